// A scene graph: nodes with local transforms, children and mesh instances, stored in arrays and
// referred to by index. A mesh is stored once in `meshes` and instanced by every node that names
// it; a node may even be the child of several parents (a shared subtree is drawn once per path).
// Because loaders build these arrays from untrusted files, a Scene may contain cycles: flatten()
// and every other traversal detect them instead of looping.
#pragma once

#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

#include "raster/camera.h"
#include "raster/lighting.h"
#include "raster/material.h"
#include "raster/render_options.h"
#include "scenegraph/mesh.h"

namespace baryon::scene {

using NodeId = std::uint32_t;
using MeshId = std::uint32_t;

// A node's transform relative to its parent: either a full matrix, or translation, rotation and
// scale composed as T * R * S.
struct LocalTransform {
    std::optional<glm::mat4> matrix;
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // w, x, y, z
    glm::vec3 scale{1.0f};
    // The rotation as the file wrote it, axis (x, y, z) and angle in degrees (w), when it was
    // given as axis + angle; only for echoing it back (`info`), `rotation` is what is applied.
    std::optional<glm::vec4> authored_axis_angle;

    glm::mat4 parent_from_local() const;

    static LocalTransform from_matrix(const glm::mat4& m);
    static LocalTransform from_trs(const glm::vec3& t, const glm::quat& r = glm::quat(1, 0, 0, 0),
                                   const glm::vec3& s = glm::vec3(1.0f));
};

struct Node {
    std::string name;
    LocalTransform local;
    std::vector<NodeId> children;
    std::vector<MeshId> meshes;
    // Draws every mesh instance at or below this node with this material instead of the mesh's
    // own (the nearest such node on the path wins), so one stored mesh can appear in several
    // colours.
    std::optional<std::uint32_t> material;
    // glTF skinning: the index into Scene::skins whose joints deform this node's meshes.
    std::optional<std::uint32_t> skin;
    // Morph target weights of this node's meshes (glTF node.weights, written by animation
    // channels whose path is `weights`); empty means each mesh's own default weights.
    std::vector<float> weights;
};

// A skin (glTF 2.0, "Skins"): the joints are nodes of this scene; a vertex bound to joint j is
// moved by world_from_joint(j) * inverse_bind_matrices[j].
struct Skin {
    std::string name;
    std::vector<NodeId> joints;
    std::vector<glm::mat4> inverse_bind_matrices;  // one per joint (identity when the file has none)
    std::optional<NodeId> skeleton;                // the file's common root of the joints, if given
};

// Keyframed animation with glTF's semantics ("Animations"): each channel drives one property of
// one node's local transform (or its morph weights) through a sampler of key times and values.
enum class AnimationPath { translation, rotation, scale, weights };
enum class Interpolation { linear, step, cubic_spline };

struct AnimationSampler {
    std::vector<float> times;  // seconds, strictly increasing, at least one
    // Per key, the property's components (3 for translation and scale, 4 for a rotation as
    // x, y, z, w, the number of morph targets for weights); for cubic_spline each key holds
    // in-tangent, value, out-tangent, in that order (glTF's layout).
    std::vector<float> values;
    Interpolation interpolation = Interpolation::linear;
};

struct AnimationChannel {
    NodeId node = 0;
    AnimationPath path = AnimationPath::translation;
    std::uint32_t sampler = 0;  // index into Animation::samplers
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
};

// A camera that lives in the graph (glTF's camera nodes): it looks down the node's -Z with +Y up,
// from the node's origin, through the node's world transform.
struct CameraNode {
    std::string name;
    NodeId node = 0;
    raster::Projection projection = raster::Projection::perspective;
    float yfov_degrees = 45.0f;   // perspective
    std::optional<float> aspect;  // perspective: the aspect ratio the file asks for
    float znear = 0.1f;
    std::optional<float> zfar;       // empty: infinite (perspective)
    float xmag = 1.0f, ymag = 1.0f;  // orthographic half extents
};

// What a scene file may say about how it wants to be rendered; command-line flags win.
struct RenderDefaults {
    std::optional<int> width, height;
    std::optional<raster::ShadingMode> shading;
    std::optional<glm::vec3> background;
};

struct Scene {
    std::vector<Node> nodes;
    std::vector<NodeId> roots;
    std::vector<Mesh> meshes;
    std::vector<raster::Material> materials;   // a mesh's `material` indexes this list
    std::optional<raster::Camera> camera;      // the scene's own camera, if it has one
    std::optional<raster::Lighting> lighting;  // the scene's own lights, if it has any
    std::vector<CameraNode> cameras;           // cameras placed in the graph
    std::vector<Skin> skins;                   // Node::skin indexes this list
    std::vector<Animation> animations;
    RenderDefaults defaults;

    // Adds a node under `parent` (or as a root when parent is empty) and returns its id.
    NodeId add_node(std::string name, const LocalTransform& local = {},
                    std::optional<NodeId> parent = std::nullopt);
    MeshId add_mesh(Mesh mesh);
    std::uint32_t add_material(raster::Material material);
    void add_instance(NodeId node, MeshId mesh);

    // The first node with this name, if any.
    std::optional<NodeId> find(const std::string& name) const;

    // Copies every node, mesh, material and camera of `other` into this scene (indices shifted)
    // and returns a new node named `name` whose children are other's roots. The new node is not
    // a root: attach it where it belongs (under several parents to instance the whole subtree).
    NodeId append(const Scene& other, std::string name);
};

// The world transform of `node` along the first path from a root that reaches it (depth first,
// roots in order), with that path; empty when no root reaches it. Iterative and cycle-safe.
struct NodePath {
    std::vector<NodeId> path;
    glm::mat4 world_from_node{1.0f};
};
std::optional<NodePath> find_path(const Scene& scene, NodeId node);

// The raster camera of a camera node. `lo`/`hi` bound the scene, to choose a far plane when the
// file gives none (infinite). Throws baryon::Error when the node is unreachable or its
// transform is singular.
raster::Camera camera_from_node(const Scene& scene, const CameraNode& camera, const glm::vec3& lo,
                                const glm::vec3& hi);

}  // namespace baryon::scene
