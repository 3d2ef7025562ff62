find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' main: one temporary directory per test process (support/test_main.cpp says why).
add_library(facet_test_main OBJECT support/test_main.cpp)
target_link_libraries(facet_test_main PRIVATE GTest::gtest)

# One executable per test file; each test case becomes its own CTest test.
function(facet_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE facet GTest::gtest facet_test_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Tests that use ../shared/data find it from the source tree, and skip where it is absent.
  target_compile_definitions(${name} PRIVATE FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Tests whose statistics need the release build's speed run a reduced form under the sanitizers.
  if(FACET_SANITIZE)
    target_compile_definitions(${name} PRIVATE FACET_SANITIZED_TESTS=1)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

facet_test(math_test math/vec_frame_test.cpp)
facet_test(spectrum_test math/spectrum_test.cpp)
facet_test(pcg32_test sampling/pcg32_test.cpp)
facet_test(warp_test sampling/warp_test.cpp)
facet_test(gtr_test bsdf/gtr_test.cpp)
facet_test(smith_test bsdf/smith_test.cpp)
facet_test(vndf_test bsdf/vndf_test.cpp)
facet_test(fresnel_test bsdf/fresnel_test.cpp)
facet_test(diffuse_test bsdf/diffuse_test.cpp)
facet_test(material_test bsdf/material_test.cpp)
facet_test(disney_test bsdf/disney_test.cpp)
facet_test(openpbr_test bsdf/openpbr_test.cpp)
facet_test(energy_test bsdf/energy_test.cpp)
facet_test(sheen_test bsdf/sheen_test.cpp)
facet_test(dielectric_test bsdf/dielectric_test.cpp)
facet_test(random_walk_test bsdf/random_walk_test.cpp)
facet_test(chi2_test analysis/chi2_test.cpp)
facet_test(checks_test analysis/checks_test.cpp)
facet_test(verify_test analysis/verify_test.cpp)
facet_test(brdf_batch_test analysis/brdf_batch_test.cpp)
facet_test(fit_test analysis/fit_test.cpp)
facet_test(rusinkiewicz_test bsdf/rusinkiewicz_test.cpp)
facet_test(merl_test bsdf/merl_test.cpp)
facet_test(rgl_test bsdf/rgl_test.cpp)
facet_test(brdf_file_test bsdf/brdf_file_test.cpp)
facet_test(glsl_brdf_test bsdf/glsl_brdf_test.cpp)
facet_test(glsl_es_test bsdf/glsl_es_test.cpp)
facet_test(bsdf_test bsdf/bsdf_test.cpp)
facet_test(material_spec_test scene/material_spec_test.cpp)
facet_test(plot_test plot/plot_test.cpp)
facet_test(render_test render/render_test.cpp)
facet_test(transform_test math/transform_test.cpp)
facet_test(shortest_test math/shortest_test.cpp)
facet_test(distribution_test sampling/distribution_test.cpp)
facet_test(sobol_test sampling/sobol_test.cpp)
facet_test(texture_test image/texture_test.cpp)
facet_test(lights_test render/lights_test.cpp)
facet_test(integrator_test render/integrator_test.cpp)
facet_test(mnee_test render/mnee_test.cpp)
facet_test(ordered_merge_test render/ordered_merge_test.cpp)
facet_test(load_test scene/load_test.cpp)
facet_test(bake_test bake/bake_test.cpp)
# shaders/facet_ibl.glsl in the process's GL context (gl/compute.h: Mesa's llvmpipe, surfaceless
# EGL). Not under the sanitizers: the driver's own allocations are not facet's to answer for.
if(NOT FACET_SANITIZE)
  facet_test(shader_gl_test bake/shader_gl_test.cpp)
  target_link_libraries(shader_gl_test PRIVATE OpenGL::OpenGL)
endif()
facet_test(gltf_test scene/gltf_test.cpp)
facet_test(hostile_input_test scene/hostile_input_test.cpp)

# The command-line tool, end to end, and the comparison with the independent Python
# implementation of the Disney notes (tests/reference/disney_reference.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli.end_to_end
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py $<TARGET_FILE:facet_cli>)
# The committed plots and renders match what their commands make, and the README's test count is
# the suite's (numpy and PIL: Debian's interpreter). A release-build check: the sanitizers see the
# same code through plot_test and cli.end_to_end, and their build's suite is smaller.
if(NOT FACET_SANITIZE)
  add_test(NAME cli.docs_images
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_docs_images.py $<TARGET_FILE:facet_cli> ${PROJECT_SOURCE_DIR})
endif()
# The BRDF explorer in headless Chromium (tests/web/test_explorer.py): the WebAssembly module
# scripts/web.sh builds (build.sh runs it where emscripten is installed) against the native CLI.
# Skipped (exit 77) without the site, chromium or python3-websocket; a release-build check.
if(NOT FACET_SANITIZE)
  add_test(NAME web.explorer_in_chromium
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/test_explorer.py $<TARGET_FILE:facet_cli> ${PROJECT_SOURCE_DIR}/build/web/site)
  set_tests_properties(web.explorer_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
# BRDF Explorer .brdf files through the CLI (skips, 77, without OpenGL 4.3).
add_test(NAME cli.brdf_files
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_brdf_files.py $<TARGET_FILE:facet_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.brdf_files PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli.bake
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bake.py $<TARGET_FILE:facet_cli> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.render
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_render.py $<TARGET_FILE:facet_cli> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.disney2012_matches_independent_reference
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reference/compare_eval.py $<TARGET_FILE:facet_cli>)
# OpenPBR Surface against the independent numpy implementation of the specification.
add_test(NAME cli.openpbr_matches_independent_reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference/compare_openpbr.py $<TARGET_FILE:facet_cli>)
# RGL measured BRDFs against the independent numpy evaluation of the paper (skips, 77, without ../shared/data/rgl).
add_test(NAME cli.rgl_matches_independent_reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference/compare_rgl.py $<TARGET_FILE:facet_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.rgl_matches_independent_reference PROPERTIES SKIP_RETURN_CODE 77)
# RGL measured BRDFs through the CLI's doors (skips, 77, without ../shared/data/rgl).
# One render over many processes, checkpoints and resume (mpirun; skips, 77, without it).
add_test(NAME cli.mpi COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mpi.py $<TARGET_FILE:facet_cli>)
set_tests_properties(cli.mpi PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli.rgl
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_rgl.py $<TARGET_FILE:facet_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.rgl PROPERTIES SKIP_RETURN_CODE 77)
