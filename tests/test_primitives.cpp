#include "scenegraph/primitives.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenegraph/mesh.h"

using baryon::scene::Mesh;

namespace {

constexpr double pi = std::numbers::pi;

using Triangle = std::array<glm::vec3, 3>;

// A primitive with the facts a test needs to judge it.
struct Case {
    Mesh mesh;
    bool closed;
    // A direction that counts as "outward" for this triangle.
    std::function<glm::vec3(const Triangle&)> outward;
};

glm::vec3 from_centre(const Triangle& t) {
    return (t[0] + t[1] + t[2]) / 3.0f;
}

// Away from the centre line of the tube, which for a coarse torus is a polygon: average the
// points of the major circle under each corner rather than projecting the centroid.
std::function<glm::vec3(const Triangle&)> from_tube(float major_radius) {
    return [major_radius](const Triangle& t) {
        glm::vec3 tube_centre(0.0f);
        for (const glm::vec3& p : t)
            tube_centre += major_radius * glm::normalize(glm::vec3(p.x, 0.0f, p.z)) / 3.0f;
        return from_centre(t) - tube_centre;
    };
}

std::vector<Case> all_primitives() {
    using namespace baryon::scene;
    const auto up = [](const Triangle&) { return glm::vec3(0, 1, 0); };
    return {
        {make_cube(), true, from_centre},
        {make_cube(0.01f), true, from_centre},
        {make_cube(3.5f), true, from_centre},
        {make_uv_sphere(), true, from_centre},
        {make_uv_sphere(1.0f, 3, 2), true, from_centre},
        {make_uv_sphere(0.5f, 7, 5), true, from_centre},
        {make_uv_sphere(20.0f, 64, 3), true, from_centre},
        {make_cylinder(), true, from_centre},
        {make_cylinder(1.0f, 2.0f, 3), true, from_centre},
        {make_cylinder(0.5f, 3.0f, 17), true, from_centre},
        {make_cone(), true, from_centre},
        {make_cone(1.0f, 2.0f, 3), true, from_centre},
        {make_cone(2.0f, 0.5f, 40), true, from_centre},
        {make_cone(0.1f, 5.0f, 9), true, from_centre},
        {make_plane(), false, up},
        {make_plane(4.0f, 7), false, up},
        {make_torus(), true, from_tube(1.0f)},
        {make_torus(1.0f, 0.25f, 3, 3), true, from_tube(1.0f)},
        {make_torus(2.0f, 0.5f, 48, 24), true, from_tube(2.0f)},
        {make_torus(1.0f, 0.9f, 5, 7), true, from_tube(1.0f)},
    };
}

glm::vec3 corner(const Mesh& mesh, const glm::uvec3& t, int k) {
    return mesh.positions[t[k]];
}

// Unnormalised: its length is twice the triangle's area.
glm::vec3 geometric_normal(const Mesh& mesh, const glm::uvec3& t) {
    const glm::vec3 p1 = corner(mesh, t, 0), p2 = corner(mesh, t, 1), p3 = corner(mesh, t, 2);
    return glm::cross(p2 - p1, p3 - p1);
}

double area(const Mesh& mesh) {
    double sum = 0.0;
    for (const glm::uvec3& t : mesh.triangles) sum += glm::length(geometric_normal(mesh, t)) / 2.0;
    return sum;
}

// Divergence theorem: the volume is the sum of the signed tetrahedra from the origin.
double volume(const Mesh& mesh) {
    double sum = 0.0;
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::dvec3 p1 = corner(mesh, t, 0), p2 = corner(mesh, t, 1), p3 = corner(mesh, t, 2);
        sum += glm::dot(p1, glm::cross(p2, p3)) / 6.0;
    }
    return sum;
}

// Directed edges keyed by the positions of their ends, not by index: a closed surface uses
// every one exactly once and its reverse exactly once. Returns the number that do not.
int unmatched_edges(const Mesh& mesh) {
    using Key = std::array<float, 6>;
    std::map<Key, int> directed;
    for (const glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 a = corner(mesh, t, k), b = corner(mesh, t, (k + 1) % 3);
            ++directed[Key{a.x, a.y, a.z, b.x, b.y, b.z}];
        }
    int unmatched = 0;
    for (const auto& [key, count] : directed) {
        const Key reverse{key[3], key[4], key[5], key[0], key[1], key[2]};
        const auto it = directed.find(reverse);
        if (count != 1 || it == directed.end() || it->second != 1) ++unmatched;
    }
    return unmatched;
}

bool near(double value, double expected, double relative) {
    return std::abs(value - expected) <= relative * std::abs(expected);
}

// The message of the baryon::Error that `make` throws, or "" if it throws none.
std::string error_message(const std::function<Mesh()>& make) {
    try {
        make();
    } catch (const baryon::Error& e) {
        return e.what();
    }
    return "";
}

void check_refused(const std::function<Mesh()>& make, const std::string& function,
                   const std::string& argument) {
    const std::string message = error_message(make);
    INFO("message: \"", message, "\"");
    CHECK(message.find(function) != std::string::npos);
    CHECK(message.find(argument) != std::string::npos);
}

}  // namespace

TEST_CASE("every primitive has indices in range, unit normals and no degenerate triangles") {
    for (const Case& c : all_primitives()) {
        const Mesh& m = c.mesh;
        INFO(m.name, " with ", m.vertex_count(), " vertices");
        CHECK_NOTHROW(baryon::scene::check_mesh(m, "test"));
        REQUIRE(m.normals.size() == m.positions.size());
        int out_of_range = 0, not_unit = 0, degenerate = 0;
        for (const glm::vec3& n : m.normals)
            if (!(std::abs(glm::length(n) - 1.0f) < 1e-5f)) ++not_unit;
        for (const glm::uvec3& t : m.triangles) {
            if (t.x >= m.vertex_count() || t.y >= m.vertex_count() || t.z >= m.vertex_count()) {
                ++out_of_range;
                continue;
            }
            // Degenerate relative to the triangle's own size, so that a tiny cube is not flagged.
            float longest = 0.0f;
            for (int k = 0; k < 3; ++k)
                longest =
                    std::max(longest, glm::length(corner(m, t, (k + 1) % 3) - corner(m, t, k)));
            if (!(glm::length(geometric_normal(m, t)) > 1e-6f * longest * longest)) ++degenerate;
        }
        CHECK(out_of_range == 0);
        CHECK(not_unit == 0);
        CHECK(degenerate == 0);
    }
}

TEST_CASE("every triangle's geometric normal agrees with its vertex normals and points outward") {
    for (const Case& c : all_primitives()) {
        const Mesh& m = c.mesh;
        INFO(m.name, " with ", m.vertex_count(), " vertices");
        int disagreeing = 0, inward = 0;
        for (const glm::uvec3& t : m.triangles) {
            const glm::vec3 g = glm::normalize(geometric_normal(m, t));
            for (int k = 0; k < 3; ++k)
                if (!(glm::dot(g, m.normals[t[k]]) > 0.0f)) ++disagreeing;
            const Triangle corners{corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)};
            if (!(glm::dot(g, c.outward(corners)) > 0.0f)) ++inward;
        }
        CHECK(disagreeing == 0);
        CHECK(inward == 0);
    }
}

TEST_CASE("closed primitives are watertight: each edge is shared by two opposite triangles") {
    for (const Case& c : all_primitives()) {
        if (!c.closed) continue;
        INFO(c.mesh.name, " with ", c.mesh.vertex_count(), " vertices");
        CHECK(unmatched_edges(c.mesh) == 0);
        CHECK(volume(c.mesh) > 0.0);  // a closed surface wound outward encloses positive volume
    }
}

TEST_CASE("an open plane has a boundary, which the watertightness check detects") {
    CHECK(unmatched_edges(baryon::scene::make_plane(1.0f, 3)) == 4 * 3);
}

TEST_CASE("triangle and vertex counts follow from the tessellation parameters") {
    using namespace baryon::scene;
    CHECK(make_cube().triangle_count() == 12);
    CHECK(make_cube().vertex_count() == 24);
    const int tessellations[][2] = {{3, 2}, {8, 5}, {32, 16}};
    for (const auto& [segments, rings] : tessellations) {
        const Mesh sphere = make_uv_sphere(1.0f, segments, rings);
        CHECK(sphere.triangle_count() == std::size_t(2 * segments * (rings - 1)));
        // A copy of each pole per segment, and a seam copy per ring (texture coordinates).
        CHECK(sphere.vertex_count() == std::size_t(2 * segments + (segments + 1) * (rings - 1)));
        const Mesh torus = make_torus(1.0f, 0.25f, segments, rings + 1);
        CHECK(torus.triangle_count() == std::size_t(2 * segments * (rings + 1)));
        CHECK(torus.vertex_count() == std::size_t((segments + 1) * (rings + 2)));
    }
    for (const int segments : {3, 4, 31}) {
        CHECK(make_cylinder(1.0f, 2.0f, segments).triangle_count() == std::size_t(4 * segments));
        CHECK(make_cylinder(1.0f, 2.0f, segments).vertex_count() == std::size_t(4 * segments + 4));
        CHECK(make_cone(1.0f, 2.0f, segments).triangle_count() == std::size_t(2 * segments));
        CHECK(make_cone(1.0f, 2.0f, segments).vertex_count() == std::size_t(3 * segments + 2));
    }
    for (const int n : {1, 2, 9}) {
        CHECK(make_plane(1.0f, n).triangle_count() == std::size_t(2 * n * n));
        CHECK(make_plane(1.0f, n).vertex_count() == std::size_t((n + 1) * (n + 1)));
    }
}

TEST_CASE(
    "sphere vertices lie at the radius, with normals radial and one copy of each pole per "
    "segment") {
    for (const float radius : {0.5f, 1.0f, 20.0f}) {
        const Mesh m = baryon::scene::make_uv_sphere(radius, 12, 7);
        int off_sphere = 0, not_radial = 0, poles = 0;
        for (std::size_t i = 0; i < m.vertex_count(); ++i) {
            const glm::vec3& p = m.positions[i];
            if (!near(glm::length(p), radius, 1e-6)) ++off_sphere;
            if (!(glm::dot(glm::normalize(p), m.normals[i]) > 1.0f - 1e-6f)) ++not_radial;
            if (std::abs(p.y) == radius) ++poles;
        }
        CHECK(off_sphere == 0);
        CHECK(not_radial == 0);
        CHECK(poles == 2 * 12);
    }
}

TEST_CASE("cone side normals tilt by the slope, and the apex gets one vertex per segment") {
    const float radius = 2.0f, height = 0.5f;
    const int segments = 10;
    const Mesh m = baryon::scene::make_cone(radius, height, segments);
    const float slope = std::hypot(radius, height);
    int apex_vertices = 0, wrong_tilt = 0;
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        const glm::vec3 &p = m.positions[i], &n = m.normals[i];
        if (p.y == height / 2.0f) ++apex_vertices;
        if (n.y == -1.0f) continue;  // the base disc
        // Outward normal of the line from (radius, -h/2) to (0, h/2) in the (radial, y) plane.
        const float radial = std::hypot(n.x, n.z);
        if (!(std::abs(radial - height / slope) < 1e-6f && std::abs(n.y - radius / slope) < 1e-6f))
            ++wrong_tilt;
    }
    // Each side triangle's apex normal faces the middle of its segment: it is as close to one
    // rim corner's direction as to the other's.
    int side_triangles = 0, off_middle = 0;
    for (const glm::uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
            if (corner(m, t, k).y != height / 2.0f) continue;
            ++side_triangles;
            const glm::vec3 n = m.normals[t[k]];
            const glm::vec3 a = corner(m, t, (k + 1) % 3), b = corner(m, t, (k + 2) % 3);
            if (!(std::abs(glm::dot(n, a) - glm::dot(n, b)) < 1e-5f)) ++off_middle;
        }
    CHECK(apex_vertices == segments);
    CHECK(wrong_tilt == 0);
    CHECK(side_triangles == segments);
    CHECK(off_middle == 0);
}

TEST_CASE("flat faces carry their face normal: cube sides, cylinder caps, cone base, plane") {
    using namespace baryon::scene;
    struct Flat {
        Mesh mesh;
        bool only_horizontal;  // the caps and the base, not the curved side
        std::size_t faces;
    };
    const int segments = 9;  // odd, so a side quad faces -X and is still not mistaken for a cap
    for (const Flat& flat : {Flat{make_cube(2.0f), false, 12},
                             Flat{make_cylinder(1.0f, 2.0f, segments), true, 2 * segments},
                             Flat{make_cone(1.0f, 2.0f, segments), true, segments},
                             Flat{make_plane(2.0f, 3), false, 2 * 3 * 3}}) {
        const Mesh& m = flat.mesh;
        INFO(m.name);
        std::size_t faces = 0;
        int wrong = 0;
        for (const glm::uvec3& t : m.triangles) {
            const glm::vec3 g = glm::normalize(geometric_normal(m, t));
            if (flat.only_horizontal && std::abs(g.y) < 1.0f - 1e-6f) continue;
            ++faces;
            for (int k = 0; k < 3; ++k)
                if (!(glm::dot(g, m.normals[t[k]]) > 1.0f - 1e-6f)) ++wrong;
        }
        CHECK(faces == flat.faces);
        CHECK(wrong == 0);
    }
}

TEST_CASE("surface area and volume approach the analytic values as tessellation grows") {
    using namespace baryon::scene;
    struct Solid {
        std::function<Mesh(int)> make;
        double area, volume;
    };
    const double r = 0.75, h = 1.5, major = 2.0, minor = 0.5;
    const std::vector<Solid> solids = {
        {[&](int n) { return make_uv_sphere(float(r), n, n / 2); }, 4 * pi * r * r,
         4.0 / 3.0 * pi * r * r * r},
        {[&](int n) { return make_cylinder(float(r), float(h), n); }, 2 * pi * r * (r + h),
         pi * r * r * h},
        {[&](int n) { return make_cone(float(r), float(h), n); }, pi * r * (r + std::hypot(r, h)),
         pi * r * r * h / 3},
        {[&](int n) { return make_torus(float(major), float(minor), n, n / 2); },
         4 * pi * pi * major * minor, 2 * pi * pi * major * minor * minor},
    };
    for (const Solid& solid : solids) {
        double area_error = INFINITY, volume_error = INFINITY;
        for (const int n : {8, 32, 128}) {
            const Mesh m = solid.make(n);
            INFO(m.name, " with ", n, " segments");
            const double a = std::abs(area(m) / solid.area - 1.0);
            const double v = std::abs(volume(m) / solid.volume - 1.0);
            CHECK(a < area_error);
            CHECK(v < volume_error);
            area_error = a;
            volume_error = v;
        }
        INFO(solid.make(8).name);
        CHECK(area_error < 0.01);
        CHECK(volume_error < 0.01);
    }
    CHECK(near(volume(make_cube(3.0f)), 27.0, 1e-6));
    CHECK(near(area(make_cube(3.0f)), 54.0, 1e-6));
    CHECK(near(area(make_plane(3.0f, 5)), 9.0, 1e-6));
}

TEST_CASE("faceted() gives three vertices per triangle carrying its face normal") {
    for (const Case& c : all_primitives()) {
        const Mesh& m = c.mesh;
        const Mesh f = baryon::scene::faceted(m);
        INFO(m.name, " with ", m.vertex_count(), " vertices");
        REQUIRE(f.triangle_count() == m.triangle_count());
        REQUIRE(f.vertex_count() == 3 * m.triangle_count());
        REQUIRE(f.normals.size() == f.vertex_count());
        int moved = 0, not_face_normal = 0;
        for (std::size_t t = 0; t < f.triangle_count(); ++t) {
            const auto base = static_cast<unsigned>(3 * t);
            CHECK(f.triangles[t] == glm::uvec3(base, base + 1, base + 2));
            const glm::vec3 g = glm::normalize(geometric_normal(m, m.triangles[t]));
            for (int k = 0; k < 3; ++k) {
                if (f.positions[base + k] != corner(m, m.triangles[t], k)) ++moved;
                if (!(glm::length(f.normals[base + k] - g) < 1e-5f)) ++not_face_normal;
            }
        }
        CHECK(moved == 0);
        CHECK(not_face_normal == 0);
        if (c.closed) CHECK(unmatched_edges(f) == 0);  // same positions, so still watertight
    }
}

TEST_CASE("primitives are named, carry no colours and use material 0") {
    using namespace baryon::scene;
    const std::vector<std::pair<Mesh, std::string>> named = {
        {make_cube(), "cube"}, {make_uv_sphere(), "sphere"}, {make_cylinder(), "cylinder"},
        {make_cone(), "cone"}, {make_plane(), "plane"},      {make_torus(), "torus"},
    };
    for (const auto& [m, name] : named) {
        CHECK(m.name == name);
        CHECK(m.colors.empty());
        CHECK(m.material == 0);
    }
}

TEST_CASE("bad arguments throw baryon::Error naming the function and the argument") {
    using namespace baryon::scene;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (const float bad : {0.0f, -1.0f, nan, inf, -inf}) {
        INFO("bad size ", bad);
        check_refused([&] { return make_cube(bad); }, "make_cube", "size");
        check_refused([&] { return make_uv_sphere(bad); }, "make_uv_sphere", "radius");
        check_refused([&] { return make_cylinder(bad); }, "make_cylinder", "radius");
        check_refused([&] { return make_cylinder(1.0f, bad); }, "make_cylinder", "height");
        check_refused([&] { return make_cone(bad); }, "make_cone", "radius");
        check_refused([&] { return make_cone(1.0f, bad); }, "make_cone", "height");
        check_refused([&] { return make_plane(bad); }, "make_plane", "size");
        check_refused([&] { return make_torus(bad); }, "make_torus", "major_radius");
        check_refused([&] { return make_torus(1.0f, bad); }, "make_torus", "minor_radius");
    }
    for (const int bad : {2, 0, -5, std::numeric_limits<int>::min()}) {
        INFO("bad segments ", bad);
        check_refused([&] { return make_uv_sphere(1.0f, bad); }, "make_uv_sphere", "segments");
        check_refused([&] { return make_cylinder(1.0f, 2.0f, bad); }, "make_cylinder", "segments");
        check_refused([&] { return make_cone(1.0f, 2.0f, bad); }, "make_cone", "segments");
        check_refused([&] { return make_torus(1.0f, 0.25f, bad); }, "make_torus", "segments");
    }
    check_refused([] { return make_uv_sphere(1.0f, 8, 1); }, "make_uv_sphere", "rings");
    check_refused([] { return make_uv_sphere(1.0f, 8, -3); }, "make_uv_sphere", "rings");
    check_refused([] { return make_torus(1.0f, 0.25f, 8, 2); }, "make_torus", "rings");
    check_refused([] { return make_plane(1.0f, 0); }, "make_plane", "subdivisions");
    check_refused([] { return make_plane(1.0f, -1); }, "make_plane", "subdivisions");
    // A tube as thick as the ring crosses the axis and would produce degenerate triangles.
    check_refused([] { return make_torus(1.0f, 1.0f); }, "make_torus", "minor_radius");
    check_refused([] { return make_torus(1.0f, 2.0f); }, "make_torus", "minor_radius");
    CHECK_THROWS_AS(make_cube(-1.0f), baryon::Error);
}

TEST_CASE("huge tessellation counts are refused before anything is allocated") {
    using namespace baryon::scene;
    const int huge = std::numeric_limits<int>::max();
    check_refused([&] { return make_uv_sphere(1.0f, huge, huge); }, "make_uv_sphere", "triangles");
    check_refused([&] { return make_uv_sphere(1.0f, 1 << 15, 1 << 14); }, "make_uv_sphere",
                  "triangles");
    check_refused([&] { return make_cylinder(1.0f, 2.0f, huge); }, "make_cylinder", "triangles");
    check_refused([&] { return make_cone(1.0f, 2.0f, huge); }, "make_cone", "triangles");
    check_refused([&] { return make_plane(1.0f, huge); }, "make_plane", "triangles");
    check_refused([&] { return make_torus(1.0f, 0.25f, huge, huge); }, "make_torus", "triangles");
    CHECK_NOTHROW(make_uv_sphere(1.0f, 1024, 512));  // a fine but sane sphere still works
}
