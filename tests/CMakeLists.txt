find_package(doctest REQUIRED)
include(doctest)

file(GLOB BARYON_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(baryon_tests test_main.cpp ${BARYON_TEST_SOURCES})
target_link_libraries(baryon_tests PRIVATE baryon_scenegraph baryon_testing doctest::doctest)
# The texture tests write their PNG and JPEG inputs with stb_image_write (tests/texture_images.h).
target_link_libraries(baryon_tests PRIVATE PkgConfig::STB)
# The banded PNG streams are inflated by libdeflate's decompressor too (tests/test_png_bands.cpp).
target_link_libraries(baryon_tests PRIVATE PkgConfig::DEFLATE)
# The moving-output tests decode what was written with giflib and libwebp's demuxer.
pkg_check_modules(WEBPDEMUX REQUIRED IMPORTED_TARGET libwebpdemux)
target_link_libraries(baryon_tests PRIVATE GIF::GIF PkgConfig::WEBPDEMUX)
baryon_target_flags(baryon_tests)
include(${PROJECT_SOURCE_DIR}/cmake/emulated_programs.cmake)
if(BARYON_BUILD_EXAMPLES)
  set(BARYON_TEST_PROGRAMS example_robot_arm example_instancing example_shading)
endif()
baryon_test_program_dir(program_dir baryon ${BARYON_TEST_PROGRAMS})
target_compile_definitions(baryon_tests PRIVATE
  BARYON_EXE="${program_dir}/$<TARGET_FILE_NAME:baryon>"
  BARYON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BARYON_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(baryon_tests baryon)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  # tests/test_batch.cpp: the batch's workers are started through the emulated program's script.
  target_compile_definitions(baryon_tests PRIVATE BARYON_TEST_EMULATED=1)
endif()
# The examples' command lines are tested like the CLI's (tests/test_examples.cpp).
if(BARYON_BUILD_EXAMPLES)
  target_compile_definitions(baryon_tests PRIVATE
    BARYON_EXAMPLE_DIR="${program_dir}")
  add_dependencies(baryon_tests example_robot_arm example_instancing example_shading)
endif()
doctest_discover_tests(baryon_tests)
# CTest splits a discovered name at ';', and the half-name then selects no test case at all, so a
# test case so named would never run: none may be.
add_test(NAME "no test case name holds a semicolon"
         COMMAND sh -c "! $<TARGET_FILE:baryon_tests> --list-test-cases --no-version | grep -n ';'")

# Smoke tests: every example runs and writes its pictures.
if(BARYON_BUILD_EXAMPLES)
  set(example_out ${CMAKE_CURRENT_BINARY_DIR}/examples)
  file(MAKE_DIRECTORY ${example_out})
  add_test(NAME "example robot_arm renders a pose"
           COMMAND example_robot_arm -o ${example_out}/arm.png 10 40 60)
  add_test(NAME "example robot_arm renders a sequence"
           COMMAND example_robot_arm --sequence 3 -o ${example_out}/arm_seq_)
  add_test(NAME "example instancing renders"
           COMMAND example_instancing ${example_out}/instancing.png)
  add_test(NAME "example shading renders the grid"
           COMMAND example_shading ${example_out}/shading.png)
endif()

# The golden helper's GoogleTest adapter (baryon/testing/gtest.h), in a program of its own.
find_package(GTest)
if(GTest_FOUND)
  include(GoogleTest)
  add_executable(baryon_gtest_tests gtest/test_golden_gtest.cpp)
  target_link_libraries(baryon_gtest_tests PRIVATE baryon_testing GTest::gtest_main)
  target_compile_definitions(baryon_gtest_tests PRIVATE
    BARYON_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  baryon_target_flags(baryon_gtest_tests)
  gtest_discover_tests(baryon_gtest_tests)
else()
  message(STATUS "GoogleTest not found: baryon_gtest_tests is not built "
                 "(apt-get install libgtest-dev to build it)")
endif()
