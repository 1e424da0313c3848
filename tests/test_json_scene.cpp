// load_json_scene: the example scenes, the robot arm file against the built-in scene, how
// transforms compose, instancing of named and file meshes, the JSON path in every error, broken
// files, deep hierarchies, and the examples of docs/scene-format.md. Each test writes its small
// files into a fresh folder.
#include <doctest/doctest.h>

#include "error_text.h"
#include "temp_dir.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "raster/color_space.h"
#include "scenegraph/animation.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/json_scene.h"
#include "scenegraph/io/load.h"
#include "scenegraph/io/obj.h"

namespace fs = std::filesystem;
using baryon::scene::flatten;
using baryon::scene::Flattened;
using baryon::scene::load_json_scene;
using baryon::scene::NodeId;
using baryon::scene::Scene;

using baryon::test::contains;
using baryon::test::error_of;

namespace {

const fs::path kSource = BARYON_SOURCE_DIR;

using baryon::test::TempDir;

// A scene file around `body`, the members after "baryon": 1.
std::string scene_text(const std::string& body) {
    return "{\"baryon\": 1" + (body.empty() ? std::string() : ", " + body) + "}";
}

// The error of loading a scene with `body` as scene.json in a fresh folder, with the folder's
// path (and separator) taken off the front so that messages read as for "scene.json".
std::string error_in(const std::string& body) {
    const TempDir dir;
    const fs::path file = dir.write("scene.json", scene_text(body));
    std::string message = error_of([&] { load_json_scene(file); });
    const std::string prefix = (dir.path() / "").string();
    if (message.starts_with(prefix)) message = message.substr(prefix.size());
    return message;
}

Scene load_text(const std::string& body) {
    const TempDir dir;
    return load_json_scene(dir.write("scene.json", scene_text(body)));
}

// The world matrix of the node named `name` (first path from a root).
glm::mat4 world_of(const Scene& scene, const std::string& name) {
    const auto id = scene.find(name);
    REQUIRE(id);
    const auto path = baryon::scene::find_path(scene, *id);
    REQUIRE(path);
    return path->world_from_node;
}

void check_close(const glm::mat4& a, const glm::mat4& b, float tolerance = 1e-5f) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            INFO("column " << c << ", row " << r);
            CHECK(std::abs(a[c][r] - b[c][r]) <= tolerance);
        }
}

bool close(const glm::vec3& a, const glm::vec3& b, float tolerance) {
    return std::abs(a.x - b.x) <= tolerance && std::abs(a.y - b.y) <= tolerance &&
           std::abs(a.z - b.z) <= tolerance;
}

glm::quat about(float degrees, const glm::vec3& axis) {
    return glm::angleAxis(glm::radians(degrees), axis);
}

}  // namespace

TEST_CASE("every example scene under examples/scenes loads and flattens to a non-empty soup") {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(kSource / "examples" / "scenes")) {
        if (entry.path().extension() != ".json") continue;
        INFO(entry.path().string());
        std::vector<std::string> warnings;
        const Scene scene = load_json_scene(entry.path(), &warnings);
        const Flattened flat = flatten(scene);
        CHECK(flat.soup.triangle_count() > 0);
        CHECK(warnings.empty());
        ++count;
    }
    CHECK(count >= 4);
}

TEST_CASE(
    "robot_arm.json is the built-in scene: same triangles, positions, materials, camera, "
    "lights") {
    const Scene file = load_json_scene(kSource / "examples/scenes/robot_arm.json");
    const Scene built_in = baryon::scene::make_default_scene();
    const Flattened a = flatten(file), b = flatten(built_in);
    REQUIRE(a.soup.triangle_count() == b.soup.triangle_count());
    REQUIRE(a.soup.positions.size() == b.soup.positions.size());
    std::size_t far_apart = 0, normals_apart = 0;
    for (std::size_t i = 0; i < a.soup.positions.size(); ++i) {
        far_apart += !close(a.soup.positions[i], b.soup.positions[i], 1e-4f);
        normals_apart += !close(a.soup.normals[i], b.soup.normals[i], 1e-4f);
    }
    CHECK(far_apart == 0);
    CHECK(normals_apart == 0);
    CHECK(a.soup.triangles == b.soup.triangles);
    std::size_t other_material = 0;
    for (std::size_t t = 0; t < a.soup.triangle_count(); ++t) {
        const auto& ma = a.soup.materials[a.soup.material_ids[t]];
        const auto& mb = b.soup.materials[b.soup.material_ids[t]];
        other_material += ma.name != mb.name || ma.base_color != mb.base_color ||
                          ma.specular != mb.specular || ma.shininess != mb.shininess;
    }
    CHECK(other_material == 0);
    CHECK(file.meshes.size() == built_in.meshes.size());

    // The same node names, each along the same path.
    REQUIRE(file.nodes.size() == built_in.nodes.size());
    for (const auto& node : built_in.nodes) {
        INFO(node.name);
        const auto id = file.find(node.name);
        REQUIRE(id);
        const auto pa = baryon::scene::find_path(file, *id);
        const auto pb = baryon::scene::find_path(built_in, *built_in.find(node.name));
        REQUIRE(pa);
        REQUIRE(pb);
        CHECK(baryon::scene::path_string(file, pa->path) ==
              baryon::scene::path_string(built_in, pb->path));
    }

    REQUIRE(file.camera);
    const auto& ca = *file.camera;
    const auto& cb = *built_in.camera;
    CHECK(close(ca.eye, cb.eye, 1e-6f));
    CHECK(close(ca.target, cb.target, 1e-6f));
    CHECK(close(ca.up, cb.up, 1e-6f));
    CHECK(ca.projection == cb.projection);
    CHECK(ca.fov_y_degrees == doctest::Approx(cb.fov_y_degrees));
    CHECK(ca.near == doctest::Approx(cb.near));
    CHECK(ca.far == doctest::Approx(cb.far));
    REQUIRE(file.lighting);
    CHECK(close(file.lighting->ambient, built_in.lighting->ambient, 1e-6f));
    REQUIRE(file.lighting->lights.size() == built_in.lighting->lights.size());
    for (std::size_t i = 0; i < file.lighting->lights.size(); ++i) {
        CHECK(close(file.lighting->lights[i].direction, built_in.lighting->lights[i].direction,
                    1e-6f));
        CHECK(close(file.lighting->lights[i].color, built_in.lighting->lights[i].color, 1e-6f));
    }
}

TEST_CASE("translate, rotate and scale compose as T * R * S") {
    const Scene s = load_text(R"("nodes": [{"name": "n", "translate": [1, 2, 3],
        "rotate": {"axis": [0, 2, 0], "degrees": 90}, "scale": [2, 3, 4]}])");
    const glm::mat4 expected = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)) *
                               glm::mat4_cast(about(90, {0, 1, 0})) *
                               glm::scale(glm::mat4(1.0f), glm::vec3(2, 3, 4));
    check_close(world_of(s, "n"), expected);
    // The point (1, 0, 0): scaled to (2, 0, 0), turned about +Y to (0, 0, -2), moved.
    const glm::vec4 p = world_of(s, "n") * glm::vec4(1, 0, 0, 1);
    CHECK(close(glm::vec3(p), {1, 2, 1}, 1e-5f));
}

TEST_CASE("euler angles turn about X first, then Y, then Z (R = Rz * Ry * Rx)") {
    const Scene s = load_text(R"("nodes": [{"name": "n", "euler": [90, 90, 0]},
                                           {"name": "m", "euler": [10, 20, 30]}])");
    // (0, 1, 0): about X by 90 to (0, 0, 1), then about Y by 90 to (1, 0, 0).
    const glm::vec4 p = world_of(s, "n") * glm::vec4(0, 1, 0, 1);
    CHECK(close(glm::vec3(p), {1, 0, 0}, 1e-6f));
    const glm::mat4 expected =
        glm::mat4_cast(about(30, {0, 0, 1}) * about(20, {0, 1, 0}) * about(10, {1, 0, 0}));
    check_close(world_of(s, "m"), expected);
}

TEST_CASE("a matrix is read column-major, the translation in elements 12..14") {
    const Scene s = load_text(
        R"("nodes": [{"name": "n", "matrix": [1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 2, 0, 7, 8, 9, 1]}])");
    const glm::vec4 p = world_of(s, "n") * glm::vec4(0, 2, 1, 1);
    CHECK(close(glm::vec3(p), {8, 10, 11}, 1e-6f));  // x += 0.5 y, z *= 2, then moved
}

TEST_CASE("a number scales uniformly, an array per axis, and a child's world is parent * own") {
    const Scene s = load_text(R"("nodes": [
        {"name": "parent", "translate": [10, 0, 0], "scale": 2, "children": [
            {"name": "child", "translate": [0, 1, 0], "scale": [1, -1, 3]}]}])");
    check_close(world_of(s, "parent"), glm::translate(glm::mat4(1.0f), glm::vec3(10, 0, 0)) *
                                           glm::scale(glm::mat4(1.0f), glm::vec3(2.0f)));
    const glm::vec4 p = world_of(s, "child") * glm::vec4(1, 1, 1, 1);
    // child: (1, 1, 1) -> scaled (1, -1, 3) -> moved (1, 0, 3); parent: doubled, moved.
    CHECK(close(glm::vec3(p), {12, 0, 6}, 1e-6f));
    CHECK(s.roots == std::vector<NodeId>{*s.find("parent")});
}

TEST_CASE("a named mesh is stored once and instanced by every node that names it") {
    const Scene s = load_text(R"(
        "meshes": {"box": {"cube": {}}, "ball": {"sphere": {"segments": 8, "rings": 4}},
                   "unused": {"cone": {}}},
        "nodes": [{"name": "a", "mesh": "box"}, {"name": "b", "meshes": ["box", "ball"]},
                  {"name": "c", "mesh": "ball", "meshes": ["box"]}])");
    CHECK(s.meshes.size() == 2);  // an unused mesh is checked but not stored
    const Flattened flat = flatten(s);
    CHECK(flat.instances.size() == 5);
    std::vector<int> uses(s.meshes.size(), 0);
    for (const auto& instance : flat.instances) ++uses[instance.mesh];
    CHECK(uses == std::vector<int>{3, 2});
    CHECK(flat.soup.triangle_count() == 3 * 12 + 2 * (2 * 8 * 3));
    // Meshes without a material share one default material.
    REQUIRE(s.materials.size() == 1);
    CHECK(s.materials[0].name == "default");
}

TEST_CASE("a file mesh referenced by three nodes is loaded once and drawn three times") {
    const TempDir dir;
    // A line element makes load_obj warn once per load: one warning, one load.
    dir.write("models/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\n");
    const fs::path file = dir.write("scene.json", scene_text(R"(
        "meshes": {"tri": {"file": "models/tri.obj"}},
        "nodes": [{"name": "a", "mesh": "tri"}, {"name": "b", "mesh": "tri", "translate": [2, 0, 0]},
                  {"name": "c", "children": [{"name": "d", "mesh": "tri"}]}])"));
    std::vector<std::string> warnings;
    const Scene s = load_json_scene(file, &warnings);
    const Scene obj = baryon::scene::load_obj(dir.path() / "models/tri.obj");
    CHECK(s.meshes.size() == obj.meshes.size());
    CHECK(warnings.size() == 1);
    const Flattened flat = flatten(s);
    CHECK(flat.instances.size() == 3);
    CHECK(flat.soup.triangle_count() == 3);
    for (const auto& instance : flat.instances) CHECK(instance.mesh == flat.instances[0].mesh);
    // One group node, named after the mesh, sits under each user.
    const NodeId group = s.nodes[*s.find("a")].children.back();
    CHECK(s.nodes[group].name == "tri");
    CHECK(s.nodes[*s.find("b")].children == std::vector<NodeId>{group});
    CHECK(s.nodes[*s.find("d")].children == std::vector<NodeId>{group});
}

TEST_CASE("an OBJ mesh keeps its own materials unless the JSON names one, and can be faceted") {
    const fs::path tetra = kSource / "examples/scenes/models/tetrahedron.obj";
    const TempDir dir;
    const fs::path file =
        dir.write("scene.json", scene_text(R"(
        "materials": {"chalk": {"color": [1, 1, 1]}},
        "meshes": {"own": {"file": ")" + tetra.string() +
                                           R"("},
                   "white": {"file": ")" + tetra.string() +
                                           R"(", "material": "chalk", "faceted": true}},
        "nodes": [{"name": "a", "mesh": "own"}, {"name": "b", "mesh": "white"}])"));
    const Scene s = load_json_scene(file);
    const Flattened flat = flatten(s);
    REQUIRE(flat.soup.triangle_count() == 8);
    std::vector<std::string> own, white;
    for (const auto& instance : flat.instances)
        for (std::uint32_t t = instance.first_triangle;
             t < instance.first_triangle + instance.triangle_count; ++t) {
            const std::string& name = flat.soup.materials[flat.soup.material_ids[t]].name;
            (instance.path.front() == *s.find("a") ? own : white).push_back(name);
        }
    CHECK(std::count(own.begin(), own.end(), "teal") == 3);
    CHECK(std::count(own.begin(), own.end(), "coral") == 1);
    CHECK(std::count(white.begin(), white.end(), "chalk") == 4);
    // Faceted: every triangle has its own three corners.
    std::size_t vertices = 0;
    for (const auto& instance : flat.instances)
        if (instance.path.front() == *s.find("b"))
            vertices += s.meshes[instance.mesh].vertex_count();
    CHECK(vertices == 12);
}

TEST_CASE("a node listed by two parents is a shared subtree, drawn once per path") {
    const Scene s = load_text(R"(
        "meshes": {"box": {"cube": {}}},
        "nodes": [{"name": "left", "translate": [-5, 0, 0], "children": ["shared"]},
                  {"name": "right", "translate": [5, 0, 0], "children": ["shared", "leaf"]},
                  {"name": "shared", "children": [{"name": "leaf", "mesh": "box"}]}])");
    CHECK(s.roots == std::vector<NodeId>{*s.find("left"), *s.find("right")});
    const Flattened flat = flatten(s);
    CHECK(flat.instances.size() == 3);  // left/shared/leaf, right/shared/leaf, right/leaf
    CHECK(flat.soup.triangle_count() == 36);
}

TEST_CASE("roots are the top-level nodes that no node lists as a child, in file order") {
    const Scene s = load_text(R"("nodes": [{"name": "c"}, {"name": "a", "children": ["b"]},
                                           {"name": "b"}, {"children": [{"name": "x"}]}])");
    REQUIRE(s.roots.size() == 3);
    CHECK(s.nodes[s.roots[0]].name == "c");
    CHECK(s.nodes[s.roots[1]].name == "a");
    CHECK(s.nodes[s.roots[2]].name.empty());
}

TEST_CASE("image, camera and lights become the scene's render defaults, camera and lighting") {
    const Scene s = load_text(R"(
        "image": {"width": 640, "height": 480, "shading": "flat", "background": [0, 0.5, 1]},
        "camera": {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1], "projection": "orthographic",
                   "height": 4, "near": -1, "far": 50},
        "lights": {"ambient": [0.1, 0.2, 0.3], "directional": [{"direction": [0, 1, 0]},
                   {"direction": [1, 0, 0], "color": [0.5, 0.5, 0]}]})");
    CHECK(*s.defaults.width == 640);
    CHECK(*s.defaults.height == 480);
    CHECK(*s.defaults.shading == baryon::raster::ShadingMode::flat);
    CHECK(*s.defaults.background == glm::vec3(0, 0.5f, 1));
    REQUIRE(s.camera);
    CHECK(s.camera->eye == glm::vec3(1, 2, 3));
    CHECK(s.camera->up == glm::vec3(0, 0, 1));
    CHECK(s.camera->projection == baryon::raster::Projection::orthographic);
    CHECK(s.camera->ortho_height == 4.0f);
    CHECK(s.camera->near == -1.0f);
    REQUIRE(s.lighting);
    CHECK(s.lighting->ambient == glm::vec3(0.1f, 0.2f, 0.3f));
    REQUIRE(s.lighting->lights.size() == 2);
    CHECK(s.lighting->lights[0].color == glm::vec3(1.0f));
    CHECK(s.lighting->lights[1].color == glm::vec3(0.5f, 0.5f, 0));

    const Scene bare = load_text("");
    CHECK(!bare.camera);
    CHECK(!bare.lighting);
    CHECK(!bare.defaults.width);
    CHECK(bare.nodes.empty());
    CHECK(load_text(R"("nodes": [])").roots.empty());
    CHECK(flatten(bare).soup.triangle_count() == 0);
}

TEST_CASE("a JSON scene may use another JSON scene as a mesh") {
    const TempDir dir;
    dir.write("parts/wheel.json", scene_text(R"("meshes": {"w": {"torus": {"segments": 8,
        "rings": 4}}}, "nodes": [{"name": "rim", "mesh": "w"}])"));
    const fs::path file = dir.write("car.json", scene_text(R"(
        "meshes": {"wheel": {"file": "parts/wheel.json"}},
        "nodes": [{"name": "front", "mesh": "wheel"}, {"name": "back", "mesh": "wheel"}])"));
    const Scene s = load_json_scene(file);
    const Flattened flat = flatten(s);
    CHECK(s.meshes.size() == 1);
    CHECK(flat.instances.size() == 2);
    CHECK(flat.soup.triangle_count() == 2 * 2 * 8 * 4);
    CHECK(baryon::scene::path_string(s, flat.instances[0].path) == "front/wheel/rim");
    // load_scene dispatches .json files here too.
    CHECK(baryon::scene::load_scene(file).nodes.size() == s.nodes.size());
}

TEST_CASE("an unknown child name is reported as file: JSON path: what") {
    const TempDir dir;
    const fs::path file = dir.write("scene.json", scene_text(R"("nodes": [{"name": "a"},
        {"name": "b"}, {"name": "c"}, {"name": "d", "children": ["a", "forearm"]}])"));
    CHECK(error_of([&] { load_json_scene(file); }) ==
          file.string() + ": nodes[3].children[1]: no node named \"forearm\"");
    CHECK(error_in(R"("nodes": [{"children": [{"children": ["nope"]}]}])") ==
          "scene.json: nodes[0].children[0].children[0]: no node named \"nope\"");
}

TEST_CASE("a duplicate node name names both JSON paths") {
    CHECK(error_in(R"("nodes": [{"name": "arm"}, {"children": [{"name": "arm"}]}])") ==
          "scene.json: nodes[1].children[0].name: a second node named \"arm\" (the first is "
          "nodes[0])");
}

TEST_CASE("unknown materials, meshes and shading modes are reported with their JSON path") {
    CHECK(error_in(
              R"("materials": {"paint": {}}, "meshes": {"m": {"cube": {}, "material": "pain"}})") ==
          "scene.json: meshes.m.material: no material named \"pain\"");
    CHECK(error_in(R"("meshes": {"beam": {"cube": {}}}, "nodes": [{"meshes": ["beam", "bem"]}])") ==
          "scene.json: nodes[0].meshes[1]: no mesh named \"bem\"");
    CHECK(contains(error_in(R"("image": {"shading": "phogn"})"),
                   "scene.json: image.shading: unknown shading mode \"phogn\""));
}

TEST_CASE("a value of the wrong type names the path and the type expected") {
    CHECK(error_in(R"("meshes": {"b": {"sphere": {"radius": "big"}}})") ==
          "scene.json: meshes.b.sphere.radius: expected a number, got a string (\"big\")");
    CHECK(error_in(R"("nodes": [{"translate": [1, 2]}])") ==
          "scene.json: nodes[0].translate: expected an array of 3 numbers, got an array of 2");
    CHECK(error_in(R"("nodes": [{"children": [3]}])") ==
          "scene.json: nodes[0].children[0]: expected a node name (a string) or a node (an "
          "object), got a number (3)");
    CHECK(error_in(R"("nodes": {"a": {}})") ==
          "scene.json: nodes: expected an array of nodes, got an object");
    CHECK(error_in(R"("image": {"width": 12.5})") ==
          "scene.json: image.width: expected an integer, got 12.5");
    CHECK(error_in(R"("image": {"width": 20000})") ==
          "scene.json: image.width: must be between 1 and 16384, got 20000");
    CHECK(error_in(R"("meshes": {"b": {"cube": {}, "faceted": 1}})") ==
          "scene.json: meshes.b.faceted: expected true or false, got a number (1)");
    CHECK(error_in(R"("nodes": [{"name": 7}])") ==
          "scene.json: nodes[0].name: expected a string, got a number (7)");
    CHECK(error_in(R"("nodes": [{"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2]}])") ==
          "scene.json: nodes[0].matrix: the bottom row (elements 3, 7, 11 and 15) must be 0, 0, "
          "0, 1: a node's transform is affine");
}

TEST_CASE("numbers beyond a float, and non-finite ones, are refused") {
    CHECK(error_in(R"("camera": {"fov": 1e39})") ==
          "scene.json: camera.fov: 1e+39 is out of range (not finite as a 32-bit float)");
    CHECK(error_in(R"("nodes": [{"scale": [1, -1e300, 1]}])") ==
          "scene.json: nodes[0].scale[1]: -1e+300 is out of range (not finite as a 32-bit float)");
    // JSON has no spelling for NaN or infinity; an overflowing literal is a parse error.
    CHECK(error_in(R"("camera": {"fov": 1e999})") ==
          "scene.json: not valid JSON at line 1, column 33: number overflow parsing '1e999'");
    CHECK(contains(error_in(R"("camera": {"fov": NaN})"), "scene.json: not valid JSON: "));
}

TEST_CASE("bad primitive parameters and cameras are reported with their JSON path") {
    CHECK(error_in(R"("meshes": {"ball": {"sphere": {"segments": 2}}})") ==
          "scene.json: meshes.ball.sphere: make_uv_sphere: segments must be at least 3, got 2");
    CHECK(error_in(R"("meshes": {"pipe": {"cylinder": {"radius": -1}}})") ==
          "scene.json: meshes.pipe.cylinder.radius: must be > 0, got -1");
    CHECK(
        contains(error_in(R"("meshes": {"r": {"torus": {"major_radius": 1, "minor_radius": 2}}})"),
                 "scene.json: meshes.r.torus: make_torus: minor_radius must be less than"));
    CHECK(contains(error_in(R"("meshes": {"g": {"plane": {"subdivisions": 100000}}})"),
                   "scene.json: meshes.g.plane: make_plane: "));
    CHECK(error_in(R"("meshes": {"g": {"plane": {}, "cube": {}}})") ==
          "scene.json: meshes.g: a mesh has one shape, this one has both \"cube\" and \"plane\"");
    CHECK(error_in(R"("camera": {"eye": [0, 0, 0], "target": [0, 0, 0]})") ==
          "scene.json: camera: eye and target are the same point");
    CHECK(error_in(R"("lights": {"directional": [{"direction": [0, 0, 0]}]})") ==
          "scene.json: lights.directional[0].direction: the direction must not be [0, 0, 0]");
    CHECK(error_in(R"("nodes": [{"rotate": {"axis": [0, 0, 0], "degrees": 5}}])") ==
          "scene.json: nodes[0].rotate.axis: the axis must not be [0, 0, 0]");
    CHECK(error_in(
              R"("nodes": [{"rotate": {"axis": [0, 1, 0], "degrees": 5}, "euler": [0, 0, 0]}])") ==
          "scene.json: nodes[0]: \"rotate\" and \"euler\" are exclusive: give one rotation");
    CHECK(contains(
        error_in(R"("nodes": [{"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], "scale": 2}])"),
        "scene.json: nodes[0]: \"matrix\" cannot be combined with"));
}

TEST_CASE("unknown keys are errors, notes starting with _ or comment are not") {
    CHECK(error_in(R"("meshes": {"ball": {"sphere": {"radius": 1, "segmets": 8}}})") ==
          "scene.json: meshes.ball.sphere: unknown key \"segmets\" (expected radius, segments, "
          "rings; keys starting with \"_\" or \"comment\" are notes)");
    CHECK(contains(error_in(R"("camrea": {})"), "scene.json: unknown key \"camrea\""));
    CHECK(contains(error_in(R"("nodes": [{"children": [{"mesh ": "x"}]}])"),
                   "scene.json: nodes[0].children[0]: unknown key \"mesh \""));
    CHECK(error_in(R"("_note": "hello", "comment": [1, 2], "meshes": {"_x": 5, "b": {"cube": {},
        "comments": {"any": "thing"}}}, "nodes": [{"_why": 1, "mesh": "b"}])") == "");
    // A key given twice is a typo too (nlohmann-json would keep the last silently).
    CHECK(error_in(R"("nodes": [{"name": "a", "translate": [0, 0, 0], "translate": [1, 1, 1]}])") ==
          "scene.json: nodes[0].translate: the key \"translate\" appears twice in this object");
}

TEST_CASE("a node cycle names the JSON path that closes it and the nodes around it") {
    CHECK(
        error_in(R"("nodes": [{"name": "root", "children": ["a"]}, {"name": "a", "children": ["b"]},
                                {"name": "b", "children": [{"name": "c", "children": ["a"]}]}])") ==
        "scene.json: nodes[2].children[0].children[0]: node cycle: \"a\" -> \"b\" -> \"c\" -> "
        "\"a\" (a node cannot be its own ancestor)");
    // No root at all: every node is someone's child.
    CHECK(contains(error_in(R"("nodes": [{"name": "x", "children": ["x"]}])"),
                   "scene.json: nodes[0].children[0]: node cycle: \"x\" -> \"x\""));
}

TEST_CASE("a JSON scene that includes itself, or a cycle of them, is refused") {
    const TempDir dir;
    const fs::path self =
        dir.write("self.json", scene_text(R"("meshes": {"me": {"file": "self.json"}})"));
    const std::string message = error_of([&] { load_json_scene(self); });
    CHECK(message.starts_with(self.string() + ": meshes.me.file: JSON scene files include each "
                                              "other in a cycle: "));
    const fs::path a =
        dir.write("a.json", scene_text(R"("meshes": {"b": {"file": "sub/b.json"}})"));
    dir.write("sub/b.json", scene_text(R"("meshes": {"a": {"file": "../a.json"}})"));
    const std::string cycle = error_of([&] { load_json_scene(a); });
    CHECK(cycle.starts_with(a.string() +
                            ": meshes.b.file: " + (dir.path() / "sub/b.json").string() +
                            ": meshes.a.file: JSON scene files include each other in a cycle: "));
}

TEST_CASE("a missing mesh file is reported with the JSON path and the file") {
    const TempDir dir;
    const fs::path file =
        dir.write("scene.json", scene_text(R"("meshes": {"bunny": {"file": "models/bunny.obj"}})"));
    CHECK(error_of([&] { load_json_scene(file); }) ==
          file.string() + ": meshes.bunny.file: " + (dir.path() / "models/bunny.obj").string() +
              ": cannot open (no such file)");
    // Errors inside a nested JSON scene keep that file's own path.
    dir.write("inner.json", scene_text(R"("nodes": [{"mesh": "nothing"}])"));
    const fs::path outer =
        dir.write("outer.json", scene_text(R"("meshes": {"in": {"file": "inner.json"}})"));
    CHECK(error_of([&] { load_json_scene(outer); }) ==
          outer.string() + ": meshes.in.file: " + (dir.path() / "inner.json").string() +
              ": nodes[0].mesh: no mesh named \"nothing\"");
    CHECK(
        contains(error_in(R"("meshes": {"x": {"file": "x.stl"}})"), "scene.json: meshes.x.file: "));
}

TEST_CASE("missing, empty, truncated and garbage files fail cleanly, naming the file") {
    const TempDir dir;
    const auto error_for = [&](const std::string& text) {
        const fs::path file = dir.write("f.json", text);
        return error_of([&] { load_json_scene(file); });
    };
    const std::string f = (dir.path() / "f.json").string();
    CHECK(error_of([&] { load_json_scene(dir.path() / "none.json"); }) ==
          (dir.path() / "none.json").string() + ": cannot open (no such file)");
    CHECK(error_of([&] { load_json_scene(dir.path()); }) ==
          dir.path().string() + ": cannot open (it is a directory)");
    CHECK(contains(error_for(""), f + ": the file is empty"));
    CHECK(contains(error_for(" \n\t "), f + ": the file is empty"));
    CHECK(error_for("{\"baryon\": 1,\n  \"nodes\": [tru]}") ==
          f + ": not valid JSON: syntax error at line 2, column 16: invalid literal; last read: "
              "'\"nodes\": [tru]' (while parsing value)");
    const std::string cut = R"({"baryon": 1, "nodes": [{"name": "a"})";
    const std::string truncated = error_for(cut);
    CHECK(contains(truncated, f + ": not valid JSON: syntax error at line 1, column " +
                                  std::to_string(cut.size() + 1) + ": "));
    CHECK(contains(truncated, "unexpected end of input"));
    CHECK(contains(error_for("\x7f"
                             "ELF\x01\x02 garbage"),
                   f + ": not valid JSON: syntax error at line 1"));
    CHECK(error_for("[1, 2]") == f + ": expected a JSON object at the top level, got an array");
    CHECK(contains(error_for("{\"nodes\": []}"), f + ": not a Baryon scene"));
    CHECK(error_for("{\"baryon\": 2}") ==
          f + ": baryon: unsupported format version 2 (this Baryon reads version 1)");
    CHECK(error_for("{\"baryon\": \"1\"}") ==
          f + ": baryon: expected the format version 1, got a string (\"1\")");
}

namespace {

// `count` top-level nodes n0 -> n1 -> ... each the only child of the one before; the last one,
// `last`, holds a cube when it is empty.
std::string chain_of(int count, const std::string& last = "") {
    std::string nodes;
    nodes.reserve(std::size_t(count) * 32);
    for (int i = 0; i < count; ++i) {
        nodes += i ? ",{\"name\":\"n" : "{\"name\":\"n";
        nodes += std::to_string(i);
        if (i + 1 < count) {
            nodes += "\",\"children\":[\"n" + std::to_string(i + 1) + "\"]}";
        } else {
            nodes += "\"," + (last.empty() ? std::string("\"mesh\":\"box\"") : last) + "}";
        }
    }
    return R"("meshes": {"box": {"cube": {}}}, "nodes": [)" + nodes + "]";
}

}  // namespace

TEST_CASE("a chain of 100 000 nodes linked by name loads and flattens") {
    constexpr int kDepth = 100000;
    const Scene s = load_text(chain_of(kDepth));
    CHECK(s.roots == std::vector<NodeId>{0});
    const Flattened flat = flatten(s);
    REQUIRE(flat.instances.size() == 1);
    CHECK(flat.instances[0].path.size() == kDepth);
    CHECK(flat.soup.triangle_count() == 12);
    // A cycle at the far end of a long chain is found, and its message stays short.
    const std::string message = error_in(chain_of(5000, R"("children":["n0"])"));
    CHECK(message.starts_with("scene.json: nodes[4999].children[0]: node cycle: \"n0\" -> "));
    CHECK(contains(message, " -> <4989 more> -> "));
    CHECK(message.size() < 300);
}

TEST_CASE("inline children nested 100 000 levels deep load and flatten (no nesting limit)") {
    constexpr int kDepth = 100000;
    std::string text = R"("meshes": {"box": {"cube": {}}}, "nodes": [)";
    text.reserve(kDepth * 40);
    for (int i = 0; i < kDepth; ++i) text += R"({"children":[)";
    text += R"({"name": "leaf", "mesh": "box"})";
    for (int i = 0; i < kDepth; ++i) text += "]}";
    text += "]";
    const Scene s = load_text(text);
    CHECK(s.nodes.size() == kDepth + 1);
    const Flattened flat = flatten(s);
    REQUIRE(flat.instances.size() == 1);
    CHECK(flat.instances[0].path.size() == kDepth + 1);
    // An error at the bottom names a shortened path: its first and last steps.
    const std::string bad = text.substr(0, text.find(R"({"name": "leaf")")) +
                            R"({"mesh": "bolt"})" + text.substr(text.find(R"("box"})") + 6);
    CHECK(error_in(bad) ==
          "scene.json: nodes[0].children[0].children[0].children[0].<99993 more levels>.children[0]"
          ".children[0].children[0].children[0].mesh: no mesh named \"bolt\"");
    // A key given twice at the bottom: found by the first pass, with a shortened path too.
    const std::string twice = text.substr(0, text.find(R"({"name": "leaf")")) +
                              R"({"mesh": "box", "mesh": "box"})" +
                              text.substr(text.find(R"("box"})") + 6);
    const std::string message = error_in(twice);
    INFO(message);
    CHECK(message.starts_with("scene.json: nodes[0].children[0].<199995 more steps>[0]"));
    CHECK(message.ends_with(".children[0].mesh: the key \"mesh\" appears twice in this object"));
    // Cut off half way: a clean parse error, not a crash.
    CHECK(contains(error_in(text.substr(0, text.size() / 2)), "not valid JSON"));
}

TEST_CASE("every json block of docs/scene-format.md is a complete scene that loads") {
    std::ifstream in(kSource / "docs/scene-format.md");
    REQUIRE(in);
    std::stringstream doc;
    doc << in.rdbuf();
    // The blocks are written beside a copy of examples/scenes, so that they may refer to
    // models/tetrahedron.obj and to the example scenes as their own files would.
    const TempDir dir;
    fs::copy(kSource / "examples/scenes", dir.path(), fs::copy_options::recursive);
    std::istringstream lines(doc.str());
    std::string line, block;
    bool inside = false;
    int count = 0, line_number = 0, start = 0;
    while (std::getline(lines, line)) {
        ++line_number;
        if (!inside && line == "```json") {
            inside = true;
            block.clear();
            start = line_number;
        } else if (inside && line == "```") {
            inside = false;
            INFO("the block at line " << start << " of docs/scene-format.md");
            const fs::path file = dir.write("doc_block_" + std::to_string(start) + ".json", block);
            CHECK(error_of([&] { flatten(load_json_scene(file)); }) == "");
            ++count;
        } else if (inside) {
            block += line + "\n";
        }
    }
    CHECK(!inside);
    CHECK(count >= 10);
}

TEST_CASE("files that include one another by many ways are refused after bounded work") {
    // level0 includes level1 twice (under two spellings), level1 includes level2 twice, and so
    // on: 2^24 reads of the last file if nothing bounded them.
    const TempDir dir;
    constexpr int kLevels = 24;
    for (int k = 0; k < kLevels; ++k) {
        const std::string next = "level" + std::to_string(k + 1) + ".json";
        dir.write("level" + std::to_string(k) + ".json",
                  scene_text(R"("meshes": {"a": {"file": ")" + next + R"("}, "b": {"file": "./)" +
                             next + R"("}}, "nodes": [{"meshes": ["a", "b"]}])"));
    }
    dir.write("level" + std::to_string(kLevels) + ".json",
              scene_text(R"("meshes": {"box": {"cube": {}}}, "nodes": [{"meshes": ["box"]}])"));
    const std::string message = error_of([&] { load_json_scene(dir.path() / "level0.json"); });
    CHECK(contains(message, "inclusions of JSON scene files in one load"));
    // Two ways to the same file are fine in themselves.
    CHECK_NOTHROW(load_json_scene(dir.path() / ("level" + std::to_string(kLevels - 2) + ".json")));
}

// ---- colours: [r, g, b] is linear, "#rrggbb" is sRGB -------------------------------------------

TEST_CASE("a \"#rrggbb\" colour is read as sRGB and converted to linear wherever a colour is") {
    using baryon::raster::linear_from_srgb_byte;
    const Scene s = load_text(R"(
        "image": {"background": "#102030"},
        "lights": {"ambient": "#808080", "directional": [{"direction": [0, 1, 0], "color": "#fff"}]},
        "materials": {"paint": {"color": "#FF8000"}, "plain": {"color": [0.5, 0.5, 0.5]}},
        "meshes": {"tri": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]],
                           "colors": ["#ff0000", [0, 0.5, 0], "#00f"], "material": "paint"}},
        "nodes": [{"mesh": "tri"}])");
    const float grey = linear_from_srgb_byte(0x80);
    CHECK(grey == doctest::Approx(0.2158605).epsilon(1e-6));
    CHECK(*s.defaults.background == glm::vec3(linear_from_srgb_byte(0x10),
                                              linear_from_srgb_byte(0x20),
                                              linear_from_srgb_byte(0x30)));
    REQUIRE(s.lighting);
    CHECK(s.lighting->ambient == glm::vec3(grey));
    CHECK(s.lighting->lights.at(0).color == glm::vec3(1.0f));
    std::map<std::string, glm::vec3> base;
    for (const auto& m : s.materials) base[m.name] = m.base_color;
    CHECK(base.at("paint") == glm::vec3(1.0f, grey, 0.0f));
    // Arrays stay linear, as they always were: 0.5 is 0.5, not the sRGB 0.5.
    CHECK(base.at("plain") == glm::vec3(0.5f));
    REQUIRE(s.meshes.size() == 1);
    CHECK(s.meshes[0].colors == std::vector<glm::vec3>{{1, 0, 0}, {0, 0.5f, 0}, {0, 0, 1}});
}

TEST_CASE("a malformed colour names the file, the JSON path and the forms a colour takes") {
    const std::string forms = "\"#rrggbb\" or \"#rgb\" (sRGB, hex digits)";
    CHECK(error_in(R"("materials": {"m": {"color": "#12345"}})") ==
          "scene.json: materials.m.color: expected a colour " + forms +
              ", got a string (\"#12345\")");
    CHECK(error_in(R"("image": {"background": "white"})") ==
          "scene.json: image.background: expected a colour " + forms +
              ", got a string (\"white\")");
    CHECK(error_in(R"("lights": {"ambient": "#80808g"})") ==
          "scene.json: lights.ambient: expected a colour " + forms +
              ", got a string (\"#80808g\")");
    CHECK(error_in(
              R"("lights": {"directional": [{"direction": [0, 1, 0], "color": "#ff00ff80"}]})") ==
          "scene.json: lights.directional[0].color: expected a colour " + forms +
              ", got a string (\"#ff00ff80\")");
    CHECK(error_in(R"("meshes": {"t": {"vertices": [[0, 0, 0]], "triangles": [],
                                       "colors": ["ff0000"]}})") ==
          "scene.json: meshes.t.colors[0]: expected a colour " + forms +
              ", got a string (\"ff0000\")");
    CHECK(error_in(R"("materials": {"m": {"color": 0.5}})") ==
          "scene.json: materials.m.color: expected a colour: [r, g, b] (linear) or " + forms +
              ", got a number (0.5)");
    CHECK(error_in(R"("lights": {"ambient": true})") ==
          "scene.json: lights.ambient: expected a number, [r, g, b] (linear) or " + forms +
              ", got a boolean (true)");
    // The array form keeps its own messages.
    CHECK(error_in(R"("materials": {"m": {"color": [1, -1, 0]}})") ==
          "scene.json: materials.m.color[1]: a colour component must be >= 0, got -1");
    CHECK(error_in(R"("materials": {"m": {"color": [1, 0]}})") ==
          "scene.json: materials.m.color: expected an array of 3 numbers, got an array of 2");
}

// ---------------------------------------------------------------------------------------------
// Animations: keyframed node properties with glTF's semantics.

namespace {

// One node "n" (a mesh, `node` more keys) and one animation of `channels` (JSON text).
Scene animated_text(const std::string& channels, const std::string& node = "") {
    return load_text(R"("meshes": {"b": {"cube": {}}}, "nodes": [{"name": "n", "mesh": "b")" +
                     node + R"(}], "animations": [{"name": "a", "channels": [)" + channels + "]}]");
}

glm::quat rotation_at(Scene& scene, double t) {
    baryon::scene::animate(scene, {}, t);
    return scene.nodes[0].local.rotation;
}

bool same_rotation(const glm::quat& a, const glm::quat& b) {
    return std::abs(std::abs(glm::dot(a, b)) - 1.0f) < 1e-6f;
}

}  // namespace

TEST_CASE("JSON animation keys: translate, uniform scale, rotate by axis and degrees, slerped") {
    Scene s = animated_text(
        R"({"node": "n", "property": "translate", "keys": [[1, 0, 0, 0], [3, 4, 2, 0]]},)"
        R"({"node": "n", "property": "scale", "keys": [[0, 1], [1, 3]]},)"
        R"({"node": "n", "property": "rotate", "keys": [[0, 0, 0, 1, 0], [1, 0, 0, 1, 90]]})");
    REQUIRE(s.animations.size() == 1);
    CHECK(s.animations[0].name == "a");
    baryon::scene::animate(s, {}, 0.5);
    const auto& l = s.nodes[0].local;
    CHECK(l.translation == glm::vec3(0));  // before the first key (t = 1)
    CHECK(l.scale == glm::vec3(2));
    CHECK(same_rotation(l.rotation, about(45, {0, 0, 1})));
    baryon::scene::animate(s, {}, 2.0);
    CHECK(s.nodes[0].local.translation == glm::vec3(2, 1, 0));
    CHECK(s.nodes[0].local.scale == glm::vec3(3));
}

TEST_CASE("JSON rotation keys turn the short way: 170 to 190 degrees passes 180, linear or cubic") {
    for (const char* mode : {"linear", "cubic"}) {
        CAPTURE(mode);
        Scene s = animated_text(R"({"node": "n", "property": "rotate", "interpolation": ")" +
                                std::string(mode) +
                                R"(", "keys": [[0, 0, 0, 1, 170], [1, 0, 0, 1, 190]]})");
        CHECK(same_rotation(rotation_at(s, 0.5), about(180, {0, 0, 1})));
        CHECK(same_rotation(rotation_at(s, 1.0), about(190, {0, 0, 1})));
    }
}

TEST_CASE("JSON step and cubic keys: step holds, cubic eases without tangents and takes them") {
    Scene step = animated_text(R"({"node": "n", "property": "translate", "interpolation": "step",)"
                               R"( "keys": [[0, 1, 0, 0], [1, 2, 0, 0]]})");
    baryon::scene::animate(step, {}, 0.999);
    CHECK(step.nodes[0].local.translation.x == 1.0f);
    baryon::scene::animate(step, {}, 1.0);
    CHECK(step.nodes[0].local.translation.x == 2.0f);
    // No tangents: 0, so at u = 1/4 the Hermite weights give 0 + (5/32)(8) = 1.25.
    Scene ease = animated_text(R"({"node": "n", "property": "translate", "interpolation": "cubic",)"
                               R"( "keys": [[0, 0, 0, 0], [2, 8, 0, 0]]})");
    baryon::scene::animate(ease, {}, 0.5);
    CHECK(ease.nodes[0].local.translation.x == doctest::Approx(1.25f));
    // Tangents after the value, per second: x leaves 1 at 3 per second and reaches 5 at -1:
    // at u = 1/2 of a 2 s interval, 0.5 + 2(1/8)3 + 2.5 + 2(-1/8)(-1) = 4.
    Scene tangents = animated_text(
        R"({"node": "n", "property": "translate", "interpolation": "cubic",)"
        R"( "keys": [[0, 1, 0, 0, 9, 9, 9, 3, 0, 0], [2, 5, 0, 0, -1, 0, 0, 9, 9, 9]]})");
    const auto& v = tangents.animations[0].samplers[0].values;
    REQUIRE(v.size() == 18);  // glTF's layout: in-tangent, value, out-tangent per key
    CHECK(v[3] == 1.0f);
    CHECK(v[6] == 3.0f);
    CHECK(v[9] == -1.0f);
    baryon::scene::animate(tangents, {}, 1.0);
    CHECK(tangents.nodes[0].local.translation.x == doctest::Approx(4.0f));
}

TEST_CASE("JSON animation errors name the animation, channel and key") {
    const auto channel = [](const std::string& c, const std::string& node = "") {
        return error_in(R"("meshes": {"b": {"cube": {}}}, "nodes": [{"name": "n", "mesh": "b")" +
                        node + R"(}], "animations": [{"channels": [)" + c + "]}]");
    };
    const std::string at = "scene.json: animations[0].channels[0]";
    CHECK(channel(R"({"node": "m", "property": "rotate", "keys": [[0, 0, 0, 1, 0]]})") ==
          at + ".node: no node named \"m\"");
    CHECK(channel(R"({"node": "n", "property": "euler", "keys": [[0, 0, 0, 0]]})") ==
          at + ".property: expected \"translate\", \"rotate\" or \"scale\", got \"euler\"");
    CHECK(channel(R"({"node": "n", "property": "scale", "interpolation": "smooth", "keys": []})") ==
          at + ".interpolation: expected \"linear\", \"step\" or \"cubic\", got \"smooth\"");
    CHECK(channel(R"({"node": "n", "property": "scale", "keys": []})") ==
          at + ".keys: an animation channel needs at least one key");
    CHECK(channel(R"({"node": "n", "property": "scale"})") ==
          at + ": a channel needs \"node\", \"property\" and \"keys\"");
    CHECK(
        contains(channel(R"({"node": "n", "property": "rotate", "keys": [[0, 0, 0, 1]]})"),
                 at + ".keys[0]: expected a key [time, axis x, y, z, degrees], got an array of 4"));
    CHECK(contains(channel(R"({"node": "n", "property": "translate", "keys": [5]})"),
                   at + ".keys[0]: expected a key [time, x, y, z], got a number (5)"));
    CHECK(channel(
              R"({"node": "n", "property": "translate", "keys": [[2, 0, 0, 0], [1, 0, 0, 0]]})") ==
          at + ".keys[1][0]: key times must increase: 1 is not after 2");
    CHECK(channel(R"({"node": "n", "property": "translate", "keys": [[-1, 0, 0, 0]]})") ==
          at + ".keys[0][0]: must be >= 0, got -1");
    CHECK(channel(R"({"node": "n", "property": "translate", "keys": [[0, 0, "x", 0]]})") ==
          at + ".keys[0][2]: expected a number, got a string (\"x\")");
    CHECK(channel(R"({"node": "n", "property": "rotate", "keys": [[0, 0, 0, 0, 9]]})") ==
          at + ".keys[0][1]: the axis must not be [0, 0, 0]");
    CHECK(contains(channel(R"({"node": "n", "property": "scale", "keys": [[0, 1]], "loop": 1})"),
                   at + ": unknown key \"loop\""));
    CHECK(contains(channel(R"({"node": "n", "property": "scale", "keys": [[0, 1]]})",
                           R"(, "matrix": [1,0,0,0, 0.5,1,0,0, 0,0,1,0, 0,0,0,1])"),
                   at + ".node: node \"n\" has a matrix that is not translate * rotate * scale"));
    CHECK(contains(error_in(R"("animations": [{"name": "a"}])"),
                   "animations[0]: an animation needs \"channels\""));
}

TEST_CASE("robot_arm.json swings for 4 s from the built-in pose back to it, its joints moving") {
    Scene arm = load_json_scene(kSource / "examples/scenes/robot_arm.json");
    const Scene rest = arm;
    REQUIRE(arm.animations.size() == 1);
    CHECK(arm.animations[0].name == "swing");
    CHECK(baryon::scene::animation_duration(arm, {}) == 4.0);
    const auto hand_at = [&](double t) {
        baryon::scene::animate(arm, {}, t);
        return glm::vec3(world_of(arm, "hand")[3]);
    };
    const glm::vec3 start = glm::vec3(world_of(rest, "hand")[3]);
    // At 0 and at 4 s every joint holds the very bits of its pose at rest (and keeps the axis
    // and angle it was written with, for `info`).
    for (const double t : {0.0, 4.0}) {
        CHECK(hand_at(t) == start);
        for (const char* joint : {"base", "lower_arm", "upper_arm"}) {
            const auto& a = arm.nodes[*arm.find(joint)].local;
            const auto& b = rest.nodes[*rest.find(joint)].local;
            CHECK(a.rotation == b.rotation);
            CHECK(a.authored_axis_angle == b.authored_axis_angle);
        }
    }
    // At 2 s the base has turned to 75 degrees and the shoulder to -5: the hand moved far.
    CHECK(glm::length(hand_at(2.0) - start) > 1.0f);
    CHECK(same_rotation(arm.nodes[*arm.find("base")].local.rotation, about(75, {0, 1, 0})));
    CHECK(same_rotation(arm.nodes[*arm.find("lower_arm")].local.rotation, about(-5, {0, 0, 1})));
}

TEST_CASE("a JSON scene that includes an animated file plays its animations on the copied nodes") {
    const TempDir dir;
    fs::copy_file(kSource / "examples/scenes/robot_arm.json", dir.path() / "arm.json");
    const fs::path file =
        dir.write("two.json", scene_text(R"("meshes": {"arm": {"file": "arm.json"}},)"
                                         R"( "nodes": [{"name": "left", "mesh": "arm"}])"));
    Scene s = load_json_scene(file);
    REQUIRE(s.animations.size() == 1);
    baryon::scene::animate(s, {}, 2.0);
    const NodeId base = s.animations[0].channels[0].node;
    CHECK(s.nodes[base].name == "base");
    CHECK(same_rotation(s.nodes[base].local.rotation, about(75, {0, 1, 0})));
}
