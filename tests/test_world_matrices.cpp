// The lecture's matrices per node (scenegraph/world_matrices.h) and `baryon info --world`: M is
// the product of the local matrices from the root, M^-1 inverts it, M_L^-T is the inverse
// transpose itself, and every matrix prints as rows.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/outline.h"
#include "scenegraph/world_matrices.h"

using namespace baryon;
using namespace baryon::scene;
using namespace baryon::test;

namespace {

// Row i, column j: glm stores columns.
template <int N>
void check_rows(const glm::mat<N, N, float, glm::defaultp>& m, const float (&rows)[N][N],
                float tolerance = 0.0f) {
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
            CAPTURE(i);
            CAPTURE(j);
            CHECK(std::abs(m[j][i] - rows[i][j]) <= tolerance);
        }
}

// The lecture's 2-D example, M = T(1, 1) * S(1, 2), lifted to 3-D, with a child turned 90 deg
// about z and moved 2 along its parent's x, and a mirrored grandchild.
Scene lecture_scene() {
    Scene s;
    const NodeId m =
        s.add_node("M", LocalTransform::from_trs({1, 1, 0}, glm::quat(1, 0, 0, 0), {1, 2, 1}));
    const NodeId arm =
        s.add_node("arm",
                   LocalTransform::from_trs(
                       {2, 0, 0}, glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1))),
                   m);
    s.add_node("mirror", LocalTransform::from_trs({0, 0, 0}, glm::quat(1, 0, 0, 0), {-1, 1, 1}),
               arm);
    return s;
}

}  // namespace

TEST_CASE("world matrices are the lecture's: M = T(1,1) S(1,2), its inverse, its normal matrix") {
    const Scene s = lecture_scene();
    const std::vector<NodeMatrices> m = world_matrices(s, outline(s));
    REQUIRE(m.size() == 3);
    check_rows(m[0].world, {{1, 0, 0, 1}, {0, 2, 0, 1}, {0, 0, 1, 0}, {0, 0, 0, 1}});
    REQUIRE(m[0].world_inverse);
    check_rows(*m[0].world_inverse,
               {{1, 0, 0, -1}, {0, 0.5f, 0, -0.5f}, {0, 0, 1, 0}, {0, 0, 0, 1}});
    REQUIRE(m[0].normal_matrix);
    // M_L^-T of S(1, 2): the lecture's normal (-sqrt .5, sqrt .5) becomes (-sqrt .5, sqrt .5 / 2),
    // perpendicular to M_L (2, 2) = (2, 4).
    check_rows(*m[0].normal_matrix, {{1, 0, 0}, {0, 0.5f, 0}, {0, 0, 1}});
    CHECK(m[0].determinant == 2.0f);
    CHECK_FALSE(m[0].mirrors);
    CHECK_FALSE(m[0].parent);

    // arm: local = T(2, 0, 0) R_z(90); M = M_parent * local (cos 90 deg is not 0 in float).
    check_rows(m[1].local, {{0, -1, 0, 2}, {1, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}, 1e-6f);
    check_rows(m[1].world, {{0, -1, 0, 3}, {2, 0, 0, 1}, {0, 0, 1, 0}, {0, 0, 0, 1}}, 1e-6f);
    REQUIRE(m[1].parent);
    CHECK(*m[1].parent == 0);

    CHECK(m[2].mirrors);
    CHECK(m[2].determinant == doctest::Approx(-2.0f));
}

TEST_CASE("M times M^-1 is the identity and the normal matrix is the inverse transpose, per node") {
    const Scene s = make_default_scene();
    const std::vector<NodeMatrices> nodes = world_matrices(s, outline(s));
    REQUIRE(nodes.size() == s.nodes.size());
    for (const NodeMatrices& m : nodes) {
        CAPTURE(s.nodes[m.node].name);
        REQUIRE(m.world_inverse);
        REQUIRE(m.normal_matrix);
        const glm::mat4 identity = m.world * *m.world_inverse;
        const glm::mat3 linear(m.world);
        // (M_L^-T)^T M_L = M_L^-1 M_L = I: the inverse transpose, not the cofactor matrix (which
        // would give det * I).
        const glm::mat3 normal_check = glm::transpose(*m.normal_matrix) * linear;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                CHECK(identity[c][r] == doctest::Approx(c == r ? 1.0f : 0.0f).epsilon(1e-5));
                if (c < 3 && r < 3)
                    CHECK(normal_check[c][r] ==
                          doctest::Approx(c == r ? 1.0f : 0.0f).epsilon(1e-5));
            }
        CHECK(m.determinant == doctest::Approx(glm::determinant(linear)));
        CHECK(m.mirrors == (m.determinant < 0.0f));
    }
}

TEST_CASE("a zero scale is singular: no M^-1 and no normal matrix") {
    Scene s;
    s.add_node("flat", LocalTransform::from_trs({0, 0, 0}, glm::quat(1, 0, 0, 0), {1, 1, 0}));
    const std::vector<NodeMatrices> m = world_matrices(s, outline(s));
    REQUIRE(m.size() == 1);
    CHECK_FALSE(m[0].world_inverse);
    CHECK_FALSE(m[0].normal_matrix);
    CHECK(m[0].determinant == 0.0f);
    CHECK_FALSE(m[0].mirrors);
}

TEST_CASE("a node under two parents has one entry, along the first path, marked shared") {
    Scene s;
    const NodeId a = s.add_node("a", LocalTransform::from_trs({1, 0, 0}));
    const NodeId b = s.add_node("b", LocalTransform::from_trs({0, 5, 0}));
    const NodeId shared = s.add_node("shared", LocalTransform::from_trs({0, 0, 2}), a);
    s.nodes[b].children.push_back(shared);
    const std::vector<NodeMatrices> m = world_matrices(s, outline(s));
    REQUIRE(m.size() == 3);
    const NodeMatrices& entry = m[1];
    CHECK(entry.node == shared);
    CHECK(entry.shared);
    REQUIRE(entry.parent);
    CHECK(*entry.parent == a);
    check_rows(entry.world, {{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 2}, {0, 0, 0, 1}});
    CHECK_FALSE(m[0].shared);
}

TEST_CASE("the world matrices of a chain 100000 nodes deep come without recursion") {
    Scene s;
    std::optional<NodeId> parent;
    for (int i = 0; i < 100000; ++i)
        parent = s.add_node("n", LocalTransform::from_trs({1, 0, 0}), parent);
    const std::vector<NodeMatrices> m = world_matrices(s, outline(s));
    REQUIRE(m.size() == 100000);
    CHECK(m.back().world[3][0] == 100000.0f);
    CHECK((*m.back().world_inverse)[3][0] == -100000.0f);
}

TEST_CASE("info --world prints the matrices as rows, as text blocks and as JSON") {
    const fs::path scene = write_file("lecture.json", R"({"baryon": 1,
      "meshes": {"box": {"cube": {}}},
      "nodes": [
        {"name": "M", "translate": [1, 1, 0], "scale": [1, 2, 1], "children": ["turned"]},
        {"name": "turned", "rotate": {"axis": [0, 1, 0], "degrees": 270}, "mesh": "box",
         "children": ["mirror", "flat"]},
        {"name": "mirror", "scale": [-1, 1, 1], "mesh": "box"},
        {"name": "flat", "scale": [1, 1, 0]}
      ]})");
    const Run text = run_baryon("info " + scene.string() + " --world");
    REQUIRE(text.code == 0);
    for (const char* expected :
         {"world matrices", "M (world from node)", "M^-1 (node from world)", "M_L^-T (normals)",
          "[  1  0  0  1 ]", "[  0  2  0  1 ]", "[  0  0.5  0  -0.5 ]", "mirrors (det < 0)",
          "(singular: M has no inverse)", "R(270 deg about 0, 1, 0)"})
        CHECK_MESSAGE(text.out.find(expected) != std::string::npos, expected);

    const Run j = run_baryon("info " + scene.string() + " --world --json");
    REQUIRE(j.code == 0);
    const nlohmann::json doc = nlohmann::json::parse(j.out);
    const nlohmann::json& nodes = doc["nodes"];
    REQUIRE(nodes.size() == 4);
    const nlohmann::json& m = nodes[0];
    CHECK(m["world_matrix"] == nlohmann::json::parse("[[1,0,0,1],[0,2,0,1],[0,0,1,0],[0,0,0,1]]"));
    CHECK(m["world_inverse"] ==
          nlohmann::json::parse("[[1,0,0,-1],[0,0.5,0,-0.5],[0,0,1,0],[0,0,0,1]]"));
    CHECK(m["normal_matrix"] == nlohmann::json::parse("[[1,0,0],[0,0.5,0],[0,0,1]]"));
    CHECK(m["local_matrix"] == m["world_matrix"]);  // a root: M is its local matrix
    CHECK(m["determinant"] == 2.0);
    CHECK(m["mirrors"] == false);
    CHECK(m["shared"] == false);
    CHECK(m["parent"].is_null());
    // 270 deg about +y, echoed as written (not 90 deg about -y).
    const nlohmann::json& turned = nodes[1];
    CHECK(turned["local"] == "R(270 deg about 0, 1, 0)");
    CHECK(turned["rotation_as_written"]["degrees"] == 270.0);
    CHECK(turned["rotation_as_written"]["axis"] == nlohmann::json::parse("[0, 1, 0]"));
    CHECK(turned["parent"] == 0);
    // Its local matrix, rows as rows: 270 deg about +y takes x to +z and z to -x.
    const float expected[4][4] = {{0, 0, -1, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}, {0, 0, 0, 1}};
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k)
            CHECK(turned["local_matrix"][i][k].get<double>() ==
                  doctest::Approx(expected[i][k]).epsilon(1e-6));
    CHECK(nodes[2]["mirrors"] == true);
    CHECK(nodes[2]["determinant"].get<double>() < 0.0);
    CHECK(nodes[3]["world_inverse"].is_null());
    CHECK(nodes[3]["normal_matrix"].is_null());
    CHECK(nodes[3]["determinant"] == 0.0);
    // Without --world the matrices are not there, but the rotation is still as written.
    const Run plain = run_baryon("info " + scene.string() + " --json");
    REQUIRE(plain.code == 0);
    CHECK(plain.out.find("world_matrix") == std::string::npos);
    CHECK(plain.out.find("R(270 deg about 0, 1, 0)") != std::string::npos);
    CHECK(run_baryon("info " + scene.string()).out.find("turned  R(270 deg about 0, 1, 0)") !=
          std::string::npos);
    CHECK(run_baryon("info --world=yes").code == 2);
}

TEST_CASE("info --world --json of a chain 3000 deep multiplies all the way down") {
    std::string json = R"({"baryon": 1, "meshes": {"box": {"cube": {}}}, "nodes": [)";
    const int depth = 3000;
    for (int i = 0; i < depth; ++i) {
        json += "{\"name\": \"n" + std::to_string(i) + "\", \"translate\": [0.5, 0, 0]";
        json += i + 1 < depth ? ", \"children\": [\"n" + std::to_string(i + 1) + "\"]}, "
                              : ", \"mesh\": \"box\"}";
    }
    const Run r =
        run_baryon("info " + write_file("chain.json", json + "]}").string() + " --world --json");
    REQUIRE(r.code == 0);
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    const nlohmann::json& last = doc["nodes"].back();
    CHECK(last["depth"] == depth - 1);
    CHECK(last["world_matrix"][0][3] == 1500.0);
    CHECK(last["world_inverse"][0][3] == -1500.0);
    CHECK(last["parent"] == depth - 2);
}
