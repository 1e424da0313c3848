// Wavefront OBJ through tinyobjloader: one root node named after the file, one mesh per material
// used (so each mesh has a single material). Faces are triangulated; `v x y z r g b` vertex
// colours and `usemtl` / .mtl diffuse colours (Kd) are kept; missing normals are computed as
// area-weighted vertex normals. tinyobjloader accepts out-of-range indices silently, so every
// index and every number is checked here.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scenegraph/scene.h"

namespace baryon::scene {

// Throws baryon::Error ("FILE: what and where") on a missing or unreadable file, an index out of
// range, or a non-finite number. Non-fatal oddities (points or lines skipped, a missing .mtl)
// are appended to `warnings` when it is given.
Scene load_obj(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

}  // namespace baryon::scene
