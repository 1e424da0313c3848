// load_obj: triangulation and winding, vertex colours, materials, normals, de-indexing, and the
// checks on untrusted indices and numbers. Each test writes its small files into a fresh folder.
#include <doctest/doctest.h>

#include "error_text.h"
#include "temp_dir.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenegraph/io/obj.h"

namespace fs = std::filesystem;
using baryon::scene::load_obj;
using baryon::scene::Mesh;
using baryon::scene::Scene;

using baryon::test::contains;
using baryon::test::error_of;

namespace {

using baryon::test::TempDir;

bool any_contains(const std::vector<std::string>& lines, const std::string& part) {
    for (const std::string& line : lines)
        if (contains(line, part)) return true;
    return false;
}

glm::vec3 geometric_normal(const Mesh& mesh, std::size_t t) {
    const glm::uvec3& tri = mesh.triangles[t];
    const glm::vec3& p1 = mesh.positions[tri.x];
    return glm::cross(mesh.positions[tri.y] - p1, mesh.positions[tri.z] - p1);
}

// A unit cube around the origin, every face counter-clockwise seen from outside, no normals.
const char* const kCube =
    "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
    "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

}  // namespace

TEST_CASE("a quad becomes two triangles that keep its counter-clockwise winding") {
    TempDir dir;
    const fs::path file = dir.write("quad.obj",
                                    "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\n"
                                    "vn 0 0 1\n"
                                    "f 1//1 2//1 3//1 4//1\n");
    const Scene scene = load_obj(file);
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& mesh = scene.meshes[0];
    CHECK(mesh.triangle_count() == 2);
    CHECK(mesh.vertex_count() == 4);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) CHECK(geometric_normal(mesh, t).z > 0);
    CHECK(mesh.colors.empty());
    REQUIRE(scene.roots.size() == 1);
    CHECK(scene.nodes[scene.roots[0]].name == "quad");
    CHECK(scene.nodes[scene.roots[0]].meshes == std::vector<baryon::scene::MeshId>{0});
}

TEST_CASE("a pentagon becomes three triangles facing the same way as the pentagon") {
    TempDir dir;
    const fs::path file = dir.write("pentagon.obj",
                                    "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\n"
                                    "f 1 2 3 4 5\n");
    const Scene scene = load_obj(file);
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& mesh = scene.meshes[0];
    CHECK(mesh.triangle_count() == 3);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) CHECK(geometric_normal(mesh, t).z > 0);
}

TEST_CASE("vertex colours from 'v x y z r g b' are kept, clamped to [0, 1]") {
    TempDir dir;
    const fs::path file = dir.write("colors.obj",
                                    "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 1.5 -0.25 0.5\n"
                                    "f 1 2 3\n");
    const Scene scene = load_obj(file);
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& mesh = scene.meshes[0];
    REQUIRE(mesh.colors.size() == 3);
    // Vertices are numbered in order of first use, which here is file order.
    CHECK(mesh.colors[0] == glm::vec3(1, 0, 0));
    CHECK(mesh.colors[1] == glm::vec3(0, 1, 0));
    CHECK(mesh.colors[2] == glm::vec3(1, 0, 0.5f));
}

TEST_CASE("explicit white vertex colours are kept, and a file without colours has none") {
    TempDir dir;
    const Scene white =
        load_obj(dir.write("white.obj", "v 0 0 0 1 1 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    REQUIRE(white.meshes.size() == 1);
    CHECK(white.meshes[0].colors == std::vector<glm::vec3>(3, glm::vec3(1.0f)));

    const Scene plain = load_obj(dir.write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0 1\nf 1 2 3\n"));
    REQUIRE(plain.meshes.size() == 1);
    CHECK(plain.meshes[0].colors.empty());  // "v x y z w" is a weight, not a colour
}

TEST_CASE("usemtl with a .mtl gives one mesh per material, with Kd as its base colour") {
    TempDir dir;
    dir.write("two.mtl",
              "newmtl red\nKd 1 0 0\nKs 0.5 0.25 0.1\nNs 4000\n"
              "newmtl green\nKd 0 2 0\n"
              "newmtl unused\nKd 0 0 1\n");
    const fs::path file = dir.write("two.obj",
                                    "mtllib two.mtl\n"
                                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                    "usemtl red\nf 1 2 3\n"
                                    "usemtl green\nf 1 3 4\n"
                                    "usemtl red\nf 1 3 4\n");
    std::vector<std::string> warnings;
    const Scene scene = load_obj(file, &warnings);
    CHECK(warnings.empty());
    REQUIRE(scene.meshes.size() == 2);
    REQUIRE(scene.materials.size() == 2);  // "unused" is not used by any face
    const baryon::raster::Material& red = scene.materials[scene.meshes[0].material];
    const baryon::raster::Material& green = scene.materials[scene.meshes[1].material];
    CHECK(red.name == "red");
    CHECK(red.base_color == glm::vec3(1, 0, 0));
    CHECK(red.specular == doctest::Approx(0.5f));      // the largest component of Ks
    CHECK(red.shininess == doctest::Approx(1024.0f));  // Ns clamped
    CHECK(scene.meshes[0].triangle_count() == 2);      // both "usemtl red" runs in one mesh
    CHECK(green.name == "green");
    CHECK(green.base_color == glm::vec3(0, 1, 0));  // Kd clamped
    const baryon::raster::Material defaults;
    CHECK(green.specular == defaults.specular);  // no Ks, no Ns: the defaults
    CHECK(green.shininess == defaults.shininess);
    CHECK(scene.meshes[1].triangle_count() == 1);
    REQUIRE(scene.roots.size() == 1);
    CHECK(scene.nodes[scene.roots[0]].meshes.size() == 2);
}

TEST_CASE("faces without a material get the default material, named \"default\"") {
    TempDir dir;
    dir.write("m.mtl", "newmtl blue\nKd 0 0 1\n");
    const fs::path file = dir.write("m.obj",
                                    "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\n"
                                    "f 1 2 3\nusemtl blue\nf 1 3 2\n");
    const Scene scene = load_obj(file);
    REQUIRE(scene.meshes.size() == 2);
    const baryon::raster::Material& first = scene.materials[scene.meshes[0].material];
    const baryon::raster::Material defaults;
    CHECK(first.name == "default");
    CHECK(first.base_color == defaults.base_color);
    CHECK(scene.materials[scene.meshes[1].material].name == "blue");
}

TEST_CASE("a missing .mtl or an unknown material is a warning naming the file, not an error") {
    TempDir dir;
    const fs::path file = dir.write("nomtl.obj",
                                    "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\n"
                                    "usemtl ghost\nf 1 2 3\n");
    std::vector<std::string> warnings;
    const Scene scene = load_obj(file, &warnings);
    REQUIRE(scene.meshes.size() == 1);
    CHECK(scene.materials[scene.meshes[0].material].name == "default");
    REQUIRE_FALSE(warnings.empty());
    for (const std::string& w : warnings) CHECK(w.starts_with(file.string() + ": "));
    CHECK(any_contains(warnings, "nowhere.mtl"));
}

TEST_CASE("missing normals are computed: unit length and pointing outward on a cube") {
    TempDir dir;
    const Scene scene = load_obj(dir.write("cube.obj", kCube));
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& mesh = scene.meshes[0];
    CHECK(mesh.vertex_count() == 8);
    CHECK(mesh.triangle_count() == 12);
    REQUIRE(mesh.normals.size() == 8);
    for (std::size_t i = 0; i < 8; ++i) {
        CHECK(glm::length(mesh.normals[i]) == doctest::Approx(1.0f));
        // Outward: close to the corner's direction from the centre. Not exactly along it, since
        // the quads' diagonals give the three faces at a corner unequal triangle areas there.
        CHECK(glm::dot(mesh.normals[i], glm::normalize(mesh.positions[i])) > 0.9f);
    }
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        const glm::vec3 centre =
            (mesh.positions[tri.x] + mesh.positions[tri.y] + mesh.positions[tri.z]) / 3.0f;
        CHECK(glm::dot(geometric_normal(mesh, t), centre) > 0);  // outward winding kept
    }
}

TEST_CASE("given normals are normalised") {
    TempDir dir;
    const Scene scene =
        load_obj(dir.write("long.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 5\nf 1//1 2//1 3//1\n"));
    REQUIRE(scene.meshes.size() == 1);
    for (const glm::vec3& n : scene.meshes[0].normals) CHECK(n == glm::vec3(0, 0, 1));
}

TEST_CASE("a zero-length normal in the file makes the loader compute that mesh's normals") {
    TempDir dir;
    std::vector<std::string> warnings;
    const Scene scene = load_obj(dir.write("zero.obj",
                                           "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nvn 1 0 0\n"
                                           "f 1//1 2//2 3//2\n"),
                                 &warnings);
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& mesh = scene.meshes[0];
    REQUIRE(mesh.normals.size() == 3);
    for (const glm::vec3& n : mesh.normals) CHECK(n == glm::vec3(0, 0, 1));  // not the given +X
    CHECK(any_contains(warnings, "normals are computed"));
}

TEST_CASE("corners that share a position and a normal are one vertex") {
    TempDir dir;
    const Scene flat = load_obj(dir.write("shared.obj",
                                          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
                                          "f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n"));
    REQUIRE(flat.meshes.size() == 1);
    CHECK(flat.meshes[0].vertex_count() == 4);  // not 6

    // The same positions with a different normal per face are different vertices.
    const Scene creased = load_obj(dir.write("creased.obj",
                                             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                             "vn 0 0 1\nvn 0 0.1 1\n"
                                             "f 1//1 2//1 3//1\nf 1//2 3//2 4//2\n"));
    REQUIRE(creased.meshes.size() == 1);
    CHECK(creased.meshes[0].vertex_count() == 6);
}

TEST_CASE("relative face indices that land inside the file are accepted") {
    TempDir dir;
    const Scene scene =
        load_obj(dir.write("relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"));
    REQUIRE(scene.meshes.size() == 1);
    CHECK(scene.meshes[0].triangles[0] == glm::uvec3(0, 1, 2));
}

TEST_CASE("a face index past the last vertex is an error naming the file, face and line") {
    TempDir dir;
    const std::string eight =
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
    SUBCASE("in a triangle") {
        const fs::path file = dir.write("past.obj", eight + "f 1 2 3\nf 1 2 12\n");
        const std::string message = error_of([&] { load_obj(file); });
        CHECK(contains(message, file.string()));
        CHECK(contains(message, "face 2 (line 10)"));
        CHECK(contains(message, "vertex index 12 out of range (file has 8 vertices)"));
    }
    SUBCASE("in a quad, which tinyobjloader would drop without an error") {
        const fs::path file = dir.write("quad_past.obj", eight + "f 1 2 3 9\n");
        const std::string message = error_of([&] { load_obj(file); });
        CHECK(contains(message, file.string()));
        CHECK(contains(message, "vertex index 9 out of range"));
    }
    SUBCASE("with \\r\\n and lone \\r line endings, counted as tinyobjloader counts them") {
        const fs::path file =
            dir.write("crlf.obj", "v 0 0 0\r\nv 1 0 0\rv 1 1 0\r\n\r\nf 1 2 3\rf 1 2 7\r\n");
        CHECK(contains(error_of([&] { load_obj(file); }), "face 2 (line 6)"));
    }
    SUBCASE("a normal index") {
        const fs::path file = dir.write("normal_past.obj", eight + "vn 0 0 1\nf 1//1 2//1 3//2\n");
        const std::string message = error_of([&] { load_obj(file); });
        CHECK(contains(message, file.string()));
        CHECK(contains(message, "normal index 2 out of range (file has 1 normal)"));
    }
}

TEST_CASE("a relative face index before the first vertex is an error naming the file") {
    TempDir dir;
    SUBCASE("in a triangle") {
        const fs::path file = dir.write("before.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n");
        const std::string message = error_of([&] { load_obj(file); });
        CHECK(contains(message, file.string()));
        CHECK(contains(message, "face 1 (line 4)"));
        CHECK(contains(message, "vertex index -9 out of range"));
    }
    SUBCASE("in a quad") {
        const fs::path file =
            dir.write("before4.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -3 -4\n");
        CHECK(contains(error_of([&] { load_obj(file); }), "vertex index -4 out of range"));
    }
    SUBCASE("in a pentagon") {
        const fs::path file =
            dir.write("before5.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 -1 -20\n");
        CHECK(contains(error_of([&] { load_obj(file); }), "vertex index -20 out of range"));
    }
}

TEST_CASE("NaN and infinite numbers are errors naming the file and the vertex") {
    TempDir dir;
    struct Case {
        const char* name;
        const char* vertex_line;
        const char* expected;
    };
    const Case cases[] = {
        {"nan", "v nan 0 0", "vertex 2 (line 2)"},
        {"minus_nan", "v 0 -nan 0", "vertex 2 (line 2)"},
        {"inf", "v 0 0 inf", "vertex 2 (line 2)"},
        {"infinity", "v -Infinity 0 0", "vertex 2 (line 2)"},
        {"msvc", "v 1.#INF 0 0", "vertex 2 (line 2)"},
        {"overflow", "v 1e39 0 0", "vertex 2 (line 2)"},          // finite in text, inf as a float
        {"zero_times_huge", "v 0e999 0 0", "vertex 2 (line 2)"},  // tinyobjloader makes a NaN
        {"colour", "v 0 0 0 1 nan 1", "vertex 2 (line 2)"},
        {"normal", "vn 0 nan 1", "normal 1 (line 2)"},
        {"huge_normal", "vn 0 1e39 1", "normal 1 (line 2)"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.vertex_line);
        const fs::path file =
            dir.write(std::string(c.name) + ".obj",
                      std::string("v 0 0 0\n") + c.vertex_line + "\nv 1 0 0\nv 0 1 0\nf 1 3 4\n");
        const std::string message = error_of([&] { load_obj(file); });
        CHECK(contains(message, file.string()));
        CHECK(contains(message, c.expected));
    }
}

TEST_CASE("a number whose exponent would overflow the OBJ parser is refused, naming the line") {
    TempDir dir;
    // tinyobjloader reads an exponent into an int: ten significant digits can overflow it.
    for (const char* line :
         {"v 1e2147483648 0 0", "vt 0 -1.5E-99999999999", "vn 0 0 1e+0004000000000"}) {
        CAPTURE(line);
        const fs::path file = dir.write(
            "exponent.obj", std::string("v 0 0 0\n") + line + "\nv 1 0 0\nv 0 1 0\nf 1 3 4\n");
        const std::string message = error_of([&] { load_obj(file); });
        CHECK(contains(message, file.string() + ": line 2:"));
        CHECK(contains(message, "exponent out of range"));
    }
    // In a material library too (colours, exponents and texture options are read the same way);
    // long exponents with leading zeros, and names that only look numeric later, are fine.
    dir.write("bad.mtl", "newmtl a\r\nKd 1 1 1\r\nNs 1e2147483648\r\n");
    const fs::path obj =
        dir.write("uses.obj", "mtllib bad.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string message = error_of([&] { load_obj(obj); });
    CHECK(contains(message, "bad.mtl: line 3:"));
    const fs::path fine =
        dir.write("fine.obj", "o e1234567890\nv 0 0 1e0000000000001\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK(error_of([&] { load_obj(fine); }) == "");
}

TEST_CASE("a skin-weight joint tinyobjloader could not convert to an int is refused") {
    TempDir dir;
    const std::string mesh = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    for (const char* line : {"vw 0 3.4e38 0.5", "vw 0 0e999 1", "vw 1 0 0.5 12345678901 0.5"}) {
        CAPTURE(line);
        const fs::path file = dir.write("weights.obj", mesh + line + "\n");
        const std::string message = error_of([&] { load_obj(file); });
        CHECK(contains(message, file.string() + ": line 5:"));
        CHECK(contains(message, "out of range"));
    }
    // Joints that fit, and weights of any size, load (the weights are not used).
    const fs::path fine = dir.write("fine.obj", mesh + "vw 0 0 0.25 000000000012 1e3\n");
    CHECK(error_of([&] { load_obj(fine); }) == "");
}

TEST_CASE("a trailing comment on a vertex line is neither a colour nor a NaN") {
    TempDir dir;
    const Scene scene =
        load_obj(dir.write("comment.obj", "v 0 0 0 # info: nan inf\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    REQUIRE(scene.meshes.size() == 1);
    CHECK(scene.meshes[0].colors.empty());
}

TEST_CASE("a missing file, or a folder, is an error naming it") {
    TempDir dir;
    const fs::path missing = dir.path() / "missing.obj";
    const std::string message = error_of([&] { load_obj(missing); });
    CHECK(contains(message, missing.string() + ": cannot open"));
    CHECK(contains(error_of([&] { load_obj(dir.path()); }), dir.path().string() + ": cannot open"));
}

TEST_CASE("a face line tinyobjloader cannot parse is an error naming the file") {
    TempDir dir;
    const fs::path file = dir.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    CHECK(error_of([&] { load_obj(file); }).starts_with(file.string() + ": "));
}

TEST_CASE("an empty file gives a scene without meshes, and a warning") {
    TempDir dir;
    for (const char* text : {"", "# only a comment\n\n", "v 0 0 0\nv 1 0 0\n"}) {
        CAPTURE(text);
        const fs::path file = dir.write("empty.obj", text);
        std::vector<std::string> warnings;
        Scene scene;
        CHECK_NOTHROW(scene = load_obj(file, &warnings));
        CHECK(scene.meshes.empty());
        CHECK(any_contains(warnings, file.string() + ": contains no faces"));
    }
}

TEST_CASE("points and lines alone give no meshes and one warning with their counts") {
    TempDir dir;
    const fs::path file = dir.write("wire.obj",
                                    "v 0 0 0\nv 1 0 0\nv 1 1 0\n"
                                    "p 1 2 3\nl 1 2\nl 2 3 1\nf 1 2\n");
    std::vector<std::string> warnings;
    const Scene scene = load_obj(file, &warnings);
    CHECK(scene.meshes.empty());
    int skipped = 0;
    for (const std::string& w : warnings)
        if (contains(w, "skipped")) {
            ++skipped;
            CHECK(contains(w, "skipped 1 face with fewer than 3 vertices, 3 points and 2 lines"));
        }
    CHECK(skipped == 1);
}

TEST_CASE("garbage bytes never crash the loader: it loads or throws baryon::Error") {
    TempDir dir;
    std::mt19937 random(20240611u);
    const std::string alphabet = "vnft/ -0123456789.e#\n\r\tx";
    for (int round = 0; round < 200; ++round) {
        std::string text;
        const int size = static_cast<int>(random() % 400);
        for (int i = 0; i < size; ++i)
            text += round % 2 == 0 ? static_cast<char>(random() % 256)
                                   : alphabet[random() % alphabet.size()];
        const fs::path file = dir.write("garbage.obj", text);
        CAPTURE(round);
        try {
            const Scene scene = load_obj(file);
            for (const Mesh& mesh : scene.meshes)
                CHECK_NOTHROW(baryon::scene::check_mesh(mesh, file.string()));
        } catch (const baryon::Error&) {
        } catch (...) {
            FAIL("an exception other than baryon::Error");
        }
    }
}

TEST_CASE("every assimp OBJ test model loads cleanly or throws baryon::Error") {
    const fs::path folders[] = {"/usr/share/assimp/models/OBJ", "/usr/share/assimp/models/invalid"};
    if (!fs::is_directory(folders[0])) {
        MESSAGE("skipped: " << folders[0].string()
                            << " does not exist (Debian: assimp-testmodels)");
        return;
    }
    int files = 0;
    for (const fs::path& folder : folders) {
        if (!fs::is_directory(folder)) continue;
        for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
            if (entry.path().extension() != ".obj") continue;
            ++files;
            CAPTURE(entry.path().string());
            try {
                std::vector<std::string> warnings;
                const Scene scene = load_obj(entry.path(), &warnings);
                for (const Mesh& mesh : scene.meshes)
                    CHECK_NOTHROW(baryon::scene::check_mesh(mesh, entry.path().string()));
            } catch (const baryon::Error& e) {
                CHECK(contains(e.what(), entry.path().string()));
            } catch (...) {
                FAIL("an exception other than baryon::Error");
            }
        }
    }
    CHECK(files > 0);
}
