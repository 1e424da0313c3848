// load_gltf: the real-world files of the assimp test models (valid ones load and flatten, broken
// ones are refused with a message naming the file and the fault), truncated files, and small
// generated files for the things those do not show (deep hierarchies, strips and fans, strides,
// normalised colours, instancing, absurd counts). Generated files go to a fresh folder per test.
#include <doctest/doctest.h>

#include <unistd.h>
#include "error_text.h"
#include "temp_dir.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenegraph/animation.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/gltf.h"

namespace fs = std::filesystem;
using baryon::scene::CameraNode;
using baryon::scene::Flattened;
using baryon::scene::load_gltf;
using baryon::scene::Mesh;
using baryon::scene::MeshId;
using baryon::scene::NodeId;
using baryon::scene::Scene;

using baryon::test::contains;
using baryon::test::error_of;

namespace {

const fs::path kModels = "/usr/share/assimp/models/glTF2";

// The assimp test models come from the Debian package assimp-testmodels; without it the tests
// that need them say so and pass.
bool have_models() {
    if (fs::is_directory(kModels)) return true;
    MESSAGE("skipped: " << kModels.string() << " is missing (install assimp-testmodels)");
    return false;
}

using baryon::test::TempDir;

std::string read_bytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count_containing(const std::vector<std::string>& lines, const std::string& part) {
    return static_cast<std::size_t>(std::count_if(
        lines.begin(), lines.end(), [&](const std::string& line) { return contains(line, part); }));
}

glm::vec3 geometric_normal(const Mesh& mesh, std::size_t t) {
    const glm::uvec3& tri = mesh.triangles[t];
    const glm::vec3& p1 = mesh.positions[tri.x];
    return glm::cross(mesh.positions[tri.y] - p1, mesh.positions[tri.z] - p1);
}

std::size_t triangle_count(const Scene& scene) {
    return baryon::scene::flatten(scene).soup.triangle_count();
}

// The depth of the deepest node below the roots (a root alone is 1), without recursion.
std::size_t hierarchy_depth(const Scene& scene) {
    std::size_t deepest = 0;
    std::vector<std::pair<NodeId, std::size_t>> stack;
    for (const NodeId root : scene.roots) stack.emplace_back(root, 1);
    while (!stack.empty()) {
        const auto [node, depth] = stack.back();
        stack.pop_back();
        deepest = std::max(deepest, depth);
        for (const NodeId child : scene.nodes[node].children) stack.emplace_back(child, depth + 1);
    }
    return deepest;
}

// ---------------------------------------------------------------------------------------------
// Writing glTF files.

std::string base64(const std::string& bytes) {
    static const char* const digits =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const auto n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]) << 16 |
                                                  static_cast<unsigned char>(bytes[i + 1]) << 8 |
                                                  static_cast<unsigned char>(bytes[i + 2]));
        for (int k = 3; k >= 0; --k) out += digits[(n >> (6 * k)) & 63];
    }
    if (i < bytes.size()) {
        const bool two = i + 1 < bytes.size();
        const auto n =
            static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]) << 16 |
                                       (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0));
        out += digits[(n >> 18) & 63];
        out += digits[(n >> 12) & 63];
        out += two ? digits[(n >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

// The bytes of one glTF buffer, each block 4-byte aligned as glTF wants.
struct Bytes {
    std::string data;

    template <typename T>
    std::size_t add(const std::vector<T>& values) {
        while (data.size() % 4 != 0) data.push_back('\0');
        const std::size_t offset = data.size();
        data.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
        return offset;
    }

    // The buffer as a JSON object with the data embedded in a data URI.
    std::string embedded() const {
        return R"({"byteLength":)" + std::to_string(data.size()) +
               R"(,"uri":"data:application/octet-stream;base64,)" + base64(data) + "\"}";
    }
};

std::string number(std::size_t n) {
    return std::to_string(n);
}

// A .glb: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros) if any.
std::string glb(std::string json, std::string bin) {
    while (json.size() % 4 != 0) json += ' ';
    while (bin.size() % 4 != 0) bin += '\0';
    std::string out = "glTF";
    const auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    const auto total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
    u32(2);
    u32(static_cast<std::uint32_t>(total));
    u32(static_cast<std::uint32_t>(json.size()));
    u32(0x4E4F534Au);
    out += json;
    if (!bin.empty()) {
        u32(static_cast<std::uint32_t>(bin.size()));
        u32(0x004E4942u);
        out += bin;
    }
    return out;
}

const std::string kAsset = R"("asset":{"version":"2.0"})";

// One node with one mesh of one primitive. `accessors`, `views` and `primitive` are JSON text;
// the single buffer is `bytes`, embedded.
std::string one_primitive(const std::string& accessors, const std::string& views,
                          const std::string& primitive, const Bytes& bytes) {
    return "{" + kAsset + R"(,"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)" +
           R"("meshes":[{"name":"m","primitives":[)" + primitive + "]}]," + R"("accessors":[)" +
           accessors + R"(],"bufferViews":[)" + views + R"(],"buffers":[)" + bytes.embedded() +
           "]}";
}

std::string view_json(std::size_t offset, std::size_t length, std::size_t stride = 0) {
    return R"({"buffer":0,"byteOffset":)" + number(offset) + R"(,"byteLength":)" + number(length) +
           (stride ? R"(,"byteStride":)" + number(stride) : "") + "}";
}

std::string accessor_json(int view, std::size_t count, const char* type, int component,
                          std::size_t offset = 0, bool normalized = false) {
    return R"({"bufferView":)" + std::to_string(view) + R"(,"byteOffset":)" + number(offset) +
           R"(,"count":)" + number(count) + R"(,"type":")" + type + R"(","componentType":)" +
           std::to_string(component) + (normalized ? R"(,"normalized":true)" : "") + "}";
}

constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;

// One triangle in the z = 0 plane, counter-clockwise seen from +Z, as positions for a buffer.
const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

// A file with `kTriangle` as the mesh and `nodes` (JSON array text) as the hierarchy; the scene
// has `roots` (JSON array text).
std::string triangle_with_nodes(const std::string& nodes, const std::string& roots) {
    Bytes bytes;
    bytes.add(kTriangle);
    return "{" + kAsset + R"(,"scene":0,"scenes":[{"nodes":)" + roots + "}],\"nodes\":" + nodes +
           R"(,"meshes":[{"name":"tri","primitives":[{"attributes":{"POSITION":0}}]}],)" +
           R"("accessors":[)" + accessor_json(0, 3, "VEC3", kFloat) + R"(],"bufferViews":[)" +
           view_json(0, 36) + R"(],"buffers":[)" + bytes.embedded() + "]}";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Real-world files.

TEST_CASE(
    "2CylinderEngine.glb loads with a hierarchy deeper than 3 and meshes instanced by "
    "several nodes") {
    if (!have_models()) return;
    std::vector<std::string> warnings;
    const Scene scene =
        load_gltf(kModels / "2CylinderEngine-glTF-Binary/2CylinderEngine.glb", {}, &warnings);
    CHECK(warnings.empty());
    CHECK(hierarchy_depth(scene) > 3);
    // The file has 82 nodes, 29 meshes of 34 triangle primitives; one mesh is used by 20 nodes.
    CHECK(scene.nodes.size() == 82);
    CHECK(scene.meshes.size() == 34);
    std::vector<std::size_t> users(scene.meshes.size(), 0);
    for (const auto& node : scene.nodes)
        for (const MeshId m : node.meshes) ++users[m];
    CHECK(*std::max_element(users.begin(), users.end()) > 1);
    const Flattened flat = baryon::scene::flatten(scene);
    CHECK(flat.soup.triangle_count() > 0);
    CHECK(flat.instances.size() > scene.meshes.size());
    CHECK(flat.soup.normals.size() == flat.soup.positions.size());
}

TEST_CASE(
    "BoxTextured as .gltf, .glb and embedded .gltf gives the same 12 triangles with uvs and its "
    "211 x 211 logo bound with the file's sampler") {
    if (!have_models()) return;
    for (const char* file :
         {"BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-glTF-Binary/BoxTextured.glb",
          "BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
        CAPTURE(file);
        std::vector<std::string> warnings;
        const Scene scene = load_gltf(kModels / file, {}, &warnings);
        CHECK(triangle_count(scene) == 12);
        CHECK(warnings.empty());
        REQUIRE(scene.materials.size() == 1);
        CHECK(scene.materials[0].name == "Texture");
        const baryon::raster::TextureBinding& logo = scene.materials[0].base_color_texture;
        REQUIRE(logo);
        CHECK(logo.texture->width() == 211);
        CHECK(logo.texture->height() == 211);
        // The .gltf's sampler says MIRRORED_REPEAT and CLAMP_TO_EDGE, the other two REPEAT.
        const bool separate = std::string(file) == "BoxTextured-glTF/BoxTextured.gltf";
        CHECK(logo.sampler.wrap_s ==
              (separate ? baryon::raster::Wrap::mirrored_repeat : baryon::raster::Wrap::repeat));
        CHECK(logo.sampler.wrap_t ==
              (separate ? baryon::raster::Wrap::clamp_to_edge : baryon::raster::Wrap::repeat));
        CHECK(logo.sampler.mag == baryon::raster::MagFilter::linear);
        CHECK(logo.sampler.min == baryon::raster::MinFilter::nearest_mipmap_linear);
        // TEXCOORD_0 only; the file's u runs to 6 (its faces repeat the image).
        for (const Mesh& m : scene.meshes) {
            CHECK(m.uvs.size() == m.vertex_count());
            CHECK(m.uvs1.empty());
        }
    }
}

TEST_CASE(
    "TextureTransformTest's materials carry KHR_texture_transform's offset, rotation, scale") {
    if (!have_models()) return;
    const Scene scene = load_gltf(kModels / "textureTransform/TextureTransformTest.gltf");
    int offset = 0, rotated = 0, scaled = 0;
    for (const auto& m : scene.materials) {
        const auto& t = m.base_color_texture.transform;
        offset += t.offset != glm::vec2(0.0f);
        rotated += t.rotation != 0.0f;
        scaled += t.scale != glm::vec2(1.0f);
    }
    CHECK(offset > 0);
    CHECK(rotated > 0);
    CHECK(scaled > 0);
}

TEST_CASE("Cameras.gltf yields a perspective and an orthographic camera node") {
    if (!have_models()) return;
    const Scene scene = load_gltf(kModels / "cameras/Cameras.gltf");
    REQUIRE(scene.cameras.size() == 2);
    const CameraNode& perspective = scene.cameras[0];
    CHECK(perspective.node == 1);
    CHECK(perspective.name == "node_1");  // the camera has no name, so its node's
    CHECK(perspective.projection == baryon::raster::Projection::perspective);
    CHECK(perspective.yfov_degrees == doctest::Approx(0.7 * 180.0 / 3.141592653589793));
    REQUIRE(perspective.aspect);
    CHECK(*perspective.aspect == doctest::Approx(1.0f));
    CHECK(perspective.znear == doctest::Approx(0.01f));
    REQUIRE(perspective.zfar);
    CHECK(*perspective.zfar == doctest::Approx(100.0f));
    const CameraNode& orthographic = scene.cameras[1];
    CHECK(orthographic.node == 2);
    CHECK(orthographic.projection == baryon::raster::Projection::orthographic);
    CHECK(orthographic.xmag == doctest::Approx(1.0f));
    CHECK(orthographic.ymag == doctest::Approx(1.0f));
    // The camera sits at its node's translation.
    const baryon::raster::Camera camera =
        baryon::scene::camera_from_node(scene, perspective, glm::vec3(0), glm::vec3(1));
    CHECK(camera.eye.x == doctest::Approx(0.5f));
    CHECK(camera.eye.y == doctest::Approx(0.5f));
    CHECK(camera.eye.z == doctest::Approx(3.0f));
    CHECK(triangle_count(scene) == 2);
}

TEST_CASE(
    "every Mesh_PrimitiveMode file loads: strips, fans and lists give 2 triangles facing "
    "+Z, points and lines are skipped with one warning") {
    if (!have_models()) return;
    // From the folder's README: 00-03 and 07-10 are points, lines, line loops and line strips;
    // 04 and 11 are strips, 05 and 12 fans, 06 and 13-15 triangle lists (13-15 with int, byte and
    // short indices), each drawing one quad of 2 triangles.
    const fs::path folder = kModels / "glTF-Asset-Generator/Mesh_PrimitiveMode";
    for (int i = 0; i <= 15; ++i) {
        const std::string name =
            std::string("Mesh_PrimitiveMode_") + (i < 10 ? "0" : "") + std::to_string(i) + ".gltf";
        CAPTURE(name);
        std::vector<std::string> warnings;
        const Scene scene = load_gltf(folder / name, {}, &warnings);
        const bool skipped = i <= 3 || (i >= 7 && i <= 10);
        if (skipped) {
            CHECK(scene.meshes.empty());
            REQUIRE(warnings.size() == 1);
            CHECK(contains(warnings[0], "skipped 1 primitive drawn as points or lines"));
            CHECK(triangle_count(scene) == 0);
        } else {
            CHECK(warnings.empty());
            REQUIRE(scene.meshes.size() == 1);
            const Mesh& mesh = scene.meshes[0];
            CHECK(mesh.triangle_count() == 2);
            for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
                CHECK(geometric_normal(mesh, t).z > 0);
            CHECK(triangle_count(scene) == 2);
        }
    }
}

TEST_CASE("broken files are refused with a message naming the file and the fault") {
    if (!have_models()) return;
    struct Case {
        const char* file;
        std::vector<const char*> says;
    };
    const std::vector<Case> cases = {
        {"IndexOutOfRange/IndexOutOfRange.gltf",
         {"meshes[0] 'Mesh' primitives[0]", "accessors[0]", "index 255", "out of range"}},
        {"IndexOutOfRange/AllIndicesOutOfRange.gltf", {"accessors[0]", "index 65535"}},
        {"MissingBin/BoxTextured.gltf", {"buffers[0]", "BoxTextured0.bin", "no such file"}},
        {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
         {"meshes[0] 'Mesh'", "POSITION", "accessors[2]", "not finite"}},
        {"SchemaFailures/sceneWrongType.gltf", {"scene: expected an index", "\"hello\""}},
        {"TestNoRootNode/NoScene.gltf", {"has no scene"}},
        {"wrongTypes/badArray.gltf", {"meshes[0].primitives: expected an array"}},
        {"wrongTypes/badExtension.gltf",
         {"baseColorTexture.extensions.KHR_texture_transform: expected an object"}},
        {"wrongTypes/badNumber.gltf", {"normalTexture.scale: expected a number"}},
        {"wrongTypes/badObject.gltf", {"pbrMetallicRoughness: expected an object"}},
        {"wrongTypes/badString.gltf", {"scenes[0].name: expected a string"}},
        {"wrongTypes/badUint.gltf", {"baseColorTexture.index: expected an index", "-1"}},
        {"draco/2CylinderEngine.gltf", {"Draco", "not supported"}},
    };
    for (const Case& c : cases) {
        CAPTURE(c.file);
        const fs::path file = kModels / c.file;
        const std::string message = error_of([&] { load_gltf(file); });
        CAPTURE(message);
        CHECK(message.starts_with(file.string() + ": "));
        for (const char* part : c.says) CHECK(contains(message, part));
    }
}

TEST_CASE("RecursiveNodes.gltf is refused as a node cycle naming the nodes") {
    if (!have_models()) return;
    const fs::path file = kModels / "RecursiveNodes/RecursiveNodes.gltf";
    const std::string message = error_of([&] {
        const Scene scene = load_gltf(file);
        baryon::scene::flatten(scene);  // should it ever load, flattening must refuse it
    });
    CAPTURE(message);
    CHECK(contains(message, "cycle"));
    CHECK(contains(message, "nodes[0]"));
    CHECK(contains(message, "nodes[1]"));
}

TEST_CASE("SceneWithoutNodes.gltf loads as a scene with no roots") {
    if (!have_models()) return;
    std::vector<std::string> warnings;
    const Scene scene = load_gltf(kModels / "TestNoRootNode/SceneWithoutNodes.gltf", {}, &warnings);
    CHECK(scene.roots.empty());
    CHECK(scene.nodes.empty());
    CHECK(warnings.empty());
    CHECK(triangle_count(scene) == 0);
}

TEST_CASE("zero-byte .gltf and .glb files are refused as empty") {
    TempDir dir;
    for (const char* name : {"empty.gltf", "empty.glb"}) {
        const fs::path file = dir.write(name, "");
        const std::string message = error_of([&] { load_gltf(file); });
        CHECK(message == file.string() + ": the file is empty");
    }
}

TEST_CASE("a missing file or a folder cannot be opened") {
    TempDir dir;
    CHECK(contains(error_of([&] { load_gltf(dir.path() / "nowhere.gltf"); }), "cannot open"));
    fs::create_directory(dir.path() / "folder.glb");
    CHECK(contains(error_of([&] { load_gltf(dir.path() / "folder.glb"); }), "cannot open"));
}

TEST_CASE("every valid file truncated at 1, 12, 20, half and all but one byte is refused") {
    if (!have_models()) return;
    const std::vector<fs::path> files = {
        kModels / "2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
        kModels / "BoxTextured-glTF/BoxTextured.gltf",
        kModels / "BoxTextured-glTF-Binary/BoxTextured.glb",
        kModels / "BoxTextured-glTF-Embedded/BoxTextured.gltf",
        kModels / "cameras/Cameras.gltf",
        kModels / "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf",
        kModels / "TestNoRootNode/SceneWithoutNodes.gltf",
    };
    for (const fs::path& original : files) {
        TempDir dir;
        // The external files beside it, so that only the truncation is wrong.
        for (const auto& entry : fs::directory_iterator(original.parent_path()))
            fs::copy_file(entry.path(), dir.path() / entry.path().filename());
        std::string bytes = read_bytes(original);
        // Trailing white space is not content: a .gltf without its final newline is whole.
        const bool text = original.extension() == ".gltf";
        std::size_t length = bytes.size();
        while (text && length > 0 && std::isspace(static_cast<unsigned char>(bytes[length - 1])))
            --length;
        for (const std::size_t cut :
             {std::size_t{1}, std::size_t{12}, std::size_t{20}, length / 2, length - 1}) {
            CAPTURE(original.string());
            CAPTURE(cut);
            const fs::path file = dir.write(original.filename().string(), bytes.substr(0, cut));
            const std::string message = error_of([&] { load_gltf(file); });
            CAPTURE(message);
            CHECK(message.starts_with(file.string() + ": "));
        }
    }
}

TEST_CASE("a truncated external .bin or BIN chunk is refused") {
    if (!have_models()) return;
    TempDir dir;
    const fs::path folder = kModels / "BoxTextured-glTF";
    for (const auto& entry : fs::directory_iterator(folder))
        fs::copy_file(entry.path(), dir.path() / entry.path().filename());
    const std::string bin = read_bytes(folder / "BoxTextured0.bin");
    dir.write("BoxTextured0.bin", bin.substr(0, bin.size() / 2));
    const std::string message = error_of([&] { load_gltf(dir.path() / "BoxTextured.gltf"); });
    CAPTURE(message);
    CHECK(contains(message, "BoxTextured.gltf: "));
    CHECK(contains(message, "BoxTextured0.bin"));

    // A .glb whose BIN chunk is too short for its buffer.
    Bytes bytes;
    bytes.add(kTriangle);
    const std::string json = "{" + kAsset +
                             R"(,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
                             R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                             R"("accessors":[)" +
                             accessor_json(0, 3, "VEC3", kFloat) + R"(],"bufferViews":[)" +
                             view_json(0, 36) + R"(],"buffers":[{"byteLength":36}]})";
    CHECK(triangle_count(load_gltf(dir.write("whole.glb", glb(json, bytes.data)))) == 1);
    const fs::path cut = dir.write("cut.glb", glb(json, bytes.data.substr(0, 20)));
    CHECK(contains(error_of([&] { load_gltf(cut); }), "cut.glb: "));
}

// ---------------------------------------------------------------------------------------------
// Generated files.

TEST_CASE("a 100 000-level node chain loads and flattens, the leaf placed by every translation") {
    constexpr std::size_t kDepth = 100000;
    // Each node moves its child by 2^-10 along x: exactly representable, and so is every sum, so
    // the leaf's world position is exact.
    std::string nodes = "[";
    for (std::size_t i = 0; i < kDepth; ++i) {
        nodes += i ? "," : "";
        nodes += R"({"translation":[0.0009765625,0,0])";
        nodes += i + 1 < kDepth ? R"(,"children":[)" + number(i + 1) + "]}" : R"(,"mesh":0})";
    }
    nodes += "]";
    TempDir dir;
    const fs::path file = dir.write("chain.gltf", triangle_with_nodes(nodes, "[0]"));
    const Scene scene = load_gltf(file);
    CHECK(scene.nodes.size() == kDepth);
    CHECK(hierarchy_depth(scene) == kDepth);
    const Flattened flat = baryon::scene::flatten(scene);
    REQUIRE(flat.soup.triangle_count() == 1);
    CHECK(flat.instances[0].path.size() == kDepth);
    const float x = static_cast<float>(kDepth) / 1024.0f;
    CHECK(flat.soup.positions[0] == glm::vec3(x, 0, 0));
    CHECK(flat.soup.positions[1] == glm::vec3(x + 1, 0, 0));
}

TEST_CASE(
    "a TRIANGLE_STRIP quad and a TRIANGLE_FAN quad each give 2 triangles facing the same "
    "way") {
    TempDir dir;
    // Strip order zig-zags (0,0) (1,0) (0,1) (1,1); fan order goes round (0,0) (1,0) (1,1) (0,1).
    const std::vector<std::pair<int, std::vector<float>>> quads = {
        {5, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}},
        {6, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}},
    };
    for (const auto& quad : quads) {
        const int mode = quad.first;
        const std::vector<float>& positions = quad.second;
        CAPTURE(mode);
        Bytes bytes;
        bytes.add(positions);
        const fs::path file = dir.write(
            "quad" + std::to_string(mode) + ".gltf",
            one_primitive(accessor_json(0, 4, "VEC3", kFloat), view_json(0, 48),
                          R"({"attributes":{"POSITION":0},"mode":)" + std::to_string(mode) + "}",
                          bytes));
        const Scene scene = load_gltf(file);
        REQUIRE(scene.meshes.size() == 1);
        const Mesh& mesh = scene.meshes[0];
        REQUIRE(mesh.triangle_count() == 2);
        float area = 0;
        for (std::size_t t = 0; t < 2; ++t) {
            const glm::vec3 n = geometric_normal(mesh, t);
            CHECK(n.z > 0);  // counter-clockwise from +Z, as the strip or fan is
            area += 0.5f * glm::length(n);
        }
        CHECK(area == doctest::Approx(1.0f));  // the two triangles cover the unit square
        CHECK(mesh.name == "m/0");
    }
}

TEST_CASE("interleaved attributes are read through byteOffset and byteStride") {
    // Per vertex: position (12 bytes), normal (12), colour as 4 normalised bytes (4), padding (4):
    // 32 bytes apart. The view starts 8 bytes into the buffer.
    struct Vertex {
        float position[3];
        float normal[3];
        std::uint8_t color[4];
        std::uint32_t padding;
    };
    static_assert(sizeof(Vertex) == 32);
    std::vector<Vertex> vertices = {{{0, 0, 0}, {0, 0, 2}, {255, 0, 0, 7}, 0xFFFFFFFF},
                                    {{1, 0, 0}, {0, 0, 3}, {0, 255, 0, 7}, 0xFFFFFFFF},
                                    {{0, 1, 0}, {0, 0, 4}, {0, 0, 51, 7}, 0xFFFFFFFF}};
    Bytes bytes;
    bytes.add(std::vector<std::uint32_t>{0xDEADBEEF, 0xDEADBEEF});
    bytes.add(vertices);
    const std::string accessors = accessor_json(0, 3, "VEC3", kFloat, 0) + "," +
                                  accessor_json(0, 3, "VEC3", kFloat, 12) + "," +
                                  accessor_json(0, 3, "VEC4", kUnsignedByte, 24, true);
    TempDir dir;
    const fs::path file =
        dir.write("interleaved.gltf",
                  one_primitive(accessors, view_json(8, 96, 32),
                                R"({"attributes":{"POSITION":0,"NORMAL":1,"COLOR_0":2}})", bytes));
    const Scene scene = load_gltf(file);
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& mesh = scene.meshes[0];
    REQUIRE(mesh.vertex_count() == 3);
    CHECK(mesh.positions == std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    CHECK(mesh.normals == std::vector<glm::vec3>(3, glm::vec3(0, 0, 1)));  // normalised
    REQUIRE(mesh.colors.size() == 3);
    CHECK(mesh.colors[0] == glm::vec3(1, 0, 0));
    CHECK(mesh.colors[1] == glm::vec3(0, 1, 0));
    CHECK(mesh.colors[2].z == doctest::Approx(0.2f));  // alpha ignored
}

TEST_CASE(
    "normalised UNSIGNED_BYTE and UNSIGNED_SHORT COLOR_0 read as value / 255 and / 65535; "
    "unnormalised ones are refused") {
    TempDir dir;
    const std::vector<std::uint8_t> bytes3 = {255, 128, 0, 0, 51, 255, 10, 20, 30};
    const std::vector<std::uint16_t> shorts3 = {65535, 0, 13107, 0, 0, 0, 1, 2, 3};
    for (const int component : {kUnsignedByte, kUnsignedShort}) {
        CAPTURE(component);
        Bytes bytes;
        bytes.add(kTriangle);
        const std::size_t at = component == kUnsignedByte ? bytes.add(bytes3) : bytes.add(shorts3);
        const std::size_t length = component == kUnsignedByte ? 9 : 18;
        const auto model = [&](bool normalized) {
            return one_primitive(accessor_json(0, 3, "VEC3", kFloat) + "," +
                                     accessor_json(1, 3, "VEC3", component, 0, normalized),
                                 view_json(0, 36) + "," + view_json(at, length),
                                 R"({"attributes":{"POSITION":0,"COLOR_0":1}})", bytes);
        };
        const Scene scene = load_gltf(dir.write("colors.gltf", model(true)));
        REQUIRE(scene.meshes.size() == 1);
        // Without normals the mesh is faceted, which keeps each corner's colour in order.
        const Mesh& mesh = scene.meshes[0];
        REQUIRE(mesh.colors.size() == 3);
        if (component == kUnsignedByte) {
            CHECK(mesh.colors[0] == glm::vec3(1.0f, 128 / 255.0f, 0.0f));
            CHECK(mesh.colors[1] == glm::vec3(0.0f, 51 / 255.0f, 1.0f));
        } else {
            CHECK(mesh.colors[0] == glm::vec3(1.0f, 0.0f, 13107 / 65535.0f));
        }
        const fs::path raw = dir.write("raw.gltf", model(false));
        CHECK(contains(error_of([&] { load_gltf(raw); }), "must be normalized"));
    }
}

TEST_CASE("an accessor claiming 4 billion elements fails at once, before allocating") {
    Bytes bytes;
    bytes.add(kTriangle);
    TempDir dir;
    const fs::path file = dir.write(
        "huge.gltf", one_primitive(accessor_json(0, 4000000000u, "VEC3", kFloat), view_json(0, 36),
                                   R"({"attributes":{"POSITION":0}})", bytes));
    const auto start = std::chrono::steady_clock::now();
    const std::string message = error_of([&] { load_gltf(file); });
    const auto elapsed = std::chrono::steady_clock::now() - start;
    CAPTURE(message);
    CHECK(contains(message, "accessors[0]"));
    CHECK(contains(message, "4000000000 elements"));
    CHECK(contains(message, "do not fit"));
    CHECK(elapsed < std::chrono::seconds(1));

    // The same with a stride that would overflow 64 bits if multiplied out.
    const fs::path strided =
        dir.write("strided.gltf",
                  one_primitive(accessor_json(0, 18446744073709551615u, "VEC3", kFloat),
                                view_json(0, 36, 252), R"({"attributes":{"POSITION":0}})", bytes));
    CHECK(contains(error_of([&] { load_gltf(strided); }), "do not fit"));
}

TEST_CASE("an accessor reaching past its buffer view, or a view past its buffer, is refused") {
    Bytes bytes;
    bytes.add(kTriangle);
    TempDir dir;
    const auto model = [&](std::size_t accessor_offset, std::size_t view_length) {
        return one_primitive(accessor_json(0, 3, "VEC3", kFloat, accessor_offset),
                             view_json(0, view_length), R"({"attributes":{"POSITION":0}})", bytes);
    };
    CHECK(contains(error_of([&] { load_gltf(dir.write("a.gltf", model(4, 36))); }),
                   "do not fit in bufferViews[0]"));
    CHECK(contains(error_of([&] { load_gltf(dir.write("b.gltf", model(0, 40))); }),
                   "bufferViews[0]: 40 bytes from byte 0 do not fit in buffers[0] (36 bytes)"));
    CHECK(triangle_count(load_gltf(dir.write("c.gltf", model(0, 36)))) == 1);
}

TEST_CASE("glTF 1.0 is refused saying that only 2.0 is supported") {
    TempDir dir;
    const std::vector<std::string> files = {
        R"({"asset":{"version":"1.0"},"scenes":{"s":{"nodes":[]}},"scene":"s"})",
        R"({"scenes":{"defaultScene":{"nodes":["node_1"]}},"nodes":{"node_1":{}}})",
        R"({"asset":{"version":1},"scenes":{}})",
    };
    for (std::size_t i = 0; i < files.size(); ++i) {
        const fs::path file = dir.write("old" + std::to_string(i) + ".gltf", files[i]);
        const std::string message = error_of([&] { load_gltf(file); });
        CAPTURE(message);
        CHECK(contains(message, "glTF 1.0 is not supported, only glTF 2.0"));
    }
    if (!have_models()) return;
    // The assimp models of glTF 1.0, text and binary.
    for (const char* old :
         {"BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-glTF-Binary/BoxTextured.glb"}) {
        const fs::path file = kModels.parent_path() / "glTF" / old;
        if (!fs::exists(file)) continue;
        CHECK(contains(error_of([&] { load_gltf(file); }), "glTF 1.0 is not supported"));
    }
}

TEST_CASE("a mesh used by two nodes is stored once and instanced twice") {
    TempDir dir;
    const fs::path file = dir.write(
        "twice.gltf",
        triangle_with_nodes(
            R"([{"mesh":0,"translation":[-2,0,0]},{"mesh":0,"translation":[2,0,0]}])", "[0,1]"));
    const Scene scene = load_gltf(file);
    REQUIRE(scene.meshes.size() == 1);
    CHECK(scene.nodes[0].meshes == std::vector<MeshId>{0});
    CHECK(scene.nodes[1].meshes == std::vector<MeshId>{0});
    const Flattened flat = baryon::scene::flatten(scene);
    REQUIRE(flat.instances.size() == 2);
    CHECK(flat.soup.positions[0] == glm::vec3(-2, 0, 0));
    CHECK(flat.soup.positions[3] == glm::vec3(2, 0, 0));
}

TEST_CASE("a node under two parents is drawn once per path") {
    TempDir dir;
    const fs::path file =
        dir.write("shared.gltf",
                  triangle_with_nodes(R"([{"children":[2],"translation":[0,5,0]},{"children":[2]},)"
                                      R"({"mesh":0}])",
                                      "[0,1]"));
    CHECK(baryon::scene::flatten(load_gltf(file)).instances.size() == 2);
}

TEST_CASE("matrix and TRS nodes give the same world positions, rotation read as x, y, z, w") {
    // T (1, 2, 3) * R (90 degrees about +Z) * S (2, 2, 2), once as TRS and once as the
    // column-major matrix: columns (0,2,0), (-2,0,0), (0,0,2), (1,2,3).
    const float h = std::sqrt(0.5f);
    const std::string trs = R"({"mesh":0,"translation":[1,2,3],"rotation":[0,0,)" +
                            std::to_string(h) + "," + std::to_string(h) + R"(],"scale":[2,2,2]})";
    const std::string matrix = R"({"mesh":0,"matrix":[0,2,0,0, -2,0,0,0, 0,0,2,0, 1,2,3,1]})";
    TempDir dir;
    const Flattened a = baryon::scene::flatten(
        load_gltf(dir.write("trs.gltf", triangle_with_nodes("[" + trs + "]", "[0]"))));
    const Flattened b = baryon::scene::flatten(
        load_gltf(dir.write("matrix.gltf", triangle_with_nodes("[" + matrix + "]", "[0]"))));
    REQUIRE(a.soup.positions.size() == 3);
    REQUIRE(b.soup.positions.size() == 3);
    for (std::size_t i = 0; i < 3; ++i) {
        CAPTURE(i);
        CHECK(glm::length(a.soup.positions[i] - b.soup.positions[i]) < 1e-5f);
    }
    // (1, 0, 0) is scaled to (2, 0, 0), turned to (0, 2, 0) and moved to (1, 4, 3).
    CHECK(glm::length(b.soup.positions[1] - glm::vec3(1, 4, 3)) < 1e-6f);
}

TEST_CASE("a primitive without normals gets flat normals, one facet per triangle") {
    // A quad folded along its diagonal: two triangles sharing two vertices, at right angles.
    Bytes bytes;
    bytes.add(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 1, 1, 1});
    bytes.add(std::vector<std::uint16_t>{0, 1, 2, 1, 3, 2});
    TempDir dir;
    const fs::path file = dir.write(
        "folded.gltf", one_primitive(accessor_json(0, 4, "VEC3", kFloat) + "," +
                                         accessor_json(1, 6, "SCALAR", kUnsignedShort),
                                     view_json(0, 48) + "," + view_json(48, 12),
                                     R"({"attributes":{"POSITION":0},"indices":1})", bytes));
    const Scene scene = load_gltf(file);
    REQUIRE(scene.meshes.size() == 1);
    const Mesh& mesh = scene.meshes[0];
    REQUIRE(mesh.triangle_count() == 2);
    CHECK(mesh.vertex_count() == 6);  // no corner shared, as faceted() makes it
    for (std::size_t t = 0; t < 2; ++t) {
        const glm::vec3 facet = glm::normalize(geometric_normal(mesh, t));
        for (int k = 0; k < 3; ++k)
            CHECK(glm::length(mesh.normals[mesh.triangles[t][k]] - facet) < 1e-6f);
    }
}

TEST_CASE("zero-length normals are replaced by computed ones, with a warning") {
    Bytes bytes;
    bytes.add(kTriangle);
    bytes.add(std::vector<float>{0, 0, 1, 0, 0, 0, 0, 0, 5});
    TempDir dir;
    const fs::path file =
        dir.write("zero.gltf", one_primitive(accessor_json(0, 3, "VEC3", kFloat) + "," +
                                                 accessor_json(1, 3, "VEC3", kFloat),
                                             view_json(0, 36) + "," + view_json(36, 36),
                                             R"({"attributes":{"POSITION":0,"NORMAL":1}})", bytes));
    std::vector<std::string> warnings;
    const Scene scene = load_gltf(file, {}, &warnings);
    REQUIRE(scene.meshes.size() == 1);
    CHECK(scene.meshes[0].normals == std::vector<glm::vec3>(3, glm::vec3(0, 0, 1)));
    CHECK(count_containing(warnings, "1 zero-length normal replaced") == 1);
}

TEST_CASE("index accessors of every unsigned type are checked against the vertex count") {
    TempDir dir;
    for (const int component : {kUnsignedByte, kUnsignedShort, kUnsignedInt}) {
        CAPTURE(component);
        Bytes bytes;
        bytes.add(kTriangle);
        std::size_t size = 0;
        if (component == kUnsignedByte) {
            bytes.add(std::vector<std::uint8_t>{0, 1, 3});
            size = 3;
        } else if (component == kUnsignedShort) {
            bytes.add(std::vector<std::uint16_t>{0, 1, 3});
            size = 6;
        } else {
            bytes.add(std::vector<std::uint32_t>{0, 1, 3});
            size = 12;
        }
        const fs::path file = dir.write(
            "bad.gltf", one_primitive(accessor_json(0, 3, "VEC3", kFloat) + "," +
                                          accessor_json(1, 3, "SCALAR", component),
                                      view_json(0, 36) + "," + view_json(36, size),
                                      R"({"attributes":{"POSITION":0},"indices":1})", bytes));
        const std::string message = error_of([&] { load_gltf(file); });
        CAPTURE(message);
        CHECK(contains(message, "meshes[0] 'm' primitives[0]: indices: accessors[1]"));
        CHECK(contains(message, "index 3 (element 2) is out of range"));
    }
}

TEST_CASE("accessors of the wrong type or component type are refused naming both") {
    Bytes bytes;
    bytes.add(kTriangle);
    TempDir dir;
    const fs::path file =
        dir.write("vec2.gltf", one_primitive(accessor_json(0, 3, "VEC2", kFloat), view_json(0, 36),
                                             R"({"attributes":{"POSITION":0}})", bytes));
    const std::string message = error_of([&] { load_gltf(file); });
    CAPTURE(message);
    CHECK(contains(message, "POSITION must be VEC3 of FLOAT, not VEC2 of FLOAT"));
}

TEST_CASE("sparse accessors and Draco primitives are refused as unsupported") {
    Bytes bytes;
    bytes.add(kTriangle);
    bytes.add(std::vector<std::uint32_t>{0, 0, 0, 0});
    TempDir dir;
    const std::string sparse =
        R"({"bufferView":0,"count":3,"type":"VEC3","componentType":5126,"sparse":{"count":1,)"
        R"("indices":{"bufferView":1,"componentType":5125},"values":{"bufferView":1}}})";
    const fs::path a =
        dir.write("sparse.gltf", one_primitive(sparse, view_json(0, 36) + "," + view_json(36, 16),
                                               R"({"attributes":{"POSITION":0}})", bytes));
    CHECK(contains(error_of([&] { load_gltf(a); }), "sparse accessors are not supported"));
    const fs::path b = dir.write(
        "draco.gltf",
        one_primitive(accessor_json(0, 3, "VEC3", kFloat), view_json(0, 36),
                      R"({"attributes":{"POSITION":0},"extensions":{"KHR_draco_mesh_compression":)"
                      R"({"bufferView":0,"attributes":{"POSITION":0}}}})",
                      bytes));
    CHECK(contains(error_of([&] { load_gltf(b); }), "Draco-compressed meshes"));
}

TEST_CASE("indices out of range in the node graph are refused naming nodes[i]") {
    TempDir dir;
    const auto message = [&](const std::string& nodes, const std::string& roots) {
        return error_of([&] { load_gltf(dir.write("n.gltf", triangle_with_nodes(nodes, roots))); });
    };
    CHECK(contains(message(R"([{"children":[5]}])", "[0]"), "nodes[0]: child 5 does not exist"));
    CHECK(contains(message(R"([{"mesh":3}])", "[0]"), "nodes[0]: mesh 3 does not exist"));
    CHECK(contains(message(R"([{"camera":0}])", "[0]"), "nodes[0]: camera 0 does not exist"));
    CHECK(contains(message(R"([{}])", "[1]"), "scenes[0].nodes[0]: node 1 does not exist"));
    // tinygltf would cast 2^32 to the int 0, the first mesh.
    CHECK(contains(message(R"([{"mesh":4294967296}])", "[0]"), "nodes[0].mesh: expected an index"));
    CHECK(contains(message(R"([{"matrix":[1,0,0]}])", "[0]"), "nodes[0]: matrix needs 16 numbers"));
    CHECK(contains(message(R"([{"children":[1]},{"children":[2]},{"children":[1]}])", "[0]"),
                   "node cycle: nodes[1] 'node_1' -> nodes[2] 'node_2' -> nodes[1] 'node_1'"));
}

TEST_CASE("the scene index chooses among the file's scenes and is checked against their count") {
    Bytes bytes;
    bytes.add(kTriangle);
    const std::string file_text =
        "{" + kAsset + R"(,"scene":1,"scenes":[{"nodes":[0]},{"nodes":[0,1]}],)" +
        R"("nodes":[{"mesh":0},{"mesh":0}],)" +
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)" + R"("accessors":[)" +
        accessor_json(0, 3, "VEC3", kFloat) + R"(],"bufferViews":[)" + view_json(0, 36) +
        R"(],"buffers":[)" + bytes.embedded() + "]}";
    TempDir dir;
    const fs::path file = dir.write("scenes.gltf", file_text);
    CHECK(load_gltf(file).roots.size() == 2);  // the file's own choice, scene 1
    CHECK(load_gltf(file, 0).roots.size() == 1);
    const std::string message = error_of([&] { load_gltf(file, 2); });
    CHECK(contains(message, "scene 2 does not exist (2 scenes)"));
    CHECK(contains(error_of([&] { load_gltf(file, -1); }), "scene -1 does not exist"));
}

TEST_CASE("camera values are checked, naming cameras[i]") {
    TempDir dir;
    const auto with_camera = [&](const std::string& camera) {
        std::string text = triangle_with_nodes(R"([{"camera":0}])", "[0]");
        text.insert(text.size() - 1, R"(,"cameras":[)" + camera + "]");
        return dir.write("camera.gltf", text);
    };
    const fs::path wide =
        with_camera(R"({"type":"perspective","perspective":{"yfov":4,"znear":1}})");
    CHECK(contains(error_of([&] { load_gltf(wide); }), "cameras[0]: yfov"));
    const fs::path near =
        with_camera(R"({"type":"perspective","perspective":{"yfov":1,"znear":2,"zfar":1}})");
    CHECK(contains(error_of([&] { load_gltf(near); }), "cameras[0]: zfar"));
    const fs::path infinite = with_camera(
        R"({"name":"eye","type":"perspective","perspective":{"yfov":1.5707963,"znear":0.5}})");
    const Scene scene = load_gltf(infinite);
    REQUIRE(scene.cameras.size() == 1);
    CHECK(scene.cameras[0].name == "eye");
    CHECK(scene.cameras[0].yfov_degrees == doctest::Approx(90.0f));
    CHECK(!scene.cameras[0].zfar);  // absent: infinite
    CHECK(!scene.cameras[0].aspect);
}

TEST_CASE("materials keep their names and base colours; primitives without one share a default") {
    Bytes bytes;
    bytes.add(kTriangle);
    // Three meshes: the first with material 0, the other two without one.
    const std::string meshes = R"([{"primitives":[{"attributes":{"POSITION":0},"material":0}]},)"
                               R"({"primitives":[{"attributes":{"POSITION":0}}]},)"
                               R"({"primitives":[{"attributes":{"POSITION":0}}]}])";
    const std::string text =
        "{" + kAsset +
        R"(,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"materials":[{"name":"shiny",)"
        R"("pbrMetallicRoughness":{"baseColorFactor":[2,0.5,-1,1],"roughnessFactor":0}}],)"
        R"("meshes":)" +
        meshes + R"(,"accessors":[)" + accessor_json(0, 3, "VEC3", kFloat) +
        R"(],"bufferViews":[)" + view_json(0, 36) + R"(],"buffers":[)" + bytes.embedded() + "]}";
    TempDir dir;
    const Scene scene = load_gltf(dir.write("materials.gltf", text));
    REQUIRE(scene.materials.size() == 2);
    CHECK(scene.materials[0].name == "shiny");
    CHECK(scene.materials[0].base_color == glm::vec3(1, 0.5f, 0));  // clamped to [0, 1]
    CHECK(scene.materials[0].specular == doctest::Approx(0.5f));    // roughness 0
    CHECK(scene.materials[1].name == "default");
    REQUIRE(scene.meshes.size() == 3);
    CHECK(scene.meshes[0].material == 0);
    CHECK(scene.meshes[1].material == 1);
    CHECK(scene.meshes[2].material == 1);
    CHECK(scene.meshes[1].name == "mesh_1/0");
}

TEST_CASE("deeply nested JSON is refused instead of overflowing the stack") {
    TempDir dir;
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const fs::path file =
        dir.write("deep.gltf", "{" + kAsset + R"(,"scenes":[{}],"extras":)" + deep + "}");
    CHECK(contains(error_of([&] { load_gltf(file); }), "nested more than"));
}

TEST_CASE("a .glb written here loads like the .gltf with the same content") {
    Bytes bytes;
    bytes.add(kTriangle);
    const std::string json = "{" + kAsset +
                             R"(,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
                             R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                             R"("accessors":[)" +
                             accessor_json(0, 3, "VEC3", kFloat) + R"(],"bufferViews":[)" +
                             view_json(0, 36) + R"(],"buffers":[{"byteLength":36}]})";
    TempDir dir;
    const Scene scene = load_gltf(dir.write("tri.glb", glb(json, bytes.data)));
    REQUIRE(scene.meshes.size() == 1);
    CHECK(scene.meshes[0].positions.size() == 3);  // faceted: the same three corners
    CHECK(contains(error_of([&] { load_gltf(dir.write("text.glb", json)); }),
                   "not a binary glTF file"));
}

// ---------------------------------------------------------------------------------------------
// Animations: samplers and channels read, checked and played (scene::animate).

namespace {

// A glTF file with a triangle mesh of two morph targets at node 0, a plain node 1 under it and an
// `animations` array; key data is added as accessors 1, 2, ... (accessor 0: the positions).
struct AnimatedGltf {
    Bytes bytes;
    std::vector<std::string> accessors{accessor_json(0, 3, "VEC3", kFloat)};
    std::vector<std::string> views{view_json(0, 36)};
    std::string nodes = R"([{"mesh":0,"children":[1]},{"translation":[1,2,3]}])";

    AnimatedGltf() { bytes.add(kTriangle); }

    template <typename T>
    int add(const std::vector<T>& values, const char* type, int component,
            bool normalized = false) {
        const std::size_t offset = bytes.add(values);
        views.push_back(view_json(offset, values.size() * sizeof(T)));
        const std::size_t components = std::string(type) == "SCALAR" ? 1
                                       : std::string(type) == "VEC3" ? 3
                                                                     : 4;
        accessors.push_back(accessor_json(static_cast<int>(views.size() - 1),
                                          values.size() / components, type, component, 0,
                                          normalized));
        return static_cast<int>(accessors.size() - 1);
    }
    int floats(const std::vector<float>& values, const char* type) {
        return add(values, type, kFloat);
    }

    std::string json(const std::string& animations) const {
        const auto joined = [](const std::vector<std::string>& parts) {
            std::string out;
            for (const std::string& p : parts) out += (out.empty() ? "" : ",") + p;
            return out;
        };
        return "{" + kAsset + R"(,"scene":0,"scenes":[{"nodes":[0]}],"nodes":)" + nodes +
               R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},)" +
               R"("targets":[{"POSITION":0},{"POSITION":0}]}],"weights":[0,0]}],)" +
               R"("accessors":[)" + joined(accessors) + R"(],"bufferViews":[)" + joined(views) +
               R"(],"buffers":[)" + bytes.embedded() + R"(],"animations":)" + animations + "}";
    }
};

// One animation of one sampler (input, output, interpolation) and one channel on `node`.
std::string one_channel(int input, int output, const std::string& path, int node = 1,
                        const std::string& interpolation = "LINEAR") {
    return R"([{"name":"go","samplers":[{"input":)" + std::to_string(input) + R"(,"output":)" +
           std::to_string(output) + R"(,"interpolation":")" + interpolation +
           R"("}],"channels":[{"sampler":0,"target":{"node":)" + std::to_string(node) +
           R"(,"path":")" + path + R"("}}]}])";
}

constexpr int kByte = 5120;
constexpr int kShort = 5122;

}  // namespace

TEST_CASE("simple_skin's rotation channel turns node 2 by slerp between its keys") {
    if (!have_models()) return;
    std::vector<std::string> warnings;
    Scene scene = load_gltf(kModels / "simple_skin/simple_skin.gltf", {}, &warnings);
    // The skin is still ignored (another part of the loader); the animation is not.
    CHECK(count_containing(warnings, "animation") == 0);
    REQUIRE(scene.animations.size() == 1);
    const auto& a = scene.animations[0];
    REQUIRE(a.channels.size() == 1);
    CHECK(a.channels[0].node == 2);
    CHECK(a.channels[0].path == baryon::scene::AnimationPath::rotation);
    // Twelve keys 0.5 s apart: 0, 45, 90, 90, 45, 0, 0, -45, -90, -90, -45, 0 degrees about z
    // (written with three digits: 0.383, 0.924 and 0.707, 0.707).
    CHECK(baryon::scene::animation_duration(scene, {}) == 5.5);
    const auto angle_z = [&](double t) {
        baryon::scene::animate(scene, {}, t);
        const glm::quat q = scene.nodes[2].local.rotation;
        CHECK(std::abs(q.x) < 1e-7f);
        CHECK(std::abs(q.y) < 1e-7f);
        CHECK(glm::length(q) == doctest::Approx(1.0f));
        return 2.0 * std::atan2(double(q.z), double(q.w)) * 180.0 / 3.141592653589793;
    };
    const double key45 = 2.0 * std::atan2(0.383, 0.924) * 180.0 / 3.141592653589793;
    CHECK(angle_z(0.0) == doctest::Approx(0.0));
    CHECK(angle_z(0.5) == doctest::Approx(key45).epsilon(1e-6));
    CHECK(angle_z(0.25) == doctest::Approx(key45 / 2).epsilon(1e-5));  // slerp: half the angle
    CHECK(angle_z(1.25) == doctest::Approx(90.0).epsilon(1e-5));       // between two equal keys
    CHECK(angle_z(4.0) == doctest::Approx(-90.0).epsilon(1e-5));
    CHECK(angle_z(100.0) == doctest::Approx(0.0));  // after the last key: the last
}

TEST_CASE("AnimatedMorphCube's weights channel writes the node's two weights, lerped") {
    if (!have_models()) return;
    std::vector<std::string> warnings;
    Scene scene =
        load_gltf(kModels / "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", {},
                  &warnings);
    CHECK(warnings.empty());
    REQUIRE(scene.animations.size() == 1);
    CHECK(scene.animations[0].name == "Square");
    CHECK(baryon::scene::select_animations(scene, {std::nullopt, "Square"}).size() == 1);
    CHECK(baryon::scene::animation_duration(scene, {}) == doctest::Approx(4.19999743));
    // Keys 1 and 2 (times 1/30 and 2/30 s as floats) hold weights (0.001284, 0), (0.005064, 0).
    const double t1 = 0.03333333507180214, t2 = 0.06666667014360428;
    baryon::scene::animate(scene, {}, (t1 + t2) / 2);
    REQUIRE(scene.nodes[0].weights.size() == 2);
    CHECK(scene.nodes[0].weights[0] ==
          doctest::Approx((0.0012839989503845572 + 0.005063657183200121) / 2));
    CHECK(scene.nodes[0].weights[1] == 0.0f);
}

TEST_CASE("glTF LINEAR, STEP and CUBICSPLINE samplers load as written and play by the spec") {
    AnimatedGltf g;
    const int times = g.floats({0, 2}, "SCALAR");
    const int move = g.floats({0, 0, 0, 4, 8, 0}, "VEC3");
    // Cubic: in-tangent, value, out-tangent per key; x leaves 1 at 3 per second, reaches 5.
    const int cubic = g.floats({9, 0, 0, 1, 0, 0, 3, 0, 0, -1, 0, 0, 5, 0, 0, 9, 0, 0}, "VEC3");
    const std::string anims = R"([{"samplers":[{"input":)" + std::to_string(times) +
                              R"(,"output":)" + std::to_string(move) + R"(},{"input":)" +
                              std::to_string(times) + R"(,"output":)" + std::to_string(move) +
                              R"(,"interpolation":"STEP"},{"input":)" + std::to_string(times) +
                              R"(,"output":)" + std::to_string(cubic) +
                              R"(,"interpolation":"CUBICSPLINE"}],"channels":[)"
                              R"({"sampler":0,"target":{"node":1,"path":"translation"}},)"
                              R"({"sampler":1,"target":{"node":1,"path":"scale"}},)"
                              R"({"sampler":2,"target":{"node":0,"path":"translation"}}]}])";
    TempDir dir;
    std::vector<std::string> warnings;
    Scene scene = load_gltf(dir.write("a.gltf", g.json(anims)), {}, &warnings);
    CHECK(warnings.empty());
    REQUIRE(scene.animations.size() == 1);
    const auto& samplers = scene.animations[0].samplers;
    REQUIRE(samplers.size() == 3);
    CHECK(samplers[1].interpolation == baryon::scene::Interpolation::step);
    CHECK(samplers[2].interpolation == baryon::scene::Interpolation::cubic_spline);
    CHECK(samplers[2].values.size() == 18);
    baryon::scene::animate(scene, {}, 1.0);
    CHECK(scene.nodes[1].local.translation == glm::vec3(2, 4, 0));
    CHECK(scene.nodes[1].local.scale == glm::vec3(0));  // STEP: key 0 until t = 2
    // Hermite at u = 1/2 with an interval of 2 s: 0.5 + 2(1/8)3 + 2.5 + 2(-1/8)(-1) = 4.
    CHECK(scene.nodes[0].local.translation.x == doctest::Approx(4.0f));
    baryon::scene::animate(scene, {}, 2.0);
    CHECK(scene.nodes[1].local.scale == glm::vec3(4, 8, 0));
}

TEST_CASE("normalised integer rotations and weights are read as the spec maps them") {
    AnimatedGltf g;
    const int times = g.floats({0, 1}, "SCALAR");
    // Signed bytes: 127 is 1, -128 clamps to -1; key 1 is 180 degrees about z.
    const int rot =
        g.add(std::vector<std::int8_t>{0, 0, 0, 127, 0, 0, -128, 0}, "VEC4", kByte, true);
    const int rot16 =
        g.add(std::vector<std::int16_t>{0, 0, 0, 32767, 0, 0, 32767, 0}, "VEC4", kShort, true);
    const int weights =
        g.add(std::vector<std::uint8_t>{0, 255, 51, 0}, "SCALAR", kUnsignedByte, true);
    const int weights16 =
        g.add(std::vector<std::uint16_t>{0, 65535, 65535, 0}, "SCALAR", kUnsignedShort, true);
    TempDir dir;
    for (const int r : {rot, rot16}) {
        CAPTURE(r);
        Scene scene = load_gltf(dir.write("r.gltf", g.json(one_channel(times, r, "rotation"))));
        const auto& v = scene.animations[0].samplers[0].values;
        REQUIRE(v.size() == 8);
        CHECK(v[3] == 1.0f);
        CHECK(std::abs(v[6]) == 1.0f);
        baryon::scene::animate(scene, {}, 0.5);
        const glm::quat q = scene.nodes[1].local.rotation;
        CHECK(std::abs(q.z) == doctest::Approx(std::sqrt(0.5f)));  // 90 degrees about z
        CHECK(std::abs(q.w) == doctest::Approx(std::sqrt(0.5f)));
    }
    Scene w8 = load_gltf(dir.write("w.gltf", g.json(one_channel(times, weights, "weights", 0))));
    baryon::scene::animate(w8, {}, 1.0);
    REQUIRE(w8.nodes[0].weights.size() == 2);
    CHECK(w8.nodes[0].weights[0] == doctest::Approx(0.2f));
    CHECK(w8.nodes[0].weights[1] == 0.0f);
    Scene w16 = load_gltf(dir.write("w.gltf", g.json(one_channel(times, weights16, "weights", 0))));
    baryon::scene::animate(w16, {}, 0.0);
    CHECK(w16.nodes[0].weights[1] == 1.0f);
}

TEST_CASE("bad animation data is refused naming the JSON path of the sampler or channel") {
    AnimatedGltf g;
    const float nan = std::nanf("");
    const int times = g.floats({0, 1}, "SCALAR");
    const int backwards = g.floats({1, 1}, "SCALAR");
    const int negative = g.floats({-1, 1}, "SCALAR");
    const int nan_time = g.floats({0, nan}, "SCALAR");
    const int vec3_times = g.floats({0, 1, 2}, "VEC3");
    const int move = g.floats({0, 0, 0, 1, 1, 1}, "VEC3");
    const int short_move = g.floats({0, 0, 0}, "VEC3");
    const int nan_move = g.floats({0, 0, 0, 1, nan, 1}, "VEC3");
    const int quat = g.floats({0, 0, 0, 1, 0, 0, 1, 0}, "VEC4");
    const int zero_quat = g.floats({0, 0, 0, 1, 0, 0, 0, 0}, "VEC4");
    const int raw_bytes = g.add(std::vector<std::int8_t>{0, 0, 0, 1, 0, 0, 1, 0}, "VEC4", kByte);
    const int three_weights = g.floats({0, 0, 0, 1, 1, 1}, "SCALAR");
    TempDir dir;
    const auto message = [&](const std::string& animations) {
        return error_of([&] { load_gltf(dir.write("bad.gltf", g.json(animations))); });
    };
    const std::string s = "animations[0].samplers[0]";
    const std::string c = "animations[0].channels[0]";
    CHECK(contains(message(one_channel(vec3_times, move, "translation")),
                   s + ".input: key times: accessors[5]"));
    CHECK(contains(message(one_channel(vec3_times, move, "translation")),
                   "key times must be SCALAR of FLOAT, not VEC3 of FLOAT"));
    CHECK(contains(message(one_channel(backwards, move, "translation")),
                   s + ".input: accessors[2]: key 1 (1.000000) is not after the key before it"));
    CHECK(contains(message(one_channel(negative, move, "translation")),
                   s + ".input: accessors[3]: key 0 (-1.000000) is negative"));
    CHECK(
        contains(message(one_channel(nan_time, move, "translation")), "key 1 (nan) is not finite"));
    CHECK(contains(message(one_channel(times, short_move, "translation")),
                   s + ".output: accessors[7]: 1 elements, but the input's keys need 2"));
    CHECK(contains(message(one_channel(times, move, "translation", 1, "CUBICSPLINE")),
                   "2 elements, but the input's keys need 6"));
    CHECK(contains(message(one_channel(times, nan_move, "translation")),
                   s + ".output: accessors[8]: element 1 is not finite"));
    CHECK(contains(message(one_channel(times, quat, "translation")),
                   "translation values must be VEC3 of FLOAT, not VEC4 of FLOAT"));
    CHECK(contains(message(one_channel(times, move, "rotation")),
                   "rotation values must be VEC4 of FLOAT, BYTE, UNSIGNED_BYTE, SHORT or "
                   "UNSIGNED_SHORT, not VEC3 of FLOAT"));
    CHECK(contains(message(one_channel(times, raw_bytes, "rotation")),
                   "rotation values of integers must be normalized"));
    CHECK(contains(message(one_channel(times, zero_quat, "rotation")),
                   s + ".output: key 1 is not a rotation (0, 0, 0, 0)"));
    CHECK(contains(message(one_channel(times, move, "translation", 1, "SMOOTH")),
                   s + ".interpolation: 'SMOOTH' is not LINEAR, STEP or CUBICSPLINE"));
    CHECK(contains(message(one_channel(times, move, "translation", 9)),
                   c + ".target.node: node 9 does not exist (2 nodes)"));
    CHECK(contains(message(one_channel(times, three_weights, "weights", 1)),
                   c + ".target.node: nodes[1] has no mesh with morph targets"));
    CHECK(contains(message(one_channel(times, three_weights, "weights", 0)),
                   c + ": sampler 0 holds 3 weight(s) per key, but nodes[0]'s mesh has 2 morph"));
    CHECK(contains(message(R"([{"samplers":[],"channels":[{"sampler":0,"target":{"node":0,)"
                           R"("path":"translation"}}]}])"),
                   c + ".sampler: sampler 0 does not exist (0 samplers)"));
    CHECK(contains(message(R"([{"samplers":[{"input":1,"output":6}],"channels":[)"
                           R"({"sampler":0,"target":{"node":0,"path":"translation"}},)"
                           R"({"sampler":0,"target":{"node":1,"path":"scale"}}]}])"),
                   "animations[0].channels[1]: sampler 0 drives both translation and scale"));
    CHECK(contains(message(R"([{"samplers":[{"input":1}],"channels":[]}])"),
                   s + ": the required 'output' is missing"));
}

TEST_CASE(
    "a channel without a target node (KHR_animation_pointer) or with an unknown path is "
    "skipped with one warning each, and later channels keep their JSON index") {
    AnimatedGltf g;
    const int times = g.floats({0, 1}, "SCALAR");
    const int move = g.floats({0, 0, 0, 1, 1, 1}, "VEC3");
    const std::string samplers = R"("samplers":[{"input":)" + std::to_string(times) +
                                 R"(,"output":)" + std::to_string(move) + "}]";
    const std::string pointer =
        R"({"sampler":0,"target":{"path":"pointer","extensions":{"KHR_animation_pointer":)"
        R"({"pointer":"/materials/0/emissiveFactor"}}}})";
    const std::string unknown = R"({"sampler":0,"target":{"node":0,"path":"visibility"}})";
    const std::string good = R"({"sampler":0,"target":{"node":1,"path":"translation"}})";
    TempDir dir;
    std::vector<std::string> warnings;
    Scene scene =
        load_gltf(dir.write("p.gltf", g.json("[{" + samplers + R"(,"channels":[)" + pointer + "," +
                                             unknown + "," + good + "]}]")),
                  {}, &warnings);
    REQUIRE(warnings.size() == 2);
    CHECK(contains(warnings[0],
                   "1 animation channel(s) without a target node skipped (first "
                   "animations[0].channels[0]"));
    CHECK(contains(warnings[1],
                   "1 animation channel(s) skipped: their target path is not "
                   "translation, rotation, scale or weights (first "
                   "animations[0].channels[1] ('visibility'))"));
    REQUIRE(scene.animations[0].channels.size() == 1);
    baryon::scene::animate(scene, {}, 1.0);
    CHECK(scene.nodes[1].local.translation == glm::vec3(1));
    // An error after a skipped channel names the channel as the file numbers it.
    const std::string bad = R"({"sampler":0,"target":{"node":7,"path":"translation"}})";
    CHECK(contains(error_of([&] {
                       load_gltf(dir.write("q.gltf", g.json("[{" + samplers + R"(,"channels":[)" +
                                                            pointer + "," + bad + "]}]")));
                   }),
                   "animations[0].channels[1].target.node: node 7 does not exist"));
}

TEST_CASE("a glTF channel on a matrix node decomposes it, and a shearing matrix is refused") {
    AnimatedGltf g;
    const int times = g.floats({0, 1}, "SCALAR");
    const int move = g.floats({0, 0, 0, 1, 1, 1}, "VEC3");
    TempDir dir;
    g.nodes = R"([{"mesh":0,"children":[1]},{"matrix":[2,0,0,0,0,2,0,0,0,0,2,0,5,0,0,1]}])";
    Scene scene = load_gltf(dir.write("m.gltf", g.json(one_channel(times, move, "translation"))));
    baryon::scene::animate(scene, {}, 1.0);
    CHECK_FALSE(scene.nodes[1].local.matrix);
    CHECK(scene.nodes[1].local.translation == glm::vec3(1));
    CHECK(scene.nodes[1].local.scale.y == doctest::Approx(2.0f));
    g.nodes = R"([{"mesh":0,"children":[1]},{"matrix":[1,0,0,0,0.5,1,0,0,0,0,1,0,0,0,0,1]}])";
    CHECK(contains(error_of([&] {
                       load_gltf(dir.write("s.gltf", g.json(one_channel(times, move, "scale"))));
                   }),
                   "animations[0].channels[0].target.node: nodes[1] has a matrix that is not "
                   "translation * rotation * scale"));
}
