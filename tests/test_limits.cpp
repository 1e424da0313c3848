// Limits, stated and enforced: instances counted before they are made (a DAG of shared subtrees
// that multiplies into 2^60 paths is refused at once), flattened scenes and images checked
// against the memory limit before anything is allocated, and the worst cases that fit rendered
// in bounded time: a million triangles over every pixel, a million instances, a chain a million
// nodes deep.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "core/memory.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/outline.h"
#include "scenegraph/raycast.h"
#include "scenegraph/traverse.h"
#include "temp_dir.h"

using namespace baryon;
using namespace baryon::scene;

namespace {

// The sanitizer build is a Debug build and ten to thirty times slower: the bounded-time cases
// run there at a quarter of their size (the property is the same).
#if defined(NDEBUG)
constexpr int kScaleDown = 0;
#else
constexpr int kScaleDown = 2;
#endif

constexpr std::uint64_t kUnlimited = ~std::uint64_t{0};

Mesh triangle_mesh() {
    Mesh m;
    m.name = "tri";
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    return m;
}

// A triangle that covers the whole view of `full_view_camera()`, far past its edges.
Mesh full_screen_triangle() {
    Mesh m;
    m.name = "cover";
    m.positions = {{-4, -4, 0}, {8, -4, 0}, {-4, 8, 0}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.triangles = {{0, 1, 2}};
    return m;
}

raster::Camera full_view_camera() {
    raster::Camera c;
    c.eye = {0, 0, 3};
    c.target = {0, 0, 0};
    c.near = 1.0f;
    c.far = 5.0f;
    return c;
}

// levels + 1 nodes; each of the first `levels` lists the next one twice, so the last is
// reached along 2^levels paths, and carries `mesh` when given.
Scene doubling_dag(int levels, std::optional<Mesh> mesh) {
    Scene s;
    std::optional<NodeId> previous;
    for (int i = 0; i <= levels; ++i) {
        const NodeId n = s.add_node(std::string("level").append(std::to_string(i)), {}, previous);
        if (previous) s.nodes[*previous].children.push_back(n);  // the second link
        previous = n;
    }
    if (mesh) s.add_instance(*previous, s.add_mesh(*mesh));
    return s;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("instances are counted by paths over the DAG, not by walking them: 2^60 at once") {
    const Scene s = doubling_dag(60, triangle_mesh());
    const SceneCounts c = count_instances(s);
    CHECK(c.instances == std::uint64_t{1} << 60);
    CHECK(c.triangles == std::uint64_t{1} << 60);
    CHECK(c.vertices == std::uint64_t{3} << 60);
    CHECK(c.path_nodes == ~std::uint64_t{0});  // 61 * 2^60 saturates instead of wrapping
    CHECK(c.nodes_reached == 61);
    CHECK(c.depth == 61);
}

TEST_CASE("flatten and the ray caster refuse 2^60 instances before making any, saying why") {
    const Scene s = doubling_dag(60, triangle_mesh());
    const std::string message = error_of([&] { flatten(s); });
    CHECK(contains(message, "1152921504606846976 (about 2^60.0) instances"));
    CHECK(contains(message, "limit"));
    CHECK(contains(error_of([&] { flatten(s, kUnlimited); }), "4294967294 instances"));
    CHECK(contains(error_of([&] { RaycastScene rays(s); }), "(about 2^60.0) instances"));
}

TEST_CASE("counts agree with what flatten produces, on random DAGs with repeated links") {
    std::mt19937 rng(20240607);
    for (int trial = 0; trial < 60; ++trial) {
        CAPTURE(trial);
        Scene s;
        const int n = 1 + int(rng() % 14);
        for (int i = 0; i < n; ++i) s.nodes.emplace_back().name = std::to_string(i);
        s.add_mesh(triangle_mesh());
        Mesh quad = triangle_mesh();
        quad.positions.push_back({1, 1, 0});
        quad.triangles.push_back({1, 3, 2});
        s.add_mesh(quad);
        // Links only to later nodes: a DAG. Repeats allowed; roots may repeat too.
        for (int i = 0; i < n; ++i) {
            for (int k = int(rng() % 4); k > 0 && i + 1 < n; --k)
                s.nodes[i].children.push_back(NodeId(i + 1 + rng() % (n - i - 1)));
            for (int k = int(rng() % 3); k > 0; --k) s.nodes[i].meshes.push_back(rng() % 2);
        }
        s.roots.push_back(0);
        if (rng() % 2) s.roots.push_back(NodeId(rng() % n));
        const SceneCounts c = count_instances(s);
        const Flattened f = flatten(s, kUnlimited);
        CHECK(c.instances == f.instances.size());
        CHECK(c.triangles == f.soup.triangles.size());
        CHECK(c.vertices == f.soup.positions.size());
        std::uint64_t path_nodes = 0;
        std::size_t deepest = 0;
        for (const Instance& i : f.instances) {
            path_nodes += i.path.size();
            deepest = std::max(deepest, i.path.size());
        }
        CHECK(c.path_nodes == path_nodes);
        CHECK(c.depth >= deepest);
    }
}

TEST_CASE("a scene is refused exactly when its flattened memory is over the limit") {
    const Scene s = doubling_dag(10, triangle_mesh());
    const SceneCounts c = count_instances(s);
    const std::uint64_t need = flattened_memory(c);
    CHECK(need == c.vertices * raster::kBytesPerVertex + c.triangles * raster::kBytesPerTriangle +
                      c.instances * kBytesPerInstance + c.path_nodes * kBytesPerPathNode);
    CHECK(flatten(s, need).instances.size() == 1024);
    const std::string message = error_of([&] { flatten(s, need - 1); });
    CHECK(contains(message, "1024 instances with 1024 triangles and 3072 vertices"));
    CHECK(contains(message, "the limit is " + baryon::format_bytes(need - 1)));
}

TEST_CASE("more vertices than 32-bit indices can name are refused, whatever the memory") {
    Mesh big = triangle_mesh();
    for (int i = 0; i < 5; ++i) big.positions.push_back({0, 0, 0});  // 8 vertices
    const Scene s = doubling_dag(29, big);                           // 2^29 * 8 = 2^32 vertices
    CHECK(contains(error_of([&] { flatten(s, kUnlimited); }), "the limit is 4294967295 vertices"));
}

TEST_CASE("subtrees without meshes are neither counted nor walked, however many paths they have") {
    Scene s = doubling_dag(60, std::nullopt);
    s.add_instance(0, s.add_mesh(triangle_mesh()));
    const Flattened f = flatten(s);
    CHECK(f.instances.size() == 1);
    CHECK(f.instances[0].path == std::vector<NodeId>{0});
    CHECK(count_instances(s).nodes_reached == 61);
    const RaycastScene rays(s);
    CHECK(rays.skipped().empty());
}

TEST_CASE("a chain a million nodes deep with a mesh on every node is refused at once") {
    // Its instances' paths alone would hold 5 * 10^11 node ids.
    Scene s;
    const MeshId mesh = s.add_mesh(triangle_mesh());
    std::optional<NodeId> parent;
    const int depth = 1000000 >> kScaleDown;
    for (int i = 0; i < depth; ++i) {
        parent = s.add_node("", {}, parent);
        s.nodes[*parent].meshes.push_back(mesh);
    }
    const SceneCounts c = count_instances(s);
    CHECK(c.instances == std::uint64_t(depth));
    CHECK(c.path_nodes == std::uint64_t(depth) * (depth + 1) / 2);
    CHECK(contains(error_of([&] { flatten(s, std::uint64_t{8} << 30); }), "the limit is 8 GiB"));
}

TEST_CASE("a chain a million nodes deep is counted, flattened, outlined, ray cast and rendered") {
    Scene s;
    const MeshId mesh = s.add_mesh(full_screen_triangle());
    std::optional<NodeId> parent;
    const int depth = 1000000 >> kScaleDown;
    for (int i = 0; i < depth; ++i)
        parent = s.add_node("", LocalTransform::from_trs({1e-7f, 0, 0}), parent);
    s.add_instance(*parent, mesh);
    CHECK(count_instances(s).depth == std::size_t(depth));
    const Flattened f = flatten(s);
    REQUIRE(f.instances.size() == 1);
    CHECK(f.instances[0].path.size() == std::size_t(depth));
    CHECK(outline(s).back().depth == std::size_t(depth - 1));
    const RaycastScene rays(s);
    const auto hit = rays.raycast(Ray{{0, 0, 3}, {0, 0, -1}});
    REQUIRE(hit);
    CHECK(hit->path.size() == std::size_t(depth));
    raster::Renderer renderer(2);
    raster::Image image;
    raster::RenderOptions options;
    options.width = options.height = 16;
    renderer.render(f.soup, full_view_camera(), raster::Lighting::default_lighting(), options,
                    image);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) CHECK(renderer.visibility().triangle_at(x, y) == 0);
}

TEST_CASE("a triangle drawn over every pixel a million times renders, the first one winning") {
    // One mesh holding the same full-screen triangle a million times: every pixel is tested and
    // depth-compared a million times, all at equal depth, so the lowest index must win.
    Mesh m = full_screen_triangle();
    const std::size_t copies = std::size_t{1000000} >> kScaleDown;
    m.triangles.assign(copies, glm::uvec3(0, 1, 2));
    Scene s;
    s.add_instance(s.add_node("cover"), s.add_mesh(m));
    const Flattened f = flatten(s);
    REQUIRE(f.soup.triangle_count() == copies);
    raster::Renderer renderer(2);
    raster::Image image;
    raster::RenderOptions options;
    options.width = 8;
    options.height = 8;
    renderer.render(f.soup, full_view_camera(), raster::Lighting::default_lighting(), options,
                    image);
    CHECK(renderer.stats().raster_triangles == copies);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) CHECK(renderer.visibility().triangle_at(x, y) == 0);
}

TEST_CASE("a million instances from 20 levels of shared subtrees flatten and render") {
    const int levels = 20 - kScaleDown;
    const Scene s = doubling_dag(levels, full_screen_triangle());
    const Flattened f = flatten(s);
    CHECK(f.instances.size() == std::size_t{1} << levels);
    CHECK(f.soup.triangle_count() == std::size_t{1} << levels);
    CHECK(f.instances.back().path.size() == std::size_t(levels + 1));
    raster::Renderer renderer(2);
    raster::Image image;
    raster::RenderOptions options;
    options.width = 8;
    options.height = 8;
    renderer.render(f.soup, full_view_camera(), raster::Lighting::default_lighting(), options,
                    image);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) CHECK(renderer.visibility().triangle_at(x, y) == 0);
}

TEST_CASE("an image over the memory limit is refused by check_options before allocating") {
    raster::RenderOptions o;
    o.width = 1000;
    o.height = 1000;
    o.memory_limit = raster::image_memory(1000, 1000);
    CHECK_NOTHROW(raster::check_options(o));
    o.memory_limit -= 1;
    CHECK(contains(error_of([&] { raster::check_options(o); }),
                   "image size 1000x1000 needs about 19.1 MiB of memory, more than the limit"));
    o.memory_limit = 0;  // the default: half the machine's memory, at least a 1000 x 1000 image
    CHECK(baryon::default_memory_limit() > raster::image_memory(1000, 1000));
    CHECK_NOTHROW(raster::check_options(o));
    o.width = raster::kMaxImageDimension + 1;
    CHECK_THROWS_AS(raster::check_options(o), Error);
}

TEST_CASE("format_bytes names sizes in binary units") {
    CHECK(baryon::format_bytes(512) == "512 bytes");
    CHECK(baryon::format_bytes(1536) == "1.5 KiB");
    CHECK(baryon::format_bytes(std::uint64_t{8} << 30) == "8 GiB");
    CHECK(baryon::format_bytes(~std::uint64_t{0}) == "16 EiB");
}

TEST_CASE("the command line refuses sizes over the memory limit: exit 2 for --size, 1 for a file") {
    using baryon::test::run_baryon;
    using baryon::test::scratch;
    const std::string out = scratch("limit.png").string();
    baryon::test::Run r =
        run_baryon(std::string("render --size 16384x16384 --memory-limit 1G -o ") + out);
    CHECK(r.code == 2);
    CHECK(contains(r.err,
                   "--size 16384x16384 needs about 5 GiB of memory, more than the limit "
                   "of 1 GiB"));
    CHECK(run_baryon(std::string("render --size 4x4 --memory-limit 1x -o ") + out).code == 2);
    CHECK(run_baryon(std::string("render --size 4x4 --memory-limit 0 -o ") + out).code == 2);
    CHECK(run_baryon(std::string("render --size 40x40 --memory-limit 31K -o ") + out).code == 2);
    // The image fits in 64 KiB, the built-in scene does not.
    r = run_baryon(std::string("render --size 40x40 --memory-limit 64K -o ") + out);
    CHECK(r.code == 1);
    CHECK(contains(r.err, "built-in scene: flattened, it has 12 instances"));
    CHECK(run_baryon(
              std::string(
                  "render --size 100x100 --compare-shading flat,phong --memory-limit 400K -o ") +
              out)
              .code == 2);

    baryon::test::TempDir dir;
    const auto scene = dir.write("big.json", R"({"baryon": 1, "image": {"width": 16384,
        "height": 16384}, "meshes": {"box": {"cube": {}}}, "nodes": [{"mesh": "box"}]})");
    r = run_baryon(std::string("render ") + scene.string() + " --memory-limit 1G -o " + out);
    CHECK(r.code == 1);
    CHECK(contains(r.err, "big.json: the image size 16384x16384 it asks for needs about 5 GiB"));
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("a scene file whose shared subtrees multiply into 2^60 instances exits 1 at once") {
    // Diamonds: level i lists a_i and b_i, both of which list level i + 1.
    std::string json = R"({"baryon": 1, "meshes": {"box": {"cube": {}}}, "nodes": [)";
    for (int i = 0; i < 60; ++i) {
        const std::string n = std::to_string(i), next = std::to_string(i + 1);
        json += R"({"name": "l)" + n + R"(", "children": ["a)" + n + R"(", "b)" + n + R"("]},)";
        json += R"({"name": "a)" + n + R"(", "children": ["l)" + next + R"("]},)";
        json += R"({"name": "b)" + n + R"(", "children": ["l)" + next + R"("]},)";
    }
    json += R"({"name": "l60", "mesh": "box"}]})";
    baryon::test::TempDir dir;
    const auto scene = dir.write("dag.json", json);
    const std::string out = baryon::test::scratch("dag.png").string();
    const baryon::test::Run r =
        baryon::test::run_baryon(std::string("render ") + scene.string() + " -o " + out);
    CHECK(r.code == 1);
    CHECK(contains(r.err,
                   "dag.json: it has 1152921504606846976 (about 2^60.0) instances, one per path"));
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(baryon::test::run_baryon(std::string("info ") + scene.string()).code == 1);
}

TEST_CASE("large fresh buffers and images start on a huge page boundary, small ones work too") {
    constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
    for (const std::size_t bytes : {std::size_t{0}, std::size_t{1}, std::size_t{4096},
                                    kHugePage - 1, kHugePage, 3 * kHugePage + 17}) {
        CAPTURE(bytes);
        const baryon::WritingBuffer<std::uint8_t> buffer =
            baryon::buffer_for_writing<std::uint8_t>(bytes);
        REQUIRE(buffer != nullptr);
        if (bytes >= kHugePage)
            CHECK(reinterpret_cast<std::uintptr_t>(buffer.get()) % kHugePage == 0);
        for (std::size_t i = 0; i < bytes; i += 4096) buffer[i] = std::uint8_t(i);
    }
    const raster::Image image(1920, 1080);
    CHECK(reinterpret_cast<std::uintptr_t>(image.pixels.data()) % kHugePage == 0);
    // A fresh image is black, as it always was.
    CHECK(std::all_of(image.pixels.begin(), image.pixels.end(),
                      [](std::uint8_t b) { return b == 0; }));
    raster::Image copy = image;
    CHECK(copy.pixels == image.pixels);
}
