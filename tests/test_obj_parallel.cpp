// The parallel OBJ parser against tinyobjloader: the same scene to the bit (vertices, indices,
// normals, uvs, colours, materials, nodes, warnings) on tricky inputs and on seeded random files,
// cut into chunks at every possible place and parsed with 1 to 7 threads; the same messages for
// broken files; and proof that the inputs really went the fast way.
#include <doctest/doctest.h>

#include "error_text.h"
#include "temp_dir.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenegraph/io/obj.h"
#include "scenegraph/io/obj_parse.h"

namespace fs = std::filesystem;
using baryon::scene::load_obj;
using baryon::scene::Mesh;
using baryon::scene::ObjParseOptions;
using baryon::scene::Scene;
using baryon::test::contains;
using baryon::test::error_of;
using baryon::test::TempDir;

namespace {

// Byte equality, so that -0 and 0 (or two NaNs) are told apart.
template <typename T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void check_same_scene(const Scene& a, const Scene& b) {
    REQUIRE(a.meshes.size() == b.meshes.size());
    for (std::size_t m = 0; m < a.meshes.size(); ++m) {
        CAPTURE(m);
        const Mesh& x = a.meshes[m];
        const Mesh& y = b.meshes[m];
        CHECK(x.name == y.name);
        CHECK(same_bytes(x.positions, y.positions));
        CHECK(same_bytes(x.normals, y.normals));
        CHECK(same_bytes(x.colors, y.colors));
        CHECK(same_bytes(x.uvs, y.uvs));
        CHECK(same_bytes(x.triangles, y.triangles));
        CHECK(x.material == y.material);
    }
    REQUIRE(a.materials.size() == b.materials.size());
    for (std::size_t i = 0; i < a.materials.size(); ++i) {
        const baryon::raster::Material& x = a.materials[i];
        const baryon::raster::Material& y = b.materials[i];
        CHECK(x.name == y.name);
        CHECK(std::memcmp(&x.base_color, &y.base_color, sizeof x.base_color) == 0);
        CHECK(x.specular == y.specular);
        CHECK(x.shininess == y.shininess);
        CHECK(x.unlit == y.unlit);
    }
    REQUIRE(a.nodes.size() == b.nodes.size());
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
        CHECK(a.nodes[i].name == b.nodes[i].name);
        CHECK(a.nodes[i].meshes == b.nodes[i].meshes);
    }
}

Scene load(const fs::path& file, std::vector<std::string>& warnings, const ObjParseOptions& o) {
    return load_obj(file, &warnings, nullptr, o);
}

// Loads `file` with tinyobjloader alone and with the parallel parser in each of `ways`, and
// checks that every result is the reference's.
void check_like_reference(const fs::path& file, const std::vector<ObjParseOptions>& ways) {
    std::vector<std::string> reference_warnings;
    const Scene reference = load(file, reference_warnings, {.reference_only = true});
    for (const ObjParseOptions& way : ways) {
        CAPTURE(way.threads);
        CAPTURE(way.chunk_bytes);
        std::vector<std::string> warnings;
        const Scene scene = load(file, warnings, way);
        check_same_scene(scene, reference);
        CHECK(warnings == reference_warnings);
    }
}

// Every chunk size from one byte (every line a chunk of its own, and a cut after each "\r" of
// a "\r\n") up to past the whole file, with one to seven threads.
std::vector<ObjParseOptions> every_cut(std::size_t bytes) {
    std::vector<ObjParseOptions> ways;
    for (std::size_t chunk = 1; chunk <= bytes + 1; ++chunk)
        ways.push_back({.threads = static_cast<int>(1 + chunk % 7), .chunk_bytes = chunk});
    ways.push_back({});  // the defaults
    return ways;
}

// Whether the fast parser takes `text` (rather than handing it to tinyobjloader), cut into
// chunks of `chunk_bytes` (0: the default).
bool fast_parser_takes(const std::string& text, std::size_t chunk_bytes = 7) {
    const auto no_materials = [](const baryon::scene::obj::MaterialStatement&) { return -1; };
    return baryon::scene::obj::parse_geometry(text, no_materials,
                                              {.threads = 2, .chunk_bytes = chunk_bytes})
        .has_value();
}

void check_tricky(const std::string& text) {
    CAPTURE(text);
    CHECK(fast_parser_takes(text));
    TempDir dir;
    check_like_reference(dir.write("tricky.obj", text), every_cut(text.size()));
}

}  // namespace

TEST_CASE("negative indices, also reaching into earlier chunks, resolve as tinyobjloader's") {
    check_tricky(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nvt 1 1\n"
        "f -4/-2/-1 -3/-1/-1 -2/-2/-1\nv 2 2 0\nf -1 -2 -3 -4\nf 1/1 -2/-1 5/2\n");
}

TEST_CASE("faces with and without normals and uvs mixed in one file load as tinyobjloader's") {
    check_tricky(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 -1\nvt 0.25 0.5\n"
        "f 1 2 3\nf 1/1 3/1 4/1\nf 1//2 2//2 4//2\nf 2/1/1 3/1/1 4/1/1\nf 1 2/1 3//1\n");
}

TEST_CASE("quads are split along tinyobjloader's diagonal, both ways") {
    // A long diagonal 0-2 and a short one 1-3, then the other way round.
    check_tricky(
        "v 0 0 0\nv 1 -1 0\nv 0 10 0\nv -1 1 0\nf 1 2 3 4\n"
        "v 5 0 0\nv 5 1 0\nv 5 1 1\nv 20 0 1\nf 5 6 7 8\n");
}

TEST_CASE("CRLF, lone CR, comments, blank lines and leading blanks read as tinyobjloader's") {
    check_tricky(
        "# a comment\r\n\r\n  v 0 0 0\r\n\tv 1 0 0\rv 0 1 0\n\n\r\r\n f 1 2 3 \r\n"
        "s 1\no thing\ng a b\n#f 9 9 9\nvp 1 2\n  \t \nf 3 2 1");
}

TEST_CASE("vertex colours, w components and odd number spellings read as tinyobjloader's") {
    check_tricky(
        "v 0 0 0 1 0 0\nv 1 0 0\nv +1.5e0 .25 5. 0.333333333333 1E-3 2e+2\n"
        "v 0.1234567890123 -0 -.5 2\nvt 0.5 1e-5 0\nvt 0.70710677 0.1\n"
        "vn 1e3 -2.5E-2 0.000000012\nf 1/1/1 2/2/1 3/1/1\nf 4 3 2\n");
}

TEST_CASE("numbers with many digits round exactly as tinyobjloader's parser rounds them") {
    // That parser is not correctly rounding: these words give other floats through
    // std::from_chars, and must still give tinyobjloader's.
    std::mt19937 random(16u);
    std::string text;
    // Half of the words are the midpoint between two neighbouring floats, written with 17 to 20
    // significant digits: there the last bits of the parser's double decide the float.
    const auto word = [&](int k) -> std::string {
        char buffer[64];
        if (k % 2 == 0) {
            const float f = std::ldexp(1.0f + static_cast<float>(random() % 8388608) / 8388608.0f,
                                       static_cast<int>(random() % 20) - 10);
            const double middle =
                (static_cast<double>(f) + static_cast<double>(std::nextafter(f, 2.0f * f))) / 2.0;
            std::snprintf(buffer, sizeof buffer, "%.*g", 17 + static_cast<int>(random() % 4),
                          middle);
            return buffer;
        }
        std::string w = random() % 3 == 0 ? "-" : "";
        w += std::to_string(random() % 100000);
        w += '.';
        for (unsigned d = random() % 14; d > 0; --d) w += static_cast<char>('0' + random() % 10);
        if (random() % 4 == 0) {
            w += 'e';
            w += std::to_string(static_cast<int>(random() % 40) - 20);
        }
        return w;
    };
    for (int i = 0; i < 2000; ++i) {
        text += "v";
        for (int k = 0; k < 3; ++k) {
            text += ' ';
            text += word(i + k);
        }
        text += '\n';
    }
    // Every vertex in a face, or the meshes would not show it.
    for (int i = 1; i + 2 <= 2000; i += 3)
        text += "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " +
                std::to_string(i + 2) + "\n";
    text += "f -1 -2 -3 -4\n";
    CHECK(fast_parser_takes(text));
    TempDir dir;
    check_like_reference(dir.write("digits.obj", text),
                         {{.threads = 1}, {.threads = 3, .chunk_bytes = 100}});
}

TEST_CASE("usemtl and mtllib give the same meshes, materials and warnings as tinyobjloader") {
    TempDir dir;
    dir.write("m.mtl", "newmtl red\nKd 1 0 0\nNs 10\nnewmtl unlit\nKd 0 1 0\nillum 0\n");
    const std::string text =
        "mtllib missing.mtl\nmtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\n"
        "usemtl red\nf 1 3 4\nusemtl nothing\nf 2 3 4\nusemtl unlit\nf 1 2 4\nusemtl red\n"
        "f 4 3 2 1\nusemtl red\nusemtlunlit trailing words\nf 1 2 3\nusemtl\nf 3 2 1\n";
    CHECK(fast_parser_takes(text));
    check_like_reference(dir.write("materials.obj", text), every_cut(text.size()));
}

TEST_CASE("a line cut exactly at a chunk boundary is read whole") {
    const std::string first = "v 0 0 0\nv 1 0 0\nv 1 1 0\n";
    const std::string text = first + "f 1 2 3\n";
    TempDir dir;
    const fs::path file = dir.write("cut.obj", text);
    // The nominal cut right after a line's "\n", in the middle of "f 1 2 3", and right before
    // its "\n".
    for (std::size_t at : {first.size(), first.size() + 3, text.size() - 1}) {
        CAPTURE(at);
        check_like_reference(file, {{.threads = 2, .chunk_bytes = at}});
    }
}

TEST_CASE("the result does not depend on the thread count or the chunk size (random files)") {
    std::mt19937 random(20261222u);
    TempDir dir;
    dir.write("r.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 0 1\n");
    for (int round = 0; round < 12; ++round) {
        CAPTURE(round);
        std::string text = "mtllib r.mtl\n";
        std::size_t v = 0, vn = 0, vt = 0;
        const char* endings[] = {"\n", "\r\n", "\r"};
        const auto end = [&] { return endings[round % 3]; };
        const auto num = [&] {
            return std::to_string(static_cast<int>(random() % 2001) - 1000) + "." +
                   std::to_string(random() % 1000);
        };
        // An index to one of the `n` elements so far, absolute or relative.
        const auto index = [&](std::size_t n) {
            const std::size_t i = random() % n;
            return random() % 2 ? std::to_string(i + 1) : std::to_string(-static_cast<long>(n - i));
        };
        for (int line = 0; line < 400; ++line) {
            const unsigned kind = random() % 10;
            if (kind < 3 || v < 4) {
                text += "v " + num() + " " + num() + " " + num();
                if (round % 4 == 1 && random() % 2) text += " 0.5 0.25 1";
                ++v;
            } else if (kind == 3) {
                text += "vn " + num() + " " + num() + " " + num();
                ++vn;
            } else if (kind == 4) {
                text += "vt " + num() + " " + num();
                ++vt;
            } else if (kind == 5) {
                text += random() % 2 ? "usemtl a" : random() % 2 ? "usemtl b" : "# note";
            } else {
                text += "f";
                const unsigned corners = 3 + random() % 2;
                const unsigned form = random() % 4;
                for (unsigned c = 0; c < corners; ++c) {
                    text += ' ';
                    text += index(v);
                    if ((form == 1 || form == 3) && vt > 0) {
                        text += '/';
                        text += index(vt);
                    }
                    if (form >= 2 && vn > 0) {
                        text += form == 2 || vt == 0 ? "//" : "/";
                        text += index(vn);
                    }
                }
            }
            text += end();
        }
        CHECK(fast_parser_takes(text));
        const fs::path file = dir.write("random.obj", text);
        check_like_reference(file, {{.threads = 1},
                                    {.threads = 2, .chunk_bytes = 64},
                                    {.threads = 3, .chunk_bytes = 777},
                                    {.threads = 7, .chunk_bytes = 13}});
    }
}

TEST_CASE("broken files get tinyobjloader's messages, naming the file and the line") {
    TempDir dir;
    const std::string vertices = "v 0 0 0\nv 1 0 0\nv 1 1 0\n";
    const struct {
        std::string text, expected;
    } cases[] = {
        {vertices + "f 1 2 4\n", "line 4"},                // an index past the last vertex
        {vertices + "f 1 2 -4\n", "relative"},             // before the first vertex
        {vertices + "f 1 2 0\n", "line 4"},                // zero
        {vertices + "v 1 nan 0\nf 1 2 3\n", "line 4"},     // not a number
        {vertices + "v 1 1e99999999999 0\n", "line 4"},    // an exponent out of range
        {vertices + "v 1 1e39 0\nf 1 2 3\n", "vertex 4"},  // beyond a float
        {vertices + "f 1 2 \\\n3\n", "line 4"},            // no line continuation in OBJ
        {vertices + "f 1 2 3/\n", "line 4"},               // a truncated corner
        {vertices + "vt 0.5\nf 1/1 2/1 3/2\n", "line 5"},  // a texture coordinate past the end
    };
    for (const auto& c : cases) {
        CAPTURE(c.text);
        CHECK_FALSE(fast_parser_takes(c.text));
        const fs::path file = dir.write("broken.obj", c.text);
        const std::string reference =
            error_of([&] { load_obj(file, nullptr, nullptr, {.reference_only = true}); });
        const std::string message = error_of([&] { load_obj(file); });
        CHECK(message == reference);
        CHECK(contains(message, file.string()));
        CHECK(contains(message, c.expected));
    }
}

TEST_CASE("what the fast parser leaves to tinyobjloader still loads as before") {
    // Points, lines, a pentagon, a degenerate face, a nameless group, a trailing comment.
    const std::string texts[] = {
        "v 0 0 0\nv 1 0 0\nv 1 1 0\np 1\nl 1 2\nf 1 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 1.5 0\nv 0 1 0\nf 1 2 3 4 5\n",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2\nf 1 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\ng \nf 1 2 3\n",
        "v 0 0 0 # origin\nv 1 0 0\nv 1 1 0\nf 1 2 3\n",
    };
    TempDir dir;
    for (const std::string& text : texts) {
        CAPTURE(text);
        CHECK_FALSE(fast_parser_takes(text));
        check_like_reference(dir.write("other.obj", text), {{}});
    }
}

TEST_CASE("every assimp OBJ test model loads as with tinyobjloader alone, or fails alike") {
    const fs::path folder = "/usr/share/assimp/models/OBJ";
    if (!fs::is_directory(folder)) {
        MESSAGE("skipped: " << folder.string() << " does not exist (Debian: assimp-testmodels)");
        return;
    }
    for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
        if (entry.path().extension() != ".obj") continue;
        CAPTURE(entry.path().string());
        const std::string reference =
            error_of([&] { load_obj(entry.path(), nullptr, nullptr, {.reference_only = true}); });
        if (!reference.empty()) {
            CHECK(error_of([&] { load_obj(entry.path()); }) == reference);
            continue;
        }
        check_like_reference(entry.path(), {{.threads = 2, .chunk_bytes = 512}});
    }
}

TEST_CASE("every OBJ fuzz seed and finding loads as with tinyobjloader alone, or fails alike") {
    const fs::path fuzz = fs::path(BARYON_SOURCE_DIR) / "tests" / "fuzz";
    int files = 0;
    for (const char* kind : {"corpus", "regressions"}) {
        const fs::path folder = fuzz / kind / "obj";
        if (!fs::is_directory(folder)) continue;
        for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
            if (!entry.is_regular_file() || entry.path().extension() == ".md") continue;
            ++files;
            CAPTURE(entry.path().string());
            const std::string reference = error_of(
                [&] { load_obj(entry.path(), nullptr, nullptr, {.reference_only = true}); });
            if (!reference.empty()) {
                CHECK(error_of([&] {
                          load_obj(entry.path(), nullptr, nullptr, {.chunk_bytes = 16});
                      }) == reference);
                continue;
            }
            check_like_reference(entry.path(), {{.threads = 2, .chunk_bytes = 16}});
        }
    }
    CHECK(files > 10);
}

TEST_CASE(
    "a position with many texture coordinates gets one vertex per key, in order of first use") {
    // Position 1 with 40 different vt: past the 32 its short list holds, the keys go to a hash
    // map, and the vertices must still be numbered in the order the corners first use them.
    std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (int k = 1; k <= 40; ++k) text += "vt 0." + std::to_string(k) + " 0\n";
    for (int k = 1; k <= 40; ++k) {
        const std::string t = std::string(1, '/') + std::to_string(k);
        text += "f 1" + t + " 2" + t + " 3" + t + "\n";
    }
    text += "f 1/1 2/1 3/1\nf 1/40 2/40 3/40\n";  // seen before: no new vertices
    TempDir dir;
    const Scene scene = load_obj(dir.write("seams.obj", text));
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& mesh = scene.meshes[0];
    REQUIRE(mesh.positions.size() == 120);
    REQUIRE(mesh.triangles.size() == 42);
    for (unsigned k = 0; k < 40; ++k) {
        CAPTURE(k);
        CHECK(mesh.triangles[k] == glm::uvec3(3 * k, 3 * k + 1, 3 * k + 2));
        CHECK(mesh.uvs[3 * k].x == std::stof("0." + std::to_string(k + 1)));
    }
    CHECK(mesh.triangles[40] == glm::uvec3(0, 1, 2));
    CHECK(mesh.triangles[41] == glm::uvec3(117, 118, 119));
}

TEST_CASE("a file of several chunks by default loads the same with 1, 2 and 3 threads") {
    // A 200 x 200 grid with normals, uvs, quads and triangles and two materials: over 4 MiB, so
    // that the default cut gives several chunks.
    const int n = 200;
    std::string text = "mtllib g.mtl\n";
    text.reserve(std::size_t(6) << 20);
    char line[128];
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) {
            const float h = 0.001f * static_cast<float>((x * 7919 + y * 104729) % 1000);
            std::snprintf(line, sizeof line, "v %.6f %.6f %.7g\nvn 0 %.4f 1\nvt %.5f %.5f\n",
                          x / double(n), y / double(n), h, h, x / double(n), y / double(n));
            text += line;
        }
    for (int y = 0; y < n; ++y) {
        text += y % 50 == 0 ? "usemtl a\n" : y % 50 == 25 ? "usemtl b\n" : "";
        for (int x = 0; x < n; ++x) {
            const int a = y * (n + 1) + x + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
            if ((x + y) % 3 == 0)
                std::snprintf(line, sizeof line, "f %d/%d/%d %d/%d/%d %d/%d/%d %d/%d/%d\n", a, a, a,
                              b, b, b, c, c, c, d, d, d);
            else
                std::snprintf(line, sizeof line, "f %d//%d %d//%d %d//%d\nf %d/%d %d/%d %d/%d\n", a,
                              a, b, b, c, c, a, a, c, c, d, d);
            text += line;
        }
    }
    REQUIRE(text.size() > (std::size_t(4) << 20));  // two chunks at least
    CHECK(fast_parser_takes(text, 0));
    TempDir dir;
    dir.write("g.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\n");
    const fs::path file = dir.write("grid.obj", text);
    // (The random files above are checked against tinyobjloader; here one thread is the
    // reference, which keeps this test fast.)
    std::vector<std::string> one_thread_warnings;
    const Scene one_thread = load(file, one_thread_warnings, {.threads = 1});
    for (int threads : {2, 3}) {
        CAPTURE(threads);
        std::vector<std::string> warnings;
        check_same_scene(load(file, warnings, {.threads = threads}), one_thread);
        CHECK(warnings == one_thread_warnings);
    }
    CHECK(one_thread.meshes.size() == 2);
}
