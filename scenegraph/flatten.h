// Flattening: the scene graph becomes the rasterizer's world-space triangle soup. Each mesh
// instance reached along a path from a root is written once per path with M, the product of the
// local transforms along it: positions by M, rendering normals by M_L^-T (renormalised), and
// winding flipped where M mirrors, so faces keep pointing outward.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "raster/triangle_soup.h"
#include "scenegraph/scene.h"
#include "scenegraph/transform.h"
#include "scenegraph/traverse.h"

namespace baryon::scene {

struct FlattenOptions {
    // The flattened scene (and a render of it) may need at most this many bytes
    // (0: baryon::default_memory_limit()).
    std::uint64_t memory_limit = 0;
    // How rendering normals reach world space; the geometric normal is the triangle's own and
    // never depends on it. inverse_transpose is the right one; the others are for teaching.
    NormalTransform normals = NormalTransform::inverse_transpose;
};

// One drawn instance: the soup's object id indexes this list.
struct Instance {
    std::vector<NodeId> path;  // from the root to the node holding the mesh
    MeshId mesh = 0;
    Transform world_from_model;
    std::uint32_t first_triangle = 0;  // the instance's triangles in the soup
    std::uint32_t triangle_count = 0;
};

struct Flattened {
    raster::TriangleSoup soup;
    std::vector<Instance> instances;
};

// Iterative (an explicit stack, no recursion on input structure). Throws baryon::Error when a
// node is its own ancestor (naming the path), when an index in the scene is out of range, when
// an instance's world transform cannot be drawn (see for_each_instance), and, before anything
// is allocated, when what it would write does not fit: more than 2^32 - 1 vertices or 2^32 - 2
// triangles (the soup's 32-bit indices), or more memory than `memory_limit` bytes
// (options.memory_limit) by raster::kBytesPerVertex and kBytesPerTriangle and the walk's
// kBytesPerInstance and kBytesPerPathNode. Rendering normals go through
// rendering_normal_matrix(M, options.normals) and are renormalised.
Flattened flatten(const Scene& scene, const FlattenOptions& options);
inline Flattened flatten(const Scene& scene, std::uint64_t memory_limit = 0) {
    return flatten(scene, FlattenOptions{memory_limit});
}

// The texture coordinate set a mesh drawn with `material` (an index into `materials`) is
// textured by: uvs1 (TEXCOORD_1) when the material's base_color_texture.tex_coord is 1, else
// uvs (TEXCOORD_0); null when the mesh lacks that set. flatten() writes it into
// TriangleSoup::uvs ((0, 0) where null, all of it empty when no mesh has any) and the ray caster
// interpolates it into Hit::uv, so both agree.
const std::vector<glm::vec2>* uv_set(const Mesh& mesh,
                                     const std::vector<raster::Material>& materials,
                                     std::uint32_t material);

// The memory flatten() and a render of its soup need for `counts`, in bytes (saturating).
std::uint64_t flattened_memory(const SceneCounts& counts);

// "root/arm/hand": node names joined by '/', unnamed nodes as #id.
std::string path_string(const Scene& scene, std::span<const NodeId> path);
// The same, for messages: a path longer than 2 * `keep` nodes shows its first and last `keep`
// with the number left out between them ("a/b/c/... 999994 more .../x/y/z").
std::string short_path_string(const Scene& scene, std::span<const NodeId> path,
                              std::size_t keep = 4);

}  // namespace baryon::scene
