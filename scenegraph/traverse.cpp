#include "scenegraph/traverse.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "raster/render_options.h"
#include "scenegraph/flatten.h"
#include "scenegraph/walk.h"

namespace baryon::scene {

namespace {

constexpr std::uint64_t kSaturated = ~std::uint64_t{0};

std::uint64_t add(std::uint64_t a, std::uint64_t b) {
    std::uint64_t sum;
    return __builtin_add_overflow(a, b, &sum) ? kSaturated : sum;
}

std::uint64_t multiply(std::uint64_t a, std::uint64_t b) {
    std::uint64_t product;
    return __builtin_mul_overflow(a, b, &product) ? kSaturated : product;
}

void check_node(const Scene& scene, NodeId id) {
    if (id >= scene.nodes.size())
        throw Error("scene: node " + std::to_string(id) + " does not exist (" +
                    std::to_string(scene.nodes.size()) + " nodes)");
}

[[noreturn]] void throw_cycle(const Scene& scene, std::span<const NodeId> path) {
    throw Error("scene: node cycle: " + short_path_string(scene, path) +
                " (a node is its own ancestor)");
}

// The analysis both the count and the walk need: which nodes are reachable, in an order where
// every parent comes before its children, and which of them have an instance at or below them.
struct Analysis {
    std::vector<NodeId> topological;     // reachable nodes, parents first
    std::vector<std::uint8_t> has_mesh;  // per node: an instance at or below it
};

// Over the reachable nodes, each entered once; checks every index on the way. A node is left
// after all its children, so the order of leaving is a topological order backwards.
struct Analyser {
    const Scene& scene;
    Analysis& a;
    std::vector<NodeId> finished{};  // children before parents

    const std::vector<NodeId>& children(NodeId id) const { return scene.nodes[id].children; }
    bool follow(NodeId id) const {
        check_node(scene, id);
        return true;
    }
    void enter(std::span<const NodeId> path) const {
        for (const MeshId mesh : scene.nodes[path.back()].meshes)
            if (mesh >= scene.meshes.size())
                throw Error("scene: node '" + short_path_string(scene, path) + "' uses mesh " +
                            std::to_string(mesh) + " of " + std::to_string(scene.meshes.size()));
    }
    void leave(std::span<const NodeId> path) {
        const NodeId id = path.back();
        const Node& node = scene.nodes[id];
        std::uint8_t below = node.meshes.empty() ? 0 : 1;
        for (const NodeId child : node.children) below |= a.has_mesh[child];
        a.has_mesh[id] = below;
        finished.push_back(id);
    }
    void cycle(const WalkCycle<NodeId>& c) const { throw_cycle(scene, c.path); }
};

Analysis analyse(const Scene& scene) {
    Analysis a;
    a.has_mesh.assign(scene.nodes.size(), 0);
    Analyser analyser{scene, a};
    walk(Shared::once, scene.roots, analyser);
    a.topological.assign(analyser.finished.rbegin(), analyser.finished.rend());
    return a;
}

SceneCounts count(const Scene& scene, const Analysis& a) {
    const std::size_t n = scene.nodes.size();
    std::vector<std::uint64_t> paths(n, 0), lengths(n, 0);
    std::vector<std::size_t> depth(n, 0);
    for (const NodeId root : scene.roots) {
        paths[root] = add(paths[root], 1);
        depth[root] = 1;
    }
    SceneCounts c;
    c.nodes_reached = a.topological.size();
    for (const NodeId id : a.topological) {
        // Every path to a parent, extended by this node: `lengths` sums their lengths.
        lengths[id] = add(lengths[id], paths[id]);
        c.node_paths = add(c.node_paths, paths[id]);
        const Node& node = scene.nodes[id];
        c.depth = std::max(c.depth, depth[id]);
        for (const NodeId child : node.children) {
            paths[child] = add(paths[child], paths[id]);
            lengths[child] = add(lengths[child], lengths[id]);
            depth[child] = std::max(depth[child], depth[id] + 1);
        }
        for (const MeshId mesh : node.meshes) {
            const Mesh& m = scene.meshes[mesh];
            c.instances = add(c.instances, paths[id]);
            c.triangles = add(c.triangles, multiply(paths[id], m.triangles.size()));
            c.vertices = add(c.vertices, multiply(paths[id], m.positions.size()));
            c.path_nodes = add(c.path_nodes, lengths[id]);
        }
    }
    return c;
}

// A world transform flatten() can apply: finite, and affine (positions by M need no divide,
// normals by M_L^-T are only defined then). Products of affine matrices keep the last row
// exactly, so a tolerance only forgives files that wrote it with rounding.
void check_world(const Scene& scene, std::span<const NodeId> path, const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r]))
                throw Error("scene: node '" + short_path_string(scene, path) +
                            "': its world transform is not finite (the product of the local "
                            "transforms along the path overflows), so it cannot be drawn");
    constexpr float kTolerance = 1e-6f;
    if (std::abs(m[0][3]) > kTolerance || std::abs(m[1][3]) > kTolerance ||
        std::abs(m[2][3]) > kTolerance || std::abs(m[3][3] - 1.0f) > kTolerance) {
        char row[160];
        std::snprintf(row, sizeof row, "%g, %g, %g, %g", m[0][3], m[1][3], m[2][3], m[3][3]);
        throw Error("scene: node '" + short_path_string(scene, path) +
                    "': its world transform is projective (last row " + row +
                    ", not 0, 0, 0, 1); only affine transforms can be drawn");
    }
}

}  // namespace

void check_scene_meshes(const Scene& scene) {
    for (const Mesh& mesh : scene.meshes) {
        check_mesh(mesh, "scene");
        if (!scene.materials.empty() && mesh.material >= scene.materials.size())
            throw Error("scene: mesh '" + mesh.name + "' uses material " +
                        std::to_string(mesh.material) + " of " +
                        std::to_string(scene.materials.size()));
    }
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        const Node& node = scene.nodes[id];
        if (!node.material || *node.material < scene.materials.size()) continue;
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "..." + string&&.
        std::string message = "scene: node '";
        if (node.name.empty()) {
            message += '#';
            message += std::to_string(id);
        } else {
            message += node.name;
        }
        message += "' draws its subtree with material " + std::to_string(*node.material) + " of " +
                   std::to_string(scene.materials.size());
        throw Error(message);
    }
}

std::uint32_t instance_material(const Scene& scene, std::span<const NodeId> path, MeshId mesh) {
    for (auto it = path.rbegin(); it != path.rend(); ++it)
        if (scene.nodes[*it].material) return *scene.nodes[*it].material;
    return scene.materials.empty() ? 0 : scene.meshes[mesh].material;
}

std::string count_text(std::uint64_t n) {
    if (n == kSaturated) return "more than 2^64";
    std::string out = std::to_string(n);
    if (n >= (std::uint64_t{1} << 32)) {
        char power[32];
        std::snprintf(power, sizeof power, " (about 2^%.1f)", std::log2(double(n)));
        out += power;
    }
    return out;
}

SceneCounts count_instances(const Scene& scene) {
    return count(scene, analyse(scene));
}

void check_instance_limits(const SceneCounts& c, std::uint64_t memory_limit) {
    const std::uint64_t limit = baryon::resolve_memory_limit(memory_limit);
    const std::uint64_t need =
        add(multiply(c.instances, kBytesPerInstance), multiply(c.path_nodes, kBytesPerPathNode));
    if (c.instances > kMaxInstances || need > limit)
        throw Error("scene: it has " + count_text(c.instances) +
                    " instances, one per path from a root to a mesh (" + count_text(c.triangles) +
                    " triangles, paths of " + count_text(c.path_nodes) +
                    " nodes in all), which need about " + baryon::format_bytes(need) +
                    "; the limit is " +
                    (c.instances > kMaxInstances ? count_text(kMaxInstances) + " instances and "
                                                 : std::string()) +
                    baryon::format_bytes(limit) + " of memory");
}

namespace {

// Every path from the roots, depth first: enters every node for which wanted(id) holds (a node
// not wanted is skipped with its subtree), calling visit(path, world_from_node) on the way down.
// The analysis has found no cycle and no index out of range among the reachable nodes.
template <class Wanted, class Visit>
struct PathWalker {
    const Scene& scene;
    Wanted& wanted;
    Visit& visit;
    // Per node on the path; plain matrices: the inverse and normal matrix only where needed.
    std::vector<glm::mat4> worlds{};

    const std::vector<NodeId>& children(NodeId id) const { return scene.nodes[id].children; }
    bool follow(NodeId id) const { return wanted(id); }
    void enter(std::span<const NodeId> path) {
        const glm::mat4 local = scene.nodes[path.back()].local.parent_from_local();
        // A root's world is I * local, not local itself: the product differs in the sign of
        // a zero and where local is not finite, and flatten()'s bits must not change.
        const glm::mat4 world = worlds.empty() ? glm::mat4(1.0f) * local : worlds.back() * local;
        visit(path, world);
        worlds.push_back(world);
    }
    void leave(std::span<const NodeId>) { worlds.pop_back(); }
    void cycle(const WalkCycle<NodeId>& c) const { throw_cycle(scene, c.path); }
};

template <class Wanted, class Visit>
void walk_paths(const Scene& scene, Wanted&& wanted, Visit&& visit) {
    walk(Shared::per_path, scene.roots, PathWalker<Wanted, Visit>{scene, wanted, visit});
}

}  // namespace

void for_each_instance(
    const Scene& scene,
    const std::function<void(std::span<const NodeId>, MeshId, const Transform&)>& visit,
    std::uint64_t memory_limit) {
    const Analysis analysis = analyse(scene);
    check_instance_limits(count(scene, analysis), memory_limit);
    walk_paths(
        scene, [&](NodeId id) { return bool(analysis.has_mesh[id]); },
        [&](std::span<const NodeId> path, const glm::mat4& world_matrix) {
            const Node& node = scene.nodes[path.back()];
            if (node.meshes.empty()) return;
            check_world(scene, path, world_matrix);
            const Transform world(world_matrix);
            for (const MeshId mesh : node.meshes) visit(path, mesh, world);
        });
}

void for_each_node(const Scene& scene,
                   const std::function<void(std::span<const NodeId>, const glm::mat4&)>& visit,
                   std::uint64_t max_paths) {
    const Analysis analysis = analyse(scene);
    const SceneCounts counts = count(scene, analysis);
    if (counts.node_paths > max_paths)
        throw Error("scene: it has " + count_text(counts.node_paths) +
                    " paths from a root to a node, more than the " + count_text(max_paths) +
                    " that can be drawn");
    walk_paths(
        scene, [](NodeId) { return true; }, visit);
}

}  // namespace baryon::scene
