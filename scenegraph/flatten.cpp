#include "scenegraph/flatten.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <optional>

#include "raster/error.h"

namespace baryon::scene {

std::string path_string(const Scene& scene, const std::vector<NodeId>& path) {
    std::string out;
    for (const NodeId id : path) {
        if (!out.empty()) out += '/';
        const std::string& name = id < scene.nodes.size() ? scene.nodes[id].name : std::string();
        if (name.empty()) {
            out += '#';
            out += std::to_string(id);
        } else {
            out += name;
        }
    }
    return out;
}

namespace {

void append_instance(const Scene& scene, const Mesh& mesh, const std::vector<glm::vec3>& normals,
                     const Transform& world, bool with_colors, std::uint32_t object,
                     Flattened& out) {
    raster::TriangleSoup& soup = out.soup;
    if (soup.positions.size() + mesh.positions.size() > std::numeric_limits<std::uint32_t>::max())
        throw Error("scene has more than 4 billion vertices");
    const auto base = static_cast<std::uint32_t>(soup.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        soup.positions.push_back(world.point(mesh.positions[i]));
        const glm::vec3 n = world.normal(normals[i]);
        const float length = glm::length(n);
        // A singular M_L can collapse a normal; its triangles have no area and are never drawn,
        // but the soup still gets a unit vector rather than a NaN.
        soup.normals.push_back(length > 0.0f && std::isfinite(length) ? n / length
                                                                      : glm::vec3(0, 0, 1));
        if (with_colors)
            soup.colors.push_back(mesh.colors.empty() ? glm::vec3(1.0f) : mesh.colors[i]);
    }
    const bool mirror = world.flips_handedness();
    const std::uint32_t material = scene.materials.empty() ? 0 : mesh.material;
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::uvec3 w = t + glm::uvec3(base);
        soup.triangles.push_back(mirror ? glm::uvec3(w.x, w.z, w.y) : w);
        soup.object_ids.push_back(object);
        soup.material_ids.push_back(material);
    }
}

struct Frame {
    NodeId node;
    std::size_t next_child;
    glm::mat4 world;  // a plain matrix: the inverse and normal matrix are only needed for meshes
};

}  // namespace

Flattened flatten(const Scene& scene) {
    for (const Mesh& mesh : scene.meshes) {
        check_mesh(mesh, "scene");
        if (!scene.materials.empty() && mesh.material >= scene.materials.size())
            throw Error("scene: mesh '" + mesh.name + "' uses material " +
                        std::to_string(mesh.material) + " of " +
                        std::to_string(scene.materials.size()));
    }
    bool with_colors = false;
    for (const Mesh& mesh : scene.meshes) with_colors |= !mesh.colors.empty();

    // Meshes without normals get area-weighted ones, computed once per mesh, not per instance.
    std::vector<std::optional<std::vector<glm::vec3>>> computed(scene.meshes.size());
    const auto normals_of = [&](MeshId id) -> const std::vector<glm::vec3>& {
        const Mesh& mesh = scene.meshes[id];
        if (!mesh.normals.empty()) return mesh.normals;
        if (!computed[id]) computed[id] = area_weighted_normals(mesh);
        return *computed[id];
    };

    Flattened out;
    out.soup.materials = scene.materials;
    std::vector<std::uint8_t> on_path(scene.nodes.size(), 0);
    std::vector<Frame> stack;
    std::vector<NodeId> path;

    const auto enter = [&](NodeId id, const glm::mat4& parent_world) {
        if (id >= scene.nodes.size())
            throw Error("scene: node " + std::to_string(id) + " does not exist (" +
                        std::to_string(scene.nodes.size()) + " nodes)");
        if (on_path[id]) {
            std::vector<NodeId> cycle = path;
            cycle.push_back(id);
            throw Error("scene: node cycle: " + path_string(scene, cycle) +
                        " (a node is its own ancestor)");
        }
        const Node& node = scene.nodes[id];
        const glm::mat4 world_matrix = parent_world * node.local.parent_from_local();
        on_path[id] = 1;
        path.push_back(id);
        const Transform world(node.meshes.empty() ? glm::mat4(1.0f) : world_matrix);
        for (const MeshId mesh : node.meshes) {
            if (mesh >= scene.meshes.size())
                throw Error("scene: node '" + path_string(scene, path) + "' uses mesh " +
                            std::to_string(mesh) + " of " + std::to_string(scene.meshes.size()));
            const auto object = static_cast<std::uint32_t>(out.instances.size());
            const auto first = static_cast<std::uint32_t>(out.soup.triangles.size());
            append_instance(scene, scene.meshes[mesh], normals_of(mesh), world, with_colors, object,
                            out);
            out.instances.push_back(
                Instance{path, mesh, world, first,
                         static_cast<std::uint32_t>(out.soup.triangles.size() - first)});
        }
        stack.push_back(Frame{id, 0, world_matrix});
    };

    for (const NodeId root : scene.roots) {
        enter(root, glm::mat4(1.0f));
        while (!stack.empty()) {
            Frame& top = stack.back();
            const Node& node = scene.nodes[top.node];
            if (top.next_child < node.children.size()) {
                const NodeId child = node.children[top.next_child++];
                const glm::mat4 world = top.world;  // `top` may move when the stack grows
                enter(child, world);
            } else {
                on_path[top.node] = 0;
                path.pop_back();
                stack.pop_back();
            }
        }
    }
    return out;
}

}  // namespace baryon::scene
