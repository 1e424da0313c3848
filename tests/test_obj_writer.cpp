// The flattened scene exported as a world-space OBJ + MTL (scenegraph/io/obj_writer.h and
// `baryon flatten`): numbers that read back to the same floats, and a file that renders as the
// scene itself.
#include <doctest/doctest.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <random>
#include <sstream>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "raster/compare.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/load.h"
#include "scenegraph/io/obj.h"
#include "scenegraph/io/obj_writer.h"
#include "temp_dir.h"

using namespace baryon;
using namespace baryon::scene;
using baryon::test::run_baryon;
using baryon::test::scratch;
using baryon::test::TempDir;
namespace fs = std::filesystem;

namespace {

// Writes `flat` as NAME.obj + NAME.mtl into `dir` and returns the OBJ's path.
fs::path write_files(const Scene& scene, const Flattened& flat, const TempDir& dir,
                     const std::string& name = "world") {
    std::string obj, mtl;
    ObjWriteOptions options;
    options.mtl_file_name = name + ".mtl";
    options.comment = "a test";
    write_obj(
        scene, flat, options, [&](std::string_view t) { obj += t; },
        [&](std::string_view t) { mtl += t; });
    dir.write(name + ".mtl", mtl);
    return dir.write(name + ".obj", obj);
}

// A JSON scene with what the writer must carry: one OBJ mesh with vertex colours and its own
// two materials, instanced three times (turned, stretched, mirrored), two primitives, materials
// that come back after others, and an instance under a shared subtree.
const char* const kScene = R"({
  "baryon": 1,
  "materials": {
    "chalk": {"color": [0.9, 0.9, 0.85], "specular": 0, "shininess": 8},
    "slate": {"color": [0.3, 0.32, 0.36], "specular": 0.3, "shininess": 20.5}
  },
  "meshes": {
    "tetra": {"file": "tetra.obj"},
    "floor": {"plane": {"size": 6, "subdivisions": 3}, "material": "slate"},
    "ball": {"sphere": {"radius": 0.5, "segments": 16, "rings": 8}, "material": "chalk"}
  },
  "nodes": [
    {"name": "floor", "mesh": "floor"},
    {"name": "a", "translate": [-1.2, 0.6, 0], "scale": 0.5, "mesh": "tetra"},
    {"name": "ball", "translate": [0, 0.5, 0.8], "scale": [1.4, 0.7, 1], "mesh": "ball"},
    {"name": "b", "translate": [1.2, 0.6, -0.3], "rotate": {"axis": [0, 1, 0], "degrees": 35},
     "scale": [0.6, 0.4, 0.5], "mesh": "tetra"},
    {"name": "mirror", "translate": [0.2, 0.6, -1.4], "scale": [-0.5, 0.5, 0.5], "mesh": "tetra",
     "children": [{"name": "ball_again", "translate": [0, 1.6, 0], "mesh": "ball"}]}
  ]
})";

const char* const kTetra = R"(mtllib tetra.mtl
v 1 1 1 1 0.2 0.2
v 1 -1 -1 0.2 1 0.2
v -1 1 -1 0.2 0.2 1
v -1 -1 1 1 1 0.2
usemtl teal
f 1 2 3
f 1 4 2
f 1 3 4
usemtl coral
f 2 4 3
)";

const char* const kTetraMtl = R"(newmtl teal
Kd 0.1 0.55 0.6
Ks 0.5 0.5 0.5
Ns 40
newmtl coral
Kd 0.95 0.45 0.35
)";

Scene test_scene(const TempDir& dir) {
    dir.write("tetra.obj", kTetra);
    dir.write("tetra.mtl", kTetraMtl);
    return load_scene(dir.write("scene.json", kScene));
}

// A glTF file (and its .bin) with one mesh under three nodes, one of them mirrored, a second
// mesh with another material between them, and a parent node over two of them. No normals: the
// loader computes flat ones, as the specification asks.
Scene test_gltf(const TempDir& dir) {
    const float positions[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
    const std::uint16_t indices[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    std::string bin(reinterpret_cast<const char*>(positions), sizeof positions);
    bin.append(reinterpret_cast<const char*>(indices), sizeof indices);
    dir.write("tetra.bin", bin);
    return load_scene(dir.write("scene.gltf", R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 3, 4]}],
  "nodes": [
    {"name": "group", "translation": [0, 0.5, 0], "children": [1, 2]},
    {"name": "left", "translation": [-1, 0, 0], "scale": [0.5, 0.8, 0.5], "mesh": 0},
    {"name": "mirrored", "translation": [1, 0, 0], "scale": [-0.6, 0.6, 0.6], "mesh": 0},
    {"name": "other", "translation": [0, 0, -1.2], "rotation": [0, 0.3826834, 0, 0.9238795],
     "mesh": 1},
    {"name": "again", "translation": [0, 1.4, 0.5], "scale": [0.4, 0.4, 0.4], "mesh": 0}
  ],
  "meshes": [
    {"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 1}]}
  ],
  "materials": [
    {"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.3, 0.2, 1], "roughnessFactor": 0.6}},
    {"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.5, 0.9, 1], "roughnessFactor": 0.3}}
  ],
  "buffers": [{"byteLength": 72, "uri": "tetra.bin"}],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 48, "target": 34962},
    {"buffer": 0, "byteOffset": 48, "byteLength": 24, "target": 34963}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
     "min": [-1, -1, -1], "max": [1, 1, 1]},
    {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}
  ]
})"));
}

raster::Camera camera_for_test() {
    raster::Camera c;
    c.eye = {3.5f, 3.2f, 5.0f};
    c.target = {0.0f, 0.4f, 0.0f};
    c.fov_y_degrees = 40.0f;
    c.near = 1.0f;
    c.far = 20.0f;
    return c;
}

raster::Image draw(const raster::TriangleSoup& soup, const raster::Camera& camera,
                   const raster::Lighting& lighting, raster::ShadingMode mode) {
    raster::RenderOptions o;
    o.width = 200;
    o.height = 150;
    o.shading = mode;
    raster::Renderer renderer(2);
    raster::Image image;
    renderer.render(soup, camera, lighting, o, image);
    return image;
}

// What the renderer draws triangle `t` with: an empty list means the default material.
raster::Material material_of(const raster::TriangleSoup& soup, std::size_t t) {
    return soup.materials.empty() ? raster::Material{} : soup.materials[soup.material_ids[t]];
}

// The soup of the scene and the soup of its world.obj read back: the same triangles in the same
// order, corners at the same floats with the same normals, colours and materials.
void check_same_soup(const raster::TriangleSoup& a, const raster::TriangleSoup& b) {
    REQUIRE(a.triangles.size() == b.triangles.size());
    REQUIRE(b.colors.empty() == a.colors.empty());
    for (std::size_t t = 0; t < a.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t i = a.triangles[t][k], j = b.triangles[t][k];
            if (a.positions[i] != b.positions[j]) FAIL_CHECK("triangle " << t << " corner " << k);
            if (!a.colors.empty() && a.colors[i] != b.colors[j]) FAIL_CHECK("colour " << t);
            if (a.normals[i] != b.normals[j]) FAIL_CHECK("normal " << t << " corner " << k);
            const raster::Material ma = material_of(a, t), mb = material_of(b, t);
            if (ma.base_color != mb.base_color || ma.specular != mb.specular ||
                ma.shininess != mb.shininess || ma.unlit != mb.unlit)
                FAIL_CHECK("material of triangle " << t);
        }
}

// The scene drawn directly and through its world.obj, with one camera and the same lights.
void check_same_pictures(const raster::TriangleSoup& scene_soup,
                         const raster::TriangleSoup& obj_soup, const raster::Camera& camera,
                         const raster::Lighting& lighting) {
    for (const raster::ShadingMode mode : raster::kShadingModes) {
        CAPTURE(raster::to_string(mode));
        CHECK(draw(scene_soup, camera, lighting, mode).pixels ==
              draw(obj_soup, camera, lighting, mode).pixels);
    }
}

}  // namespace

TEST_CASE("obj writer: numbers are the shortest text that reads back to the same float, never -0") {
    CHECK(float_text(0.1f) == "0.1");
    CHECK(float_text(-0.0f) == "0");
    CHECK(float_text(2.0f) == "2");
    CHECK(float_text(-1.5e-7f) == "-1.5e-07");
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> mantissa(-1.0f, 1.0f);
    std::uniform_int_distribution<int> exponent(-40, 40);
    for (int i = 0; i < 20000; ++i) {
        const float x = std::ldexp(mantissa(rng), exponent(rng));
        const std::string text = float_text(x);
        float back = 0.0f;
        std::from_chars(text.data(), text.data() + text.size(), back);
        if (back != x) FAIL_CHECK(text);
    }
}

TEST_CASE("obj writer: positions read back through Baryon's OBJ reader to the same floats") {
    // tinyobjloader parses numbers with its own code, not strtod: every float must survive it.
    Scene s;
    Mesh mesh;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> mantissa(-1.0f, 1.0f);
    std::uniform_int_distribution<int> exponent(-20, 20);
    for (int i = 0; i < 3000; ++i) {
        for (int k = 0; k < 3; ++k)
            mesh.positions.push_back(glm::vec3(std::ldexp(mantissa(rng), exponent(rng)),
                                               std::ldexp(mantissa(rng), exponent(rng)),
                                               std::ldexp(mantissa(rng), exponent(rng))));
        mesh.triangles.push_back(glm::uvec3(3 * i, 3 * i + 1, 3 * i + 2));
    }
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));
    s.add_instance(s.add_node("cloud"), s.add_mesh(mesh));
    TempDir dir;
    const Flattened flat = flatten(s);
    const Flattened back = flatten(load_obj(write_files(s, flat, dir)));
    check_same_soup(flat.soup, back.soup);
}

TEST_CASE(
    "obj writer: one o group per node path, a usemtl for each, a repeated material under a "
    "new name") {
    const Scene s = make_default_scene();
    const Flattened flat = flatten(s);
    TempDir dir;
    const fs::path obj = write_files(s, flat, dir);
    std::ifstream in(obj);
    std::vector<std::string> groups, usemtl;
    std::string line;
    std::size_t vertices = 0, normals = 0, faces = 0;
    bool negative_zero = false;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string key, word;
        words >> key;
        if (key == "o") groups.push_back(line.substr(2));
        if (key == "usemtl") usemtl.push_back(line.substr(7));
        vertices += key == "v";
        normals += key == "vn";
        faces += key == "f";
        while (words >> word) negative_zero |= word == "-0";
    }
    CHECK_FALSE(negative_zero);
    REQUIRE(groups.size() == flat.instances.size());
    for (std::size_t i = 0; i < groups.size(); ++i)
        CHECK(groups[i] == path_string(s, flat.instances[i].path));
    CHECK(usemtl.size() == groups.size());
    CHECK(usemtl[0] == "ground");
    CHECK(usemtl[1] == "steel");    // base
    CHECK(usemtl[2] == "paint");    // lower arm
    CHECK(usemtl[3] == "steel.2");  // shoulder: steel again, after paint
    CHECK(vertices == flat.soup.positions.size());
    CHECK(normals == vertices);
    CHECK(faces == flat.soup.triangles.size());
    const std::string mtl = baryon::test::read_text(dir.path() / "world.mtl");
    CHECK(mtl.find("newmtl steel.2\nKd 0.35 0.38 0.45\nKs 0.6 0.6 0.6\nNs 48\nillum 2\n") !=
          std::string::npos);
    CHECK(baryon::test::read_text(obj).rfind("# a test\nmtllib world.mtl\no ground\n", 0) == 0);
}

TEST_CASE(
    "obj writer: an unlit material is written as illum 0, a soup without materials as the "
    "default one") {
    Scene s;
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.triangles = {{0, 1, 2}};
    s.add_instance(s.add_node("tri"), s.add_mesh(mesh));
    TempDir dir;
    write_files(s, flatten(s), dir);
    CHECK(baryon::test::read_text(dir.path() / "world.mtl")
              .find("newmtl default\nKd 0.8 0.8 0.8\nKs 0.25 0.25 0.25\nNs 32\nillum 2\n") !=
          std::string::npos);
    raster::Material helper;
    helper.name = "helper geometry";  // a blank cannot be in an MTL name
    helper.unlit = true;
    s.meshes[0].material = s.add_material(helper);
    write_files(s, flatten(s), dir);
    CHECK(baryon::test::read_text(dir.path() / "world.mtl").find("newmtl helper_geometry\n") !=
          std::string::npos);
    CHECK(baryon::test::read_text(dir.path() / "world.mtl").find("illum 0\n") != std::string::npos);
    ObjWriteOptions bad;
    bad.mtl_file_name = "my world.mtl";
    CHECK_THROWS_AS(write_obj(
                        s, flatten(s), bad, [](std::string_view) {}, [](std::string_view) {}),
                    baryon::Error);
}

TEST_CASE("obj writer: the built-in scene and its world.obj give the same picture") {
    const Scene s = make_default_scene();
    const Flattened flat = flatten(s);
    TempDir dir;
    const Scene back = load_obj(write_files(s, flat, dir));
    const Flattened back_flat = flatten(back);
    check_same_soup(flat.soup, back_flat.soup);
    check_same_pictures(flat.soup, back_flat.soup, *s.camera, *s.lighting);
}

TEST_CASE(
    "obj writer: a JSON scene with instancing, a mirrored node and vertex colours gives the "
    "same picture through its world.obj") {
    TempDir dir;
    const Scene s = test_scene(dir);
    const Flattened flat = flatten(s);
    REQUIRE(!flat.soup.colors.empty());
    const Flattened back = flatten(load_obj(write_files(s, flat, dir)));
    check_same_soup(flat.soup, back.soup);
    check_same_pictures(flat.soup, back.soup, camera_for_test(),
                        raster::Lighting::default_lighting());
    // The same for the normals a wrong transform makes: the file carries them as they are.
    const Flattened wrong = flatten(s, FlattenOptions{0, NormalTransform::direction});
    const Flattened wrong_back = flatten(load_obj(write_files(s, wrong, dir, "wrong")));
    check_same_soup(wrong.soup, wrong_back.soup);
    check_same_pictures(wrong.soup, wrong_back.soup, camera_for_test(),
                        raster::Lighting::default_lighting());
}

TEST_CASE(
    "obj writer: a glTF scene with a mesh under three nodes, one mirrored, gives the same "
    "picture through its world.obj") {
    TempDir dir;
    const Scene s = test_gltf(dir);
    const Flattened flat = flatten(s);
    REQUIRE(flat.instances.size() == 4);
    const fs::path obj = write_files(s, flat, dir, "world");
    const Flattened back = flatten(load_obj(obj));
    check_same_soup(flat.soup, back.soup);
    check_same_pictures(flat.soup, back.soup, camera_for_test(),
                        raster::Lighting::default_lighting());
    // The last instance's material came back after the other one: a second name for it.
    const std::string text = baryon::test::read_text(obj);
    CHECK(text.find("o group/mirrored\n") != std::string::npos);
    CHECK(text.find("o again\n") != std::string::npos);
    CHECK(text.find(".2\nf ") != std::string::npos);
}

TEST_CASE("baryon flatten writes world.obj and world.mtl that render as the scene itself") {
    const fs::path obj = scratch("world.obj");
    const fs::path mtl = scratch("world.mtl");
    const auto r = run_baryon("flatten -o " + obj.string() + " --json");
    REQUIRE(r.code == 0);
    CHECK(r.out.find("\"instances\": 12") != std::string::npos);
    CHECK(r.out.find("\"triangles\": 13816") != std::string::npos);
    CHECK(r.out.find("\"normal_transform\": \"inverse-transpose\"") != std::string::npos);
    CHECK(r.out.find("\"mtl\": \"" + mtl.string() + "\"") != std::string::npos);
    REQUIRE(fs::exists(mtl));
    const std::string view =
        " --size 96x72 --eye 5.6,4.6,8.4 --target 0.9,1.1,0.3 --fov 40 --near 0.5 --far 40 "
        "--light 0.4,0.8,0.45 --ambient 0.12 --shading unlit -o ";
    const fs::path a = scratch("direct.png"), b = scratch("via_obj.png");
    REQUIRE(run_baryon("render" + view + a.string()).code == 0);
    REQUIRE(run_baryon("render " + obj.string() + view + b.string()).code == 0);
    CHECK(raster::read_png(a).pixels == raster::read_png(b).pixels);

    // The scene flags work through prepare(): a pose moves positions, a normal transform only
    // the normals.
    const auto lines = [](const fs::path& p, const std::string& key) {
        std::string out, line;
        std::ifstream in(p);
        while (std::getline(in, line))
            if (line.rfind(key + " ", 0) == 0) out += line + "\n";
        return out;
    };
    const fs::path wrong = scratch("wrong.obj");
    const auto text = run_baryon("flatten --normal-transform direction -o " + wrong.string());
    REQUIRE(text.code == 0);
    CHECK(text.out.find("normals by direction") != std::string::npos);
    CHECK(lines(wrong, "v") == lines(obj, "v"));
    CHECK(lines(wrong, "vn") != lines(obj, "vn"));
    CHECK(lines(wrong, "f") == lines(obj, "f"));
    const fs::path posed = scratch("posed.obj");
    REQUIRE(run_baryon("flatten --arm 0,0,0 -o " + posed.string()).code == 0);
    CHECK(lines(posed, "v") != lines(obj, "v"));
}

TEST_CASE("baryon flatten: bad usage exits 2, bad input 1, and nothing is left half written") {
    TempDir dir;
    const fs::path scene = dir.write("scene.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string before = baryon::test::read_text(scene);
    CHECK(run_baryon("flatten").code == 2);  // no -o
    CHECK(run_baryon("flatten -o " + (dir.path() / "w.obj").string() + " --frobnicate").code == 2);
    CHECK(run_baryon("flatten -o " + (dir.path() / "w.obj").string() + " --normal-transform x")
              .code == 2);
    CHECK(run_baryon("flatten -o " + (dir.path() / "w.mtl").string()).code == 2);
    CHECK(run_baryon("flatten -o '" + (dir.path() / "my world.obj").string() + "'").code == 2);
    // Never over the scene, by any path.
    auto r = run_baryon("flatten " + scene.string() + " -o " + scene.string());
    CHECK(r.code == 1);
    CHECK(r.err.find("refusing to write over the input") != std::string::npos);
    r = run_baryon("flatten " + scene.string() + " -o " +
                   (dir.path() / "." / "scene.obj").string());
    CHECK(r.code == 1);
    CHECK(baryon::test::read_text(scene) == before);
    // A missing folder, and a scene that cannot be read: exit 1, no file appears, an earlier
    // world.obj stays as it was, and no temporary file is left behind.
    CHECK(run_baryon("flatten -o " + (dir.path() / "no" / "w.obj").string()).code == 1);
    const fs::path world = dir.write("world.obj", "old");
    r = run_baryon("flatten " + (dir.path() / "missing.json").string() + " -o " + world.string());
    CHECK(r.code == 1);
    CHECK(baryon::test::read_text(world) == "old");
    CHECK_FALSE(fs::exists(dir.path() / "world.mtl"));
    for (const auto& entry : fs::directory_iterator(dir.path()))
        CHECK(entry.path().extension() != ".tmp");
    CHECK(run_baryon("flatten --help").code == 0);
    CHECK(run_baryon("flatten --help").out.find("-o, --output FILE") != std::string::npos);
}
