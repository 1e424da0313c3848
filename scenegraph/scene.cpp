#include "scenegraph/scene.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "scenegraph/transform.h"
#include "scenegraph/walk.h"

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
    Node& node = nodes.emplace_back();
    node.name = std::move(name);
    node.local = local;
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

NodeId Scene::append(const Scene& other, std::string name) {
    const auto node_base = static_cast<NodeId>(nodes.size());
    const auto mesh_base = static_cast<MeshId>(meshes.size());
    // Materials: an empty list means "the default material", which index 0 of ours may not be.
    auto material_base = static_cast<std::uint32_t>(materials.size());
    if (other.materials.empty() && !other.meshes.empty()) {
        materials.emplace_back();
    } else {
        materials.insert(materials.end(), other.materials.begin(), other.materials.end());
    }
    for (Mesh mesh : other.meshes) {
        mesh.material = other.materials.empty() ? material_base : material_base + mesh.material;
        meshes.push_back(std::move(mesh));
    }
    for (Node node : other.nodes) {
        for (NodeId& c : node.children) c += node_base;
        for (MeshId& m : node.meshes) m += mesh_base;
        // An override names one of other's materials (which other then has: it is not empty).
        if (node.material) node.material = material_base + *node.material;
        if (node.skin) *node.skin += static_cast<std::uint32_t>(skins.size());
        nodes.push_back(std::move(node));
    }
    for (Skin skin : other.skins) {
        for (NodeId& j : skin.joints) j += node_base;
        if (skin.skeleton) *skin.skeleton += node_base;
        skins.push_back(std::move(skin));
    }
    for (Animation animation : other.animations) {
        for (AnimationChannel& c : animation.channels) c.node += node_base;
        animations.push_back(std::move(animation));
    }
    for (CameraNode camera : other.cameras) {
        camera.node += node_base;
        cameras.push_back(std::move(camera));
    }
    const auto group = static_cast<NodeId>(nodes.size());
    nodes.emplace_back().name = std::move(name);
    for (NodeId r : other.roots) nodes[group].children.push_back(r + node_base);
    return group;
}

namespace {

// Depth first from the roots, each node entered once, so the first path that reaches the target
// is the one reported; a cycle or an index out of range is passed by, not refused.
struct PathSearch {
    const Scene& scene;
    NodeId target;
    std::vector<glm::mat4> worlds{};  // per node on the path
    std::optional<NodePath> found{};

    const std::vector<NodeId>& children(NodeId id) const { return scene.nodes[id].children; }
    bool follow(NodeId id) const { return id < scene.nodes.size(); }
    Next enter(std::span<const NodeId> path) {
        const glm::mat4 local = scene.nodes[path.back()].local.parent_from_local();
        worlds.push_back(worlds.empty() ? local : worlds.back() * local);
        if (path.back() != target) return Next::children;
        found = NodePath{{path.begin(), path.end()}, worlds.back()};
        return Next::stop;
    }
    void leave(std::span<const NodeId>) { worlds.pop_back(); }
    void cycle(const WalkCycle<NodeId>&) const {}
};

}  // namespace

std::optional<NodePath> find_path(const Scene& scene, NodeId target) {
    PathSearch search{scene, target};
    walk(Shared::once, scene.roots, search);
    return search.found;
}

raster::Camera camera_from_node(const Scene& scene, const CameraNode& c, const glm::vec3& lo,
                                const glm::vec3& hi) {
    const std::string label = "camera '" + c.name + "'";
    const auto path = find_path(scene, c.node);
    if (!path) throw Error(label + ": its node is not reachable from the scene's roots");
    const glm::mat4& m = path->world_from_node;
    // As for_each_instance: a last row off by rounding only counts as affine.
    if (std::abs(m[0][3]) > 1e-6f || std::abs(m[1][3]) > 1e-6f || std::abs(m[2][3]) > 1e-6f ||
        std::abs(m[3][3] - 1.0f) > 1e-6f)
        throw Error(label +
                    ": its node's world transform is projective (its last row is not 0, 0, "
                    "0, 1), so it gives no eye position or view direction");
    const Transform world(m);
    if (world.is_singular()) throw Error(label + ": its node's transform is singular");
    raster::Camera camera;
    camera.eye = world.point(glm::vec3(0.0f));
    const glm::vec3 forward = world.direction(glm::vec3(0, 0, -1));
    camera.up = world.direction(glm::vec3(0, 1, 0));
    camera.target = camera.eye + glm::normalize(forward);
    camera.projection = c.projection;
    camera.fov_y_degrees = c.yfov_degrees;
    camera.ortho_height = 2.0f * c.ymag;
    camera.near = c.znear;
    if (c.zfar) {
        camera.far = *c.zfar;
    } else {
        // An infinite far plane: put it just beyond the farthest corner of the scene.
        raster::Camera fitted = camera;
        raster::fit_near_far(fitted, lo, hi);
        camera.far = std::max(fitted.far, camera.near * 2.0f);
    }
    return camera;
}

}  // namespace baryon::scene
