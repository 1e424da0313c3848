# Where the tests find the programs they start as child processes (`baryon`, the examples). In a
# cross build (CMAKE_CROSSCOMPILING_EMULATOR set, cmake/aarch64-linux-gnu.cmake) the built
# programs cannot be started directly: a child the tests start is the build machine's process,
# and without binfmt_misc its kernel does not know the target's executables. There, each program
# gets a shell script of the same name in <build>/emulated/ that runs it under the emulator, and
# the tests start those instead.

# Sets `out` to the folder that holds the programs a test may start: the build folder of
# `target`, or the emulated/ folder of scripts, written for each target in ARGN.
function(baryon_test_program_dir out target)
  if(NOT CMAKE_CROSSCOMPILING OR NOT CMAKE_CROSSCOMPILING_EMULATOR)
    set(${out} "$<TARGET_FILE_DIR:${target}>" PARENT_SCOPE)
    return()
  endif()
  set(dir "${PROJECT_BINARY_DIR}/emulated")
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR "\" \"" emulator)
  foreach(program ${target} ${ARGN})
    file(GENERATE OUTPUT "${dir}/$<TARGET_FILE_NAME:${program}>"
         CONTENT "#!/bin/sh\nexec \"${emulator}\" \"$<TARGET_FILE:${program}>\" \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                          WORLD_READ WORLD_EXECUTE)
  endforeach()
  set(${out} "${dir}" PARENT_SCOPE)
endfunction()
