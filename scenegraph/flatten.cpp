#include "scenegraph/flatten.h"

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/memory.h"
#include "raster/render_options.h"
#include "scenegraph/traverse.h"

namespace baryon::scene {

std::string path_string(const Scene& scene, std::span<const NodeId> path) {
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

std::string short_path_string(const Scene& scene, std::span<const NodeId> path, std::size_t keep) {
    if (path.size() <= 2 * keep + 1) return path_string(scene, path);
    std::string out = path_string(scene, path.first(keep));
    out += "/... ";
    out += std::to_string(path.size() - 2 * keep);
    out += " more .../";
    out += path_string(scene, path.last(keep));
    return out;
}

std::uint64_t flattened_memory(const SceneCounts& c) {
    constexpr std::uint64_t kMax = ~std::uint64_t{0};
    const auto times = [](std::uint64_t a, std::uint64_t b) {
        std::uint64_t p;
        return __builtin_mul_overflow(a, b, &p) ? kMax : p;
    };
    std::uint64_t total = 0;
    for (const std::uint64_t part :
         {times(c.vertices, raster::kBytesPerVertex), times(c.triangles, raster::kBytesPerTriangle),
          times(c.instances, kBytesPerInstance), times(c.path_nodes, kBytesPerPathNode)})
        if (__builtin_add_overflow(total, part, &total)) return kMax;
    return total;
}

namespace {

// Refuses, before anything is allocated, a scene whose flattened soup would not fit.
void check_flatten_limits(const SceneCounts& c, std::uint64_t memory_limit) {
    check_instance_limits(c, memory_limit);
    const std::string size = count_text(c.instances) + " instances with " +
                             count_text(c.triangles) + " triangles and " + count_text(c.vertices) +
                             " vertices";
    constexpr std::uint64_t kMaxVertices = std::numeric_limits<std::uint32_t>::max();
    constexpr std::uint64_t kMaxTriangles = std::numeric_limits<std::uint32_t>::max() - 1;
    if (c.vertices > kMaxVertices || c.triangles > kMaxTriangles)
        throw Error("scene: flattened, it has " + size + "; the limit is " +
                    std::to_string(kMaxVertices) + " vertices and " +
                    std::to_string(kMaxTriangles) + " triangles");
    const std::uint64_t limit = baryon::resolve_memory_limit(memory_limit);
    const std::uint64_t need = flattened_memory(c);
    if (need > limit)
        throw Error("scene: flattened, it has " + size + ", which need about " +
                    baryon::format_bytes(need) + " of memory to render; the limit is " +
                    baryon::format_bytes(limit));
}

void append_instance(const Mesh& mesh, std::uint32_t material,
                     const std::vector<glm::vec3>& normals, const Transform& world,
                     NormalTransform how, bool with_colors, bool with_uvs, std::uint32_t object,
                     Flattened& out) {
    raster::TriangleSoup& soup = out.soup;
    // The set the instance's material samples its texture with; a mesh without it gets (0, 0).
    const std::vector<glm::vec2>* uvs = with_uvs ? uv_set(mesh, soup.materials, material) : nullptr;
    const auto base = static_cast<std::uint32_t>(soup.positions.size());
    // Chosen once per instance, so the vertex loop is the same for every choice.
    const glm::mat3 normal_matrix = rendering_normal_matrix(world, how);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        soup.positions.push_back(world.point(mesh.positions[i]));
        // A singular M_L can collapse a normal; its triangles have no area and are never drawn,
        // but the soup still gets a unit vector rather than a NaN.
        soup.normals.push_back(
            unit_normal(normal_matrix * normals[i]).value_or(glm::vec3(0, 0, 1)));
        if (with_colors)
            soup.colors.push_back(mesh.colors.empty() ? glm::vec3(1.0f) : mesh.colors[i]);
        if (with_uvs) soup.uvs.push_back(uvs ? (*uvs)[i] : glm::vec2(0.0f));
    }
    const bool mirror = world.flips_handedness();
    // Every vertex of an instance belongs to its one material (the mesh's, or its path's
    // override): vertices are written per instance, so instances in several colours share none.
    soup.vertex_materials.insert(soup.vertex_materials.end(), mesh.positions.size(), material);
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::uvec3 w = t + glm::uvec3(base);
        soup.triangles.push_back(mirror ? glm::uvec3(w.x, w.z, w.y) : w);
        soup.object_ids.push_back(object);
        soup.material_ids.push_back(material);
    }
}

}  // namespace

const std::vector<glm::vec2>* uv_set(const Mesh& mesh,
                                     const std::vector<raster::Material>& materials,
                                     std::uint32_t material) {
    const bool second =
        material < materials.size() && materials[material].base_color_texture.tex_coord == 1;
    const std::vector<glm::vec2>& set = second ? mesh.uvs1 : mesh.uvs;
    return set.empty() ? nullptr : &set;
}

Flattened flatten(const Scene& scene, const FlattenOptions& options) {
    const std::uint64_t memory_limit = options.memory_limit;
    check_scene_meshes(scene);
    const SceneCounts counts = count_instances(scene);
    check_flatten_limits(counts, memory_limit);
    bool with_colors = false;
    bool with_uvs = false;
    for (const Mesh& mesh : scene.meshes) {
        with_colors |= !mesh.colors.empty();
        with_uvs |= !mesh.uvs.empty() || !mesh.uvs1.empty();
    }

    // Meshes without normals get area-weighted ones, computed once per mesh, not per instance.
    std::vector<std::optional<std::vector<glm::vec3>>> computed(scene.meshes.size());
    const auto normals_of = [&](MeshId id) -> const std::vector<glm::vec3>& {
        const Mesh& mesh = scene.meshes[id];
        if (!mesh.normals.empty()) return mesh.normals;
        if (!computed[id]) computed[id] = area_weighted_normals(mesh);
        return *computed[id];
    };

    // Counted exactly, so reserved exactly: no vector grows to twice its size on the way.
    Flattened out;
    out.soup.materials = scene.materials;
    out.instances.reserve(counts.instances);
    baryon::reserve_for_writing(out.soup.positions, counts.vertices);
    baryon::reserve_for_writing(out.soup.normals, counts.vertices);
    if (with_colors) baryon::reserve_for_writing(out.soup.colors, counts.vertices);
    if (with_uvs) baryon::reserve_for_writing(out.soup.uvs, counts.vertices);
    baryon::reserve_for_writing(out.soup.vertex_materials, counts.vertices);
    baryon::reserve_for_writing(out.soup.triangles, counts.triangles);
    baryon::reserve_for_writing(out.soup.object_ids, counts.triangles);
    baryon::reserve_for_writing(out.soup.material_ids, counts.triangles);
    for_each_instance(
        scene,
        [&](std::span<const NodeId> path, MeshId mesh, const Transform& world) {
            const auto object = static_cast<std::uint32_t>(out.instances.size());
            const auto first = static_cast<std::uint32_t>(out.soup.triangles.size());
            append_instance(scene.meshes[mesh], instance_material(scene, path, mesh),
                            normals_of(mesh), world, options.normals, with_colors, with_uvs, object,
                            out);
            out.instances.push_back(
                Instance{{path.begin(), path.end()},
                         mesh,
                         world,
                         first,
                         static_cast<std::uint32_t>(out.soup.triangles.size() - first)});
        },
        memory_limit);
    return out;
}

}  // namespace baryon::scene
