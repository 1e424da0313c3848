#include "scenegraph/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include "raster/error.h"

namespace baryon::scene {

glm::mat4 LocalTransform::parent_from_local() const {
    if (matrix) return *matrix;
    return glm::translate(glm::mat4(1.0f), translation) * glm::mat4_cast(rotation) *
           glm::scale(glm::mat4(1.0f), scale);
}

LocalTransform LocalTransform::from_matrix(const glm::mat4& m) {
    LocalTransform local;
    local.matrix = m;
    return local;
}

LocalTransform LocalTransform::from_trs(const glm::vec3& t, const glm::quat& r,
                                        const glm::vec3& s) {
    LocalTransform local;
    local.translation = t;
    local.rotation = r;
    local.scale = s;
    return local;
}

NodeId Scene::add_node(std::string name, const LocalTransform& local,
                       std::optional<NodeId> parent) {
    const auto id = static_cast<NodeId>(nodes.size());
    if (parent && *parent >= nodes.size())
        throw Error("add_node: parent " + std::to_string(*parent) + " does not exist");
    nodes.push_back(Node{std::move(name), local, {}, {}});
    if (parent)
        nodes[*parent].children.push_back(id);
    else
        roots.push_back(id);
    return id;
}

MeshId Scene::add_mesh(Mesh mesh) {
    meshes.push_back(std::move(mesh));
    return static_cast<MeshId>(meshes.size() - 1);
}

std::uint32_t Scene::add_material(raster::Material material) {
    materials.push_back(std::move(material));
    return static_cast<std::uint32_t>(materials.size() - 1);
}

void Scene::add_instance(NodeId node, MeshId mesh) {
    if (node >= nodes.size())
        throw Error("add_instance: node " + std::to_string(node) + " does not exist");
    if (mesh >= meshes.size())
        throw Error("add_instance: mesh " + std::to_string(mesh) + " does not exist");
    nodes[node].meshes.push_back(mesh);
}

std::optional<NodeId> Scene::find(const std::string& name) const {
    for (NodeId i = 0; i < nodes.size(); ++i)
        if (nodes[i].name == name) return i;
    return std::nullopt;
}

}  // namespace baryon::scene
