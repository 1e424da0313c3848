// Texture coordinates of the procedural primitives: the whole image once over each surface, in
// glTF's convention (v down), seams carried by duplicated vertices, never mirrored seen from
// outside, and the sphere laid out as three.js's SphereGeometry lays it out.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "scenegraph/mesh.h"
#include "scenegraph/primitives.h"

using baryon::scene::Mesh;

namespace {

std::vector<Mesh> every_primitive() {
    using namespace baryon::scene;
    return {make_cube(2.0f),
            make_uv_sphere(1.5f, 12, 7),
            make_uv_sphere(1.0f, 7, 4),
            make_cylinder(1.0f, 3.0f, 10),
            make_cone(2.0f, 1.0f, 9),
            make_plane(4.0f, 3),
            make_torus(2.0f, 0.5f, 16, 8)};
}

// The uv triangle's signed area (2-D cross product of its edges).
float uv_area(const Mesh& m, const glm::uvec3& t) {
    const glm::vec2 a = m.uvs[t.y] - m.uvs[t.x], b = m.uvs[t.z] - m.uvs[t.x];
    return a.x * b.y - a.y * b.x;
}

// Vertices merged where position and normal are bit-identical.
std::size_t distinct_position_normal(const Mesh& m) {
    std::map<std::tuple<float, float, float, float, float, float>, int> seen;
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        const glm::vec3 &p = m.positions[i], &n = m.normals[i];
        seen[{p.x, p.y, p.z, n.x, n.y, n.z}] = 1;
    }
    return seen.size();
}

}  // namespace

TEST_CASE("every primitive has one texture coordinate per vertex, each in [0, 1]") {
    for (const Mesh& m : every_primitive()) {
        INFO(m.name);
        REQUIRE(m.uvs.size() == m.vertex_count());
        CHECK(m.uvs1.empty());
        int outside = 0;
        for (const glm::vec2& uv : m.uvs)
            if (!(uv.x >= 0.0f && uv.x <= 1.0f && uv.y >= 0.0f && uv.y <= 1.0f)) ++outside;
        CHECK(outside == 0);
        const auto [lo_u, hi_u] = std::minmax_element(m.uvs.begin(), m.uvs.end(),
                                                      [](auto a, auto b) { return a.x < b.x; });
        const auto [lo_v, hi_v] = std::minmax_element(m.uvs.begin(), m.uvs.end(),
                                                      [](auto a, auto b) { return a.y < b.y; });
        // The whole image is used: u and v each reach 0 and 1.
        CHECK(lo_u->x == 0.0f);
        CHECK(hi_u->x == 1.0f);
        CHECK(lo_v->y == 0.0f);
        CHECK(hi_v->y == 1.0f);
    }
}

TEST_CASE("the texture is upright, never mirrored, on every triangle seen from outside") {
    // Seen from outside a counter-clockwise triangle keeps its turn in the image only if u
    // goes right and v down: its uv triangle then has negative signed area (v is down).
    for (const Mesh& m : every_primitive()) {
        INFO(m.name);
        int mirrored = 0, degenerate = 0;
        for (const glm::uvec3& t : m.triangles) {
            const float area = uv_area(m, t);
            if (area > 0.0f) ++mirrored;
            if (area == 0.0f) ++degenerate;
        }
        CHECK(mirrored == 0);
        CHECK(degenerate == 0);
    }
}

TEST_CASE("no triangle of a round primitive spans the seam: its u range is one segment at most") {
    using namespace baryon::scene;
    const struct {
        Mesh mesh;
        int segments;
    } cases[] = {{make_uv_sphere(1.0f, 16, 8), 16},
                 {make_cylinder(1.0f, 2.0f, 12), 12},
                 {make_cone(1.0f, 2.0f, 11), 11},
                 {make_torus(1.0f, 0.3f, 20, 10), 20}};
    for (const auto& c : cases) {
        INFO(c.mesh.name);
        const Mesh& m = c.mesh;
        int wide = 0;
        for (const glm::uvec3& t : m.triangles) {
            const float lo = std::min({m.uvs[t.x].x, m.uvs[t.y].x, m.uvs[t.z].x});
            const float hi = std::max({m.uvs[t.x].x, m.uvs[t.y].x, m.uvs[t.z].x});
            // Caps map the disc's plane: their chords are shorter than the radius.
            if (hi - lo > 1.0f / float(c.segments) + 1e-6f &&
                m.normals[t.x].y * m.normals[t.x].y < 0.999f)
                ++wide;
        }
        CHECK(wide == 0);
    }
}

TEST_CASE("seam vertices are exact copies: merging them gives the untextured vertex counts") {
    using namespace baryon::scene;
    // Positions and normals of the copies are bit-identical to the originals, so the surface and
    // its shading are what they were before texture coordinates: only u tells them apart.
    const int s = 12, rings = 7;
    CHECK(distinct_position_normal(make_uv_sphere(1.0f, s, rings)) ==
          std::size_t(2 + s * (rings - 1)));
    CHECK(distinct_position_normal(make_cylinder(1.0f, 2.0f, s)) == std::size_t(4 * s + 2));
    CHECK(distinct_position_normal(make_cone(1.0f, 2.0f, s)) == std::size_t(3 * s + 1));
    CHECK(distinct_position_normal(make_torus(1.0f, 0.25f, s, rings)) == std::size_t(s * rings));
    const Mesh sphere = make_uv_sphere(1.0f, s, rings);
    int seam_pairs = 0;
    for (std::size_t i = 0; i < sphere.vertex_count(); ++i) {
        if (sphere.uvs[i].x != 1.0f) continue;
        for (std::size_t j = 0; j < sphere.vertex_count(); ++j)
            if (sphere.uvs[j].x == 0.0f && sphere.positions[j] == sphere.positions[i] &&
                sphere.normals[j] == sphere.normals[i] && sphere.uvs[j].y == sphere.uvs[i].y)
                ++seam_pairs;
    }
    CHECK(seam_pairs == rings - 1);  // one per ring, the poles have copies of their own
}

TEST_CASE(
    "sphere uvs follow three.js: u counter-clockwise seen from +y from -x, v from the north "
    "pole down") {
    // three.js SphereGeometry: x = -cos(2 pi u) sin(theta), z = sin(2 pi u) sin(theta),
    // y = cos(theta), theta = pi v (its v is flipped to 1 - v for OpenGL; glTF's is not).
    const float radius = 2.0f;
    const Mesh m = baryon::scene::make_uv_sphere(radius, 16, 9);
    int wrong = 0, checked = 0;
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        const glm::vec3 p = m.positions[i] / radius;
        const float u = m.uvs[i].x, v = m.uvs[i].y;
        const double theta = std::numbers::pi * v;
        CHECK(std::abs(p.y - std::cos(theta)) < 1e-5);
        if (std::abs(p.y) > 0.999999f) continue;  // a pole: u is the segment's middle
        const double ring = std::sin(theta);
        const double phi = 2.0 * std::numbers::pi * u;
        ++checked;
        if (std::abs(p.x + std::cos(phi) * ring) > 1e-5 ||
            std::abs(p.z - std::sin(phi) * ring) > 1e-5)
            ++wrong;
    }
    CHECK(checked == (16 + 1) * 8);
    CHECK(wrong == 0);
}

TEST_CASE("the sphere's poles get one copy per segment, at the middle of its u range") {
    const int s = 8;
    const Mesh m = baryon::scene::make_uv_sphere(1.0f, s, 4);
    std::vector<float> north;
    for (std::size_t i = 0; i < m.vertex_count(); ++i)
        if (m.positions[i].y == 1.0f) {
            CHECK(m.uvs[i].y == 0.0f);
            north.push_back(m.uvs[i].x);
        }
    std::sort(north.begin(), north.end());
    REQUIRE(north.size() == std::size_t(s));
    for (int k = 0; k < s; ++k) CHECK(north[k] == doctest::Approx((k + 0.5) / s).epsilon(1e-6));
}

TEST_CASE("plane uvs are its position scaled to the unit square, u along +x and v along +z") {
    const float size = 3.0f;
    const Mesh m = baryon::scene::make_plane(size, 4);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        CHECK(m.uvs[i].x == doctest::Approx(m.positions[i].x / size + 0.5f).epsilon(1e-6));
        CHECK(m.uvs[i].y == doctest::Approx(m.positions[i].z / size + 0.5f).epsilon(1e-6));
    }
}

TEST_CASE("each cube face carries the whole image, its top towards +y on the sides") {
    const Mesh m = baryon::scene::make_cube(2.0f);
    REQUIRE(m.vertex_count() == 24);
    for (int face = 0; face < 6; ++face) {
        const glm::vec3 n = m.normals[4 * face];
        CAPTURE(n.x);
        CAPTURE(n.y);
        CAPTURE(n.z);
        std::vector<std::pair<float, float>> corners;
        for (int k = 0; k < 4; ++k)
            corners.emplace_back(m.uvs[4 * face + k].x, m.uvs[4 * face + k].y);
        std::sort(corners.begin(), corners.end());
        CHECK(corners == std::vector<std::pair<float, float>>{{0, 0}, {0, 1}, {1, 0}, {1, 1}});
        if (n.y != 0.0f) continue;
        // On a side face the image's top row (v = 0) is the upper edge.
        for (int k = 0; k < 4; ++k) {
            const std::size_t i = 4 * face + k;
            CHECK(m.uvs[i].y == (m.positions[i].y > 0.0f ? 0.0f : 1.0f));
        }
    }
}

TEST_CASE("cylinder and cone caps map the disc upright: +x to the right seen from outside") {
    using namespace baryon::scene;
    for (const Mesh& m : {make_cylinder(2.0f, 1.0f, 12), make_cone(2.0f, 1.0f, 12)}) {
        INFO(m.name);
        int checked = 0;
        for (std::size_t i = 0; i < m.vertex_count(); ++i) {
            const glm::vec3& n = m.normals[i];
            if (std::abs(n.y) != 1.0f) continue;
            const glm::vec3& p = m.positions[i];
            CHECK(m.uvs[i].x == doctest::Approx(0.5f + p.x / 4.0f).epsilon(1e-6));
            CHECK(m.uvs[i].y == doctest::Approx(0.5f + n.y * p.z / 4.0f).epsilon(1e-6));
            ++checked;
        }
        CHECK(checked > 12);
    }
}
