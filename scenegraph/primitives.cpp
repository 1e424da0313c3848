#include "scenegraph/primitives.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/memory.h"

namespace baryon::scene {

namespace {

// Far beyond any useful tessellation (a benchmark's 100 M-triangle grid fits), yet small enough
// that a typo or an untrusted number in a scene file fails with a message instead of allocating
// more than the machine has: the mesh, about 28 bytes per triangle (12 of indices, half a vertex
// of position, normal and uv), must also fit the default memory limit.
constexpr std::int64_t kMaxTriangles = std::int64_t{1} << 28;
constexpr std::int64_t kMeshBytesPerTriangle = 28;

std::int64_t triangle_budget() {
    static const std::int64_t budget = std::min<std::int64_t>(
        kMaxTriangles, std::int64_t(baryon::default_memory_limit()) / kMeshBytesPerTriangle);
    return budget;
}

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
    if (triangles > triangle_budget())
        throw Error(std::string(function) + ": " + text(triangles) +
                    " triangles requested, more than the limit of " + text(triangle_budget()));
}

Mesh begin(const char* name, std::size_t vertices, std::size_t triangles) {
    Mesh mesh;
    mesh.name = name;
    // Advised to be huge pages before they are written: a 100 M-triangle grid's 2.8 GB would
    // otherwise fault in 4 KiB at a time (core/memory.h).
    baryon::reserve_for_writing(mesh.positions, vertices);
    baryon::reserve_for_writing(mesh.normals, vertices);
    baryon::reserve_for_writing(mesh.uvs, vertices);
    baryon::reserve_for_writing(mesh.triangles, triangles);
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

std::uint32_t add_vertex(Mesh& mesh, const glm::vec3& position, const glm::vec3& normal,
                         const glm::vec2& uv) {
    mesh.positions.push_back(position);
    mesh.normals.push_back(normal);
    mesh.uvs.push_back(uv);
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

// Texture coordinates around the Y axis follow three.js's SphereGeometry: u grows
// counter-clockwise seen from +Y (towards -Z from +X, the opposite of the angle of `Circle`),
// u = 0 at -X and 0.5 at +X. The seam (u = 0 and u = 1) lies on the circle's vertex
// `seam(segments)`, which is -X exactly when `segments` is even (half a segment past it when odd).
std::uint32_t seam(std::uint32_t segments) {
    return segments / 2;
}
float around_u(std::uint32_t j, std::uint32_t segments) {
    return static_cast<float>(double((seam(segments) + segments - j) % segments) / segments);
}

// A ring whose texture coordinates wrap: the circle's `segments` vertices in its order, then a
// copy of the seam vertex (same position and normal) carrying u = 1, so no triangle interpolates
// u from 1/segments back down to 0 across the seam. Every vertex gets texture coordinate v.
std::uint32_t add_ring(Mesh& mesh, const Circle& around, float radius, float y, float normal_radial,
                       float normal_y, float v) {
    const auto first = static_cast<std::uint32_t>(mesh.positions.size());
    const auto segments = static_cast<std::uint32_t>(around.cos.size());
    for (std::uint32_t i = 0; i <= segments; ++i) {
        const std::uint32_t j = i < segments ? i : seam(segments);
        const float c = around.cos[j], s = around.sin[j];
        add_vertex(mesh, {radius * c, y, radius * s},
                   glm::normalize(glm::vec3(normal_radial * c, normal_y, normal_radial * s)),
                   {i < segments ? around_u(j, segments) : 1.0f, v});
    }
    return first;
}

// A flat disc's ring (a cap's rim): `segments` vertices, no seam, texture coordinates mapped
// from the disc's plane so the texture is upright seen from outside: seen from +Y, +X is right
// and +Z down (u = 0.5 + x/2r, v = 0.5 + z/2r); seen from -Y, +X is right and +Z up.
glm::vec2 disc_uv(float c, float s, bool up) {
    return {0.5f + 0.5f * c, up ? 0.5f + 0.5f * s : 0.5f - 0.5f * s};
}
std::uint32_t add_disc_ring(Mesh& mesh, const Circle& around, float radius, float y, bool up) {
    const auto first = static_cast<std::uint32_t>(mesh.positions.size());
    for (std::size_t i = 0; i < around.cos.size(); ++i) {
        const float c = around.cos[i], s = around.sin[i];
        // The normal computed as add_ring() always did (signed zeros included).
        add_vertex(mesh, {radius * c, y, radius * s},
                   glm::normalize(glm::vec3(0.0f * c, up ? 1.0f : -1.0f, 0.0f * s)),
                   disc_uv(c, s, up));
    }
    return first;
}

// The vertex of a ring made by add_ring() at circle index `j`, as the left (lower index) corner
// of segment j: the seam's copy with u = 1 there, so the segment's u runs from that down to
// around_u(j + 1) without wrapping. As the right corner of segment j - 1 it is the ring's own j.
std::uint32_t left(std::uint32_t ring, std::uint32_t j, std::uint32_t segments) {
    return j == seam(segments) ? ring + segments : ring + j;
}

// Two triangles per segment between two rings made by add_ring(). `upper` must lie further
// along the surface (higher, on a cylinder) so that the quads face away from the axis: with
// angles increasing from +X towards +Z, (up) x (around) points out.
void connect_rings(Mesh& mesh, std::uint32_t lower, std::uint32_t upper, std::uint32_t segments) {
    for (std::uint32_t i = 0; i < segments; ++i) {
        const std::uint32_t next = (i + 1) % segments;
        mesh.triangles.emplace_back(left(lower, i, segments), left(upper, i, segments),
                                    lower + next);
        mesh.triangles.emplace_back(lower + next, left(upper, i, segments), upper + next);
    }
}

// Closes a disc ring made by add_disc_ring() with a fan around `centre`, facing +Y if `up`.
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

// A point where a ring made by add_ring() closes (a sphere's pole, a cone's apex): u has no
// single value there, so each segment gets its own copy of the point, with the u of the middle
// of the segment (as three.js does), and its fan triangle uses that copy. `normal(i)` gives the
// copy's normal. Returns the first copy.
template <typename Normal>
std::uint32_t add_tip(Mesh& mesh, const glm::vec3& point, std::uint32_t segments, float v,
                      Normal normal) {
    const auto first = static_cast<std::uint32_t>(mesh.positions.size());
    for (std::uint32_t i = 0; i < segments; ++i) {
        const float u_left = i == seam(segments) ? 1.0f : around_u(i, segments);
        const float u_right = around_u((i + 1) % segments, segments);
        add_vertex(mesh, point, normal(i), {0.5f * (u_left + u_right), v});
    }
    return first;
}

}  // namespace

Mesh make_cube(float size) {
    require_size("make_cube", "size", size);
    const float h = size / 2.0f;
    // Each face: its normal n and two edge directions with u x v = n, so that the corners
    // (-u-v), (+u-v), (+u+v), (-u+v) run counter-clockwise seen from outside. The texture's
    // right and up directions (right x up = n) put the whole image on every face, upright seen
    // from outside: up is +Y on the sides, -Z on top and +Z below (as if the box were tipped
    // forward and back onto those faces).
    struct Face {
        glm::vec3 n, u, v, right, up;
    };
    const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    const Face faces[6] = {{x, y, z, -z, y}, {-x, z, y, z, y}, {y, z, x, x, -z},
                           {-y, x, z, x, z}, {z, x, y, x, y},  {-z, y, x, -x, y}};
    const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    Mesh mesh = begin("cube", 24, 12);
    for (const Face& f : faces) {
        const auto first = static_cast<std::uint32_t>(mesh.positions.size());
        for (const auto& [su, sv] : corners) {
            const glm::vec3 corner = f.n + su * f.u + sv * f.v;  // entries +-1: exact
            add_vertex(mesh, corner * h, f.n,
                       {0.5f * (glm::dot(corner, f.right) + 1.0f),
                        0.5f * (1.0f - glm::dot(corner, f.up))});
        }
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
    Mesh mesh = begin("sphere", 2 * std::size_t{s} + std::size_t{s + 1} * (bands - 1),
                      2 * std::size_t{s} * (bands - 1));
    const Circle around = circle(segments);
    // The poles close the rings with fans: a ring of zero radius would give zero-area triangles.
    // v runs from 0 at the north pole to 1 at the south pole.
    const std::uint32_t south =
        add_tip(mesh, {0, -radius, 0}, s, 1.0f, [](std::uint32_t) { return glm::vec3(0, -1, 0); });
    std::vector<std::uint32_t> ring(bands);
    for (std::uint32_t i = 1; i < bands; ++i) {
        // Latitude measured from the equator, so that the equator of an even `rings` is exact.
        const double latitude = std::numbers::pi * (double(i) / bands - 0.5);
        const auto c = static_cast<float>(std::cos(latitude));
        const auto sn = static_cast<float>(std::sin(latitude));
        ring[i] = add_ring(mesh, around, radius * c, radius * sn, c, sn,
                           static_cast<float>(1.0 - double(i) / bands));
    }
    const std::uint32_t north =
        add_tip(mesh, {0, radius, 0}, s, 0.0f, [](std::uint32_t) { return glm::vec3(0, 1, 0); });
    for (std::uint32_t i = 0; i < s; ++i)
        mesh.triangles.emplace_back(south + i, left(ring[1], i, s), ring[1] + (i + 1) % s);
    for (std::uint32_t i = 1; i + 1 < bands; ++i) connect_rings(mesh, ring[i], ring[i + 1], s);
    for (std::uint32_t i = 0; i < s; ++i)
        mesh.triangles.emplace_back(north + i, ring[bands - 1] + (i + 1) % s,
                                    left(ring[bands - 1], i, s));
    return mesh;
}

Mesh make_cylinder(float radius, float height, int segments) {
    require_size("make_cylinder", "radius", radius);
    require_size("make_cylinder", "height", height);
    require_count("make_cylinder", "segments", segments, 3);
    require_triangle_budget("make_cylinder", 4 * std::int64_t{segments});
    const auto s = static_cast<std::uint32_t>(segments);
    const float h = height / 2.0f;
    Mesh mesh = begin("cylinder", 4 * std::size_t{s} + 4, 4 * std::size_t{s});
    const Circle around = circle(segments);
    // The side: u around (as the sphere), v from 0 at the top to 1 at the bottom.
    const std::uint32_t side_bottom = add_ring(mesh, around, radius, -h, 1, 0, 1.0f);
    const std::uint32_t side_top = add_ring(mesh, around, radius, h, 1, 0, 0.0f);
    connect_rings(mesh, side_bottom, side_top, s);
    // The caps repeat the rim positions with their own face normal: a sharp edge.
    const std::uint32_t bottom = add_vertex(mesh, {0, -h, 0}, {0, -1, 0}, {0.5f, 0.5f});
    add_fan(mesh, bottom, add_disc_ring(mesh, around, radius, -h, false), s, false);
    const std::uint32_t top = add_vertex(mesh, {0, h, 0}, {0, 1, 0}, {0.5f, 0.5f});
    add_fan(mesh, top, add_disc_ring(mesh, around, radius, h, true), s, true);
    return mesh;
}

Mesh make_cone(float radius, float height, int segments) {
    require_size("make_cone", "radius", radius);
    require_size("make_cone", "height", height);
    require_count("make_cone", "segments", segments, 3);
    require_triangle_budget("make_cone", 2 * std::int64_t{segments});
    const auto s = static_cast<std::uint32_t>(segments);
    const float h = height / 2.0f;
    Mesh mesh = begin("cone", 3 * std::size_t{s} + 2, 2 * std::size_t{s});
    const Circle around = circle(segments);
    const std::uint32_t base = add_vertex(mesh, {0, -h, 0}, {0, -1, 0}, {0.5f, 0.5f});
    add_fan(mesh, base, add_disc_ring(mesh, around, radius, -h, false), s, false);
    // The side rises by `height` over `radius`, so its outward normal is (height, radius) in the
    // (radial, y) plane, normalised. u around (as the sphere), v from 0 at the apex to 1 at the
    // rim.
    const double slope = std::hypot(double(height), double(radius));
    const auto normal_radial = static_cast<float>(height / slope);
    const auto normal_y = static_cast<float>(radius / slope);
    const std::uint32_t rim = add_ring(mesh, around, radius, -h, normal_radial, normal_y, 1.0f);
    // The apex has no single normal. One apex vertex per segment, with the normal at the middle
    // of that segment, keeps the shading smooth and every triangle non-degenerate.
    const Circle middles = circle(segments, 0.5);
    const std::uint32_t apex = add_tip(mesh, {0, h, 0}, s, 0.0f, [&](std::uint32_t i) {
        return glm::normalize(
            glm::vec3(normal_radial * middles.cos[i], normal_y, normal_radial * middles.sin[i]));
    });
    for (std::uint32_t i = 0; i < s; ++i)
        mesh.triangles.emplace_back(left(rim, i, s), apex + i, rim + (i + 1) % s);
    return mesh;
}

Mesh make_plane(float size, int subdivisions) {
    require_size("make_plane", "size", size);
    require_count("make_plane", "subdivisions", subdivisions, 1);
    require_triangle_budget("make_plane", 2 * std::int64_t{subdivisions} * subdivisions);
    const auto n = static_cast<std::uint32_t>(subdivisions);
    Mesh mesh = begin("plane", std::size_t{n + 1} * (n + 1), 2 * std::size_t{n} * n);
    // Seen from +Y with +X to the right, +Z is down: u = 0..1 along X, v = 0..1 along Z.
    for (std::uint32_t j = 0; j <= n; ++j)
        for (std::uint32_t i = 0; i <= n; ++i)
            add_vertex(mesh,
                       {static_cast<float>(size * (double(i) / n - 0.5)), 0.0f,
                        static_cast<float>(size * (double(j) / n - 0.5))},
                       {0, 1, 0},
                       {static_cast<float>(double(i) / n), static_cast<float>(double(j) / n)});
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
    Mesh mesh = begin("torus", std::size_t{s + 1} * (r + 1), 2 * std::size_t{s} * r);
    const Circle around = circle(segments);
    // Each step around the tube is a ring around Y; the tube angle starts on the outer equator
    // and rises, so consecutive rings connect like a cylinder's bottom and top. u goes around Y
    // (as the sphere), v = 1 - j / rings around the tube (decreasing as the tube angle rises, as
    // a cylinder's v falls towards its top, so the image is not mirrored); the last ring repeats
    // the first (the same table entries, so the same floats) with v = 0, the tube's seam.
    std::vector<float> cos_tube(r), sin_tube(r);
    for (std::uint32_t j = 0; j < r; ++j) {
        const double tube = 2.0 * std::numbers::pi * j / r;
        cos_tube[j] = static_cast<float>(std::cos(tube));
        sin_tube[j] = static_cast<float>(std::sin(tube));
    }
    for (std::uint32_t j = 0; j <= r; ++j) {
        const float c = cos_tube[j % r], sn = sin_tube[j % r];
        add_ring(mesh, around, major_radius + minor_radius * c, minor_radius * sn, c, sn,
                 static_cast<float>(double(r - j) / r));
    }
    for (std::uint32_t j = 0; j < r; ++j) connect_rings(mesh, j * (s + 1), (j + 1) * (s + 1), s);
    return mesh;
}

}  // namespace baryon::scene
