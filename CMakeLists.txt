cmake_minimum_required(VERSION 3.25)
project(facet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FACET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FACET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FACET_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The Python module (python/): not with the sanitizers, whose runtime must be the first library a
# process loads — an interpreter that dlopens an instrumented module cannot provide that.
if(FACET_SANITIZE OR FACET_FUZZ)
  set(FACET_PYTHON_DEFAULT OFF)
else()
  set(FACET_PYTHON_DEFAULT ON)
endif()
option(FACET_PYTHON "Build the Python module facet (pybind11) and its tests" ${FACET_PYTHON_DEFAULT})
if(FACET_PYTHON)
  # The library goes into a shared module too.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # Debian's interpreter (python3-numpy lives there), not whatever python3 is first on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  endif()
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# facet never reads errno after a math call; without this, every std::sqrt keeps a branch to the
# library for a negative argument and loops of square roots are not vectorised.
add_compile_options(-fno-math-errno)
option(FACET_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only; ASan + UBSan)" OFF)
if(FACET_SANITIZE OR FACET_FUZZ)
  # GCC's `undefined` group lacks float-cast-overflow (a float → int conversion out of range);
  # clang's includes it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      $<$<CXX_COMPILER_ID:GNU>:-fsanitize=float-cast-overflow>)
  add_link_options(-fsanitize=address,undefined $<$<CXX_COMPILER_ID:GNU>:-fsanitize=float-cast-overflow>)
endif()
if(FACET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FACET_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link -gline-tables-only)
endif()

find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(TinyGLTF REQUIRED)
find_package(Ceres REQUIRED)
# The .brdf kind's GLSL: desktop OpenGL 4.3 compute through surfaceless EGL (gl/compute.h).
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
# Open MPI: one render over many processes (render/distributed.h, docs/distributed.md).
find_package(MPI REQUIRED COMPONENTS CXX)

# ---- generated tables ----------------------------------------------------------------------------
# Directional albedos for the energy-conserving model, by quadrature at build time (about 3 min on
# 2 cores). The generator uses only header-only BRDF primitives and is always optimised and
# unsanitised: it is a build tool, and its output is checked by tests/bsdf/energy_test.cpp. Its
# output does not depend on the configuration, so another build of the same sources may reuse a
# release build's: FACET_ENERGY_TABLES_FROM=FILE (scripts/build.sh and scripts/fuzz.sh pass it when
# the release build's file is newer than every source it is made from).
set(FACET_ENERGY_TABLES_FROM "" CACHE FILEPATH "an energy_tables_data.cpp to use instead of generating one")
if(FACET_ENERGY_TABLES_FROM AND EXISTS "${FACET_ENERGY_TABLES_FROM}")
  set(FACET_ENERGY_TABLES ${FACET_ENERGY_TABLES_FROM})
else()
  add_executable(gen_energy_tables tools/gen_energy_tables.cpp)
  target_include_directories(gen_energy_tables PRIVATE src)
  set_property(TARGET gen_energy_tables PROPERTY COMPILE_OPTIONS -O2)
  set_property(TARGET gen_energy_tables PROPERTY LINK_OPTIONS "")
  target_link_libraries(gen_energy_tables PRIVATE Threads::Threads)
  set(FACET_ENERGY_TABLES ${CMAKE_CURRENT_BINARY_DIR}/generated/energy_tables_data.cpp)
  add_custom_command(
    OUTPUT ${FACET_ENERGY_TABLES}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND gen_energy_tables ${FACET_ENERGY_TABLES}
    DEPENDS gen_energy_tables
    COMMENT "Generating the energy tables (quadrature)")
endif()

# The real-time shader `facet bake` copies into every bake folder, embedded as text (a change to
# shaders/facet_ibl.glsl re-runs the configure step, which regenerates it).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/shaders/facet_ibl.glsl FACET_IBL_GLSL)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/facet_ibl.glsl)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/facet_ibl_glsl.h.in
     "// Generated from shaders/facet_ibl.glsl by CMakeLists.txt: do not edit.\n#pragma once\nnamespace facet {\ninline constexpr const char* kFacetIblGlsl = R\"facet_glsl(@FACET_IBL_GLSL@)facet_glsl\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/facet_ibl_glsl.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/facet_ibl_glsl.h @ONLY)

# ---- the library -------------------------------------------------------------------------------
add_library(facet
  ${FACET_ENERGY_TABLES}
  src/facet/file.cpp
  src/facet/progress.cpp
  src/facet/sampling/warp.cpp
  src/facet/bsdf/material.cpp
  src/facet/bsdf/dielectric.cpp
  src/facet/bsdf/random_walk.cpp
  src/facet/bsdf/disney.cpp
  src/facet/bsdf/openpbr.cpp
  src/facet/bsdf/transmissive.cpp
  src/facet/bsdf/merl.cpp
  src/facet/bsdf/rgl.cpp
  src/facet/math/spectrum.cpp
  src/facet/suggest.cpp
  src/facet/bsdf/brdf_file.cpp
  src/facet/bsdf/glsl_brdf.cpp
  src/facet/bsdf/glsl_source.cpp
  src/facet/bsdf/glsl_es.cpp
  src/facet/bsdf/file_brdf.cpp
  src/facet/bsdf/file_brdf_gl.cpp
  src/facet/gl/compute.cpp
  src/facet/bsdf/bsdf.cpp
  src/facet/analysis/chi2.cpp
  src/facet/analysis/checks.cpp
  src/facet/analysis/measured_checks.cpp
  src/facet/analysis/file_sampler.cpp
  src/facet/analysis/fit.cpp
  src/facet/analysis/verify.cpp
  src/facet/analysis/brdf_batch.cpp
  src/facet/scene/material_spec.cpp
  src/facet/plot/canvas.cpp
  src/facet/plot/axes.cpp
  src/facet/plot/ticks.cpp
  src/facet/plot/table.cpp
  src/facet/plot/data.cpp
  src/facet/plot/polar.cpp
  src/facet/plot/slice.cpp
  src/facet/plot/lobe.cpp
  src/facet/plot/albedo.cpp
  src/facet/plot/terms.cpp
  src/facet/plot/sphere.cpp
  src/facet/plot/sphere_trace.cpp
  src/facet/plot/picture.cpp
  src/facet/image/decode.cpp
  src/facet/image/image.cpp
  src/facet/image/ktx2.cpp
  src/facet/image/tone.cpp
  src/facet/image/stb_image_write.cpp
  src/facet/image/texture.cpp
  src/facet/image/hdr.cpp
  src/facet/image/read_image.cpp
  src/facet/scene/scene.cpp
  src/facet/scene/environment.cpp
  src/facet/scene/load_json.cpp
  src/facet/scene/load_gltf.cpp
  src/facet/scene/load_obj.cpp
  src/facet/scene/load_scene.cpp
  src/facet/render/accel.cpp
  src/facet/render/lights.cpp
  src/facet/render/environment_sampler.cpp
  src/facet/render/job.cpp
  src/facet/render/compare.cpp
  src/facet/render/integrator.cpp
  src/facet/render/mnee.cpp
  src/facet/render/checkpoint.cpp
  src/facet/render/distributed.cpp
  src/facet/bake/ibl.cpp
  src/facet/bake/bake.cpp
)
target_include_directories(facet PUBLIC src PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Drawing code turns pixel and item counts into coordinates everywhere; -Wconversion there would
# only ask for casts. It stays on for the numeric code.
file(GLOB FACET_PLOT_SOURCES CONFIGURE_DEPENDS src/facet/plot/*.cpp)
set_source_files_properties(${FACET_PLOT_SOURCES} PROPERTIES COMPILE_OPTIONS -Wno-conversion)
target_compile_definitions(facet PUBLIC FACET_VERSION="${PROJECT_VERSION}")
target_link_libraries(facet PUBLIC fmt::fmt Threads::Threads nlohmann_json::nlohmann_json PkgConfig::CAIRO
                      embree TBB::tbb OpenEXR::OpenEXR PkgConfig::STB PNG::PNG JPEG::JPEG TinyGLTF::TinyGLTF Ceres::ceres
                      OpenGL::OpenGL OpenGL::EGL MPI::MPI_CXX)
target_compile_definitions(facet PUBLIC FACET_HAVE_MPI=1)

# ---- the command-line tool ---------------------------------------------------------------------
add_executable(facet_cli
  apps/facet/main.cpp
  apps/facet/cmd_brdf.cpp
  apps/facet/cmd_verify.cpp
  apps/facet/cmd_plot.cpp
  apps/facet/cmd_render.cpp
  apps/facet/cmd_fit.cpp apps/facet/cmd_bake.cpp
  apps/facet/options.cpp
)
set_target_properties(facet_cli PROPERTIES OUTPUT_NAME facet)
target_link_libraries(facet_cli PRIVATE facet CLI11::CLI11)

# A documentation tool: both models side by side on the benchmark grid (docs/brdf.md).
add_executable(compare_models tools/compare_models.cpp)
target_link_libraries(compare_models PRIVATE facet)

# ---- tests and benchmarks ----------------------------------------------------------------------
if(FACET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FACET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FACET_PYTHON)
  add_subdirectory(python)
endif()
if(FACET_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
