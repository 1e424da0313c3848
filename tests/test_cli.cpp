// The command line as a user meets it: the default scene renders, every error exits with the
// right code and leaves no file behind.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "cli_support.h"
#include "raster/image.h"

namespace fs = std::filesystem;
using namespace baryon::test;

namespace {

const char* const kCube = R"(v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 4 8 7 3
f 1 5 8 4
f 2 3 7 6
)";

}  // namespace

TEST_CASE("the default scene renders a non-trivial PNG") {
    const fs::path out = scratch("default.png");
    const Run r = run_baryon("render --size 320x240 -o " + out.string());
    REQUIRE(r.code == 0);
    const baryon::raster::Image image = baryon::raster::read_png(out);
    CHECK(image.width == 320);
    CHECK(image.height == 240);
    std::set<int> colours;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = image.at(x, y);
            colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
        }
    CHECK(colours.size() > 500);  // shaded surfaces, not a flat fill
}

TEST_CASE("an OBJ file renders in every shading mode") {
    const fs::path obj = write_file("cube.obj", kCube);
    for (const char* mode : {"flat", "gouraud", "phong", "unlit"}) {
        const fs::path out = scratch(std::string("cube_") + mode + ".png");
        CHECK(run_baryon("render " + obj.string() + " --shading " + mode + " --size 64x48 -o " +
                         out.string())
                  .code == 0);
        CHECK(fs::exists(out));
    }
}

TEST_CASE("help and version exit 0") {
    CHECK(run_baryon("--help").code == 0);
    CHECK(run_baryon("render --help").code == 0);
    CHECK(run_baryon("--version").code == 0);
}

TEST_CASE("bad usage exits 2 and writes nothing") {
    const fs::path out = scratch("usage.png");
    for (const std::string args :
         {"render --frobnicate", "render --fov abc", "render --fov 200", "render --size 0x5",
          "render --size 12", "render --size 10x10x10", "render --eye 1,2", "render --eye 1,2,nan",
          "render --threads 0", "render --shading glossy", "render --light 0,0,0", "explode",
          "render a.obj b.obj", "render --cull-backfaces=yes"}) {
        CAPTURE(args);
        const Run r = run_baryon(args + " -o " + out.string());
        CHECK(r.code == 2);
        CHECK(r.err.find("baryon:") != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
    CHECK(run_baryon("").code == 2);
    CHECK(run_baryon("render -o").code == 2);
}

TEST_CASE("bad input exits 1 with a message naming the file, and writes nothing") {
    const fs::path out = scratch("input.png");
    const fs::path out_of_range = write_file("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    const fs::path negative = write_file("negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -7\n");
    const fs::path nan = write_file("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    const fs::path inf = write_file("inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n");
    const fs::path gltf = write_file("scene.gltf", "{}");
    for (const fs::path& file :
         {out_of_range, negative, nan, inf, gltf, scratch("does-not-exist.obj")}) {
        CAPTURE(file);
        const Run r = run_baryon("render " + file.string() + " -o " + out.string());
        CHECK(r.code == 1);
        CHECK(r.err.find("baryon: error: ") != std::string::npos);
        CHECK(r.err.find(file.filename().string()) != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("an unwritable output exits 1 and leaves no temporary file") {
    const fs::path dir = scratch("missing-folder");
    const Run r = run_baryon("render --size 16x16 -o " + (dir / "x.png").string());
    CHECK(r.code == 1);
    CHECK_FALSE(fs::exists(dir));
    // A failed write into an existing folder leaves nothing behind either: the target is a
    // folder, so the rename fails after the temporary file was written.
    const fs::path folder = scratch("target-is-folder");
    fs::create_directories(folder / "x.png");
    CHECK(run_baryon("render --size 16x16 -o " + (folder / "x.png").string()).code == 1);
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++entries;
    CHECK(entries == 1);
}

TEST_CASE("the output never overwrites the input scene") {
    const fs::path obj = write_file("self.obj", kCube);
    CHECK(run_baryon("render " + obj.string() + " -o " + obj.string()).code == 1);
    std::ifstream in(obj);
    std::string first;
    std::getline(in, first);
    CHECK(first == "v 0 0 0");
}

TEST_CASE("every shading mode and the wireframe overlay render from the command line") {
    for (const char* mode :
         {"flat", "gouraud", "phong", "unlit", "barycentric", "normal", "depth"}) {
        CAPTURE(mode);
        const fs::path out = scratch(std::string("mode_") + mode + ".png");
        CHECK(run_baryon(std::string("render --size 64x48 --wireframe --shading ") + mode + " -o " +
                         out.string())
                  .code == 0);
        CHECK(baryon::raster::read_png(out).width == 64);
    }
}

TEST_CASE("--compare-shading puts one labelled panel per mode side by side") {
    const fs::path out = scratch("grid.png");
    REQUIRE(
        run_baryon("render --size 80x60 --compare-shading flat,gouraud,phong -o " + out.string())
            .code == 0);
    const baryon::raster::Image grid = baryon::raster::read_png(out);
    CHECK(grid.width > 3 * 80);
    CHECK(grid.width < 3 * 80 + 16);
    CHECK(grid.height > 60);
    CHECK(run_baryon("render --compare-shading flat,shiny -o " + out.string()).code == 2);
}

TEST_CASE("--reference passes against its own render and fails, with a diff image, otherwise") {
    const fs::path golden = scratch("golden.png");
    REQUIRE(run_baryon("render --size 96x72 -o " + golden.string()).code == 0);
    const fs::path out = scratch("candidate.png");
    const fs::path diff = scratch("candidate.diff.png");
    CHECK(run_baryon("render --size 96x72 --reference " + golden.string() + " -o " + out.string())
              .code == 0);
    CHECK_FALSE(fs::exists(diff));
    const Run r = run_baryon("render --size 96x72 --shading flat --reference " + golden.string() +
                             " -o " + out.string());
    CHECK(r.code == 1);
    CHECK(r.err.find("differs") != std::string::npos);
    CHECK(fs::exists(diff));
    CHECK(baryon::raster::read_png(diff).width == 96);
    // A golden of another size is an error, not a pass.
    CHECK(run_baryon("render --size 50x50 --reference " + golden.string() + " -o " + out.string())
              .code == 1);
}

TEST_CASE("info prints the built-in scene's tree, counts, bounds, cameras and lights") {
    const Run r = run_baryon("info");
    REQUIRE(r.code == 0);
    for (const char* expected : {"nodes: 17", "meshes stored: 6", "instances drawn: 12",
                                 "world bounds:", "lights:", "tree:", "    base  R(35 deg",
                                 "[mesh 'torus', 2304 triangles]"})
        CHECK_MESSAGE(r.out.find(expected) != std::string::npos, expected);
    const Run j = run_baryon("info --json");
    REQUIRE(j.code == 0);
    for (const char* key : {"\"nodes\"", "\"meshes_stored\": 6", "\"instances_drawn\": 12",
                            "\"bounds\"", "\"cameras\"", "\"lights\"", "\"render_camera\""})
        CHECK_MESSAGE(j.out.find(key) != std::string::npos, key);
    CHECK(run_baryon("info --frobnicate").code == 2);
    CHECK(run_baryon("info " + scratch("missing.obj").string()).code == 1);
}

namespace {
const fs::path kGltfModels = "/usr/share/assimp/models/glTF2";
}

TEST_CASE("broken glTF files exit 1 with a message naming the file, and leave no PNG") {
    if (!fs::exists(kGltfModels)) {
        MESSAGE("skipped: " << kGltfModels.string() << " missing (install assimp-testmodels)");
        return;
    }
    const fs::path out = scratch("broken.png");
    for (const char* file :
         {"IndexOutOfRange/IndexOutOfRange.gltf", "IndexOutOfRange/AllIndicesOutOfRange.gltf",
          "RecursiveNodes/RecursiveNodes.gltf", "MissingBin/BoxTextured.gltf",
          "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "SchemaFailures/sceneWrongType.gltf",
          "TestNoRootNode/NoScene.gltf", "draco/2CylinderEngine.gltf"}) {
        CAPTURE(file);
        const Run r = run_baryon("render " + (kGltfModels / file).string() + " -o " + out.string());
        CHECK(r.code == 1);
        CHECK(r.err.find(fs::path(file).filename().string()) != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("real glTF files render, through their own cameras too, and info describes them") {
    if (!fs::exists(kGltfModels)) {
        MESSAGE("skipped: " << kGltfModels.string() << " missing (install assimp-testmodels)");
        return;
    }
    const fs::path engine = kGltfModels / "2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    const fs::path out = scratch("engine.png");
    CHECK(run_baryon("render " + engine.string() + " --size 160x120 -o " + out.string()).code == 0);
    CHECK(run_baryon("render " + engine.string() + " --camera 0 --size 160x120 -o " + out.string())
              .code == 0);
    CHECK(run_baryon("render " + engine.string() + " --camera 5 -o " + out.string()).code == 1);
    CHECK(run_baryon("render " + engine.string() + " --scene 3 -o " + out.string()).code == 1);
    const fs::path empty = kGltfModels / "TestNoRootNode/SceneWithoutNodes.gltf";
    CHECK(run_baryon("render " + empty.string() + " --size 32x32 -o " + out.string()).code == 0);
    const Run info = run_baryon("info " + engine.string());
    REQUIRE(info.code == 0);
    CHECK(info.out.find("nodes: 82") != std::string::npos);
    CHECK(info.out.find("instances drawn: 115") != std::string::npos);
    CHECK(info.out.find("[mesh 'body/0', 191 triangles]") != std::string::npos);
    // The camera's aspect ratio sets the height when --size is not given.
    const fs::path cameras = kGltfModels / "cameras/Cameras.gltf";
    REQUIRE(run_baryon("render " + cameras.string() + " --camera 0 -o " + out.string()).code == 0);
    const baryon::raster::Image image = baryon::raster::read_png(out);
    CHECK(image.width == 800);
    CHECK(image.height == 800);
}

TEST_CASE("every example JSON scene renders") {
    const fs::path dir = fs::path(BARYON_SOURCE_DIR) / "examples/scenes";
    int count = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".json") continue;
        CAPTURE(entry.path());
        const fs::path out = scratch("example.png");
        CHECK(run_baryon("render " + entry.path().string() + " --size 96x72 -o " + out.string())
                  .code == 0);
        ++count;
    }
    CHECK(count >= 3);
}

TEST_CASE("a scene 100 000 levels deep renders from the command line without a stack overflow") {
    std::string json = R"({"baryon": 1, "meshes": {"box": {"cube": {}}}, "nodes": [)";
    const int depth = 100000;
    for (int i = 0; i < depth; ++i) {
        json += "{\"name\": \"n" + std::to_string(i) + "\", \"translate\": [0.0001, 0, 0]";
        json += i + 1 < depth ? ", \"children\": [\"n" + std::to_string(i + 1) + "\"]}, "
                              : ", \"mesh\": \"box\"}";
    }
    json += "]}";
    const fs::path scene = write_file("deep.json", json);
    const fs::path out = scratch("deep.png");
    const Run r = run_baryon("render " + scene.string() + " --size 64x48 -o " + out.string());
    CHECK(r.code == 0);
    CHECK(fs::exists(out));
    const Run info = run_baryon("info " + scene.string());
    CHECK(info.code == 0);
    CHECK(info.out.find("depth 100000") != std::string::npos);
}

TEST_CASE("pick reports what is under a pixel and along a ray, as text and as JSON") {
    // The built-in scene's robot base sits near the image centre's lower left; the top-left
    // corner shows only background.
    const Run miss = run_baryon("pick --pixel 2,2 --json");
    REQUIRE(miss.code == 0);
    CHECK(miss.out.find("\"hit\": false") != std::string::npos);
    const Run ray = run_baryon("pick --ray 0,5,0,0,-1,0 --json");
    REQUIRE(ray.code == 0);
    CHECK(ray.out.find("\"hit\": true") != std::string::npos);
    for (const char* key : {"\"node\"", "\"mesh\"", "\"triangle\"", "\"barycentric\"", "\"t\"",
                            "\"distance\"", "\"position\"", "\"normal\"", "\"shading_normal\""})
        CHECK_MESSAGE(ray.out.find(key) != std::string::npos, key);
    // Straight down from (0, 5, 0) the first thing is the ground or the robot: a named path.
    CHECK(ray.out.find("robot/") != std::string::npos);
    // t and distance differ once the direction is not unit length.
    const Run scaled = run_baryon("pick --ray 0,5,0,0,-2,0");
    REQUIRE(scaled.code == 0);
    CHECK(scaled.out.find("hit: ") != std::string::npos);
    for (const std::string bad : {"pick", "pick --pixel 1", "pick --pixel 5,5 --ray 0,0,0,0,0,1",
                                  "pick --ray 0,0,0,0,0,0", "pick --pixel 9999,1"}) {
        CAPTURE(bad);
        CHECK(run_baryon(bad).code == 2);
    }
}

TEST_CASE("the ray-cast renderer and the cross-check run from the command line") {
    const fs::path out = scratch("rays.png");
    CHECK(run_baryon("render --renderer raycast --size 96x72 --shading flat -o " + out.string())
              .code == 0);
    CHECK(baryon::raster::read_png(out).width == 96);
    const fs::path diff = scratch("crosscheck.png");
    const Run r = run_baryon("render --crosscheck --size 128x96 -o " + diff.string());
    CHECK(r.code == 0);
    CHECK(r.out.find("agree") != std::string::npos);
    CHECK(fs::exists(diff));
    // An impossible threshold fails.
    CHECK(run_baryon("render --crosscheck --crosscheck-threshold 1.5 -o " + diff.string()).code ==
          2);
    CHECK(run_baryon("render --renderer magic -o " + out.string()).code == 2);
}
