cmake_minimum_required(VERSION 3.21)
project(baryon VERSION 0.1.0 LANGUAGES CXX)

# A project that adds Baryon (add_subdirectory, FetchContent) keeps its own build type, standard
# and flags; only a build of Baryon itself defaults to Release.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(BARYON_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BARYON_BUILD_TESTS "Build the doctest suite" ${PROJECT_IS_TOP_LEVEL})
option(BARYON_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(BARYON_BUILD_BENCH "Build the benchmark programs in bench/" ${PROJECT_IS_TOP_LEVEL})
option(BARYON_INSTALL "Install the libraries, headers, the baryon program and the CMake package"
       ${PROJECT_IS_TOP_LEVEL})
# OFF: only the scalar reference paths are compiled (core/simd.h), for machines and compilers
# the vector paths do not serve, and to test the scalar paths alone.
option(BARYON_SIMD "Compile the SIMD paths beside their scalar references" ON)

find_package(glm REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# PNG output (raster/image.cpp): the filtered rows compressed by libdeflate.
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# The moving outputs (raster/animated_image.h): GIF with a libimagequant palette, animated WebP.
find_package(GIF REQUIRED)
pkg_check_modules(IMAGEQUANT REQUIRED IMPORTED_TARGET imagequant)
pkg_check_modules(WEBPMUX REQUIRED IMPORTED_TARGET libwebpmux)
find_package(Threads REQUIRED)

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
endif()

include(GNUInstallDirs)
include(${PROJECT_SOURCE_DIR}/cmake/BaryonFlags.cmake)

add_library(baryon_core STATIC
  core/memory.cpp
  core/output_file.cpp
  core/platform.cpp
  core/thread_pool.cpp
)
add_library(baryon::core ALIAS baryon_core)
add_library(Baryon::core ALIAS baryon_core)
# The include root is the repository root in the tree ("raster/image.h", and the golden helper as
# <baryon/testing/golden.h>); installed, the headers sit under include/baryon/, and both
# include/baryon and include are searched, so the same lines work (cmake/BaryonInstall.cmake).
target_include_directories(baryon_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/baryon>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(baryon_core PUBLIC cxx_std_20)
# The public headers use glm's vectors with x, y, z, w only: a consumer must see the same types.
target_compile_definitions(baryon_core PUBLIC GLM_FORCE_XYZW_ONLY)
target_link_libraries(baryon_core PUBLIC Threads::Threads)

add_library(baryon_raster STATIC
  raster/animated_gif.cpp
  raster/animated_image.cpp
  raster/animated_webp.cpp
  raster/camera.cpp
  raster/caption.cpp
  raster/detail/clip.cpp
  raster/detail/deflate_join.cpp
  raster/color_space.cpp
  raster/compare.cpp
  raster/crosscheck.cpp
  raster/image.cpp
  raster/lighting.cpp
  raster/overlay.cpp
  raster/panels.cpp
  raster/zoom_view.cpp
  raster/rasterizer.cpp
  raster/render_options.cpp
  raster/samples.cpp
  raster/detail/setup.cpp
  raster/detail/shade_run.cpp
  raster/detail/tile_raster.cpp
  raster/detail/shaders.cpp
  raster/detail/shading.cpp
  raster/text.cpp
  raster/texture.cpp
  raster/texture_sampling.cpp
  raster/triangle_soup.cpp
  raster/video_pipe.cpp
)
add_library(baryon::raster ALIAS baryon_raster)
add_library(Baryon::raster ALIAS baryon_raster)
target_link_libraries(baryon_raster PUBLIC baryon_core glm::glm
                      PRIVATE PkgConfig::STB PkgConfig::DEFLATE GIF::GIF PkgConfig::IMAGEQUANT
                              PkgConfig::WEBPMUX)

add_library(baryon_scenegraph STATIC
  scenegraph/animation.cpp
  scenegraph/builtin_scenes.cpp
  scenegraph/bvh.cpp
  scenegraph/default_scene.cpp
  scenegraph/deform.cpp
  scenegraph/flatten.cpp
  scenegraph/io/checked_json.cpp
  scenegraph/io/gltf.cpp
  scenegraph/io/gltf_check.cpp
  scenegraph/io/input_file.cpp
  scenegraph/io/json_scene.cpp
  scenegraph/io/load.cpp
  scenegraph/io/obj.cpp
  scenegraph/io/obj_parse.cpp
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
add_library(Baryon::scenegraph ALIAS baryon_scenegraph)
# nlohmann_json is header-only: nothing of it is left to link, so an installed package does not
# ask a consumer for it. The readers with libraries are found again by BaryonConfig.cmake.
target_link_libraries(baryon_scenegraph PUBLIC baryon_raster
                      PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF
                              $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# Golden-image checks for doctest and GoogleTest suites, Baryon's own and a user's
# (baryon/testing/golden.h).
add_library(baryon_testing STATIC baryon/testing/golden.cpp)
add_library(baryon::testing ALIAS baryon_testing)
add_library(Baryon::testing ALIAS baryon_testing)
target_link_libraries(baryon_testing PUBLIC baryon_raster)

foreach(library core raster scenegraph testing)
  set_target_properties(baryon_${library} PROPERTIES EXPORT_NAME ${library})
  baryon_target_flags(baryon_${library})
endforeach()

add_executable(baryon
  cli/args.cpp
  cli/batch_command.cpp
  cli/batch_jobs.cpp
  cli/batch_shard.cpp
  cli/batch_workers.cpp
  cli/bench_command.cpp
  cli/compare_command.cpp
  cli/compare_flag.cpp
  cli/flatten_command.cpp
  cli/frames.cpp
  cli/info_command.cpp
  cli/main.cpp
  cli/overlay_flags.cpp
  cli/pick_command.cpp
  cli/progress.cpp
  cli/render_command.cpp
  cli/scene_flags.cpp
  cli/sequence.cpp
)
target_link_libraries(baryon PRIVATE baryon_scenegraph nlohmann_json::nlohmann_json)
target_compile_definitions(baryon PRIVATE BARYON_VERSION="${PROJECT_VERSION}")
baryon_target_flags(baryon)

if(BARYON_BUILD_EXAMPLES)
  set(BARYON_EXAMPLES robot_arm instancing shading)
  foreach(example ${BARYON_EXAMPLES})
    add_executable(example_${example} examples/${example}.cpp)
    target_link_libraries(example_${example} PRIVATE baryon_scenegraph)
    baryon_target_flags(example_${example})
  endforeach()
endif()

if(BARYON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BARYON_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BARYON_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(BARYON_INSTALL)
  include(${PROJECT_SOURCE_DIR}/cmake/BaryonInstall.cmake)
endif()
