#include "scenegraph/world_matrices.h"

#include "scenegraph/transform.h"

namespace baryon::scene {

std::vector<NodeMatrices> world_matrices(const Scene& scene,
                                         const std::vector<OutlineEntry>& outline) {
    // A node listed again is reached by another path: a shared subtree (a cycle is one too, but
    // flatten() refuses those before anything is printed).
    std::vector<std::uint8_t> shared(scene.nodes.size(), 0);
    for (const OutlineEntry& e : outline)
        if (e.repeated && !e.cycle) shared[e.node] = 1;

    std::vector<NodeMatrices> out;
    // The outline is depth first and does not descend into repeated entries, so the parent of a
    // full entry at depth d is the last full entry at depth d - 1: a stack indexed by depth.
    struct Level {
        NodeId node;
        glm::mat4 world;
    };
    std::vector<Level> levels;
    for (const OutlineEntry& e : outline) {
        if (e.repeated) continue;
        levels.resize(e.depth);
        NodeMatrices m;
        m.node = e.node;
        if (!levels.empty()) m.parent = levels.back().node;
        m.shared = shared[e.node] != 0;
        m.local = scene.nodes[e.node].local.parent_from_local();
        m.world = levels.empty() ? m.local : levels.back().world * m.local;
        const Transform world(m.world);
        m.determinant = world.determinant();
        m.mirrors = world.flips_handedness();
        if (!world.is_singular()) {
            m.world_inverse = world.inverse_matrix();
            m.normal_matrix = world.inverse_transpose();
        }
        levels.push_back({e.node, m.world});
        out.push_back(m);
    }
    return out;
}

}  // namespace baryon::scene
