# `cmake --install BUILD --prefix P`: the static libraries, the public headers (not raster/detail/,
# the rasterizer's stages), the baryon program, the CMake package (find_package(Baryon), targets
# Baryon::core, Baryon::raster, Baryon::scenegraph, Baryon::testing) and pkg-config files.
#
# Headers go to P/include/baryon/ with their folders, and the targets search both P/include/baryon
# and P/include: `#include "raster/image.h"` works as in the tree, and so does
# `#include <baryon/testing/golden.h>`.
include(CMakePackageConfigHelpers)

set(BARYON_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Baryon)
set(BARYON_HEADER_DIR ${CMAKE_INSTALL_INCLUDEDIR}/baryon)

install(TARGETS baryon_core baryon_raster baryon_scenegraph baryon_testing EXPORT BaryonTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS baryon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The tree's baryon/testing/ becomes include/baryon/testing/, found from include/ by the same name.
foreach(folder core raster scenegraph baryon/testing)
  get_filename_component(name ${folder} NAME)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${BARYON_HEADER_DIR}/${name}
          FILES_MATCHING PATTERN "*.h" PATTERN "detail" EXCLUDE)
endforeach()

install(EXPORT BaryonTargets NAMESPACE Baryon:: DESTINATION ${BARYON_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/BaryonConfig.cmake.in ${PROJECT_BINARY_DIR}/BaryonConfig.cmake
                              INSTALL_DESTINATION ${BARYON_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/BaryonConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/BaryonConfig.cmake ${PROJECT_BINARY_DIR}/BaryonConfigVersion.cmake
        DESTINATION ${BARYON_CMAKE_DIR})

# The .pc files find the prefix from where they are (pkg-config's ${pcfiledir}), so that they stay
# right for `cmake --install --prefix P` and for a prefix moved afterwards.
file(RELATIVE_PATH BARYON_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" BARYON_PC_TO_PREFIX "${BARYON_PC_TO_PREFIX}")
foreach(pc baryon baryon-testing)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
