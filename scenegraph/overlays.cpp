#include "scenegraph/overlays.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "scenegraph/traverse.h"

namespace baryon::scene {

namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// A segment of `length` from `from` along the direction of `v`; nothing when v has no direction.
void add_normal(raster::Overlay& out, const glm::vec3& from, const glm::vec3& v, float length,
                const glm::vec3& color, bool arrow = false) {
    const float n = glm::length(v);
    if (!(n > 0.0f) || !std::isfinite(n) || !finite(from)) return;
    out.lines.push_back({from, from + v * (length / n), color, arrow});
}

std::string node_name(const Scene& scene, NodeId id) {
    if (!scene.nodes[id].name.empty()) return scene.nodes[id].name;
    std::string unnamed = "#";  // (not "#" + ...: GCC 12 warns falsely about that)
    unnamed += std::to_string(id);
    return unnamed;
}

}  // namespace

float default_overlay_length(const raster::TriangleSoup& soup) {
    const raster::Bounds box = raster::bounds(soup);
    return 0.05f * glm::length(box.hi - box.lo);
}

namespace {

// Which vertices are texture-seam copies: a vertex of the same instance as an earlier one, with
// its position and normal bit for bit but other texture coordinates (a primitive's seam column
// and pole copies, an OBJ position split by its vt). The surface has one normal there, which is
// drawn once and counted once, so the overlay is the one the surface had without texture
// coordinates. A copy with the same uv too (a faceted mesh's corners) is a vertex as before.
std::vector<char> seam_copies(const raster::TriangleSoup& soup) {
    std::vector<char> copy(soup.positions.size(), 0);
    if (soup.uvs.size() != soup.positions.size()) return copy;
    constexpr std::uint32_t kNone = ~0u;
    std::vector<std::uint32_t> object(soup.positions.size(), kNone);
    for (std::size_t t = 0; t < soup.triangles.size() && t < soup.object_ids.size(); ++t)
        for (int k = 0; k < 3; ++k)
            if (soup.triangles[t][k] < object.size())
                object[soup.triangles[t][k]] = soup.object_ids[t];
    struct Key {
        glm::vec3 p, n;
        std::uint32_t object;
        bool operator==(const Key& o) const { return p == o.p && n == o.n && object == o.object; }
    };
    struct Hash {
        std::size_t operator()(const Key& k) const {
            std::size_t h = k.object;
            for (const float f : {k.p.x, k.p.y, k.p.z, k.n.x, k.n.y, k.n.z})
                h = h * 1000003u ^ std::hash<float>{}(f);
            return h;
        }
    };
    std::unordered_map<Key, glm::vec2, Hash> first_uv;
    for (std::size_t v = 0; v < soup.positions.size(); ++v) {
        if (object[v] == kNone) continue;
        const auto [it, added] =
            first_uv.try_emplace(Key{soup.positions[v], soup.normals[v], object[v]}, soup.uvs[v]);
        copy[v] = !added && it->second != soup.uvs[v];
    }
    return copy;
}

}  // namespace

raster::Overlay vertex_normals(const raster::TriangleSoup& soup, float length, std::size_t every) {
    raster::Overlay out;
    if (soup.normals.size() != soup.positions.size() || every == 0) return out;
    out.lines.reserve(soup.positions.size() / every + 1);
    const std::vector<char> copy = seam_copies(soup);
    std::size_t counted = 0;  // vertices that are not seam copies, before v
    for (std::size_t v = 0; v < soup.positions.size(); ++v) {
        if (copy[v]) continue;
        if (counted++ % every != 0) continue;
        add_normal(out, soup.positions[v], soup.normals[v], length,
                   overlay_color::rendering_normal);
    }
    return out;
}

raster::Overlay face_normals(const raster::TriangleSoup& soup, float length) {
    raster::Overlay out;
    out.lines.reserve(soup.triangles.size());
    for (const glm::uvec3& t : soup.triangles) {
        if (t.x >= soup.positions.size() || t.y >= soup.positions.size() ||
            t.z >= soup.positions.size())
            continue;
        const glm::vec3 p0 = soup.positions[t.x], p1 = soup.positions[t.y],
                        p2 = soup.positions[t.z];
        add_normal(out, (p0 + p1 + p2) / 3.0f, glm::cross(p1 - p0, p2 - p0), length,
                   overlay_color::geometric_normal);
    }
    return out;
}

raster::Overlay node_axes(const Scene& scene, const std::vector<NodeId>& nodes, float length) {
    raster::Overlay out;
    const std::unordered_set<NodeId> wanted(nodes.begin(), nodes.end());
    const glm::vec3 colors[3] = {overlay_color::axis_x, overlay_color::axis_y,
                                 overlay_color::axis_z};
    for_each_node(
        scene,
        [&](std::span<const NodeId> path, const glm::mat4& world) {
            if (!wanted.empty() && !wanted.count(path.back())) return;
            if (!finite(world)) return;
            const glm::vec3 origin(world[3]);
            for (int i = 0; i < 3; ++i) {
                // M(length * e_i) = origin + length * (column i of M_L): the axis as the node's
                // world transform stretches it.
                const glm::vec3 tip = origin + length * glm::vec3(world[i]);
                if (finite(tip) && tip != origin)
                    out.lines.push_back({origin, tip, colors[i], true});
            }
        },
        kMaxOverlayNodePaths);
    return out;
}

raster::Overlay node_labels(const Scene& scene, const std::vector<NodeId>& nodes) {
    raster::Overlay out;
    const std::unordered_set<NodeId> wanted(nodes.begin(), nodes.end());
    for_each_node(
        scene,
        [&](std::span<const NodeId> path, const glm::mat4& world) {
            if (!wanted.empty() && !wanted.count(path.back())) return;
            const glm::vec3 origin(world[3]);
            if (finite(origin))
                out.labels.push_back({origin, node_name(scene, path.back()), overlay_color::label});
        },
        kMaxOverlayNodePaths);
    return out;
}

raster::Overlay instance_bounds(const Flattened& flat) {
    raster::Overlay out;
    const raster::TriangleSoup& soup = flat.soup;
    for (const Instance& instance : flat.instances) {
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        const std::size_t end = std::min<std::size_t>(
            soup.triangles.size(), std::size_t(instance.first_triangle) + instance.triangle_count);
        for (std::size_t t = instance.first_triangle; t < end; ++t)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = soup.triangles[t][k];
                if (v >= soup.positions.size()) continue;
                lo = glm::min(lo, soup.positions[v]);
                hi = glm::max(hi, soup.positions[v]);
            }
        if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) continue;
        const auto corner = [&](int i) {
            return glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        };
        // The 12 edges: corners that differ in one coordinate bit.
        for (int i = 0; i < 8; ++i)
            for (int bit = 1; bit < 8; bit <<= 1)
                if (!(i & bit))
                    out.lines.push_back({corner(i), corner(i | bit), overlay_color::bounds});
    }
    return out;
}

RayOverlay ray_overlay(const RaycastScene& caster, const Ray& ray, const raster::Bounds& box,
                       float normal_length) {
    RayOverlay r;
    r.hit = caster.raycast(ray);
    raster::Overlay& out = r.overlay;
    if (!finite(ray.origin) || !finite(ray.direction) || ray.direction == glm::vec3(0.0f)) return r;
    if (r.hit) {
        r.end = r.hit->position;
        out.lines.push_back({ray.origin, r.end, overlay_color::ray, false});
        add_normal(out, r.end, r.hit->geometric_normal, normal_length,
                   overlay_color::geometric_normal, true);
        add_normal(out, r.end, r.hit->shading_normal, normal_length,
                   overlay_color::rendering_normal, true);
        out.points.push_back({r.end, overlay_color::hit});
    } else {
        // The far end of the scene along the ray: the largest t at which a plane across the ray
        // still touches the box, i.e. the farthest corner's projection onto the ray.
        const glm::vec3 d = ray.direction;
        const float d2 = glm::dot(d, d);
        float t_end = -INFINITY;
        for (int i = 0; i < 8; ++i) {
            const glm::vec3 c(i & 1 ? box.hi.x : box.lo.x, i & 2 ? box.hi.y : box.lo.y,
                              i & 4 ? box.hi.z : box.lo.z);
            t_end = std::max(t_end, glm::dot(c - ray.origin, d) / d2);
        }
        if (!(t_end > 0.0f)) t_end = glm::length(box.hi - box.lo) / std::sqrt(d2);
        r.end = ray.origin + t_end * d;
        out.lines.push_back({ray.origin, r.end, overlay_color::ray, true});
    }
    out.points.push_back({ray.origin, overlay_color::ray});
    return r;
}

raster::Overlay make_overlay(const Scene& scene, const Flattened& flat,
                             const OverlayRequest& request, const RaycastScene* caster) {
    raster::Overlay out;
    const float fallback = default_overlay_length(flat.soup);
    const float normal_length = request.normal_length.value_or(fallback);
    if (request.bounds) out.append(instance_bounds(flat));
    if (request.face_normals) out.append(face_normals(flat.soup, normal_length));
    if (request.vertex_normals_every)
        out.append(vertex_normals(flat.soup, normal_length, *request.vertex_normals_every));
    if (request.axes)
        out.append(node_axes(scene, *request.axes, request.axis_length.value_or(fallback)));
    if (!request.rays.empty()) {
        std::optional<RaycastScene> own;
        if (!caster) caster = &own.emplace(scene, request.normals);
        const raster::Bounds box = raster::bounds(flat.soup);
        for (const Ray& ray : request.rays)
            out.append(ray_overlay(*caster, ray, box, normal_length).overlay);
    }
    if (request.node_labels) out.append(node_labels(scene, *request.node_labels));
    out.labels.insert(out.labels.end(), request.labels.begin(), request.labels.end());
    return out;
}

}  // namespace baryon::scene
