#include "scenegraph/io/load.h"

#include <algorithm>
#include <cctype>

#include "raster/error.h"
#include "scenegraph/io/obj.h"

namespace baryon::scene {

Scene load_scene(const std::filesystem::path& path, std::vector<std::string>* warnings) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".obj") return load_obj(path, warnings);
    if (ext == ".gltf" || ext == ".glb" || ext == ".json")
        throw Error(path.string() + ": " + ext.substr(1) +
                    " scene files are not supported yet; this version reads .obj only");
    throw Error(path.string() + ": unknown scene format '" + ext +
                "' (this version reads .obj files)");
}

}  // namespace baryon::scene
