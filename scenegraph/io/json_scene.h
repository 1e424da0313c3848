// Baryon's own readable scene format (.json), documented in docs/scene-format.md: nodes with
// names, transforms, children and mesh references; named meshes (built-in primitives or
// external .obj / .gltf / .glb files, relative to the JSON file) and materials shared by many
// nodes; camera, lights, default shading mode and image size; keyframed animations of node
// properties (Scene::animations, glTF's semantics).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "raster/texture.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

// Throws baryon::Error whose message names the file and the JSON path of the problem, e.g.
// `scene.json: nodes[3].children[1]: no node named "forearm"`.
// `textures` decodes every texture of the scene and of the files it pulls in, each once (null: a
// cache of this call's own).
Scene load_json_scene(const std::filesystem::path& path,
                      std::vector<std::string>* warnings = nullptr,
                      raster::TextureCache* textures = nullptr);

}  // namespace baryon::scene
