# The flags of Baryon's own targets, kept off the code of a project that consumes Baryon: warnings,
# and no FMA contraction, so that Debug, Release and every machine produce the same bits (goldens
# depend on it); BARYON_SIMD=0 when the SIMD paths are off; with BARYON_SANITIZE or BARYON_FUZZ,
# the sanitizers and the fuzzer's coverage.
#
# baryon_target_flags(target) applies them PRIVATE, with ISO C++ for the target itself. A static
# library also passes the sanitizers' link options on to whatever links it, since its objects
# need their runtime.

set(BARYON_PRIVATE_FLAGS -Wall -Wextra -ffp-contract=off)
set(BARYON_LINK_FLAGS)
if(BARYON_SANITIZE)
  list(APPEND BARYON_PRIVATE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
       -fno-omit-frame-pointer)
  list(APPEND BARYON_LINK_FLAGS -fsanitize=address,undefined)
endif()
if(BARYON_FUZZ)
  list(APPEND BARYON_PRIVATE_FLAGS ${BARYON_FUZZ_FLAGS})
  list(APPEND BARYON_LINK_FLAGS -fsanitize=address,undefined)
endif()

function(baryon_target_flags target)
  target_compile_options(${target} PRIVATE ${BARYON_PRIVATE_FLAGS})
  if(NOT BARYON_SIMD)
    target_compile_definitions(${target} PRIVATE BARYON_SIMD=0)
  endif()
  # ISO C++ (-std=c++20, not gnu++20), as Baryon has always been built.
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  if(NOT BARYON_LINK_FLAGS)
    return()
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    target_link_options(${target} INTERFACE ${BARYON_LINK_FLAGS})
  else()
    target_link_options(${target} PRIVATE ${BARYON_LINK_FLAGS})
  endif()
endfunction()
