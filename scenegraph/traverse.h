// The walk over a scene's paths that flatten() and the ray caster share: every mesh instance
// reached along a path from a root, in depth-first order, with its world transform (the product
// of the local transforms along the path). Built on walk() (scenegraph/walk.h), so nothing here
// recurses on the input's structure: a chain a million nodes deep costs a million stack entries
// on the heap, not a million frames.
//
// Before walking, the walk counts what it would produce (count_instances) and refuses a scene
// whose instances would not fit in memory, so that a graph of shared subtrees that multiplies
// into 2^60 paths is refused at once instead of being enumerated.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "scenegraph/scene.h"
#include "scenegraph/transform.h"

namespace baryon::scene {

// Every mesh valid (check_mesh) and its material index in range: the checks flatten() and the
// ray caster both make before they walk, so that both refuse the same scenes with one message.
// Node material overrides are checked too.
void check_scene_meshes(const Scene& scene);

// The material an instance is drawn with: that of the nearest node on its path (the node holding
// the mesh first) that overrides it (Node::material), else the mesh's own; 0 when the scene has
// no materials. `path` as for_each_instance gives it, checked by check_scene_meshes().
std::uint32_t instance_material(const Scene& scene, std::span<const NodeId> path, MeshId mesh);

// What walking `scene` would produce, counted without producing it. The number of paths from the
// roots to each node is found by dynamic programming over the graph in topological order (each
// node and each child link visited once, however many paths share them). Counts saturate at
// 2^64 - 1 instead of wrapping.
struct SceneCounts {
    std::uint64_t instances = 0;  // (path, mesh) pairs: flatten()'s objects
    std::uint64_t triangles = 0;  // what flatten() writes
    std::uint64_t vertices = 0;
    std::uint64_t path_nodes = 0;   // the summed length of the instances' paths
    std::uint64_t node_paths = 0;   // paths from a root to any node, meshes or not
    std::size_t nodes_reached = 0;  // distinct nodes reachable from the roots
    std::size_t depth = 0;          // nodes on the longest path from a root
};

// Throws baryon::Error when a node is its own ancestor (naming the path) or an index is out of
// range. Iterative; time and memory linear in nodes + child links + mesh references.
SceneCounts count_instances(const Scene& scene);

// Memory a walk keeps per instance (its record, world transform and path) and per path node.
constexpr std::uint64_t kBytesPerInstance = 256;
constexpr std::uint64_t kBytesPerPathNode = 4;
// The largest number of instances: object ids are 32-bit.
constexpr std::uint64_t kMaxInstances = 0xfffffffeu;

// "1152921504606846976 (about 2^60)": a count for messages; "more than 2^64" when saturated.
std::string count_text(std::uint64_t n);

// Throws baryon::Error when the instances of `counts` would need more than `memory_limit` bytes
// (0: baryon::default_memory_limit()) by kBytesPerInstance and kBytesPerPathNode, or exceed
// kMaxInstances. The message says how many there would be and what the limit is.
void check_instance_limits(const SceneCounts& counts, std::uint64_t memory_limit);

// visit(path, mesh, world_from_model) once per (path, mesh instance), in the order flatten()
// numbers its object ids. Counts first and throws baryon::Error as check_instance_limits() does,
// and on a cycle, an index out of range, or a world transform that cannot be drawn: not finite
// (a long chain of scales can overflow) or projective (its last row is not 0, 0, 0, 1). Subtrees
// without instances are not walked, so the walk costs at most the instances' path nodes.
void for_each_instance(const Scene& scene,
                       const std::function<void(std::span<const NodeId> path, MeshId mesh,
                                                const Transform& world)>& visit,
                       std::uint64_t memory_limit = 0);

// visit(path, world_from_node) once per path from a root to every node, meshes or not (frames
// and names are drawn for nodes without meshes too), depth first with parents before children.
// Throws baryon::Error as count_instances() does, and when there are more than `max_paths`
// such paths (counted before walking, so a graph of shared subtrees is refused at once).
void for_each_node(
    const Scene& scene,
    const std::function<void(std::span<const NodeId> path, const glm::mat4& world)>& visit,
    std::uint64_t max_paths);

}  // namespace baryon::scene
