#include <doctest/doctest.h>

#include <glm/trigonometric.hpp>

#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/outline.h"

using namespace baryon::scene;

TEST_CASE("the outline lists every node once, depth first, with its depth") {
    const Scene s = make_default_scene();
    const std::vector<OutlineEntry> tree = outline(s);
    CHECK(tree.size() == s.nodes.size());
    const auto at = [&](const char* name) {
        for (const OutlineEntry& e : tree)
            if (s.nodes[e.node].name == name) return e;
        FAIL("missing " << name);
        return OutlineEntry{};
    };
    CHECK(at("robot").depth == 0);
    CHECK(at("base").depth == 1);
    CHECK(at("lower_arm").depth == 2);
    CHECK(at("upper_arm").depth == 3);
    CHECK(at("hand_shape").depth == 5);
}

TEST_CASE("a shared subtree is outlined once and marked where it appears again") {
    Scene s;
    const NodeId a = s.add_node("a");
    const NodeId b = s.add_node("b");
    const NodeId shared = s.add_node("shared", {}, a);
    s.add_node("leaf", {}, shared);
    s.nodes[b].children.push_back(shared);
    const std::vector<OutlineEntry> tree = outline(s);
    REQUIRE(tree.size() == 5);
    CHECK(tree[4].node == shared);
    CHECK(tree[4].repeated);
    CHECK_FALSE(tree[4].cycle);
}

TEST_CASE("a cycle is outlined without looping and marked") {
    Scene s;
    const NodeId a = s.add_node("a");
    const NodeId b = s.add_node("b", {}, a);
    s.nodes[b].children.push_back(a);
    const std::vector<OutlineEntry> tree = outline(s);
    REQUIRE(tree.size() == 3);
    CHECK(tree[2].cycle);
}

TEST_CASE("a hierarchy 100 000 levels deep is outlined and flattened without recursion") {
    Scene s;
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    const MeshId mesh = s.add_mesh(m);
    std::optional<NodeId> parent;
    for (int i = 0; i < 100000; ++i)
        parent = s.add_node("n", LocalTransform::from_trs({0.001f, 0, 0}), parent);
    s.add_instance(*parent, mesh);
    const std::vector<OutlineEntry> tree = outline(s);
    CHECK(tree.back().depth == 99999);
    const Flattened f = flatten(s);
    CHECK(f.soup.positions[0].x == doctest::Approx(100.0f).epsilon(1e-3));
    CHECK(f.instances[0].path.size() == 100000);
}

TEST_CASE("local transforms are described by their non-identity parts") {
    CHECK(describe(LocalTransform{}) == "identity");
    CHECK(describe(LocalTransform::from_trs({1, 2, 3})) == "T(1, 2, 3)");
    CHECK(describe(LocalTransform::from_trs(
              {}, glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, -1)), glm::vec3(2))) ==
          "R(90 deg about 0, 0, -1) S(2, 2, 2)");
    CHECK(describe(LocalTransform::from_matrix(glm::mat4(1.0f))) == "matrix = identity");
    glm::mat4 shear(1.0f);
    shear[1][0] = 0.5f;
    CHECK(describe(LocalTransform::from_matrix(shear)).rfind("matrix [[1, 0.5, 0, 0]", 0) == 0);
    const LocalTransform trs = LocalTransform::from_trs(
        {1, 2, 3}, glm::angleAxis(glm::radians(30.0f), glm::vec3(0, 1, 0)), {2, 2, -2});
    CHECK(describe(LocalTransform::from_matrix(trs.parent_from_local())).find("T(1, 2, 3)") !=
          std::string::npos);
}
