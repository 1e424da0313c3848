// Meshes written out inside a JSON scene ("vertices", "triangles", "normals", "colors"): what
// they load to, where they render, and the JSON path in every refusal.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "raster/image.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/json_scene.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace baryon::scene;
using baryon::test::run_baryon;
using baryon::test::scratch;
using baryon::test::TempDir;

namespace {

const fs::path kSource = BARYON_SOURCE_DIR;

std::string scene_with_mesh(const std::string& mesh) {
    return R"({"baryon": 1, "meshes": {"tri": )" + mesh +
           R"(}, "nodes": [{"name": "tri", "mesh": "tri"}]})";
}

std::string load_error(const std::string& mesh) {
    const TempDir dir;
    const fs::path file = dir.write("inline.json", scene_with_mesh(mesh));
    try {
        const Scene s = load_json_scene(file);
        flatten(s);
    } catch (const baryon::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("an inline mesh loads its vertices, triangles, normals and colours as written") {
    const Scene s = load_json_scene(kSource / "examples/scenes/one_triangle.json");
    REQUIRE(s.meshes.size() == 1);
    const Mesh& m = s.meshes[0];
    CHECK(m.name == "tri");
    CHECK(m.positions == std::vector<glm::vec3>{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}});
    CHECK(m.triangles == std::vector<glm::uvec3>{{0, 1, 2}});
    CHECK(m.normals == std::vector<glm::vec3>(3, glm::vec3(0, 0, 1)));
    CHECK(m.colors == std::vector<glm::vec3>{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
}

TEST_CASE("an inline mesh may repeat its key as \"name\", never contradict it") {
    CHECK(load_error(R"({"name": "tri", "vertices": [[0,0,0],[1,0,0],[0,1,0]],
                         "triangles": [[0,1,2]]})") == "");
    const std::string error = load_error(
        R"({"name": "other", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "triangles": [[0,1,2]]})");
    CHECK(error.find("meshes.tri.name") != std::string::npos);
    CHECK(error.find("differs from its key") != std::string::npos);
}

TEST_CASE("an inline mesh without normals gets computed ones, and given normals are normalised") {
    const TempDir dir;
    const Scene plain = load_json_scene(dir.write(
        "plain.json",
        scene_with_mesh(R"({"vertices": [[0,0,0],[2,0,0],[0,2,0]], "triangles": [[0,1,2]]})")));
    const Flattened flat = flatten(plain);
    REQUIRE(flat.soup.normals.size() == 3);
    for (const glm::vec3& n : flat.soup.normals) CHECK(n == glm::vec3(0, 0, 1));
    const Scene given = load_json_scene(
        dir.write("given.json", scene_with_mesh(R"({"vertices": [[0,0,0],[2,0,0],[0,2,0]],
            "triangles": [[0,1,2]], "normals": [[0,0,5],[0,3,0],[1e-30,0,0]]})")));
    CHECK(given.meshes[0].normals == std::vector<glm::vec3>{{0, 0, 1}, {0, 1, 0}, {1, 0, 0}});
    // An empty inline mesh is allowed and draws nothing; "faceted" and "material" apply.
    const Scene empty = load_json_scene(
        dir.write("empty.json", scene_with_mesh(R"({"vertices": [], "triangles": []})")));
    CHECK(flatten(empty).soup.triangles.empty());
    const Scene faceted =
        load_json_scene(dir.write("faceted.json",
                                  R"({"baryon": 1, "materials": {"red": {"color": [1, 0, 0]}},
            "meshes": {"quad": {"vertices": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]],
                                "triangles": [[0,1,2],[0,2,3]], "faceted": true, "material": "red"}},
            "nodes": [{"mesh": "quad"}]})"));
    CHECK(faceted.meshes[0].positions.size() == 6);
    CHECK(faceted.materials[faceted.meshes[0].material].name == "red");
}

TEST_CASE("a bad inline mesh is refused with the file and the JSON path of the bad element") {
    const std::string tri = R"("vertices": [[0,0,0],[1,0,0],[0,1,0]])";
    struct Case {
        std::string mesh, where, what;
    };
    for (const Case& c : std::initializer_list<Case>{
             {"{" + tri + R"(, "triangles": [[0,1,3]]})", "meshes.tri.triangles[0][2]",
              "between 0 and 2, got 3"},
             {"{" + tri + R"(, "triangles": [[0,-1,2]]})", "meshes.tri.triangles[0][1]", "got -1"},
             {"{" + tri + R"(, "triangles": [[0,1.5,2]]})", "meshes.tri.triangles[0][1]",
              "expected an integer"},
             {"{" + tri + R"(, "triangles": [[0,1]]})", "meshes.tri.triangles[0]",
              "expected an array of 3 vertex indices, got an array of 2"},
             {"{" + tri + R"(, "triangles": [7]})", "meshes.tri.triangles[0]", "got a number"},
             {"{" + tri + R"(, "triangles": {}})", "meshes.tri.triangles", "got an object"},
             {"{" + tri + "}", "meshes.tri", "needs \"triangles\""},
             {R"({"vertices": [[0,0,0],[1,0],[0,1,0]], "triangles": []})", "meshes.tri.vertices[1]",
              "got an array of 2"},
             {R"({"vertices": [[0,0,0],[1,"x",0]], "triangles": []})", "meshes.tri.vertices[1][1]",
              "expected a number"},
             {R"({"vertices": [[0,0,0],[1,1e39,0]], "triangles": []})", "meshes.tri.vertices[1][1]",
              "out of range"},
             {R"({"vertices": 3, "triangles": []})", "meshes.tri.vertices", "got a number"},
             {R"({"vertices": [], "triangles": [[0,0,0]]})", "meshes.tri.triangles[0][0]",
              "no vertices"},
             {"{" + tri + R"(, "triangles": [[0,1,2]], "normals": [[0,0,1]]})",
              "meshes.tri.normals", "expected 3 normals (one per vertex), got 1"},
             {"{" + tri + R"(, "triangles": [[0,1,2]], "normals": [[0,0,1],[0,0,1],[0,0,0]]})",
              "meshes.tri.normals[2]", "must not be [0, 0, 0]"},
             {"{" + tri + R"(, "triangles": [[0,1,2]], "colors": [[1,1,1],[1,1,1]]})",
              "meshes.tri.colors", "expected 3 colours"},
             {"{" + tri + R"(, "triangles": [[0,1,2]], "colors": [[1,1,1],[1,-1,1],[1,1,1]]})",
              "meshes.tri.colors[1][1]", "must be >= 0"},
             {R"({"cube": {}, "triangles": [[0,1,2]]})", "meshes.tri.triangles",
              "belongs to a mesh given inline"},
             {R"({"cube": {}, )" + tri + R"(, "triangles": []})", "meshes.tri", "has both"},
             {"{" + tri + R"(, "triangles": [], "texcoords": []})", "meshes.tri",
              "unknown key \"texcoords\""},
         }) {
        CAPTURE(c.mesh);
        const std::string e = load_error(c.mesh);
        CHECK(e.find("inline.json: " + c.where + ": ") != std::string::npos);
        CHECK(e.find(c.what) != std::string::npos);
        CAPTURE(e);
    }
}

TEST_CASE("a one-triangle JSON scene renders its triangle where its corners project") {
    // Eye at (0, 0, 3) looking at the origin with a 60 deg vertical field of view: at z = 0 the
    // image spans y in +-sqrt(3) and x in +-4/3 sqrt(3) (64x48). Each corner's neighbourhood
    // shows its own colour (unlit: the vertex colours interpolated).
    const fs::path out = scratch("one_triangle.png");
    const std::string file = (kSource / "examples/scenes/one_triangle.json").string();
    // Linear bytes: the corners' weights are read from the colours.
    REQUIRE(run_baryon("render " + file + " --size 64x48 --color-space linear -o " + out.string())
                .code == 0);
    const baryon::raster::Image image = baryon::raster::read_png(out);
    const auto pixel = [&](int x, int y) {
        const std::uint8_t* p = &image.pixels[(std::size_t(y) * 64 + x) * 3];
        return glm::ivec3(p[0], p[1], p[2]);
    };
    // 0.8 of a corner's weight: (-0.7, -0.8), (0.7, -0.8), (0, 0.6) land on these pixels.
    const glm::ivec3 red = pixel(22, 35), green = pixel(41, 35), blue = pixel(32, 15);
    CHECK(red.x > 150);
    CHECK(red.x > 3 * std::max(red.y, red.z));
    CHECK(green.y > 150);
    CHECK(green.y > 3 * std::max(green.x, green.z));
    CHECK(blue.z > 150);
    CHECK(blue.z > 3 * std::max(blue.x, blue.y));
    // Outside the triangle: the background, beside the apex and below the base.
    const glm::ivec3 background = pixel(0, 0);
    CHECK(pixel(22, 15) == background);
    CHECK(pixel(42, 15) == background);
    CHECK(pixel(32, 42) == background);
}

TEST_CASE("an inline mesh that breaks a rule or the memory limit exits 1 and writes nothing") {
    const TempDir dir;
    const fs::path bad = dir.write(
        "bad.json", scene_with_mesh(R"({"vertices": [[0,0,0]], "triangles": [[0,0,1]]})"));
    const fs::path out = scratch("inline_bad.png");
    const auto r = run_baryon("render " + bad.string() + " --size 32x32 -o " + out.string());
    CHECK(r.code == 1);
    CHECK(r.err.find("bad.json: meshes.tri.triangles[0][2]") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    // Many triangles, little memory: the flatten check refuses, naming the file.
    std::string triangles;
    for (int i = 0; i < 3000; ++i) triangles += std::string(i ? "," : "") + "[0,1,2]";
    const fs::path big = dir.write(
        "big.json", scene_with_mesh(R"({"vertices": [[0,0,0],[1,0,0],[0,1,0]], "triangles": [)" +
                                    triangles + "]}"));
    const auto limited = run_baryon("info " + big.string() + " --memory-limit 16K");
    CHECK(limited.code == 1);
    CHECK(limited.err.find("big.json") != std::string::npos);
    CHECK(limited.err.find("limit") != std::string::npos);
    CHECK(run_baryon("info " + big.string()).code == 0);
}
