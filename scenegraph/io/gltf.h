// glTF 2.0 (.gltf with its buffers, or binary .glb) through tinygltf. The node hierarchy is kept
// as it is (matrix or TRS, column-major as the spec says); a mesh used by many nodes stays one
// mesh. Each glTF primitive becomes one Mesh (one material); triangle strips and fans are
// converted, points and lines are skipped with one warning. Cameras become CameraNodes, and
// animations Scene::animations (channels targeting what Baryon cannot move are skipped with a
// warning).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "raster/texture.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

// `scene_index`: which glTF scene to load (default: the file's `scene`, else scene 0; a file
// with no scenes at all is an error). Throws baryon::Error naming the file and the place
// (accessor, mesh, primitive, node) for anything invalid: indices out of range, non-finite
// positions, missing buffers, unsupported sparse accessors or Draco compression, glTF 1.0.
// Non-fatal things (textures other than base colour, skipped points and lines) are appended
// to `warnings` once each when it is given.
//
// TEXCOORD_0 and TEXCOORD_1 (float, or normalized unsigned byte / short) become Mesh::uvs and
// uvs1. A material's pbrMetallicRoughness.baseColorTexture becomes its base_color_texture: the
// image (a data URI, a buffer view, or a file beside the model) decoded by `textures` (null: a
// cache of this call's own), the texture's sampler, texCoord and KHR_texture_transform. A
// missing or undecodable image, an index out of range or a bad sampler enum throws, naming the
// file, the place and the material; a texture whose image only an extension supplies (no
// `source`) leaves its material untextured, with a warning.
Scene load_gltf(const std::filesystem::path& path, std::optional<int> scene_index = std::nullopt,
                std::vector<std::string>* warnings = nullptr,
                raster::TextureCache* textures = nullptr);

}  // namespace baryon::scene
