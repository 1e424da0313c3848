// Texture coordinates and base colour textures as the loaders read them: OBJ's vt (flipped to
// glTF's v down, vertices split per vt) and map_Kd, glTF's TEXCOORD_0/1 and baseColorTexture
// (data URI, buffer view or file; sampler; KHR_texture_transform), and a JSON scene's "uvs",
// "texture", "sampler" and "uv_transform"; bad inputs fail naming the file and the place.
#include <doctest/doctest.h>

#include "error_text.h"
#include "temp_dir.h"

#include <cstring>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "raster/image.h"
#include "raster/texture.h"
#include "scenegraph/io/gltf.h"
#include "scenegraph/io/json_scene.h"
#include "scenegraph/io/load.h"
#include "scenegraph/io/obj.h"

namespace fs = std::filesystem;
using baryon::raster::MagFilter;
using baryon::raster::MinFilter;
using baryon::raster::TextureCache;
using baryon::raster::Wrap;
using baryon::scene::Mesh;
using baryon::scene::Scene;
using baryon::test::TempDir;
using Json = nlohmann::json;

using baryon::test::contains;
using baryon::test::error_of;

namespace {

// A w x h PNG whose pixel (x, y) is (x * 60, y * 60, 200).
std::string tiny_png(int w = 2, int h = 3) {
    baryon::raster::Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = image.at(x, y);
            p[0] = std::uint8_t(x * 60);
            p[1] = std::uint8_t(y * 60);
            p[2] = 200;
        }
    const std::vector<std::uint8_t> bytes = baryon::raster::encode_png(image);
    return std::string(bytes.begin(), bytes.end());
}

std::string base64(const std::string& bytes) {
    static const char* const digits =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8 |
                           (unsigned char)bytes[i + 2];
        for (int k = 3; k >= 0; --k) out += digits[(v >> (6 * k)) & 63];
    }
    if (i + 1 == bytes.size()) {
        const unsigned v = (unsigned char)bytes[i] << 16;
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8;
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += digits[(v >> 6) & 63];
        out += '=';
    }
    return out;
}

template <typename T>
void put(std::string& buffer, std::size_t at, const std::vector<T>& values) {
    if (buffer.size() < at + values.size() * sizeof(T))
        buffer.resize(at + values.size() * sizeof(T));
    std::memcpy(buffer.data() + at, values.data(), values.size() * sizeof(T));
}

// One triangle with TEXCOORD_0 (float), TEXCOORD_1 (normalized unsigned bytes) and, as accessor
// 3, normalized unsigned shorts; the buffer ends with a PNG (buffer view 4). The caller adds
// materials, textures, images and samplers.
Json triangle_gltf() {
    std::string buffer;
    put<float>(buffer, 0, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    put<float>(buffer, 36, {0.0f, 0.0f, 1.0f, 0.0f, 0.25f, 0.75f});
    put<std::uint8_t>(buffer, 60, {0, 255, 51, 102, 255, 0, 0, 0});
    put<std::uint16_t>(buffer, 68, {0, 65535, 13107, 0, 65535, 32768});
    const std::string png = tiny_png();
    buffer += png;
    // Parsed from text: braced initialisers make a one-element list the element itself.
    Json doc = Json::parse(R"({
      "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 2},
                                  "material": 0}]}],
      "buffers": [{"byteLength": 0, "uri": ""}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 36, "byteLength": 24},
                      {"buffer": 0, "byteOffset": 60, "byteLength": 6},
                      {"buffer": 0, "byteOffset": 68, "byteLength": 12},
                      {"buffer": 0, "byteOffset": 80, "byteLength": 0}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
                    {"bufferView": 2, "componentType": 5121, "normalized": true, "count": 3,
                     "type": "VEC2"},
                    {"bufferView": 3, "componentType": 5123, "normalized": true, "count": 3,
                     "type": "VEC2"}],
      "materials": [{"name": "Logo", "pbrMetallicRoughness": {}}]
    })");
    doc["buffers"][0]["byteLength"] = buffer.size();
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(buffer);
    doc["bufferViews"][4]["byteLength"] = png.size();
    return doc;
}

Scene load_doc(const TempDir& dir, const Json& doc, TextureCache* cache = nullptr,
               std::vector<std::string>* warnings = nullptr) {
    return baryon::scene::load_gltf(dir.write("model.gltf", doc.dump()), {}, warnings, cache);
}

// The doc with material 0 textured by texture 0 of image `image` (and `sampler` when given).
Json textured(Json doc, const Json& image, const Json& texture_info = {{"index", 0}}) {
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = texture_info;
    // Json::array: a braced list of one JSON value is that value itself, not an array of it.
    doc["textures"] = Json::array({{{"source", 0}}});
    doc["images"] = Json::array({image});
    return doc;
}

}  // namespace

// ---- OBJ ------------------------------------------------------------------------------------

TEST_CASE("OBJ vt is flipped to glTF's v down: v' = 1 - v") {
    const TempDir dir;
    const Scene scene = baryon::scene::load_obj(
        dir.write("quad.obj",
                  "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0.25 0.75\n"
                  "f 1/1 2/2 3/3 4/4\n"));
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& m = scene.meshes[0];
    REQUIRE(m.uvs.size() == m.vertex_count());
    REQUIRE(m.vertex_count() == 4);
    for (std::size_t i = 0; i < 4; ++i) {
        const glm::vec3 p = m.positions[i];
        // Position (x, y) has vt (x, y) except the last corner: the flip maps OBJ's v to 1 - v.
        const glm::vec2 vt =
            p == glm::vec3(0, 1, 0) ? glm::vec2(0.25f, 0.75f) : glm::vec2(p.x, p.y);
        CHECK(m.uvs[i].x == vt.x);
        CHECK(m.uvs[i].y == 1.0f - vt.y);
    }
}

TEST_CASE("an OBJ position with different vt in different faces becomes several vertices") {
    const TempDir dir;
    const std::string positions = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    // Two triangles sharing the edge 1-3: with the same vt there they share two vertices.
    const Scene shared = baryon::scene::load_obj(
        dir.write("shared.obj",
                  positions + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"));
    CHECK(shared.meshes[0].vertex_count() == 4);
    // With other vt at vertex 3 in the second face (a seam), that position is split.
    const Scene seam = baryon::scene::load_obj(
        dir.write("seam.obj", positions + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                                          "f 1/1 2/2 3/3\nf 1/1 3/5 4/4\n"));
    const Mesh& m = seam.meshes[0];
    REQUIRE(m.vertex_count() == 5);
    int at_corner = 0;
    for (std::size_t i = 0; i < m.vertex_count(); ++i)
        if (m.positions[i] == glm::vec3(1, 1, 0)) ++at_corner;
    CHECK(at_corner == 2);
    CHECK(m.triangle_count() == 2);
}

TEST_CASE("a face without vt in a mesh with vt gets (0, 0) and a warning") {
    const TempDir dir;
    std::vector<std::string> warnings;
    const Scene scene =
        baryon::scene::load_obj(dir.write("mixed.obj",
                                          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0.5 0.5\n"
                                          "f 1/1 2/1 3/1\nf 1 3 4\n"),
                                &warnings);
    const Mesh& m = scene.meshes[0];
    REQUIRE(m.uvs.size() == m.vertex_count());
    int zero = 0;
    for (const glm::vec2& uv : m.uvs) zero += uv == glm::vec2(0.0f);
    // The second face's corners, 1 and 3 split from the first face's (which have a vt).
    CHECK(zero == 3);
    CHECK(m.vertex_count() == 6);
    REQUIRE(warnings.size() == 1);
    CHECK(contains(warnings[0], "lack a texture coordinate"));
}

TEST_CASE("OBJ without vt has no texture coordinates") {
    const TempDir dir;
    const Scene scene =
        baryon::scene::load_obj(dir.write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    CHECK(scene.meshes[0].uvs.empty());
}

TEST_CASE("OBJ vt out of range or not finite is an error naming the file, face and line") {
    const TempDir dir;
    const fs::path range =
        dir.write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n");
    const std::string e1 = error_of([&] { baryon::scene::load_obj(range); });
    CHECK(contains(e1, range.string()));
    CHECK(contains(e1, "face 1"));
    CHECK(contains(e1, "line 5"));
    CHECK(contains(e1, "texture coordinate index 2 out of range"));
    const fs::path nan =
        dir.write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 nan\nf 1/1 2/1 3/1\n");
    const std::string e2 = error_of([&] { baryon::scene::load_obj(nan); });
    CHECK(contains(e2, nan.string()));
    CHECK(contains(e2, "texture coordinate 1"));
    CHECK(contains(e2, "line 4"));
}

TEST_CASE("OBJ map_Kd loads the image relative to the .mtl, -o/-s become the uv transform") {
    const TempDir dir;
    dir.write("materials/tex/wood.png", tiny_png(4, 2));
    dir.write("materials/wood.mtl",
              "newmtl wood\nKd 1 1 1\nmap_Kd -clamp on -o 0.25 0.5 0 -s 2 3 1 tex/wood.png\n"
              "newmtl plain\nKd 1 0 0\n");
    const fs::path obj =
        dir.write("box.obj",
                  "mtllib materials/wood.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                  "usemtl wood\nf 1/1 2/2 3/3\nusemtl plain\nf 1 3 2\n");
    TextureCache cache;
    std::vector<std::string> warnings;
    const Scene scene = baryon::scene::load_obj(obj, &warnings, &cache);
    REQUIRE(scene.materials.size() == 2);
    const auto& wood = scene.materials[0].base_color_texture;
    REQUIRE(wood);
    CHECK(wood.texture->width() == 4);
    CHECK(wood.texture->height() == 2);
    CHECK(wood.sampler.wrap_s == Wrap::clamp_to_edge);
    CHECK(wood.sampler.wrap_t == Wrap::clamp_to_edge);
    CHECK(wood.sampler.mag == MagFilter::linear);
    CHECK(wood.sampler.min == MinFilter::linear_mipmap_linear);
    // OBJ's t = s * uv + o with v up is, with v' = 1 - v, (2 u' + 0.25, 3 v' + 1 - 3 - 0.5).
    CHECK(wood.transform.scale == glm::vec2(2.0f, 3.0f));
    CHECK(wood.transform.offset == glm::vec2(0.25f, -2.5f));
    CHECK(wood.transform.rotation == 0.0f);
    CHECK_FALSE(scene.materials[1].base_color_texture);
    CHECK(warnings.empty());
}

TEST_CASE("OBJ map_Kd options without an equivalent are named in a warning") {
    const TempDir dir;
    dir.write("t.png", tiny_png());
    dir.write("m.mtl", "newmtl a\nmap_Kd -bm 2 -mm 0.1 0.9 t.png\n");
    std::vector<std::string> warnings;
    const Scene scene = baryon::scene::load_obj(
        dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n"),
        &warnings);
    CHECK(scene.materials[0].base_color_texture);
    REQUIRE(warnings.size() == 1);
    CHECK(contains(warnings[0], "material 'a': map_Kd options ignored: -mm, -bm"));
}

TEST_CASE("a missing map_Kd image is an error naming the image and the material") {
    const TempDir dir;
    dir.write("m.mtl", "newmtl stone\nmap_Kd nowhere.png\n");
    const fs::path obj =
        dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl stone\nf 1 2 3\n");
    const std::string e = error_of([&] { baryon::scene::load_obj(obj); });
    CHECK(contains(e, "nowhere.png"));
    CHECK(contains(e, "stone"));
}

// ---- glTF -----------------------------------------------------------------------------------

TEST_CASE("glTF TEXCOORD_0 (float) and TEXCOORD_1 (normalized bytes and shorts) are read") {
    const TempDir dir;
    Json doc = triangle_gltf();
    const Scene a = load_doc(dir, doc);
    REQUIRE(a.meshes.size() == 1);
    const Mesh& m = a.meshes[0];
    REQUIRE(m.vertex_count() == 3);
    REQUIRE(m.uvs.size() == 3);
    REQUIRE(m.uvs1.size() == 3);
    // The mesh has no normals, so it was faceted: corners in triangle order 0, 1, 2.
    CHECK(m.uvs[0] == glm::vec2(0.0f, 0.0f));
    CHECK(m.uvs[1] == glm::vec2(1.0f, 0.0f));
    CHECK(m.uvs[2] == glm::vec2(0.25f, 0.75f));
    CHECK(m.uvs1[0] == glm::vec2(0.0f, 1.0f));
    CHECK(m.uvs1[1] == glm::vec2(0.2f, 0.4f));
    CHECK(m.uvs1[2] == glm::vec2(1.0f, 0.0f));
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = 3;
    const Mesh s = load_doc(dir, doc).meshes[0];
    CHECK(s.uvs1[0] == glm::vec2(0.0f, 1.0f));
    CHECK(s.uvs1[1] == glm::vec2(13107.0f / 65535.0f, 0.0f));
    CHECK(s.uvs1[2] == glm::vec2(1.0f, 32768.0f / 65535.0f));
}

TEST_CASE("glTF texture coordinates of a wrong type or count are errors naming the accessor") {
    const TempDir dir;
    Json doc = triangle_gltf();
    doc["accessors"][2]["normalized"] = false;
    const std::string e1 = error_of([&] { load_doc(dir, doc); });
    CHECK(contains(e1, "model.gltf"));
    CHECK(contains(e1, "TEXCOORD_1"));
    CHECK(contains(e1, "accessors[2]"));
    CHECK(contains(e1, "normalized"));
    doc = triangle_gltf();
    doc["accessors"][1]["count"] = 2;
    const std::string e2 = error_of([&] { load_doc(dir, doc); });
    CHECK(contains(e2, "TEXCOORD_0: accessors[1]"));
    CHECK(contains(e2, "2 elements, but POSITION has 3"));
    doc = triangle_gltf();
    doc["accessors"][1]["type"] = "VEC3";
    CHECK(contains(error_of([&] { load_doc(dir, doc); }), "TEXCOORD_0 must be VEC2"));
}

TEST_CASE("a glTF base colour image from a data URI, a buffer view or a file is decoded") {
    const TempDir dir;
    dir.write("images/logo%.png", tiny_png(5, 1));
    const Json images[] = {
        {{"uri", "data:image/png;base64," + base64(tiny_png(5, 1))}},
        {{"bufferView", 4}, {"mimeType", "image/png"}},
        {{"uri", "images/logo%25.png"}},  // URI-encoded '%'
    };
    for (const Json& image : images) {
        CAPTURE(image.dump().substr(0, 60));
        TextureCache cache;
        const Scene scene = load_doc(dir, textured(triangle_gltf(), image), &cache);
        const auto& binding = scene.materials[0].base_color_texture;
        REQUIRE(binding);
        const bool from_view = image.contains("bufferView");
        CHECK(binding.texture->width() == (from_view ? 2 : 5));
        CHECK(binding.texture->height() == (from_view ? 3 : 1));
        CHECK(binding.tex_coord == 0);
        CHECK(binding.transform.is_identity());
        // No sampler: glTF's defaults, REPEAT, and LINEAR / LINEAR_MIPMAP_LINEAR chosen here.
        CHECK(binding.sampler.wrap_s == Wrap::repeat);
        CHECK(binding.sampler.wrap_t == Wrap::repeat);
        CHECK(binding.sampler.mag == MagFilter::linear);
        CHECK(binding.sampler.min == MinFilter::linear_mipmap_linear);
    }
}

TEST_CASE("one image used by two materials of two files is decoded once by the shared cache") {
    const TempDir dir;
    dir.write("shared.png", tiny_png());
    Json doc = textured(triangle_gltf(), {{"uri", "shared.png"}});
    doc["materials"][1] = doc["materials"][0];
    TextureCache cache;
    const Scene a = baryon::scene::load_gltf(dir.write("a.gltf", doc.dump()), {}, nullptr, &cache);
    const Scene b = baryon::scene::load_gltf(dir.write("b.gltf", doc.dump()), {}, nullptr, &cache);
    REQUIRE(a.materials.size() == 2);
    CHECK(a.materials[0].base_color_texture.texture == a.materials[1].base_color_texture.texture);
    CHECK(a.materials[0].base_color_texture.texture == b.materials[0].base_color_texture.texture);
}

TEST_CASE("glTF sampler enums map to raster::Sampler, and a bad one names the sampler") {
    const TempDir dir;
    const struct {
        int wrap_s, wrap_t, mag, min;
        Wrap ws, wt;
        MagFilter m;
        MinFilter n;
    } cases[] = {
        {33071, 33648, 9728, 9984, Wrap::clamp_to_edge, Wrap::mirrored_repeat, MagFilter::nearest,
         MinFilter::nearest_mipmap_nearest},
        {10497, 33071, 9729, 9985, Wrap::repeat, Wrap::clamp_to_edge, MagFilter::linear,
         MinFilter::linear_mipmap_nearest},
        {33648, 10497, 9728, 9986, Wrap::mirrored_repeat, Wrap::repeat, MagFilter::nearest,
         MinFilter::nearest_mipmap_linear},
        {10497, 10497, 9729, 9728, Wrap::repeat, Wrap::repeat, MagFilter::linear,
         MinFilter::nearest},
        {10497, 10497, 9729, 9729, Wrap::repeat, Wrap::repeat, MagFilter::linear,
         MinFilter::linear},
        {10497, 10497, 9729, 9987, Wrap::repeat, Wrap::repeat, MagFilter::linear,
         MinFilter::linear_mipmap_linear},
    };
    for (const auto& c : cases) {
        Json doc = textured(triangle_gltf(), {{"bufferView", 4}, {"mimeType", "image/png"}});
        doc["textures"][0]["sampler"] = 0;
        Json entry = Json::object();
        entry["wrapS"] = c.wrap_s;
        entry["wrapT"] = c.wrap_t;
        entry["magFilter"] = c.mag;
        entry["minFilter"] = c.min;
        doc["samplers"] = Json::array({entry});
        const auto sampler = load_doc(dir, doc).materials[0].base_color_texture.sampler;
        CHECK(sampler.wrap_s == c.ws);
        CHECK(sampler.wrap_t == c.wt);
        CHECK(sampler.mag == c.m);
        CHECK(sampler.min == c.n);
    }
    Json doc = textured(triangle_gltf(), {{"bufferView", 4}, {"mimeType", "image/png"}});
    doc["textures"][0]["sampler"] = 0;
    doc["samplers"] = Json::array({{{"wrapS", 12345}}});
    const std::string e = error_of([&] { load_doc(dir, doc); });
    CHECK(contains(e, "model.gltf: samplers[0].wrapS"));
    CHECK(contains(e, "12345 is not a glTF wrap mode"));
    doc["samplers"] = Json::array({{{"minFilter", 9730}}});
    CHECK(contains(error_of([&] { load_doc(dir, doc); }), "samplers[0].minFilter"));
}

TEST_CASE("KHR_texture_transform gives offset, rotation, scale and overrides texCoord") {
    const TempDir dir;
    const Json info = {
        {"index", 0},
        {"texCoord", 0},
        {"extensions",
         {{"KHR_texture_transform",
           {{"offset", {0.5, -0.25}}, {"rotation", 1.5}, {"scale", {2, 4}}, {"texCoord", 1}}}}}};
    const Scene scene = load_doc(
        dir, textured(triangle_gltf(), {{"bufferView", 4}, {"mimeType", "image/png"}}, info));
    const auto& binding = scene.materials[0].base_color_texture;
    CHECK(binding.transform.offset == glm::vec2(0.5f, -0.25f));
    CHECK(binding.transform.rotation == 1.5f);
    CHECK(binding.transform.scale == glm::vec2(2.0f, 4.0f));
    CHECK(binding.tex_coord == 1);
    Json bad = info;
    bad["extensions"]["KHR_texture_transform"]["scale"] = {1, "x"};
    const std::string e = error_of([&] {
        load_doc(dir,
                 textured(triangle_gltf(), {{"bufferView", 4}, {"mimeType", "image/png"}}, bad));
    });
    CHECK(contains(e,
                   "materials[0].pbrMetallicRoughness.baseColorTexture.extensions."
                   "KHR_texture_transform.scale[1]"));
}

TEST_CASE("glTF texture errors name the file, the place and the material") {
    const TempDir dir;
    Json doc = textured(triangle_gltf(), {{"uri", "missing.png"}});
    std::string e = error_of([&] { load_doc(dir, doc); });
    CHECK(contains(e, "missing.png"));
    CHECK(contains(e, "Logo"));
    doc["textures"][0]["source"] = 7;
    e = error_of([&] { load_doc(dir, doc); });
    CHECK(contains(e, "model.gltf: textures[0]"));
    CHECK(contains(e, "source image 7 does not exist (1 image"));
    CHECK(contains(e, "Logo"));
    Json no_source = textured(triangle_gltf(), {{"bufferView", 4}, {"mimeType", "image/png"}});
    no_source["textures"][0].erase("source");
    std::vector<std::string> warnings;
    CHECK_FALSE(load_doc(dir, no_source, nullptr, &warnings).materials[0].base_color_texture);
    REQUIRE(warnings.size() == 1);
    CHECK(contains(warnings[0], "textures[0] has no source image"));
    CHECK(contains(warnings[0], "material 'Logo' is drawn untextured"));
    doc = textured(triangle_gltf(), {{"uri", "missing.png"}}, {{"index", 3}});
    e = error_of([&] { load_doc(dir, doc); });
    CHECK(contains(e, "model.gltf: materials[0].pbrMetallicRoughness.baseColorTexture"));
    CHECK(contains(e, "texture 3 does not exist"));
    CHECK(contains(e, "Logo"));
    doc = textured(triangle_gltf(), {{"uri", "data:image/png;base64,%%%%"}});
    e = error_of([&] { load_doc(dir, doc); });
    CHECK(contains(e, "model.gltf"));
    CHECK(contains(e, "image"));
    // Bytes that are no image: the cache's decoder says so, naming the image and the material.
    dir.write("junk.png", "not a png at all");
    doc = textured(triangle_gltf(), {{"uri", "junk.png"}});
    e = error_of([&] { load_doc(dir, doc); });
    CHECK(contains(e, "junk.png"));
    CHECK(contains(e, "Logo"));
}

// ---- JSON scenes ----------------------------------------------------------------------------

TEST_CASE("a JSON scene's inline mesh reads uvs, and its material a texture, sampler, transform") {
    const TempDir dir;
    dir.write("img/wood.png", tiny_png(3, 3));
    const fs::path file = dir.write("scene.json", R"({
      "baryon": 1,
      "materials": {
        "checker": {"texture": "builtin:checker:4",
                    "sampler": {"wrap_s": "clamp_to_edge", "wrap_t": "mirrored_repeat",
                                "mag": "nearest", "min": "linear_mipmap_nearest"},
                    "uv_transform": {"offset": [0.5, 0.25], "rotation": 90, "scale": [2, 3]}},
        "wood": {"texture": "img/wood.png"}
      },
      "meshes": {
        "quad": {"vertices": [[0,0,0],[1,0,0],[1,1,0]], "triangles": [[0,1,2]],
                 "uvs": [[0,1],[1,1],[1,0]], "material": "checker"},
        "ball": {"sphere": {}, "material": "wood"}
      },
      "nodes": [{"mesh": "quad"}, {"mesh": "ball"}]
    })");
    const Scene scene = baryon::scene::load_json_scene(file);
    const Mesh* quad = nullptr;
    for (const Mesh& m : scene.meshes)
        if (m.name == "quad") quad = &m;
    REQUIRE(quad);
    CHECK(quad->uvs == std::vector<glm::vec2>{{0, 1}, {1, 1}, {1, 0}});
    const auto& checker = scene.materials[quad->material].base_color_texture;
    REQUIRE(checker);
    CHECK(checker.texture->width() == 4 * 64);
    CHECK(checker.sampler.wrap_s == Wrap::clamp_to_edge);
    CHECK(checker.sampler.wrap_t == Wrap::mirrored_repeat);
    CHECK(checker.sampler.mag == MagFilter::nearest);
    CHECK(checker.sampler.min == MinFilter::linear_mipmap_nearest);
    CHECK(checker.transform.offset == glm::vec2(0.5f, 0.25f));
    CHECK(checker.transform.rotation == doctest::Approx(1.5707963f));
    CHECK(checker.transform.scale == glm::vec2(2.0f, 3.0f));
    bool wood = false;
    for (const auto& m : scene.materials)
        if (m.name == "wood") {
            wood = true;
            REQUIRE(m.base_color_texture);
            CHECK(m.base_color_texture.texture->width() == 3);
            CHECK(m.base_color_texture.sampler.wrap_s == Wrap::repeat);
        }
    CHECK(wood);
}

TEST_CASE("JSON scene texture mistakes name the file and the JSON path") {
    const TempDir dir;
    const auto error_for = [&](const std::string& text) {
        const fs::path file = dir.write("bad.json", text);
        const std::string e = error_of([&] { baryon::scene::load_json_scene(file); });
        CHECK(contains(e, file.string()));
        return e;
    };
    CHECK(
        contains(error_for(R"({"baryon": 1, "meshes": {"q": {"vertices": [[0,0,0],[1,0,0],[0,1,0]],
        "triangles": [[0,1,2]], "uvs": [[0,0],[1,0]]}}, "nodes": [{"mesh": "q"}]})"),
                 "meshes.q.uvs: expected 3 texture coordinates (one per vertex), got 2"));
    CHECK(
        contains(error_for(R"({"baryon": 1, "meshes": {"q": {"vertices": [[0,0,0],[1,0,0],[0,1,0]],
        "triangles": [[0,1,2]], "uvs": [[0,0],[1,0],[0,"a"]]}}, "nodes": [{"mesh": "q"}]})"),
                 "meshes.q.uvs[2][1]"));
    CHECK(contains(error_for(R"({"baryon": 1, "meshes": {"c": {"cube": {}, "uvs": []}}})"),
                   "meshes.c.uvs"));
    CHECK(contains(error_for(R"({"baryon": 1, "materials": {"m": {"texture": "builtin:checker:4",
        "sampler": {"wrap_s": "clamp"}}}})"),
                   "materials.m.sampler.wrap_s: unknown wrap_s \"clamp\""));
    CHECK(contains(error_for(R"({"baryon": 1, "materials": {"m": {"texture": "builtin:checker:4",
        "sampler": {"minify": "linear"}}}})"),
                   "materials.m.sampler: unknown key \"minify\""));
    CHECK(contains(error_for(R"({"baryon": 1, "materials": {"m": {"sampler": {}}}})"),
                   "materials.m.sampler: \"sampler\" needs a \"texture\""));
    CHECK(contains(error_for(R"({"baryon": 1, "materials": {"m": {"texture": "nope.png"}}})"),
                   "materials.m.texture"));
    CHECK(contains(error_for(R"({"baryon": 1, "materials": {"m": {"texture": "builtin:checker:4",
        "uv_transform": {"scale": [1]}}}})"),
                   "materials.m.uv_transform.scale: expected an array of 2 numbers"));
}

TEST_CASE("a JSON scene and the OBJ files it names share one texture cache") {
    const TempDir dir;
    dir.write("t.png", tiny_png());
    dir.write("m.mtl", "newmtl a\nmap_Kd t.png\n");
    dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    const fs::path file = dir.write("scene.json", R"({
      "baryon": 1,
      "materials": {"direct": {"texture": "t.png"}},
      "meshes": {"one": {"file": "m.obj"}, "two": {"file": "m.obj"},
                 "q": {"cube": {}, "material": "direct"}},
      "nodes": [{"mesh": "one"}, {"mesh": "two"}, {"mesh": "q"}]
    })");
    const Scene scene = baryon::scene::load_scene(file);
    std::vector<const baryon::raster::Texture*> textures;
    for (const auto& m : scene.materials)
        if (m.base_color_texture) textures.push_back(m.base_color_texture.texture.get());
    REQUIRE(textures.size() == 3);
    CHECK(textures[0] == textures[1]);
    CHECK(textures[1] == textures[2]);
}
