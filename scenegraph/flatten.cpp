#include "scenegraph/flatten.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <optional>

#include "raster/error.h"
#include "scenegraph/traverse.h"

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
    // Every vertex of an instance belongs to its mesh's one material.
    soup.vertex_materials.insert(soup.vertex_materials.end(), mesh.positions.size(), material);
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::uvec3 w = t + glm::uvec3(base);
        soup.triangles.push_back(mirror ? glm::uvec3(w.x, w.z, w.y) : w);
        soup.object_ids.push_back(object);
        soup.material_ids.push_back(material);
    }
}

}  // namespace

Flattened flatten(const Scene& scene) {
    check_scene_meshes(scene);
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
    for_each_instance(
        scene, [&](const std::vector<NodeId>& path, MeshId mesh, const Transform& world) {
            const auto object = static_cast<std::uint32_t>(out.instances.size());
            const auto first = static_cast<std::uint32_t>(out.soup.triangles.size());
            append_instance(scene, scene.meshes[mesh], normals_of(mesh), world, with_colors, object,
                            out);
            out.instances.push_back(
                Instance{path, mesh, world, first,
                         static_cast<std::uint32_t>(out.soup.triangles.size() - first)});
        });
    return out;
}

}  // namespace baryon::scene
