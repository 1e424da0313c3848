#include "scenegraph/io/load.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "scenegraph/io/gltf.h"
#include "scenegraph/io/json_scene.h"
#include "scenegraph/io/obj.h"

namespace baryon::scene {

Scene load_scene(const std::filesystem::path& path, const LoadOptions& options,
                 std::vector<std::string>* warnings, raster::TextureCache* textures) {
    raster::TextureCache own_textures;
    if (!textures) textures = &own_textures;
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (options.gltf_scene && ext != ".gltf" && ext != ".glb")
        throw Error(path.string() + ": a scene index applies to glTF files only");
    if (ext == ".obj") return load_obj(path, warnings, textures);
    if (ext == ".gltf" || ext == ".glb")
        return load_gltf(path, options.gltf_scene, warnings, textures);
    if (ext == ".json") return load_json_scene(path, warnings, textures);
    throw Error(path.string() + ": unknown scene format '" + ext +
                "' (Baryon reads .obj, .gltf, .glb and .json scene files)");
}

}  // namespace baryon::scene
