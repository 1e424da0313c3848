// The implementations of tinyobjloader and tinygltf, from the Debian headers, for the fuzzing
// build only (see CMakeLists.txt): compiled with the sanitizers and coverage instrumentation.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
