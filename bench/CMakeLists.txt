find_package(benchmark REQUIRED)
add_executable(bench_brdf bench_brdf.cpp)
target_link_libraries(bench_brdf PRIVATE facet benchmark::benchmark)
add_executable(measured_noise measured_noise.cpp)
target_link_libraries(measured_noise PRIVATE facet)
add_executable(bake_accuracy bake_accuracy.cpp)
target_link_libraries(bake_accuracy PRIVATE facet)
add_executable(trace_bench trace_bench.cpp)
target_link_libraries(trace_bench PRIVATE facet)
if(FACET_BUILD_TESTS)
  # facet's Accel and raw Embree agree ray by ray on a small copy of the large benchmark scene.
  add_test(NAME bench.trace_bench_agrees_with_raw_embree
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/bench/test_trace_bench.py $<TARGET_FILE:trace_bench> $<TARGET_FILE:facet_cli>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/trace_bench_test)
endif()
# A .brdf file's GLSL in batches (bsdf/glsl_brdf.h): evaluations per second.
add_executable(bench_glsl bench_glsl.cpp)
target_link_libraries(bench_glsl PRIVATE facet benchmark::benchmark)
target_compile_definitions(bench_glsl PRIVATE FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_film bench_film.cpp)
target_link_libraries(bench_film PRIVATE facet benchmark::benchmark)
# The environment's importance sampling: the guide table's CDF inversion against a binary search.
add_executable(bench_env bench_env.cpp)
target_link_libraries(bench_env PRIVATE facet benchmark::benchmark)
# Shadow caustics' search (render/mnee.h): caustic_paths per receiver, near a ball and across a floor.
add_executable(bench_mnee bench_mnee.cpp)
target_link_libraries(bench_mnee PRIVATE facet benchmark::benchmark)
