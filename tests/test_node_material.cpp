// Materials chosen by the scene graph and materials that are never lit: a node's "material"
// recolours its subtree (nearest node wins) while the mesh stays stored once, in flatten() and
// in the ray caster alike; an unlit material looks the same under any light, in every lit mode,
// in both renderers; `illum 0` in a .mtl reads as unlit.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/json_scene.h"
#include "scenegraph/io/load.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace baryon;
using namespace baryon::scene;
using baryon::test::TempDir;

namespace {

const fs::path kSource = BARYON_SOURCE_DIR;

std::string material_name(const Flattened& flat, std::size_t instance) {
    const std::uint32_t t = flat.instances[instance].first_triangle;
    return flat.soup.materials[flat.soup.material_ids[t]].name;
}

// The left half: a quad with vertex colours in an unlit material and a sphere made unlit by
// its node; the right half: a lit sphere. Seen from +z.
const char* const kHelperScene = R"({
  "baryon": 1,
  "camera": {"eye": [0, 0, 6], "target": [0, 0, 0], "fov": 50},
  "materials": {
    "clay": {"color": [0.8, 0.7, 0.6], "specular": 0.5},
    "glow": {"color": [0.9, 0.9, 0.5], "specular": 0.9, "unlit": true}
  },
  "meshes": {
    "quad": {"vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]],
             "triangles": [[0, 1, 2], [0, 2, 3]],
             "colors": [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], "material": "glow"},
    "ball": {"sphere": {"radius": 0.8, "segments": 16, "rings": 8}, "material": "clay"}
  },
  "nodes": [
    {"name": "quad", "mesh": "quad", "translate": [-1.2, 0.6, 0], "scale": 0.6,
     "rotate": {"axis": [0, 1, 0], "degrees": 30}},
    {"name": "helper", "material": "glow", "mesh": "ball", "translate": [-1.2, -1, 0]},
    {"name": "ball", "mesh": "ball", "translate": [1.2, 0, 0]}
  ]
})";

struct Frame {
    raster::Image image;
    std::vector<std::uint32_t> triangle;  // per pixel, the visible soup triangle
};

// With `rays`, the ray-cast renderer (shading `flat`'s soup); else the rasterizer on `soup`.
Frame render(const Flattened& flat, const raster::TriangleSoup& soup, const RaycastScene* rays,
             const raster::Camera& camera, const raster::Lighting& lighting,
             raster::ShadingMode mode) {
    raster::RenderOptions o;
    o.width = 96;
    o.height = 64;
    o.shading = mode;
    o.threads = 2;
    Frame f;
    if (rays) {
        raster::VisibilityBuffer vis;
        render_raycast(*rays, flat, camera, lighting, o, f.image, vis);
        f.triangle = vis.triangle;
    } else {
        raster::Renderer renderer(2);
        renderer.render(soup, camera, lighting, o, f.image);
        f.triangle = renderer.visibility().triangle;
    }
    return f;
}

bool same_pixel(const raster::Image& a, const raster::Image& b, std::size_t p) {
    return std::equal(&a.pixels[3 * p], &a.pixels[3 * p + 3], &b.pixels[3 * p]);
}

}  // namespace

TEST_CASE(
    "a node's material recolours its subtree, the nearest override winning, one mesh stored") {
    const Scene s = load_json_scene(kSource / "examples/scenes/node_materials.json");
    CHECK(s.meshes.size() == 1);
    const Flattened flat = flatten(s);
    REQUIRE(flat.instances.size() == 7);
    const char* expected[] = {"default", "red", "green", "blue", "gold", "gold", "blue"};
    for (std::size_t i = 0; i < 7; ++i) {
        CAPTURE(i);
        CHECK(flat.instances[i].mesh == 0);
        CHECK(material_name(flat, i) == expected[i]);
    }
    // Each vertex still has the one material of its triangles (validate() checks it).
    REQUIRE(flat.soup.vertex_materials.size() == flat.soup.positions.size());
    raster::validate(flat.soup);
    for (std::size_t t = 0; t < flat.soup.triangles.size(); ++t)
        CHECK(flat.soup.vertex_materials[flat.soup.triangles[t].x] == flat.soup.material_ids[t]);

    // The ray caster reports the material the rasterizer draws: down onto each ring's tube.
    const RaycastScene rays(s);
    for (const float x : {-3.0f, -1.5f, 0.0f, 1.5f, 3.0f}) {
        Ray ray;
        ray.origin = {x + 0.55f, 10.0f, 0.0f};
        ray.direction = {0, -1, 0};
        const auto hit = rays.raycast(ray);
        REQUIRE(hit);
        const std::uint32_t t = flat.instances[hit->object].first_triangle + hit->triangle;
        CHECK(hit->material == flat.soup.material_ids[t]);
        CHECK(s.materials[hit->material].name == material_name(flat, hit->object));
    }
    CHECK(s.materials[rays.raycast(Ray{{3.55f, 10, 0}, {0, -1, 0}})->material].name == "blue");

    // info counts the one stored mesh and the seven instances.
    const auto info = test::run_baryon(
        "info " + (kSource / "examples/scenes/node_materials.json").string() + " --json");
    REQUIRE(info.code == 0);
    CHECK(info.out.find("\"meshes_stored\": 1") != std::string::npos);
    CHECK(info.out.find("\"instances_drawn\": 7") != std::string::npos);
    const auto tree =
        test::run_baryon("info " + (kSource / "examples/scenes/node_materials.json").string());
    CHECK(tree.out.find("gold_group  T(3, 0, 0)  (subtree material 'gold')") != std::string::npos);
    const auto pick =
        test::run_baryon("pick " + (kSource / "examples/scenes/node_materials.json").string() +
                         " --ray 3.55,10,0,0,-1,0 --json");
    REQUIRE(pick.code == 0);
    CHECK(pick.out.find("\"material\": \"blue\"") != std::string::npos);
    CHECK(pick.out.find("gold_group/top") != std::string::npos);
    const auto text =
        test::run_baryon("pick " + (kSource / "examples/scenes/node_materials.json").string() +
                         " --ray 3.55,10,0,0,-1,0");
    CHECK(text.out.find("material: 'blue'") != std::string::npos);
}

TEST_CASE("node materials survive a file include, and give way to the include's own material") {
    const TempDir dir;
    const std::string sub = (kSource / "examples/scenes/node_materials.json").string();
    const Scene s = load_json_scene(dir.write("outer.json", R"({"baryon": 1,
        "materials": {"first": {}, "chalk": {"color": [1, 1, 1]}},
        "meshes": {"rings": {"file": ")" + sub + R"("},
                   "white": {"file": ")" + sub + R"(", "material": "chalk"}},
        "nodes": [{"mesh": "rings"}, {"mesh": "white", "translate": [0, 0, 5]}]})"));
    const Flattened flat = flatten(s);
    REQUIRE(flat.instances.size() == 14);
    CHECK(material_name(flat, 1) == "red");
    CHECK(material_name(flat, 4) == "gold");
    CHECK(material_name(flat, 6) == "blue");
    for (std::size_t i = 7; i < 14; ++i) CHECK(material_name(flat, i) == "chalk");
}

TEST_CASE("a node material out of range is refused by flatten and the ray caster") {
    Scene s;
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    s.add_material({});
    s.add_instance(s.add_node("n"), s.add_mesh(m));
    s.nodes[0].material = 1;
    CHECK_THROWS_WITH_AS(flatten(s), doctest::Contains("node 'n'"), Error);
    CHECK_THROWS_AS(RaycastScene{s}, Error);
    s.nodes[0].material = 0;
    CHECK(flatten(s).soup.material_ids[0] == 0);
}

TEST_CASE(
    "an unlit material looks the same under any light, in flat, gouraud and phong, in both "
    "renderers, and as the unlit mode draws it") {
    const TempDir dir;
    const Scene s = load_json_scene(dir.write("helpers.json", kHelperScene));
    const Flattened flat = flatten(s);
    raster::TriangleSoup corners = flat.soup;  // Gouraud lit per triangle corner instead
    corners.vertex_materials.clear();
    const raster::TriangleSoup& per_corner = corners;
    const RaycastScene rays(s);
    const raster::Camera camera = *s.camera;
    raster::Lighting one = raster::Lighting::default_lighting();
    raster::Lighting other;
    other.ambient = glm::vec3(0.6f, 0.2f, 0.1f);
    other.lights = {{{-1, -0.2f, 0.5f}, {0.3f, 0.9f, 1.0f}}, {{0, 0, 1}, glm::vec3(0.7f)}};
    const auto unlit_of = [&](std::uint32_t t) {
        return flat.soup.materials[flat.soup.material_ids[t]].unlit;
    };
    for (const bool raycast : {false, true}) {
        for (const raster::TriangleSoup* soup : {&flat.soup, &per_corner}) {
            if (raycast && soup != &flat.soup) continue;
            const RaycastScene* r = raycast ? &rays : nullptr;
            const Frame reference = render(flat, *soup, r, camera, one, raster::ShadingMode::unlit);
            for (const raster::ShadingMode mode :
                 {raster::ShadingMode::flat, raster::ShadingMode::gouraud,
                  raster::ShadingMode::phong}) {
                CAPTURE(raycast);
                CAPTURE(soup == &per_corner);
                CAPTURE(raster::to_string(mode));
                const Frame a = render(flat, *soup, r, camera, one, mode);
                const Frame b = render(flat, *soup, r, camera, other, mode);
                REQUIRE(a.triangle == b.triangle);
                std::size_t unlit_pixels = 0, lit_pixels = 0, lit_changed = 0, unlit_wrong = 0;
                for (std::size_t p = 0; p < a.triangle.size(); ++p) {
                    if (a.triangle[p] == raster::kNoTriangle) continue;
                    if (unlit_of(a.triangle[p])) {
                        ++unlit_pixels;
                        if (!same_pixel(a.image, b.image, p) ||
                            !same_pixel(a.image, reference.image, p))
                            ++unlit_wrong;
                    } else {
                        ++lit_pixels;
                        lit_changed += !same_pixel(a.image, b.image, p);
                    }
                }
                CHECK(unlit_pixels > 300);
                CHECK(unlit_wrong == 0);
                // The lit sphere does change with the light: the comparison could fail.
                CHECK(lit_pixels > 200);
                CHECK(lit_changed > lit_pixels / 2);
            }
        }
    }
}

TEST_CASE("with the wireframe overlay, unlit triangles are drawn as the unlit mode draws them") {
    const TempDir dir;
    const Scene s = load_json_scene(dir.write("helpers.json", kHelperScene));
    const Flattened flat = flatten(s);
    raster::RenderOptions o;
    o.width = 96;
    o.height = 64;
    o.wireframe = true;
    raster::Renderer renderer(1);
    raster::Image unlit, phong;
    o.shading = raster::ShadingMode::unlit;
    renderer.render(flat.soup, *s.camera, raster::Lighting::default_lighting(), o, unlit);
    o.shading = raster::ShadingMode::phong;
    renderer.render(flat.soup, *s.camera, raster::Lighting::default_lighting(), o, phong);
    const std::vector<std::uint32_t>& ids = renderer.visibility().triangle;
    std::size_t checked = 0;
    for (std::size_t p = 0; p < ids.size(); ++p) {
        if (ids[p] == raster::kNoTriangle ||
            !flat.soup.materials[flat.soup.material_ids[ids[p]]].unlit)
            continue;
        ++checked;
        CHECK(same_pixel(unlit, phong, p));
    }
    CHECK(checked > 300);
}

TEST_CASE("illum 0 in a .mtl file reads as an unlit material, other illum values as lit") {
    const TempDir dir;
    dir.write("m.mtl",
              "newmtl flat\nKd 1 0 0\nillum 0\n\n"
              "newmtl shiny\nKd 0 1 0\nillum 2\n\n"
              "newmtl plain\nKd 0 0 1\n\n"
              "  newmtl later  \r\nillum 0\nillum 1\n\n"
              "newmtl padded\nillum\t00 \r\n");
    const fs::path obj = dir.write(
        "m.obj",
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl flat\nf 1 2 3\nusemtl shiny\nf 1 2 3\n"
        "usemtl plain\nf 1 2 3\nusemtl later\nf 1 2 3\nusemtl padded\nf 1 2 3\n");
    const Scene s = load_scene(obj);
    std::map<std::string, bool> unlit;
    for (const raster::Material& m : s.materials) unlit[m.name] = m.unlit;
    CHECK(unlit.at("flat"));
    CHECK_FALSE(unlit.at("shiny"));
    CHECK_FALSE(unlit.at("plain"));
    CHECK_FALSE(unlit.at("later"));  // the last illum of its block counts
    CHECK(unlit.at("padded"));
}

TEST_CASE("a glTF material with KHR_materials_unlit is unlit, one without is lit") {
    const TempDir dir;
    const fs::path file = dir.write("unlit.gltf", R"({
  "asset": {"version": "2.0"},
  "extensionsUsed": ["KHR_materials_unlit"],
  "buffers": [{"byteLength": 36,
               "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]}],
  "materials": [{"name": "flat", "extensions": {"KHR_materials_unlit": {}}}, {"name": "lit"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0},
                             {"attributes": {"POSITION": 0}, "material": 1}]}],
  "nodes": [{"mesh": 0}],
  "scenes": [{"nodes": [0]}]
})");
    const Scene s = load_scene(file);
    std::map<std::string, bool> unlit;
    for (const raster::Material& m : s.materials) unlit[m.name] = m.unlit;
    CHECK(unlit.at("flat"));
    CHECK_FALSE(unlit.at("lit"));
}

TEST_CASE("\"unlit\" in a JSON material must be true or false") {
    const TempDir dir;
    const fs::path file =
        dir.write("bad_unlit.json", R"({"baryon": 1, "materials": {"m": {"unlit": "yes"}}})");
    CHECK_THROWS_WITH_AS(
        load_json_scene(file),
        doctest::Contains("bad_unlit.json: materials.m.unlit: expected true or false"), Error);
    const fs::path unknown = dir.write(
        "bad_node.json", R"({"baryon": 1, "nodes": [{"name": "n", "material": "gren"}]})");
    CHECK_THROWS_WITH_AS(
        load_json_scene(unknown),
        doctest::Contains("bad_node.json: nodes[0].material: no material named \"gren\""), Error);
}

TEST_CASE("node materials and unlit materials survive baryon flatten: world.obj renders alike") {
    const fs::path obj = test::scratch("helpers_world.obj");
    const std::string scene = (kSource / "examples/scenes/unlit_helper.json").string();
    REQUIRE(test::run_baryon("flatten " + scene + " -o " + obj.string()).code == 0);
    const std::string mtl = test::read_text(fs::path(obj).replace_extension(".mtl"));
    CHECK(mtl.find("newmtl x_axis") != std::string::npos);
    CHECK(mtl.find("illum 0") != std::string::npos);
    // The same camera for both (the OBJ has none of its own).
    const std::string view =
        " --eye 2.2,1.8,2.7 --target 0.5,0.6,0.4 --near 0.5 --far 20 --size 96x64 --shading ";
    for (const char* mode : {"flat", "gouraud", "phong"}) {
        CAPTURE(mode);
        const fs::path a = test::scratch("helpers_direct.png"),
                       b = test::scratch("helpers_obj.png");
        REQUIRE(test::run_baryon("render " + scene + view + mode + " -o " + a.string()).code == 0);
        REQUIRE(
            test::run_baryon("render " + obj.string() + view + mode + " -o " + b.string()).code ==
            0);
        CHECK(raster::read_png(a).pixels == raster::read_png(b).pixels);
    }
}
