# libFuzzer harnesses, one per parser (tests/fuzz/README.md). Built only with -DFACET_FUZZ=ON and
# clang: the whole library is then compiled with -fsanitize=fuzzer-no-link,address,undefined.
set(FACET_FUZZERS scene_json gltf obj image hdr exr pfm merl csv material render brdf rgl)
foreach(name ${FACET_FUZZERS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE facet)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
