// Texture coordinates after loading: flatten() writes the set each vertex's material samples
// into the soup, `baryon flatten -o` writes them as vt and reads back the same, and a pick
// reports the uv at the hit, the barycentric blend of the corners' (closed forms on a quad).
#include <doctest/doctest.h>

#include "cli_support.h"
#include "temp_dir.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "raster/image.h"
#include "raster/triangle_soup.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/load.h"
#include "scenegraph/io/obj.h"
#include "scenegraph/io/obj_writer.h"
#include "scenegraph/raycast.h"

namespace fs = std::filesystem;
using namespace baryon::scene;
using baryon::test::TempDir;

namespace {

// A 2 x 1 quad in z = 0 from (0, 0) to (2, 1), counter-clockwise seen from +z, with
// TEXCOORD_0 = (x / 2, 1 - y) (the image upright on it) and TEXCOORD_1 = (y, x).
Mesh quad() {
    Mesh m;
    m.name = "quad";
    m.positions = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    for (const glm::vec3& p : m.positions) {
        m.uvs.emplace_back(p.x / 2.0f, 1.0f - p.y);
        m.uvs1.emplace_back(p.y, p.x);
    }
    return m;
}

Mesh triangle_without_uvs() {
    Mesh m;
    m.name = "plain";
    m.positions = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    m.triangles = {{0, 1, 2}};
    return m;
}

// A scene of the quad (material 0 samples TEXCOORD_`set`) and, if asked, a plain triangle.
Scene quad_scene(int set, bool with_plain, const LocalTransform& local = {}) {
    Scene s;
    baryon::raster::Material textured;
    textured.name = "textured";
    textured.base_color_texture.tex_coord = set;
    s.add_material(textured);
    const NodeId node = s.add_node("quad", local);
    s.add_instance(node, s.add_mesh(quad()));
    if (with_plain) {
        Mesh plain = triangle_without_uvs();
        plain.material = s.add_material({});
        s.add_instance(s.add_node("plain"), s.add_mesh(plain));
    }
    return s;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const baryon::Error& e) {
        return e.what();
    }
    return {};
}

}  // namespace

TEST_CASE("flatten writes TEXCOORD_0, or TEXCOORD_1 where the material asks for it") {
    for (const int set : {0, 1}) {
        CAPTURE(set);
        const Flattened flat = flatten(quad_scene(set, false));
        REQUIRE(flat.soup.uvs.size() == 4);
        const Mesh q = quad();
        for (std::size_t i = 0; i < 4; ++i)
            CHECK(flat.soup.uvs[i] == (set == 1 ? q.uvs1[i] : q.uvs[i]));
    }
}

TEST_CASE("flatten gives (0, 0) to meshes without uvs beside others, and no uvs when none has") {
    const Flattened mixed = flatten(quad_scene(0, true));
    REQUIRE(mixed.soup.uvs.size() == 7);
    for (std::size_t i = 4; i < 7; ++i) CHECK(mixed.soup.uvs[i] == glm::vec2(0.0f));
    Scene plain;
    plain.add_instance(plain.add_node("p"), plain.add_mesh(triangle_without_uvs()));
    CHECK(flatten(plain).soup.uvs.empty());
}

TEST_CASE("uvs stay with their vertices when a mirrored instance flips the winding") {
    const Flattened flat = flatten(
        quad_scene(0, false, LocalTransform::from_trs({1, 2, 3}, {1, 0, 0, 0}, {-1, 2, 1})));
    const Mesh q = quad();
    REQUIRE(flat.soup.uvs.size() == 4);
    for (std::size_t i = 0; i < 4; ++i) CHECK(flat.soup.uvs[i] == q.uvs[i]);
    // The triangle is written (0, 2, 1): its corners keep their own uvs.
    CHECK(flat.soup.triangles[0] == glm::uvec3(0, 2, 1));
}

TEST_CASE("a soup's uvs must be one per position and finite") {
    baryon::raster::TriangleSoup soup = flatten(quad_scene(0, false)).soup;
    CHECK_NOTHROW(baryon::raster::validate(soup));
    soup.uvs.pop_back();
    CHECK(error_of([&] {
              baryon::raster::validate_sizes(soup);
          }).find("3 texture coordinates for 4") != std::string::npos);
    soup.uvs.push_back({NAN, 0.0f});
    CHECK(error_of([&] {
              baryon::raster::validate(soup);
          }).find("texture coordinate 3 is not finite") != std::string::npos);
}

TEST_CASE("a mesh with uvs of the wrong length is refused by check_mesh, naming the mesh") {
    Mesh m = quad();
    m.uvs1.pop_back();
    const std::string e = error_of([&] { check_mesh(m, "file.x"); });
    CHECK(e.find("file.x: mesh 'quad' has 3 TEXCOORD_1 texture coordinates for 4 positions") !=
          std::string::npos);
}

TEST_CASE("pick's uv is the barycentric blend of the corners' uvs: (x / 2, 1 - y) on the quad") {
    std::mt19937 random(14);
    std::uniform_real_distribution<float> unit(0.02f, 0.98f);
    for (const int set : {0, 1}) {
        // Moved and scaled: uvs are the surface's, so the blend does not see the transform.
        const Scene scene =
            quad_scene(set, true, LocalTransform::from_trs({3, -1, 0}, {1, 0, 0, 0}, {2, 3, 1}));
        const RaycastScene rays(scene);
        for (int k = 0; k < 50; ++k) {
            const float x = 2.0f * unit(random), y = unit(random);
            const Ray ray{{3.0f + 2.0f * x, -1.0f + 3.0f * y, 5.0f}, {0, 0, -1}};
            const auto hit = rays.raycast(ray);
            REQUIRE(hit);
            REQUIRE(hit->uv);
            const glm::vec2 expected = set == 1 ? glm::vec2(y, x) : glm::vec2(x / 2.0f, 1.0f - y);
            CHECK(hit->uv->x == doctest::Approx(expected.x).epsilon(1e-5));
            CHECK(hit->uv->y == doctest::Approx(expected.y).epsilon(1e-5));
            const auto brute = raycast_brute_force(scene, ray);
            REQUIRE(brute);
            REQUIRE(brute->uv);
            CHECK(*brute->uv == *hit->uv);
        }
    }
    // A mesh without uvs reports none.
    const Scene scene = quad_scene(0, true);
    const auto plain = RaycastScene(scene).raycast(Ray{{0.2f, 0.2f, 5.0f}, {0, 0, -1}});
    REQUIRE(plain);
    CHECK(scene.meshes[plain->mesh].name == "plain");
    CHECK_FALSE(plain->uv);
}

TEST_CASE("OBJ with vt -> flatten -o -> load gives the same uvs and f v/vt/vn faces") {
    const TempDir dir;
    std::mt19937 random(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::string text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n";
    for (int i = 0; i < 6; ++i)
        text += "vt " + float_text(unit(random)) + " " + float_text(unit(random)) + "\n";
    text += "f 1/1 2/2 3/3\nf 1/1 3/4 4/5\nf 4/5 3/4 5/6\n";
    const Scene original = load_obj(dir.write("in.obj", text));
    const Flattened flat = flatten(original);
    REQUIRE(flat.soup.uvs.size() == flat.soup.positions.size());
    std::string obj, mtl;
    ObjWriteOptions options;
    options.mtl_file_name = "out.mtl";
    write_obj(
        original, flat, options, [&](std::string_view t) { obj += t; },
        [&](std::string_view t) { mtl += t; });
    CHECK(obj.find("\nvt ") != std::string::npos);
    CHECK(obj.find("\nf 1/1/1 2/2/2 3/3/3\n") != std::string::npos);
    dir.write("out.mtl", mtl);
    const Flattened back = flatten(load_obj(dir.write("out.obj", obj)));
    REQUIRE(back.soup.uvs.size() == flat.soup.uvs.size());
    for (std::size_t i = 0; i < flat.soup.uvs.size(); ++i) {
        CAPTURE(i);
        CHECK(back.soup.positions[i] == flat.soup.positions[i]);
        CHECK(back.soup.uvs[i].x == flat.soup.uvs[i].x);
        // v goes out as 1 - v and comes back as 1 - (1 - v): equal to a float's rounding of 1.
        CHECK(std::abs(back.soup.uvs[i].y - flat.soup.uvs[i].y) <= 6e-8f);
    }
}

TEST_CASE("flatten -o writes map_Kd for a texture from a file, a comment for a built-in one") {
    const TempDir dir;
    baryon::raster::Image image(2, 2);
    const std::vector<std::uint8_t> png = baryon::raster::encode_png(image);
    dir.write("tex/stone.png", std::string(png.begin(), png.end()));
    dir.write("m.mtl", "newmtl stone\nmap_Kd -o 0.5 0.25 0 tex/stone.png\n");
    const fs::path in =
        dir.write("m.obj",
                  "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                  "usemtl stone\nf 1/1 2/2 3/3\n");
    const Scene scene = load_obj(in);
    std::string obj, mtl;
    ObjWriteOptions options;
    options.mtl_file_name = "out.mtl";
    write_obj(
        scene, flatten(scene), options, [&](std::string_view t) { obj += t; },
        [&](std::string_view t) { mtl += t; });
    CHECK(mtl.find("map_Kd -o 0.5 0.25 0 -s 1 1 1 ") != std::string::npos);
    CHECK(mtl.find("stone.png\n") != std::string::npos);
    dir.write("out/out.mtl", mtl);
    const Scene back = load_obj(dir.write("out/out.obj", obj));
    REQUIRE(back.materials.size() == 1);
    const auto& binding = back.materials[0].base_color_texture;
    REQUIRE(binding);
    CHECK(binding.transform.offset == scene.materials[0].base_color_texture.transform.offset);
    CHECK(binding.texture->width() == 2);

    Scene builtin;
    baryon::raster::TextureCache cache;
    baryon::raster::Material m;
    m.name = "board";
    m.base_color_texture.texture = cache.builtin("builtin:checker:2", "test");
    builtin.add_material(m);
    builtin.add_instance(builtin.add_node("q"), builtin.add_mesh(quad()));
    mtl.clear();
    write_obj(
        builtin, flatten(builtin), options, [](std::string_view) {},
        [&](std::string_view t) { mtl += t; });
    CHECK(mtl.find("\nmap_Kd") == std::string::npos);
    CHECK(mtl.find("did not come from a file") != std::string::npos);
}

TEST_CASE("baryon pick prints the hit's uv as text and JSON when the mesh has uvs") {
    const TempDir dir;
    const fs::path scene = dir.write("quad.json", R"({
      "baryon": 1,
      "meshes": {"q": {"vertices": [[0,0,0],[2,0,0],[2,1,0],[0,1,0]],
                       "triangles": [[0,1,2],[0,2,3]],
                       "uvs": [[0,1],[1,1],[1,0],[0,0]]}},
      "nodes": [{"mesh": "q"}]
    })");
    const auto json =
        baryon::test::run_baryon("pick " + scene.string() + " --ray 0.5,0.25,3,0,0,-1 --json");
    REQUIRE(json.code == 0);
    const auto parsed = nlohmann::json::parse(json.out);
    REQUIRE(parsed.contains("uv"));
    CHECK(parsed["uv"][0].get<double>() == doctest::Approx(0.25));
    CHECK(parsed["uv"][1].get<double>() == doctest::Approx(0.75));
    const auto text =
        baryon::test::run_baryon("pick " + scene.string() + " --ray 0.5,0.25,3,0,0,-1");
    REQUIRE(text.code == 0);
    CHECK(text.out.find("uv: 0.25") != std::string::npos);
    const auto plain = baryon::test::run_baryon("pick --ray 0,5,0,0,-1,0 --json");
    REQUIRE(plain.code == 0);
    // The built-in scene's primitives carry uvs too.
    CHECK(nlohmann::json::parse(plain.out).contains("uv"));
}
