// The matrices the lecture names, for every node of a scene: its local matrix, its world matrix
// M (the product of the local matrices from the root), M^-1, the normal matrix M_L^-T, det(M_L)
// and whether M mirrors. What `baryon info --world` prints.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <optional>
#include <vector>

#include "scenegraph/outline.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

struct NodeMatrices {
    NodeId node = 0;
    std::optional<NodeId> parent;  // on the path the matrices are taken along; empty for a root
    bool shared = false;           // reached by more than one path (the matrices are the first's)
    glm::mat4 local{1.0f};         // parent_from_node
    glm::mat4 world{1.0f};         // M = world_from_node
    std::optional<glm::mat4> world_inverse;  // M^-1 = node_from_world; empty when M is singular
    std::optional<glm::mat3> normal_matrix;  // M_L^-T = (M_L^-1)^T; empty when M is singular
    float determinant = 1.0f;                // det(M_L)
    bool mirrors = false;                    // det(M_L) < 0
};

// One entry per node the outline lists in full (every node reachable from a root, once), in the
// outline's order. A node under several parents gets the matrices of the first path that reaches
// it, depth first, as the outline lists it. One pass over the outline with a stack of world
// matrices: no recursion, linear in the number of nodes however deep.
std::vector<NodeMatrices> world_matrices(const Scene& scene,
                                         const std::vector<OutlineEntry>& outline);

}  // namespace baryon::scene
