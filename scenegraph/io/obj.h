// Wavefront OBJ through tinyobjloader: one root node named after the file, one mesh per material
// used (so each mesh has a single material). Faces are triangulated; `v x y z r g b` vertex
// colours and `usemtl` / .mtl diffuse colours (Kd) are kept; missing normals are computed as
// area-weighted vertex normals. `vt` texture coordinates become Mesh::uvs, flipped to glTF's v
// down (v' = 1 - v), a position split into several vertices where faces give it different
// normals or vt; a material's `map_Kd` (relative to its .mtl) is decoded through the
// TextureCache and bound as its base colour texture, "-o" / "-s" as its UvTransform and "-clamp"
// as CLAMP_TO_EDGE (other options are warned about and ignored). tinyobjloader accepts out-of-range
// indices silently, so every index and every number is checked here.
// Big files are parsed in parallel (obj_parse.h), to the same result bit for bit; a file that
// parser does not take, among them every broken one, is read by tinyobjloader alone.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "raster/texture.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

// How load_obj parses; the defaults are for every caller. Tests and benchmarks set the rest to
// compare the ways, whose results are the same.
struct ObjParseOptions {
    int threads = 0;              // 0: one per CPU this process may use
    std::size_t chunk_bytes = 0;  // 0: chosen from the file's size and the threads
    bool reference_only = false;  // tinyobjloader alone, as before the parallel parser
};

// Throws baryon::Error ("FILE: what and where") on a missing or unreadable file, an index out of
// range, or a non-finite number. Non-fatal oddities (points or lines skipped, a missing .mtl)
// are appended to `warnings` when it is given.
// `textures` decodes the materials' images (shared by every file of a scene load: each image is
// decoded once); null: a cache of this call's own. A missing or undecodable map_Kd image throws.
Scene load_obj(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr,
               raster::TextureCache* textures = nullptr, const ObjParseOptions& options = {});

}  // namespace baryon::scene
