#include "scenegraph/primitives.h"

#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace baryon::scene {

namespace {

// Far beyond any useful tessellation, yet small enough that a typo or an untrusted number in a
// scene file fails with a message instead of allocating gigabytes.
constexpr std::int64_t kMaxTriangles = std::int64_t{1} << 24;

template <typename T>
std::string text(const T& value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

void require_size(const char* function, const char* argument, float value) {
    if (!std::isfinite(value) || value <= 0.0f)
        throw Error(std::string(function) + ": " + argument + " must be positive and finite, got " +
                    text(value));
}

void require_count(const char* function, const char* argument, int value, int minimum) {
    if (value < minimum)
        throw Error(std::string(function) + ": " + argument + " must be at least " + text(minimum) +
                    ", got " + text(value));
}

void require_triangle_budget(const char* function, std::int64_t triangles) {
    if (triangles > kMaxTriangles)
        throw Error(std::string(function) + ": " + text(triangles) +
                    " triangles requested, more than the limit of " + text(kMaxTriangles));
}

Mesh begin(const char* name, std::size_t vertices, std::size_t triangles) {
    Mesh mesh;
    mesh.name = name;
    mesh.positions.reserve(vertices);
    mesh.normals.reserve(vertices);
    mesh.triangles.reserve(triangles);
    return mesh;
}

// Cosines and sines of `segments` equal steps around the Y axis, starting `offset` steps past
// +X. Every ring of a mesh reads the same table, so vertices that must meet (a cap's rim and the
// side's) get bit-identical positions and the mesh is watertight by position, not only by index.
struct Circle {
    std::vector<float> cos, sin;
};

Circle circle(int segments, double offset = 0.0) {
    Circle c;
    for (int i = 0; i < segments; ++i) {
        const double angle = 2.0 * std::numbers::pi * (i + offset) / segments;
        c.cos.push_back(static_cast<float>(std::cos(angle)));
        c.sin.push_back(static_cast<float>(std::sin(angle)));
    }
    return c;
}

std::uint32_t add_vertex(Mesh& mesh, const glm::vec3& position, const glm::vec3& normal) {
    mesh.positions.push_back(position);
    mesh.normals.push_back(normal);
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

// Appends a circle of vertices around the Y axis at height `y`. Its normals have radial part
// `normal_radial` and vertical part `normal_y`, which is how every surface of revolution here
// (sphere, cylinder, cone, torus, caps) describes them. Returns the index of the first vertex.
std::uint32_t add_ring(Mesh& mesh, const Circle& around, float radius, float y, float normal_radial,
                       float normal_y) {
    const auto first = static_cast<std::uint32_t>(mesh.positions.size());
    for (std::size_t i = 0; i < around.cos.size(); ++i) {
        const float c = around.cos[i], s = around.sin[i];
        add_vertex(mesh, {radius * c, y, radius * s},
                   glm::normalize(glm::vec3(normal_radial * c, normal_y, normal_radial * s)));
    }
    return first;
}

// Two triangles per segment between two rings of `segments` vertices. `upper` must lie further
// along the surface (higher, on a cylinder) so that the quads face away from the axis: with
// angles increasing from +X towards +Z, (up) x (around) points out.
void connect_rings(Mesh& mesh, std::uint32_t lower, std::uint32_t upper, std::uint32_t segments) {
    for (std::uint32_t i = 0; i < segments; ++i) {
        const std::uint32_t next = (i + 1) % segments;
        mesh.triangles.emplace_back(lower + i, upper + i, lower + next);
        mesh.triangles.emplace_back(lower + next, upper + i, upper + next);
    }
}

// Closes a ring with a fan of triangles around `centre`, facing +Y if `up`, else -Y.
void add_fan(Mesh& mesh, std::uint32_t centre, std::uint32_t ring, std::uint32_t segments,
             bool up) {
    for (std::uint32_t i = 0; i < segments; ++i) {
        const std::uint32_t next = (i + 1) % segments;
        if (up)
            mesh.triangles.emplace_back(centre, ring + next, ring + i);
        else
            mesh.triangles.emplace_back(centre, ring + i, ring + next);
    }
}

}  // namespace

Mesh make_cube(float size) {
    require_size("make_cube", "size", size);
    const float h = size / 2.0f;
    // Each face: its normal n and two edge directions with u x v = n, so that the corners
    // (-u-v), (+u-v), (+u+v), (-u+v) run counter-clockwise seen from outside.
    struct Face {
        glm::vec3 n, u, v;
    };
    const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    const Face faces[6] = {{x, y, z}, {-x, z, y}, {y, z, x}, {-y, x, z}, {z, x, y}, {-z, y, x}};
    const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    Mesh mesh = begin("cube", 24, 12);
    for (const Face& f : faces) {
        const auto first = static_cast<std::uint32_t>(mesh.positions.size());
        for (const auto& [su, sv] : corners) add_vertex(mesh, (f.n + su * f.u + sv * f.v) * h, f.n);
        mesh.triangles.emplace_back(first, first + 1, first + 2);
        mesh.triangles.emplace_back(first, first + 2, first + 3);
    }
    return mesh;
}

Mesh make_uv_sphere(float radius, int segments, int rings) {
    require_size("make_uv_sphere", "radius", radius);
    require_count("make_uv_sphere", "segments", segments, 3);
    require_count("make_uv_sphere", "rings", rings, 2);
    require_triangle_budget("make_uv_sphere", 2 * std::int64_t{segments} * (rings - 1));
    const auto s = static_cast<std::uint32_t>(segments);
    const auto bands = static_cast<std::uint32_t>(rings);
    Mesh mesh = begin("sphere", 2 + std::size_t{s} * (bands - 1), 2 * std::size_t{s} * (bands - 1));
    const Circle around = circle(segments);
    // One vertex per pole, shared by a fan: a ring of zero radius would give zero-area triangles.
    const std::uint32_t south = add_vertex(mesh, {0, -radius, 0}, {0, -1, 0});
    for (std::uint32_t i = 1; i < bands; ++i) {
        // Latitude measured from the equator, so that the equator of an even `rings` is exact.
        const double latitude = std::numbers::pi * (double(i) / bands - 0.5);
        const auto c = static_cast<float>(std::cos(latitude));
        const auto sn = static_cast<float>(std::sin(latitude));
        add_ring(mesh, around, radius * c, radius * sn, c, sn);
    }
    const std::uint32_t north = add_vertex(mesh, {0, radius, 0}, {0, 1, 0});
    add_fan(mesh, south, 1, s, false);
    for (std::uint32_t i = 0; i + 2 < bands; ++i)
        connect_rings(mesh, 1 + i * s, 1 + (i + 1) * s, s);
    add_fan(mesh, north, 1 + (bands - 2) * s, s, true);
    return mesh;
}

Mesh make_cylinder(float radius, float height, int segments) {
    require_size("make_cylinder", "radius", radius);
    require_size("make_cylinder", "height", height);
    require_count("make_cylinder", "segments", segments, 3);
    require_triangle_budget("make_cylinder", 4 * std::int64_t{segments});
    const auto s = static_cast<std::uint32_t>(segments);
    const float h = height / 2.0f;
    Mesh mesh = begin("cylinder", 4 * std::size_t{s} + 2, 4 * std::size_t{s});
    const Circle around = circle(segments);
    const std::uint32_t side_bottom = add_ring(mesh, around, radius, -h, 1, 0);
    const std::uint32_t side_top = add_ring(mesh, around, radius, h, 1, 0);
    connect_rings(mesh, side_bottom, side_top, s);
    // The caps repeat the rim positions with their own face normal: a sharp edge.
    const std::uint32_t bottom = add_vertex(mesh, {0, -h, 0}, {0, -1, 0});
    add_fan(mesh, bottom, add_ring(mesh, around, radius, -h, 0, -1), s, false);
    const std::uint32_t top = add_vertex(mesh, {0, h, 0}, {0, 1, 0});
    add_fan(mesh, top, add_ring(mesh, around, radius, h, 0, 1), s, true);
    return mesh;
}

Mesh make_cone(float radius, float height, int segments) {
    require_size("make_cone", "radius", radius);
    require_size("make_cone", "height", height);
    require_count("make_cone", "segments", segments, 3);
    require_triangle_budget("make_cone", 2 * std::int64_t{segments});
    const auto s = static_cast<std::uint32_t>(segments);
    const float h = height / 2.0f;
    Mesh mesh = begin("cone", 3 * std::size_t{s} + 1, 2 * std::size_t{s});
    const Circle around = circle(segments);
    const std::uint32_t base = add_vertex(mesh, {0, -h, 0}, {0, -1, 0});
    add_fan(mesh, base, add_ring(mesh, around, radius, -h, 0, -1), s, false);
    // The side rises by `height` over `radius`, so its outward normal is (height, radius) in the
    // (radial, y) plane, normalised.
    const double slope = std::hypot(double(height), double(radius));
    const auto normal_radial = static_cast<float>(height / slope);
    const auto normal_y = static_cast<float>(radius / slope);
    const std::uint32_t rim = add_ring(mesh, around, radius, -h, normal_radial, normal_y);
    // The apex has no single normal. One apex vertex per segment, with the normal at the middle
    // of that segment, keeps the shading smooth and every triangle non-degenerate.
    const Circle middles = circle(segments, 0.5);
    const auto apex = static_cast<std::uint32_t>(mesh.positions.size());
    for (std::uint32_t i = 0; i < s; ++i)
        add_vertex(mesh, {0, h, 0},
                   glm::normalize(glm::vec3(normal_radial * middles.cos[i], normal_y,
                                            normal_radial * middles.sin[i])));
    for (std::uint32_t i = 0; i < s; ++i)
        mesh.triangles.emplace_back(rim + i, apex + i, rim + (i + 1) % s);
    return mesh;
}

Mesh make_plane(float size, int subdivisions) {
    require_size("make_plane", "size", size);
    require_count("make_plane", "subdivisions", subdivisions, 1);
    require_triangle_budget("make_plane", 2 * std::int64_t{subdivisions} * subdivisions);
    const auto n = static_cast<std::uint32_t>(subdivisions);
    Mesh mesh = begin("plane", std::size_t{n + 1} * (n + 1), 2 * std::size_t{n} * n);
    for (std::uint32_t j = 0; j <= n; ++j)
        for (std::uint32_t i = 0; i <= n; ++i)
            add_vertex(mesh,
                       {static_cast<float>(size * (double(i) / n - 0.5)), 0.0f,
                        static_cast<float>(size * (double(j) / n - 0.5))},
                       {0, 1, 0});
    // Seen from +Y, +Z then +X turns counter-clockwise: (z) x (x) = +y.
    for (std::uint32_t j = 0; j < n; ++j)
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::uint32_t v00 = j * (n + 1) + i, v10 = v00 + 1;
            const std::uint32_t v01 = v00 + n + 1, v11 = v01 + 1;
            mesh.triangles.emplace_back(v00, v01, v10);
            mesh.triangles.emplace_back(v10, v01, v11);
        }
    return mesh;
}

Mesh make_torus(float major_radius, float minor_radius, int segments, int rings) {
    require_size("make_torus", "major_radius", major_radius);
    require_size("make_torus", "minor_radius", minor_radius);
    if (minor_radius >= major_radius)
        throw Error("make_torus: minor_radius must be less than major_radius, got " +
                    text(minor_radius) + " >= " + text(major_radius) +
                    " (the tube would cross the axis)");
    require_count("make_torus", "segments", segments, 3);
    require_count("make_torus", "rings", rings, 3);
    require_triangle_budget("make_torus", 2 * std::int64_t{segments} * rings);
    const auto s = static_cast<std::uint32_t>(segments);
    const auto r = static_cast<std::uint32_t>(rings);
    Mesh mesh = begin("torus", std::size_t{s} * r, 2 * std::size_t{s} * r);
    const Circle around = circle(segments);
    // Each step around the tube is a ring around Y; the tube angle starts on the outer equator
    // and rises, so consecutive rings connect like a cylinder's bottom and top.
    for (std::uint32_t j = 0; j < r; ++j) {
        const double tube = 2.0 * std::numbers::pi * j / r;
        const auto c = static_cast<float>(std::cos(tube));
        const auto sn = static_cast<float>(std::sin(tube));
        add_ring(mesh, around, major_radius + minor_radius * c, minor_radius * sn, c, sn);
    }
    for (std::uint32_t j = 0; j < r; ++j) connect_rings(mesh, j * s, (j + 1) % r * s, s);
    return mesh;
}

}  // namespace baryon::scene
