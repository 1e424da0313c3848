find_package(doctest REQUIRED)
include(doctest)

file(GLOB BARYON_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(baryon_tests test_main.cpp ${BARYON_TEST_SOURCES})
target_link_libraries(baryon_tests PRIVATE baryon_scenegraph doctest::doctest)
target_compile_definitions(baryon_tests PRIVATE
  BARYON_EXE="$<TARGET_FILE:baryon>"
  BARYON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BARYON_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(baryon_tests baryon)
doctest_discover_tests(baryon_tests)
