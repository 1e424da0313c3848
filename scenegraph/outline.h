// The shape of a scene graph as a reader sees it: every node in depth-first order from the roots,
// with its depth. A node reached a second time (a shared subtree, or a cycle) is listed again,
// marked, and not descended into, so the outline stays as long as the node list. Iterative: a
// chain 100 000 levels deep is no problem.
#pragma once

#include <glm/vec4.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scenegraph/scene.h"

namespace baryon::scene {

struct OutlineEntry {
    NodeId node = 0;
    std::size_t depth = 0;
    bool repeated = false;  // already listed above (its subtree is not repeated)
    bool cycle = false;     // repeated because it is its own ancestor
};

std::vector<OutlineEntry> outline(const Scene& scene);

// "T(1, 2, 3) R(30 deg about 0, 1, 0) S(2, 2, 2)" with identity parts left out ("identity" when
// all are), or "matrix [[r0], [r1], [r2], [r3]]" (rows) for a matrix node. A rotation written as
// axis and angle is shown as written (authored_rotation).
std::string describe(const LocalTransform& local);

// The rotation as the file wrote it, axis (x, y, z) and degrees (w), when it was written as axis
// and angle and is still the rotation `local` applies; empty otherwise (a matrix, a quaternion,
// or a rotation a pose has replaced since).
std::optional<glm::vec4> authored_rotation(const LocalTransform& local);

}  // namespace baryon::scene
