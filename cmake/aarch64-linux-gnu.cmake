# Cross build for 64-bit Arm Linux with Debian's cross compiler (g++-aarch64-linux-gnu), against
# the arm64 multiarch packages of the libraries (BARYON_CROSS_DEPS=aarch64 tools/install-deps).
# Programs built here run under qemu-user, so CTest runs the tests as on the target
# (tools/cross-aarch64 configures build-aarch64/ with this file).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# The arm64 packages' .pc and CMake files only, never the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

find_program(BARYON_QEMU_AARCH64 qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${BARYON_QEMU_AARCH64})
