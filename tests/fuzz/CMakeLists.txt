# libFuzzer targets (BARYON_FUZZ=ON, clang only): one per reader, plus the rasterizer and the
# ray caster fed arbitrary geometry. Everything they link, Baryon's own code and the readers it
# relies on, is built with AddressSanitizer, UndefinedBehaviorSanitizer and the fuzzer's
# coverage instrumentation (see the top-level CMakeLists.txt). tools/fuzz builds and runs them.

# Debian ships tinyobjloader, tinygltf and stb_image as shared libraries built without any of
# that, so the fuzzer would be blind inside them and ASan could not see their memory errors.
# Their implementations are compiled here from the same Debian headers, instrumented; these
# objects come first on the link line, so they are the ones used.
add_library(baryon_fuzz_readers OBJECT instrumented_readers.cpp instrumented_stb.cpp)
target_compile_options(baryon_fuzz_readers PRIVATE -w ${BARYON_FUZZ_FLAGS})
# stb_image 2.27's JPEG bit reader shifts by 32 or more where a scan's data ends inside a code
# (tests/fuzz/regressions/texture/jpeg_stb_shift_of_negative_bit_count): undefined behaviour in
# the library that decodes garbage pixels and touches no memory it should not. It is not ours to
# fix, so that one check is left out of stb's object; every other check stays.
set_source_files_properties(instrumented_stb.cpp PROPERTIES COMPILE_OPTIONS
                            -fno-sanitize=shift-exponent)
target_link_libraries(baryon_fuzz_readers PRIVATE tinyobjloader::tinyobjloader
                      TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PkgConfig::STB)

set(BARYON_FUZZ_TARGETS)
function(baryon_fuzz_target name source)
  add_executable(${name} ${source} $<TARGET_OBJECTS:baryon_fuzz_readers>)
  target_link_libraries(${name} PRIVATE baryon_scenegraph)
  baryon_target_flags(${name})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  set(BARYON_FUZZ_TARGETS ${BARYON_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

baryon_fuzz_target(fuzz_obj fuzz_scene_file.cpp)
target_compile_definitions(fuzz_obj PRIVATE BARYON_FUZZ_EXTENSION=".obj")
baryon_fuzz_target(fuzz_gltf fuzz_scene_file.cpp)
target_compile_definitions(fuzz_gltf PRIVATE BARYON_FUZZ_EXTENSION=".gltf")
baryon_fuzz_target(fuzz_glb fuzz_scene_file.cpp)
target_compile_definitions(fuzz_glb PRIVATE BARYON_FUZZ_EXTENSION=".glb")
baryon_fuzz_target(fuzz_json_scene fuzz_scene_file.cpp)
target_compile_definitions(fuzz_json_scene PRIVATE BARYON_FUZZ_EXTENSION=".json")
baryon_fuzz_target(fuzz_png fuzz_png.cpp)
baryon_fuzz_target(fuzz_rasterizer fuzz_rasterizer.cpp)
baryon_fuzz_target(fuzz_raycast fuzz_raycast.cpp)
baryon_fuzz_target(fuzz_texture fuzz_texture.cpp)

add_custom_target(fuzz_targets DEPENDS ${BARYON_FUZZ_TARGETS})
