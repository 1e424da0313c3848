// glTF 2.0 (.gltf with its buffers, or binary .glb) through tinygltf. The node hierarchy is kept
// as it is (matrix or TRS, column-major as the spec says); a mesh used by many nodes stays one
// mesh. Each glTF primitive becomes one Mesh (one material); triangle strips and fans are
// converted, points and lines are skipped with one warning. Cameras become CameraNodes.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scenegraph/scene.h"

namespace baryon::scene {

// `scene_index`: which glTF scene to load (default: the file's `scene`, else scene 0; a file
// with no scenes at all is an error). Throws baryon::Error naming the file and the place
// (accessor, mesh, primitive, node) for anything invalid: indices out of range, non-finite
// positions, missing buffers, unsupported sparse accessors or Draco compression, glTF 1.0.
// Non-fatal things (textures that cannot be used yet, skipped points and lines) are appended
// to `warnings` once each when it is given.
Scene load_gltf(const std::filesystem::path& path, std::optional<int> scene_index = std::nullopt,
                std::vector<std::string>* warnings = nullptr);

}  // namespace baryon::scene
