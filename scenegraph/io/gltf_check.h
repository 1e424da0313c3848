// What a glTF file must pass before tinygltf sees it, because tinygltf would crash on it, read
// it wrongly or say only "Invalid glTF binary.": its size, the GLB header, the JSON's nesting
// depth and syntax, the glTF version, the type of every core property (after the schema of the
// specification), the required extensions, the buffer views and the external buffer files.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "raster/texture.h"

namespace baryon::scene {

// Which optional camera numbers the file gave: tinygltf writes 0 for an absent zfar or
// aspectRatio, which cannot be told from a 0 in the file.
struct CameraFacts {
    bool has_zfar = false;
    bool has_aspect = false;
};

// A material's baseColorTexture.extensions.KHR_texture_transform, checked (tinygltf keeps
// extensions as untyped values): the transform and the texCoord it may override.
struct TextureTransformFacts {
    raster::UvTransform transform;
    std::optional<int> tex_coord;
};

// A glTF file read once and checked. tinygltf is handed `bytes`, never the path.
struct CheckedGltf {
    std::string bytes;                 // the whole file
    bool binary = false;               // a .glb (by name or by its magic number)
    std::vector<CameraFacts> cameras;  // one per "cameras" entry
    // One per "materials" entry: its base colour texture's KHR_texture_transform, if any.
    std::vector<std::optional<TextureTransformFacts>> base_color_transforms;
    // Per "animations" entry, the JSON index of each channel tinygltf keeps: it drops a channel
    // whose target has no node (KHR_animation_pointer's), reporting one error for each, which
    // run_tinygltf expects `channels_without_node` times.
    std::vector<std::vector<std::size_t>> animation_channels;
    std::size_t channels_without_node = 0;
    std::vector<std::string> warnings;  // without the file name
};

// A URI's file name as tinygltf reads it: '+' is a space, %XY a byte.
std::string url_decode(const std::string& uri);

// Throws baryon::Error with `where` as the file and the JSON path of the problem.
CheckedGltf read_checked_gltf(const std::filesystem::path& path, const std::string& where);

}  // namespace baryon::scene
