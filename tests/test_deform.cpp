// Skinning and morph targets (scenegraph/deform.h) and their glTF loading: simple_skin posed
// against the specification's formula worked out here, AnimatedMorphCube at weights 0 and 1
// against its own buffer read here, normals under a non-uniformly scaled joint, the glTF rule
// that a skinned node's own transform is ignored, and bad skins and targets refused by name.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "error_text.h"
#include "temp_dir.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenegraph/deform.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/gltf.h"
#include "scenegraph/pose.h"

namespace fs = std::filesystem;
using baryon::scene::apply_skins_and_morphs;
using baryon::scene::JointSet;
using baryon::scene::load_gltf;
using baryon::scene::Mesh;
using baryon::scene::MorphTarget;
using baryon::scene::NodeId;
using baryon::scene::Scene;
using baryon::test::contains;
using baryon::test::error_of;
using nlohmann::json;

namespace {

const fs::path kSimpleSkin = "/usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf";
const fs::path kMorphCube =
    "/usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/"
    "AnimatedMorphCube.gltf";

bool have(const fs::path& file) {
    if (fs::exists(file)) return true;
    MESSAGE("skipped: " << file.string() << " is missing (install assimp-testmodels)");
    return false;
}

std::string read_bytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool near(const glm::vec3& a, const glm::vec3& b, float tolerance = 1e-5f) {
    return glm::length(a - b) <= tolerance;
}

// simple_skin's vertices as the glTF tutorial builds them: a strip two units tall, one wide,
// in five rows of two; row r is bound to joint 0 with weight 1 - r/4 and to joint 1 with r/4.
glm::vec3 strip_vertex(int i) {
    return {float(i % 2), 0.5f * float(i / 2), 0.0f};
}
float joint1_weight(int i) {
    return 0.25f * float(i / 2);
}

// The specification's skinning of strip vertex i, written out: both inverse bind matrices are
// T(-0.5, -1, 0); joint 0 (node 1) sits at T(0, 1, 0), joint 1 (node 2) is its child rotated by
// `joint1_rotation` about +Z.
glm::vec3 spec_skinned(int i, float joint1_rotation) {
    const glm::mat4 inverse_bind = glm::translate(glm::mat4(1.0f), glm::vec3(-0.5f, -1.0f, 0.0f));
    const glm::mat4 joint0 = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    const glm::mat4 joint1 = joint0 * glm::rotate(glm::mat4(1.0f), joint1_rotation, {0, 0, 1});
    const float w1 = joint1_weight(i);
    const glm::mat4 skin = (1.0f - w1) * (joint0 * inverse_bind) + w1 * (joint1 * inverse_bind);
    return glm::vec3(skin * glm::vec4(strip_vertex(i), 1.0f));
}

// The world positions flatten() gives the scene's (one) mesh instance, in vertex order.
std::vector<glm::vec3> world_positions(const Scene& scene) {
    return baryon::scene::flatten(scene).soup.positions;
}

void rotate_node(Scene& scene, const std::string& path, float degrees) {
    baryon::scene::PoseOverride pose;
    pose.path = path;
    pose.property = baryon::scene::PoseProperty::rotate;
    pose.axis_angle = glm::vec4(0, 0, 1, degrees);
    baryon::scene::apply_pose(scene, pose);
}

// A mutated copy of a glTF file written into `dir` (with the external buffer beside it).
fs::path mutated(const baryon::test::TempDir& dir, const fs::path& original,
                 const std::function<void(json&)>& change) {
    json doc = json::parse(read_bytes(original));
    change(doc);
    for (const json& buffer : doc["buffers"])
        if (buffer.contains("uri") && !buffer["uri"].get<std::string>().starts_with("data:")) {
            const std::string uri = buffer["uri"];
            fs::copy_file(original.parent_path() / uri, dir.path() / uri,
                          fs::copy_options::overwrite_existing);
        }
    return dir.write("model.gltf", doc.dump());
}

std::string load_error(const fs::path& file) {
    return error_of([&] {
        Scene scene = load_gltf(file);
        apply_skins_and_morphs(scene);
    });
}

// A mesh of one triangle with normals, each vertex bound to joint 0 alone, skinned by node
// `joint` of a new scene whose root is that joint and whose skinned node is a second root.
Scene one_joint_scene(const baryon::scene::LocalTransform& joint_local) {
    Scene scene;
    Mesh mesh;
    mesh.name = "tri";
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.normals = {glm::normalize(glm::vec3(1, 1, 0)), {0, 0, 1}, {0, 0, 1}};
    mesh.triangles = {{0, 1, 2}};
    mesh.joint_sets.push_back(JointSet{std::vector<glm::u16vec4>(3, glm::u16vec4(0)),
                                       std::vector<glm::vec4>(3, glm::vec4(1, 0, 0, 0))});
    scene.add_material({});
    const NodeId joint = scene.add_node("joint", joint_local);
    const NodeId skinned = scene.add_node("skinned");
    scene.add_instance(skinned, scene.add_mesh(mesh));
    scene.skins.push_back(baryon::scene::Skin{"skin", {joint}, {glm::mat4(1.0f)}, std::nullopt});
    scene.nodes[skinned].skin = 0;
    return scene;
}

}  // namespace

// simple_skin has no normals, so its mesh is faceted (three corners of its own per triangle):
// the strip vertex of each corner, told by its bind position.
std::vector<int> strip_indices(const Mesh& mesh) {
    std::vector<int> out;
    for (const glm::vec3& p : mesh.positions)
        out.push_back(2 * static_cast<int>(std::lround(p.y / 0.5f)) + static_cast<int>(p.x));
    return out;
}

TEST_CASE("simple_skin in its bind pose: each vertex by the joints' world x inverse bind") {
    if (!have(kSimpleSkin)) return;
    std::vector<std::string> warnings;
    Scene scene = load_gltf(kSimpleSkin, std::nullopt, &warnings);
    for (const std::string& w : warnings) CHECK_MESSAGE(!contains(w, "skin(s)"), w);
    REQUIRE(scene.skins.size() == 1);
    CHECK(scene.skins[0].joints == std::vector<NodeId>{1, 2});
    REQUIRE(scene.meshes[0].joint_sets.size() == 1);
    const std::vector<int> strip = strip_indices(scene.meshes[0]);
    apply_skins_and_morphs(scene);
    const std::vector<glm::vec3> world = world_positions(scene);
    REQUIRE(world.size() == strip.size());
    for (std::size_t k = 0; k < world.size(); ++k) {
        const int i = strip[k];
        CHECK_MESSAGE(near(world[k], spec_skinned(i, 0.0f)), "vertex " << i);
        // In the bind pose every joint matrix is T(-0.5, 0, 0): the strip moves half a unit.
        CHECK(near(world[k], strip_vertex(i) - glm::vec3(0.5f, 0, 0)));
    }
}

TEST_CASE("simple_skin with joint 1 turned 90 degrees: posed vertices and bounds as the spec") {
    if (!have(kSimpleSkin)) return;
    Scene scene = load_gltf(kSimpleSkin);
    const std::vector<int> strip = strip_indices(scene.meshes[0]);
    rotate_node(scene, "node_2", 90.0f);
    apply_skins_and_morphs(scene);
    const std::vector<glm::vec3> world = world_positions(scene);
    REQUIRE(world.size() == strip.size());
    // By hand: the bottom row stays on joint 0; the top row turns about (0, 1) with joint 1;
    // the middle row is half way between the two.
    const std::map<int, glm::vec3> by_hand = {{0, {-0.5f, 0.0f, 0.0f}},
                                              {8, {-1.0f, 0.5f, 0.0f}},
                                              {9, {-1.0f, 1.5f, 0.0f}},
                                              {4, {-0.25f, 0.75f, 0.0f}},
                                              {6, {-0.5f, 0.75f, 0.0f}}};
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (std::size_t k = 0; k < world.size(); ++k) {
        const int i = strip[k];
        CHECK_MESSAGE(near(world[k], spec_skinned(i, glm::radians(90.0f))), i);
        if (by_hand.count(i)) CHECK_MESSAGE(near(world[k], by_hand.at(i)), i);
        lo = glm::min(lo, world[k]);
        hi = glm::max(hi, world[k]);
    }
    CHECK(near(lo, {-1.0f, 0.0f, 0.0f}));
    CHECK(near(hi, {0.5f, 1.5f, 0.0f}));
}

TEST_CASE("a skinned node's own transform is ignored, mirrored or not, winding kept") {
    if (!have(kSimpleSkin)) return;
    Scene plain = load_gltf(kSimpleSkin);
    rotate_node(plain, "node_2", 40.0f);
    Scene moved = plain;
    moved.nodes[0].local =
        baryon::scene::LocalTransform::from_trs({5, -2, 1}, glm::quat(1, 0, 0, 0), {-2, 3, 0.5f});
    // The joints are the skinned node's children here, so they move with it: the whole skeleton
    // moves, and the mesh with it, but only by the joints (not twice).
    apply_skins_and_morphs(plain);
    apply_skins_and_morphs(moved);
    const auto a = baryon::scene::flatten(plain).soup;
    const auto b = baryon::scene::flatten(moved).soup;
    REQUIRE(a.positions.size() == b.positions.size());
    const glm::mat4 node = moved.nodes[0].local.parent_from_local();
    for (std::size_t i = 0; i < a.positions.size(); ++i)
        CHECK(near(b.positions[i], glm::vec3(node * glm::vec4(a.positions[i], 1.0f)), 1e-4f));
    // The mirror lies in the joints' matrices, which glTF applies without reversing the winding;
    // flatten() would reverse it for the node's mirroring matrix, and must not.
    CHECK(a.triangles == b.triangles);
}

TEST_CASE("a second apply_skins_and_morphs changes nothing") {
    if (!have(kSimpleSkin)) return;
    Scene scene = load_gltf(kSimpleSkin);
    rotate_node(scene, "node_2", 30.0f);
    apply_skins_and_morphs(scene);
    const std::vector<glm::vec3> once = world_positions(scene);
    apply_skins_and_morphs(scene);
    CHECK(world_positions(scene) == once);
}

TEST_CASE("AnimatedMorphCube: weight 0 is the base mesh, weight 1 is base + target exactly") {
    if (!have(kMorphCube)) return;
    std::vector<std::string> warnings;
    const Scene loaded = load_gltf(kMorphCube, std::nullopt, &warnings);
    for (const std::string& w : warnings)
        CHECK_MESSAGE(!contains(w, "target"), w);  // TANGENT displacements are ignored quietly
    REQUIRE(loaded.meshes.size() == 1);
    REQUIRE(loaded.meshes[0].targets.size() == 2);
    CHECK(loaded.meshes[0].default_weights == std::vector<float>{0.0f, 0.0f});

    // The file's own POSITION (accessor 2) and target 0 POSITION (accessor 4), read here.
    const json doc = json::parse(read_bytes(kMorphCube));
    const std::string bin = read_bytes(kMorphCube.parent_path() / "AnimatedMorphCube.bin");
    const auto floats = [&](int accessor) {
        const json& a = doc["accessors"][accessor];
        const json& v = doc["bufferViews"][a["bufferView"].get<int>()];
        const std::size_t start = v.value("byteOffset", 0) + a.value("byteOffset", 0);
        std::vector<glm::vec3> out(a["count"].get<std::size_t>());
        std::memcpy(out.data(), bin.data() + start, out.size() * sizeof(glm::vec3));
        return out;
    };
    const std::vector<glm::vec3> base = floats(2), delta = floats(4);

    for (const float w : {0.0f, 1.0f}) {
        Scene scene = loaded;
        scene.nodes[0].weights = {w, 0.0f};
        apply_skins_and_morphs(scene);
        const Mesh& mesh = scene.meshes[scene.nodes[0].meshes[0]];
        REQUIRE(mesh.positions.size() == base.size());
        for (std::size_t i = 0; i < base.size(); ++i)
            CHECK(mesh.positions[i] == (w == 0.0f ? base[i] : base[i] + delta[i]));
    }
    // The default weights apply when the node has none: here 0, the base mesh, left alone.
    Scene scene = loaded;
    apply_skins_and_morphs(scene);
    REQUIRE(scene.meshes.size() == 1);
    CHECK(scene.meshes[0].targets.size() == 2);  // not deformed: nothing to do
    // Half of each target, through the mesh's default weights.
    scene.meshes[0].default_weights = {0.5f, 0.5f};
    apply_skins_and_morphs(scene);
    const Mesh& half = scene.meshes[scene.nodes[0].meshes[0]];
    const std::vector<glm::vec3> delta1 = floats(7);
    for (std::size_t i = 0; i < base.size(); ++i)
        CHECK(near(half.positions[i], base[i] + 0.5f * delta[i] + 0.5f * delta1[i], 1e-7f));
    for (const glm::vec3& n : half.normals) CHECK(std::abs(glm::length(n) - 1.0f) < 1e-5f);
}

TEST_CASE("normals of a non-uniformly scaled joint go by the inverse transpose") {
    const Scene posed = one_joint_scene(
        baryon::scene::LocalTransform::from_trs({0, 0, 0}, glm::quat(1, 0, 0, 0), {2, 1, 1}));
    Scene scene = posed;
    apply_skins_and_morphs(scene);
    const auto soup = baryon::scene::flatten(scene).soup;
    REQUIRE(soup.normals.size() == 3);
    // M = diag(2, 1, 1): M^-T n for n = (1, 1, 0) is (1/2, 1, 0), not M n = (2, 1, 0).
    CHECK(near(soup.normals[0], glm::normalize(glm::vec3(0.5f, 1.0f, 0.0f))));
    CHECK(near(soup.positions[1], {2, 0, 0}));
    // Still perpendicular to the scaled surface's edges: the triangle's plane is z = 0 and the
    // normal (1, 1, 0) was perpendicular to the edge (1, -1, 0), now (2, -1, 0).
    CHECK(std::abs(glm::dot(soup.normals[0], glm::vec3(2, -1, 0))) < 1e-6f);
}

TEST_CASE("weights are normalised to sum 1, and a vertex whose weights sum to 0 stays put") {
    Scene scene = one_joint_scene(baryon::scene::LocalTransform::from_trs({1, 2, 3}));
    Mesh& mesh = scene.meshes[0];
    mesh.joint_sets[0].weights = {glm::vec4(4, 0, 0, 0), glm::vec4(0), glm::vec4(0.3f, 0, 0, 0)};
    scene.nodes[1].local = baryon::scene::LocalTransform::from_trs({0, 0, 7});
    apply_skins_and_morphs(scene);
    const auto soup = baryon::scene::flatten(scene).soup;
    CHECK(near(soup.positions[0], {1, 2, 3}));
    CHECK(near(soup.positions[2], {1, 3, 3}));
    // Bound to nothing, vertex 1 is where its node puts it.
    CHECK(near(soup.positions[1], {1, 0, 7}));
}

TEST_CASE("a joint off the scene's roots, a node cycle and a shared skinned node are refused") {
    Scene unreachable = one_joint_scene({});
    unreachable.roots = {1};
    CHECK(contains(error_of([&] { apply_skins_and_morphs(unreachable); }),
                   "skin 0 'skin': joint 0, nodes[0] 'joint', is not reachable"));
    Scene cycle = one_joint_scene({});
    const NodeId a = cycle.add_node("a", {}, NodeId{0});
    cycle.nodes[a].children.push_back(0);
    CHECK(contains(error_of([&] { apply_skins_and_morphs(cycle); }), "(a node cycle)"));
    Scene shared = one_joint_scene({});
    const NodeId parent = shared.add_node("parent");
    shared.nodes[parent].children.push_back(1);
    CHECK(contains(error_of([&] { apply_skins_and_morphs(shared); }), "reached by several paths"));
    Scene bad_joint = one_joint_scene({});
    bad_joint.meshes[0].joint_sets[0].joints[2] = glm::u16vec4(0, 3, 0, 0);
    CHECK(contains(error_of([&] { apply_skins_and_morphs(bad_joint); }),
                   "JOINTS_0 of vertex 2 names joint 3, but the skin has 1 joints"));
    Scene bad_weights = one_joint_scene({});
    bad_weights.nodes[1].weights = {1.0f};
    CHECK(contains(error_of([&] { apply_skins_and_morphs(bad_weights); }),
                   "has 1 morph weights, but its mesh 'tri' has 0 morph targets"));
}

TEST_CASE("check_mesh refuses joint sets and targets of the wrong size or not finite") {
    Mesh mesh = one_joint_scene({}).meshes[0];
    baryon::scene::check_mesh(mesh, "m");
    Mesh short_set = mesh;
    short_set.joint_sets[0].weights.pop_back();
    CHECK(contains(error_of([&] { baryon::scene::check_mesh(short_set, "m"); }),
                   "2 WEIGHTS_0 entries for 3 positions"));
    Mesh negative = mesh;
    negative.joint_sets[0].weights[1].y = -0.5f;
    CHECK(contains(error_of([&] { baryon::scene::check_mesh(negative, "m"); }),
                   "WEIGHTS_0 of vertex 1 is not a finite, non-negative number"));
    Mesh target = mesh;
    target.targets.push_back(MorphTarget{{{0, 0, 0}, {0, NAN, 0}, {0, 0, 0}}, {}});
    CHECK(contains(error_of([&] { baryon::scene::check_mesh(target, "m"); }),
                   "morph target 0 position 1 is not finite"));
    target.targets[0].positions.pop_back();
    CHECK(contains(error_of([&] { baryon::scene::check_mesh(target, "m"); }),
                   "2 morph target 0 positions for 3 positions"));
}

TEST_CASE("bad skins in a glTF file are refused naming the JSON path") {
    if (!have(kSimpleSkin)) return;
    const baryon::test::TempDir dir;
    const auto error = [&](const std::function<void(json&)>& change) {
        return load_error(mutated(dir, kSimpleSkin, change));
    };
    CHECK(contains(error([](json& d) { d["skins"][0]["joints"] = {1}; }),
                   "JOINTS_0 of vertex 0 names joint 1, but the skin has 1 joints"));
    CHECK(contains(error([](json& d) {
                       d["skins"][0]["joints"] = {1, 9};
                   }),
                   "skins[0]: joints[1]: node 9 does not exist (3 nodes)"));
    CHECK(contains(error([](json& d) {
                       d["skins"][0]["joints"] = {1, 1};
                   }),
                   "skins[0]: joints[1]: node 1 is listed twice"));
    CHECK(contains(error([](json& d) {
                       d["skins"][0]["joints"] = {1, 2, 0};
                   }),
                   "skins[0]: inverseBindMatrices: accessors[4]: 2 matrices for 3 joints"));
    CHECK(contains(error([](json& d) { d["skins"][0]["inverseBindMatrices"] = 1; }),
                   "inverseBindMatrices must be MAT4 of FLOAT, not VEC3 of FLOAT"));
    CHECK(contains(error([](json& d) { d["nodes"][0]["skin"] = 2; }),
                   "nodes[0]: skin 2 does not exist (1 skin)"));
    CHECK(contains(error([](json& d) { d["skins"][0]["skeleton"] = 7; }),
                   "skins[0]: skeleton 7 does not exist"));
    CHECK(contains(
        error([](json& d) { d["meshes"][0]["primitives"][0]["attributes"].erase("JOINTS_0"); }),
        "WEIGHTS_0 has no JOINTS_0"));
    CHECK(contains(
        error([](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = 3; }),
        "JOINTS_0 must be VEC4 of UNSIGNED_BYTE or UNSIGNED_SHORT, not VEC4 of FLOAT"));
    // No inverse bind matrices: identity, so the bind pose is the joints' world matrices alone.
    Scene identity = load_gltf(
        mutated(dir, kSimpleSkin, [](json& d) { d["skins"][0].erase("inverseBindMatrices"); }));
    apply_skins_and_morphs(identity);
    CHECK(near(world_positions(identity)[0], {0.0f, 1.0f, 0.0f}));
}

TEST_CASE("bad morph targets and weights in a glTF file are refused naming the JSON path") {
    if (!have(kMorphCube)) return;
    const baryon::test::TempDir dir;
    const auto error = [&](const std::function<void(json&)>& change) {
        return load_error(mutated(dir, kMorphCube, change));
    };
    CHECK(contains(error([](json& d) { d["meshes"][0]["weights"] = {0.5}; }),
                   "meshes[0] 'Cube': weights: 1 weight for 2 morph targets"));
    CHECK(contains(error([](json& d) {
                       d["nodes"][0]["weights"] = {1, 2, 3};
                   }),
                   "weights: 3 weights for 2 morph targets of its mesh"));
    CHECK(contains(error([](json& d) { d["nodes"][0]["weights"] = {1e39, 0}; }), "weights[0]"));
    CHECK(contains(
        error([](json& d) { d["meshes"][0]["primitives"][0]["targets"][1]["POSITION"] = 9; }),
        "primitives[0]: targets[1]: POSITION: accessors[9]"));
    CHECK(contains(error([](json& d) { d["accessors"][7]["count"] = 12; }),
                   "targets[1]: POSITION: accessors[7]: 12 elements, but POSITION has 24"));
}

TEST_CASE("pick sees the posed skin: a ray beside the bind pose hits the turned strip") {
    if (!have(kSimpleSkin)) return;
    using baryon::test::run_baryon;
    const std::string ray = " --ray -0.9,1,5,0,0,-1 --json";
    const auto bind = run_baryon("pick " + kSimpleSkin.string() + ray);
    REQUIRE(bind.code == 0);
    CHECK(contains(bind.out, "\"hit\": false"));
    const auto posed =
        run_baryon("pick " + kSimpleSkin.string() + ray + " --set node_2.rotate=0,0,1,90");
    REQUIRE(posed.code == 0);
    CHECK(contains(posed.out, "\"hit\": true"));
}

TEST_CASE("normalized unsigned byte weights, unsigned byte joints, morph then skin, by hand") {
    // tests/fuzz/corpus/gltf/skin_ubyte_weights.gltf: joint 0 is node 1 (turned 45 degrees about
    // +Z), joint 1 its child node 2 (T(1, 0, 0) S(1, 2, 1), inverse bind T(-1, 0, 0)); vertex 1
    // at (1, 0, 0) has weights 127/255 and 128/255 and moves by 0.25 in y with target 1, whose
    // node weight is 0.5.
    Scene scene =
        load_gltf(fs::path(BARYON_SOURCE_DIR) / "tests/fuzz/corpus/gltf/skin_ubyte_weights.gltf");
    const Mesh& mesh = scene.meshes[0];
    REQUIRE(mesh.joint_sets.size() == 1);
    CHECK(mesh.joint_sets[0].joints[1] == glm::u16vec4(1, 0, 0, 0));
    CHECK(mesh.joint_sets[0].weights[1] == glm::vec4(128.0f / 255.0f, 127.0f / 255.0f, 0, 0));
    CHECK(scene.nodes[0].weights == std::vector<float>{1.0f, 0.5f});
    apply_skins_and_morphs(scene);
    // Morphed: (1, 0.125, 0). Joint 0 leaves it there, joint 1 doubles its y about x = 1:
    // (1, 0.25, 0); blended (1, 0.125 + 0.125 * 128/255, 0), then turned 45 degrees.
    const float y = 0.125f + 0.125f * 128.0f / 255.0f;
    const float s = std::sqrt(0.5f);
    CHECK(near(world_positions(scene)[1], {s * (1.0f - y), s * (1.0f + y), 0.0f}));
}
