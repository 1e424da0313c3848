// The example programs as a user meets them: --help explains and writes nothing, bad usage exits
// 2 and writes nothing, and --size and the camera flags change the picture they make.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "cli_support.h"
#include "raster/image.h"

#ifdef BARYON_EXAMPLE_DIR

namespace fs = std::filesystem;
using namespace baryon::test;

namespace {

const char* const kExamples[] = {"example_robot_arm", "example_instancing", "example_shading"};

// How each example is told to write out.png.
std::string output_args(const std::string& example) {
    return example == "example_robot_arm" ? "-o out.png" : "out.png";
}

// Runs the example in a fresh, empty folder `dir`, so that any file it writes shows up there.
Run run_example_in(const fs::path& dir, const std::string& example, const std::string& args) {
    fs::create_directories(dir);
    return run_program(
        "cd " + dir.string() + " && " + (fs::path(BARYON_EXAMPLE_DIR) / example).string(), args);
}

bool same_pixels(const baryon::raster::Image& a, const baryon::raster::Image& b) {
    return a.width == b.width && a.height == b.height && a.pixels == b.pixels;
}

}  // namespace

TEST_CASE("every example's --help prints its usage and the shared flags, exits 0, writes no file") {
    for (const char* example : kExamples) {
        CAPTURE(std::string(example));
        for (const std::string& help :
             {std::string("--help"), std::string("-h"), output_args(example) + " --help"}) {
            CAPTURE(help);
            const fs::path dir = scratch("help");
            const Run r = run_example_in(dir, example, help);
            CHECK(r.code == 0);
            CHECK(r.out.find(std::string("usage: ") + example) != std::string::npos);
            for (const char* flag : {"--size WxH", "--eye", "--target", "--up", "--fov"})
                CHECK(r.out.find(flag) != std::string::npos);
            CHECK(fs::is_empty(dir));
        }
    }
}

TEST_CASE("bad usage of an example exits 2, names what is wrong, and writes no file") {
    const struct {
        const char* args;
        const char* names;  // in the message
    } common[] = {{"--frobnicate", "--frobnicate"},
                  {"--size 0x5", "--size"},
                  {"--size 12", "--size"},
                  {"--size 10x10x10", "--size"},
                  {"--size 99999x10", "--size"},
                  {"--eye 1,2", "--eye"},
                  {"--eye 1,2,nan", "--eye"},
                  {"--target 1,2,3,4", "--target"},
                  {"--up x,y,z", "--up"},
                  {"--fov 200", "--fov"},
                  {"--fov abc", "--fov"},
                  {"--near", "--near"},
                  {"--far=", "--far"}};
    for (const char* example : kExamples) {
        CAPTURE(std::string(example));
        for (const auto& c : common) {
            CAPTURE(std::string(c.args));
            const fs::path dir = scratch("usage");
            const Run r = run_example_in(dir, example, output_args(example) + " " + c.args);
            CHECK(r.code == 2);
            CHECK(r.err.find(c.names) != std::string::npos);
            CHECK(fs::is_empty(dir));
        }
    }
    for (const std::string& args : {"a.png b.png", "-x"}) {
        for (const char* example : {"example_instancing", "example_shading"}) {
            CAPTURE(std::string(example));
            CAPTURE(args);
            const fs::path dir = scratch("usage");
            CHECK(run_example_in(dir, example, args).code == 2);
            CHECK(fs::is_empty(dir));
        }
    }
    for (const std::string& args :
         {"10 20", "10 20 30 40", "10 abc 30", "--sequence 0", "--sequence 2.5", "--sequence 10001",
          "--sequence 3 10 20 30", "-o", "-o ''", "--output"}) {
        CAPTURE(args);
        const fs::path dir = scratch("usage");
        CHECK(run_example_in(dir, "example_robot_arm", args).code == 2);
        CHECK(fs::is_empty(dir));
    }
}

TEST_CASE("an example's --size sets the picture's size and its camera flags move the view") {
    const fs::path dir = scratch("examples_camera");
    REQUIRE(run_example_in(dir, "example_robot_arm", "-o plain.png --size 96x64").code == 0);
    REQUIRE(
        run_example_in(dir, "example_robot_arm", "-o moved.png --size 96x64 --eye 0,3,9").code ==
        0);
    REQUIRE(run_example_in(dir, "example_robot_arm",
                           "-o wide.png --size 96x64 --fov=70 --target 0,1,0 --up 0,1,0")
                .code == 0);
    const baryon::raster::Image plain = baryon::raster::read_png(dir / "plain.png");
    CHECK(plain.width == 96);
    CHECK(plain.height == 64);
    CHECK_FALSE(same_pixels(plain, baryon::raster::read_png(dir / "moved.png")));
    CHECK_FALSE(same_pixels(plain, baryon::raster::read_png(dir / "wide.png")));

    // The shading grid: --size is each panel's, and the camera flags move every panel's view.
    REQUIRE(run_example_in(dir, "example_shading", "grid.png --size 40x30").code == 0);
    REQUIRE(run_example_in(dir, "example_shading", "side.png --size 40x30 --eye 3,0,0").code == 0);
    const baryon::raster::Image grid = baryon::raster::read_png(dir / "grid.png");
    CHECK(grid.width > 3 * 40);
    CHECK(grid.width < 3 * 40 + 20);
    CHECK(grid.height > 2 * 30);
    CHECK(grid.height < 2 * 30 + 20);
    CHECK_FALSE(same_pixels(grid, baryon::raster::read_png(dir / "side.png")));
}

#endif  // BARYON_EXAMPLE_DIR
