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
};

struct Scene {
    std::vector<Node> nodes;
    std::vector<NodeId> roots;
    std::vector<Mesh> meshes;
    std::vector<raster::Material> materials;   // a mesh's `material` indexes this list
    std::optional<raster::Camera> camera;      // the scene's own camera, if it has one
    std::optional<raster::Lighting> lighting;  // the scene's own lights, if it has any

    // Adds a node under `parent` (or as a root when parent is empty) and returns its id.
    NodeId add_node(std::string name, const LocalTransform& local = {},
                    std::optional<NodeId> parent = std::nullopt);
    MeshId add_mesh(Mesh mesh);
    std::uint32_t add_material(raster::Material material);
    void add_instance(NodeId node, MeshId mesh);

    // The first node with this name, if any.
    std::optional<NodeId> find(const std::string& name) const;
};

}  // namespace baryon::scene
