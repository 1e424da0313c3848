// Posing a scene from outside its file: one property of one node's local transform replaced,
// with glTF's semantics (translation, rotation and scale are separate properties, and a matrix
// replaces the whole local transform). The node is found by its name or by a path of names, as
// `pick` prints them. Nothing here parses text: the CLI's --set does, then calls apply_pose().
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

enum class PoseProperty { translate, rotate, scale, matrix };

struct PoseOverride {
    std::string path;  // see find_nodes()
    PoseProperty property = PoseProperty::translate;
    glm::vec3 vector{0.0f};      // translate: the translation; scale: the scale factors
    glm::vec4 axis_angle{0.0f};  // rotate: axis x, y, z (any length but 0) and degrees (w)
    glm::mat4 matrix{1.0f};      // matrix: the whole local transform (affine)
};

// An override that does not fit the scene: a path that names no node or several, or a
// translate, rotate or scale for a node whose matrix is not translation * rotation * scale.
// The message names the closest node paths where it can; the CLI reports it as bad usage.
class PoseError : public Error {
  public:
    using Error::Error;
};

// The nodes reachable from the roots that `path` names:
// - a node whose name is the whole of `path` (so a name may hold '/' or '.'), else
// - the nodes at the end of a chain of parent-to-child links whose names are the '/'-separated
//   parts of `path` ("base/lower_arm"), anywhere in the graph, or starting at a root when `path`
//   starts with '/' ("/robot/base"). An unnamed node is called #ID, as path_string() prints it.
// A node shared by several parents is one node, however many paths lead to it.
std::vector<NodeId> find_nodes(const Scene& scene, const std::string& path);

// The one node `path` names. Throws PoseError when it names none (naming up to three nodes
// whose names are closest by edit distance) or several (naming them).
NodeId find_node(const Scene& scene, const std::string& path);

// Replaces the property of the node's local transform. translate, rotate and scale keep the
// other two; on a node given by a matrix they first decompose it into T * R * S (a negative
// determinant as a negative x scale), and throw PoseError when it is not one (a shear, a zero
// scale). rotate also records the axis and angle as given (LocalTransform::authored_axis_angle);
// matrix drops it. Throws PoseError as find_node() does, and for a rotation axis of 0, 0, 0, a
// non-finite number, or a matrix whose last row is not 0, 0, 0, 1.
void apply_pose(Scene& scene, const PoseOverride& pose);

// The same local transform as translation, rotation and scale, if it is one (to a relative
// tolerance of 1e-5).
bool decompose_trs(const glm::mat4& m, glm::vec3& translation, glm::quat& rotation,
                   glm::vec3& scale);

}  // namespace baryon::scene
