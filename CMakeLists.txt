cmake_minimum_required(VERSION 3.20)
project(baryon VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BARYON_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BARYON_BUILD_TESTS "Build the doctest suite" ON)
option(BARYON_BUILD_EXAMPLES "Build the example programs" ON)

find_package(glm REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(Threads REQUIRED)

# Every target of the project: warnings on, and no FMA contraction, so that Debug, Release and
# every machine produce the same bits (goldens depend on it).
add_library(baryon_flags INTERFACE)
target_compile_options(baryon_flags INTERFACE -Wall -Wextra -ffp-contract=off)
target_include_directories(baryon_flags INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(baryon_flags INTERFACE GLM_FORCE_XYZW_ONLY)
if(BARYON_SANITIZE)
  target_compile_options(baryon_flags INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(baryon_flags INTERFACE -fsanitize=address,undefined)
endif()

# Fuzzing (tests/fuzz, tools/fuzz): libFuzzer targets, with every library they use built with
# ASan, UBSan and coverage instrumentation. Needs clang (CC=clang CXX=clang++) and its runtime
# (Debian: clang, libclang-rt-dev); configure it in a build folder of its own.
option(BARYON_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(BARYON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BARYON_FUZZ needs clang: configure with CC=clang CXX=clang++ "
                        "in a fresh build folder")
  endif()
  set(BARYON_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                        -fno-omit-frame-pointer -g)
  target_compile_options(baryon_flags INTERFACE ${BARYON_FUZZ_FLAGS})
  target_link_options(baryon_flags INTERFACE -fsanitize=address,undefined)
endif()

add_library(baryon_core STATIC
  core/memory.cpp
  core/output_file.cpp
  core/thread_pool.cpp
)
add_library(baryon::core ALIAS baryon_core)
target_link_libraries(baryon_core PUBLIC baryon_flags Threads::Threads)

add_library(baryon_raster STATIC
  raster/camera.cpp
  raster/caption.cpp
  raster/detail/clip.cpp
  raster/compare.cpp
  raster/crosscheck.cpp
  raster/image.cpp
  raster/lighting.cpp
  raster/overlay.cpp
  raster/panels.cpp
  raster/rasterizer.cpp
  raster/render_options.cpp
  raster/detail/setup.cpp
  raster/detail/shade_run.cpp
  raster/detail/tile_raster.cpp
  raster/detail/shading.cpp
  raster/text.cpp
  raster/triangle_soup.cpp
)
add_library(baryon::raster ALIAS baryon_raster)
target_link_libraries(baryon_raster PUBLIC baryon_core glm::glm
                      PRIVATE PkgConfig::STB)

add_library(baryon_scenegraph STATIC
  scenegraph/builtin_scenes.cpp
  scenegraph/bvh.cpp
  scenegraph/default_scene.cpp
  scenegraph/flatten.cpp
  scenegraph/io/checked_json.cpp
  scenegraph/io/gltf.cpp
  scenegraph/io/gltf_check.cpp
  scenegraph/io/input_file.cpp
  scenegraph/io/json_scene.cpp
  scenegraph/io/load.cpp
  scenegraph/io/obj.cpp
  scenegraph/io/obj_writer.cpp
  scenegraph/mesh.cpp
  scenegraph/outline.cpp
  scenegraph/overlays.cpp
  scenegraph/primitives.cpp
  scenegraph/raycast.cpp
  scenegraph/raycast_renderer.cpp
  scenegraph/pose.cpp
  scenegraph/scene.cpp
  scenegraph/transform.cpp
  scenegraph/traverse.cpp
  scenegraph/triangle_intersect.cpp
  scenegraph/world_matrices.cpp
)
add_library(baryon::scenegraph ALIAS baryon_scenegraph)
target_link_libraries(baryon_scenegraph PUBLIC baryon_raster
                      PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)

add_executable(baryon
  cli/args.cpp
  cli/bench_command.cpp
  cli/compare_command.cpp
  cli/compare_flag.cpp
  cli/flatten_command.cpp
  cli/info_command.cpp
  cli/main.cpp
  cli/overlay_flags.cpp
  cli/pick_command.cpp
  cli/render_command.cpp
  cli/scene_flags.cpp
)
target_link_libraries(baryon PRIVATE baryon_scenegraph nlohmann_json::nlohmann_json)
target_compile_definitions(baryon PRIVATE BARYON_VERSION="${PROJECT_VERSION}")

if(BARYON_BUILD_EXAMPLES)
  set(BARYON_EXAMPLES robot_arm instancing shading)
  foreach(example ${BARYON_EXAMPLES})
    add_executable(example_${example} examples/${example}.cpp)
    target_link_libraries(example_${example} PRIVATE baryon_scenegraph)
  endforeach()
endif()

if(BARYON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
if(BARYON_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
