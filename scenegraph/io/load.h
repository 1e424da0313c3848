// Loading a scene file by its extension. Today: Wavefront OBJ. glTF 2.0 / GLB and the JSON scene
// format are refused with a message that says they are not supported yet.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scenegraph/scene.h"

namespace baryon::scene {

// Throws baryon::Error naming the file on any problem; warnings are appended when given.
Scene load_scene(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

}  // namespace baryon::scene
