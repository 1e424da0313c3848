// Loading a scene file by its extension: Wavefront .obj, glTF 2.0 .gltf / .glb, and Baryon's
// JSON scene format (.json).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "raster/texture.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

struct LoadOptions {
    std::optional<int> gltf_scene;  // glTF: which of the file's scenes (default: its own choice)
};

// Throws baryon::Error naming the file on any problem; warnings are appended when given.
// `textures` decodes the scene's textures, shared by every file the load pulls in (a JSON scene
// naming OBJ and glTF files), so an image used by many materials or files is decoded once;
// null: one cache for this load.
Scene load_scene(const std::filesystem::path& path, const LoadOptions& options = {},
                 std::vector<std::string>* warnings = nullptr,
                 raster::TextureCache* textures = nullptr);

}  // namespace baryon::scene
