#include <doctest/doctest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "core/error.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"

using namespace baryon;
using namespace baryon::scene;

namespace {
Mesh one_triangle() {
    Mesh m;
    m.name = "tri";
    m.positions = {{1, 0, 0}, {2, 0, 0}, {1, 1, 0}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.triangles = {{0, 1, 2}};
    return m;
}
void check_near(const glm::vec3& a, const glm::vec3& b) {
    CHECK(a.x == doctest::Approx(b.x).epsilon(1e-5));
    CHECK(a.y == doctest::Approx(b.y).epsilon(1e-5));
    CHECK(a.z == doctest::Approx(b.z).epsilon(1e-5));
}
}  // namespace

TEST_CASE("world transforms compose from the root down a 3-deep path") {
    Scene s;
    const MeshId mesh = s.add_mesh(one_triangle());
    const NodeId a = s.add_node("a", LocalTransform::from_trs({1, 0, 0}));
    const NodeId b = s.add_node(
        "b", LocalTransform::from_trs({}, glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1))),
        a);
    const NodeId c = s.add_node("c", LocalTransform::from_trs({}, {1, 0, 0, 0}, glm::vec3(2)), b);
    s.add_instance(c, mesh);
    const Flattened f = flatten(s);
    // M = T(1,0,0) * R_z(90) * S(2): (1,0,0) -> (2,0,0) -> (0,2,0) -> (1,2,0).
    check_near(f.soup.positions[0], {1, 2, 0});
    check_near(f.soup.positions[1], {1, 4, 0});
    REQUIRE(f.instances.size() == 1);
    CHECK(path_string(s, f.instances[0].path) == "a/b/c");
}

TEST_CASE("one mesh instanced under two nodes lands twice, stored once") {
    Scene s;
    const MeshId mesh = s.add_mesh(one_triangle());
    s.add_instance(s.add_node("left", LocalTransform::from_trs({-5, 0, 0})), mesh);
    s.add_instance(s.add_node("right", LocalTransform::from_trs({5, 0, 0})), mesh);
    const Flattened f = flatten(s);
    CHECK(s.meshes.size() == 1);
    CHECK(f.soup.triangle_count() == 2);
    CHECK(f.soup.object_ids[0] == 0);
    CHECK(f.soup.object_ids[1] == 1);
    check_near(f.soup.positions[0], {-4, 0, 0});
    check_near(f.soup.positions[3], {6, 0, 0});
}

TEST_CASE("a shared subtree is drawn once per path to it") {
    Scene s;
    const MeshId mesh = s.add_mesh(one_triangle());
    const NodeId shared = s.add_node("shared");
    s.roots.clear();
    s.add_instance(shared, mesh);
    const NodeId p = s.add_node("p", LocalTransform::from_trs({0, 3, 0}));
    const NodeId q = s.add_node("q", LocalTransform::from_trs({0, -3, 0}));
    s.nodes[p].children.push_back(shared);
    s.nodes[q].children.push_back(shared);
    const Flattened f = flatten(s);
    CHECK(f.soup.triangle_count() == 2);
    CHECK(path_string(s, f.instances[1].path) == "q/shared");
}

TEST_CASE("a node cycle is an error that names the path") {
    Scene s;
    const NodeId a = s.add_node("arm");
    const NodeId b = s.add_node("forearm", {}, a);
    const NodeId c = s.add_node("hand", {}, b);
    s.nodes[c].children.push_back(a);
    try {
        flatten(s);
        FAIL("flatten accepted a cycle");
    } catch (const Error& e) {
        CHECK(std::string(e.what()).find("arm/forearm/hand/arm") != std::string::npos);
    }
}

TEST_CASE("every walk refuses a cycle with the same words, the path shortened when long") {
    Scene s;
    const NodeId a = s.add_node("arm");
    const NodeId b = s.add_node("forearm", {}, a);
    const NodeId c = s.add_node("hand", {}, b);
    s.add_instance(c, s.add_mesh(one_triangle()));
    s.nodes[c].children.push_back(a);
    const char* expected = "scene: node cycle: arm/forearm/hand/arm (a node is its own ancestor)";
    CHECK_THROWS_WITH_AS(flatten(s), expected, Error);
    CHECK_THROWS_WITH_AS(count_instances(s), expected, Error);
    CHECK_THROWS_WITH_AS(for_each_node(
                             s, [](std::span<const NodeId>, const glm::mat4&) {}, 1000),
                         expected, Error);

    Scene chain;
    NodeId last = chain.add_node("n0");
    NodeId twenty = last;
    for (int i = 1; i < 40; ++i) {
        std::string name = "n";  // appended: GCC 12 warns falsely (-Wrestrict) about "n" + s
        name += std::to_string(i);
        last = chain.add_node(name, {}, last);
        if (i == 20) twenty = last;
    }
    chain.nodes[last].children.push_back(twenty);
    CHECK_THROWS_WITH_AS(flatten(chain),
                         "scene: node cycle: n0/n1/n2/n3/... 33 more .../n37/n38/n39/n20 (a node "
                         "is its own ancestor)",
                         Error);
}

TEST_CASE("an index out of range met before a cycle is the error reported, and the reverse") {
    Scene s;
    const NodeId r = s.add_node("r");
    s.nodes[r].children.push_back(55);
    s.add_node("a", {}, r);
    s.nodes[1].children.push_back(r);
    CHECK_THROWS_WITH_AS(flatten(s), "scene: node 55 does not exist (2 nodes)", Error);
    std::swap(s.nodes[r].children[0], s.nodes[r].children[1]);
    CHECK_THROWS_WITH_AS(flatten(s), "scene: node cycle: r/a/r (a node is its own ancestor)",
                         Error);
    Scene bad_mesh;
    bad_mesh.add_node("m");
    bad_mesh.nodes[0].meshes = {9};
    CHECK_THROWS_WITH_AS(flatten(bad_mesh), "scene: node 'm' uses mesh 9 of 0", Error);
}

TEST_CASE("normals stay perpendicular to surfaces under non-uniform scale") {
    Scene s;
    s.add_instance(
        s.add_node("ellipsoid", LocalTransform::from_trs({}, {1, 0, 0, 0}, {3, 1, 0.5f})),
        s.add_mesh(make_uv_sphere(1.0f, 24, 12)));
    const Flattened f = flatten(s);
    for (const glm::uvec3& t : f.soup.triangles) {
        for (int k = 0; k < 3; ++k) {
            const glm::vec3& n = f.soup.normals[t[k]];
            CHECK(glm::length(n) == doctest::Approx(1.0f));
        }
        // Each smooth normal agrees with the face it belongs to (same side).
        const glm::vec3 ng = glm::cross(f.soup.positions[t.y] - f.soup.positions[t.x],
                                        f.soup.positions[t.z] - f.soup.positions[t.x]);
        CHECK(glm::dot(ng, f.soup.normals[t.x]) > 0.0f);
    }
    // At the point (3, 0, 0) of the ellipsoid the normal is +X; at a generic point it is the
    // gradient of x^2/9 + y^2 + z^2/0.25, not the stretched sphere normal.
    for (std::size_t i = 0; i < f.soup.positions.size(); ++i) {
        const glm::vec3 p = f.soup.positions[i];
        const glm::vec3 gradient = glm::normalize(glm::vec3(p.x / 9.0f, p.y, p.z / 0.25f));
        CHECK(glm::dot(gradient, f.soup.normals[i]) == doctest::Approx(1.0f).epsilon(1e-4));
    }
}

TEST_CASE("a mirrored instance flips its winding so faces still point outward") {
    Scene s;
    s.add_instance(s.add_node("mirror", LocalTransform::from_trs({}, {1, 0, 0, 0}, {-1, 1, 1})),
                   s.add_mesh(make_uv_sphere(1.0f, 16, 8)));
    const Flattened f = flatten(s);
    for (const glm::uvec3& t : f.soup.triangles) {
        const glm::vec3 a = f.soup.positions[t.x], b = f.soup.positions[t.y],
                        c = f.soup.positions[t.z];
        const glm::vec3 ng = glm::cross(b - a, c - a);
        CHECK(glm::dot(ng, (a + b + c) / 3.0f) > 0.0f);   // outward
        CHECK(glm::dot(ng, f.soup.normals[t.x]) > 0.0f);  // agrees with the rendering normal
    }
}

TEST_CASE("a singular (scale 0) node flattens without NaNs") {
    Scene s;
    s.add_instance(s.add_node("flat", LocalTransform::from_trs({}, {1, 0, 0, 0}, {1, 0, 1})),
                   s.add_mesh(make_cube(1.0f)));
    const Flattened f = flatten(s);
    for (std::size_t i = 0; i < f.soup.positions.size(); ++i) {
        CHECK(std::isfinite(f.soup.normals[i].x));
        CHECK(glm::length(f.soup.normals[i]) == doctest::Approx(1.0f));
        CHECK(f.soup.positions[i].y == 0.0f);
    }
}

TEST_CASE("meshes without normals get area-weighted ones") {
    Scene s;
    Mesh m = make_cube(2.0f);
    m.normals.clear();
    s.add_instance(s.add_node("cube"), s.add_mesh(std::move(m)));
    const Flattened f = flatten(s);
    for (std::size_t i = 0; i < f.soup.positions.size(); ++i)
        CHECK(glm::dot(f.soup.normals[i], f.soup.positions[i]) > 0.0f);
}

TEST_CASE("the default scene is the robot arm: base, lower arm, upper arm, each a child") {
    const Scene s = make_default_scene();
    const auto base = s.find("base"), lower = s.find("lower_arm"), upper = s.find("upper_arm");
    REQUIRE(base);
    REQUIRE(lower);
    REQUIRE(upper);
    const auto is_child = [&](NodeId parent, NodeId child) {
        for (NodeId c : s.nodes[parent].children)
            if (c == child) return true;
        return false;
    };
    CHECK(is_child(*base, *lower));
    CHECK(is_child(*lower, *upper));
    const Flattened f = flatten(s);
    // Instancing: the torus mesh appears five times, the arm beam twice.
    int tori = 0;
    for (const Instance& i : f.instances) tori += s.meshes[i.mesh].name == "torus";
    CHECK(tori == 5);
    CHECK(f.instances.size() > s.meshes.size());
    REQUIRE(s.camera);
    REQUIRE(s.lighting);
}

TEST_CASE("bending the shoulder moves the hand but not the base") {
    const Flattened rest = flatten(make_default_scene({0, 0, 0}));
    const Flattened bent = flatten(make_default_scene({0, 60, 0}));
    const Scene s = make_default_scene();
    const auto hand_shape = s.find("hand_shape");
    const auto base_shape = s.find("base_shape");
    const auto instance_of = [&](const Flattened& f, NodeId node) {
        for (const Instance& i : f.instances)
            if (i.path.back() == node) return i;
        FAIL("no instance");
        return Instance{};
    };
    const glm::vec3 hand_rest = instance_of(rest, *hand_shape).world_from_model.point({0, 0, 0});
    const glm::vec3 hand_bent = instance_of(bent, *hand_shape).world_from_model.point({0, 0, 0});
    CHECK(glm::length(hand_rest - hand_bent) > 1.0f);
    const glm::vec3 base_rest = instance_of(rest, *base_shape).world_from_model.point({0, 0, 0});
    const glm::vec3 base_bent = instance_of(bent, *base_shape).world_from_model.point({0, 0, 0});
    CHECK(glm::length(base_rest - base_bent) == doctest::Approx(0.0f));
}
