// render --compare FLAG=V1,V2,...: one panel per value of any render flag, each the render of
// the command line with that value.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_support.h"
#include "raster/compare.h"
#include "raster/image.h"

using baryon::raster::Image;
using baryon::raster::read_png;
using baryon::test::run_baryon;
using baryon::test::scratch;

namespace {

const std::string kEllipsoid = std::string(BARYON_SOURCE_DIR) + "/examples/scenes/ellipsoid.json";

// Panel `i` of a row of `w` x `h` panels with a 2-pixel border, below its label (the top 40
// rows), as compose_panels lays them out.
bool panel_matches(const Image& row, int i, const Image& single, int w, int h) {
    if (single.width != w || single.height != h) return false;
    for (int y = 40; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                if (row.at(2 + i * (w + 2) + x, 2 + y)[c] != single.at(x, y)[c]) return false;
    return true;
}

}  // namespace

TEST_CASE("--compare normal-transform renders the golden of the lecture's ellipsoid") {
    const auto out = scratch("compare_nt.png");
    REQUIRE(run_baryon("render " + kEllipsoid +
                       " --compare normal-transform=direction,inverse-transpose -o " + out.string())
                .code == 0);
    const Image golden =
        read_png(std::filesystem::path(BARYON_SOURCE_DIR) / "golden/teach_normal_transform.png");
    const Image image = read_png(out);
    REQUIRE(image.width == golden.width);
    REQUIRE(image.height == golden.height);
    CHECK(image.pixels == golden.pixels);
}

TEST_CASE("--compare: each panel is the render of the command line with --FLAG VALUE") {
    const auto out = scratch("compare.png");
    const auto one = scratch("one.png");
    const std::string base = "render --size 90x70 --shading gouraud ";
    struct Case {
        std::string compare;
        std::vector<std::string> panels;  // the flags each panel is rendered with alone
    };
    const Case cases[] = {
        {"normal-transform=direction,none,inverse-transpose",
         {"--normal-transform direction", "--normal-transform none", ""}},
        {"shading=flat,phong", {"--shading flat", "--shading phong"}},
        {"renderer=raster,raycast", {"", "--renderer raycast"}},
        {"background=1,0,0,0,0,1", {"--background 1,0,0", "--background 0,0,1"}},
        {"wireframe=off,on", {"", "--wireframe"}},
        {"fov=25,60", {"--fov 25", "--fov 60"}},
        {"--cull-backfaces=on,off", {"--cull-backfaces", ""}},
        {"arm=0,0,0,90,45,10", {"--arm 0,0,0", "--arm 90,45,10"}},
    };
    for (const Case& c : cases) {
        CAPTURE(c.compare);
        REQUIRE(run_baryon(base + "--compare " + c.compare + " -o " + out.string()).code == 0);
        const Image row = read_png(out);
        const int n = int(c.panels.size());
        CHECK(row.width == n * 90 + (n + 1) * 2);
        CHECK(row.height == 70 + 4);
        for (int i = 0; i < n; ++i) {
            CAPTURE(c.panels[i]);
            REQUIRE(run_baryon(base + c.panels[i] + " -o " + one.string()).code == 0);
            CHECK(panel_matches(row, i, read_png(one), 90, 70));
        }
    }
}

TEST_CASE("--compare replaces the flag's own uses, and loads one scene per set of scene flags") {
    const auto out = scratch("compare.png");
    const auto one = scratch("one.png");
    // --light is repeatable: a panel's value replaces every --light given.
    REQUIRE(run_baryon("render --size 80x60 --light 1,0,0 --light 0,0,1 --compare "
                       "light=0,1,0,-1,0,0 --fov 30 -o " +
                       out.string())
                .code == 0);
    const Image row = read_png(out);
    REQUIRE(run_baryon("render --size 80x60 --light -1,0,0 --fov 30 -o " + one.string()).code == 0);
    CHECK(panel_matches(row, 1, read_png(one), 80, 60));
    // A flag given before is overridden per panel, whatever its place in the command line.
    REQUIRE(
        run_baryon("render --fov 10 --size 80x60 --compare fov=30,50 -o " + out.string()).code ==
        0);
    REQUIRE(run_baryon("render --size 80x60 --fov 50 -o " + one.string()).code == 0);
    CHECK(panel_matches(read_png(out), 1, read_png(one), 80, 60));
}

TEST_CASE("--compare-shading is --compare shading= with the mode alone as the label") {
    const auto a = scratch("short.png");
    const auto b = scratch("long.png");
    REQUIRE(run_baryon("render --size 120x90 --compare-shading flat,phong -o " + a.string()).code ==
            0);
    REQUIRE(run_baryon("render --size 120x90 --compare shading=flat,phong -o " + b.string()).code ==
            0);
    const Image short_form = read_png(a), long_form = read_png(b);
    REQUIRE(short_form.width == long_form.width);
    CHECK(short_form.pixels != long_form.pixels);  // the labels differ
    for (int i = 0; i < 2; ++i) {
        Image panel(120, 90);
        for (int y = 0; y < 90; ++y)
            for (int x = 0; x < 120; ++x)
                std::copy_n(short_form.at(2 + i * 122 + x, 2 + y), 3, panel.at(x, y));
        CHECK(panel_matches(long_form, i, panel, 120, 90));
    }
}

TEST_CASE("--compare: the same image for 1 and 2 threads") {
    const auto a = scratch("t1.png");
    const auto b = scratch("t2.png");
    const std::string cmd =
        "render --size 100x75 --compare normal-transform=direction,inverse-transpose,none "
        "--renderer raycast ";
    REQUIRE(run_baryon(cmd + "--threads 1 -o " + a.string()).code == 0);
    REQUIRE(run_baryon(cmd + "--threads 2 -o " + b.string()).code == 0);
    CHECK(read_png(a).pixels == read_png(b).pixels);
}

TEST_CASE("--compare: an unknown flag or a bad value exits 2 naming what is allowed") {
    const auto out = scratch("bad.png");
    const auto fails = [&](const std::string& args, const std::string& says) {
        CAPTURE(args);
        const auto r = run_baryon("render --size 40x30 " + args + " -o " + out.string());
        CHECK(r.code == 2);
        CHECK(r.err.find(says) != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    };
    fails("--compare colour=1,2", "these can: shading, depth-range, background");
    fails("--compare colour=1,2", "normal-transform");
    fails("--compare output=a.png,b.png", "is not a flag that can be compared");
    fails("--compare size=10x10,20x20", "is not a flag that can be compared");
    fails("--compare threads=1,2", "is not a flag that can be compared");
    fails("--compare normal-transform=direction,wrong", "inverse-transpose, direction, none");
    fails("--compare shading=flat,shiny", "flat, gouraud, phong");
    fails("--compare-shading flat,shiny", "flat, gouraud, phong");
    fails("--compare renderer=raster,gpu", "(raster, raycast)");
    fails("--compare background=0,0,0,1,1", "expected X,Y,Z, got '1,1'");
    fails("--compare fov=30,", "is not a finite number");
    fails("--compare wireframe=yes", "compare it as wireframe=off,on");
    fails("--compare shading", "expected FLAG=VALUE,VALUE,...");
    fails("--compare =flat", "expected FLAG=VALUE,VALUE,...");
    fails("--compare shading=flat --compare-shading phong", "give one --compare");
    fails("--compare cull-backfaces=off,on --renderer raycast", "rasterizer only");
    fails("--compare shading=flat --crosscheck", "--crosscheck");
    fails("--compare fov=1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17", "at most 16");
    fails("--size 9000x10 --compare fov=30,40", "exceed the image limit");
}

TEST_CASE("--compare: the flags that can be compared are read from render --help") {
    const auto r = run_baryon("render --compare nothing=1");
    CHECK(r.code == 2);
    // Both flags of "--near N, --far F", a scene flag and a render flag, but not -o or --size.
    for (const char* flag : {" near,", " far,", " normal-transform", " wireframe-color,", " eye,"})
        CHECK(r.err.find(flag) != std::string::npos);
    CHECK(r.err.find(" size") == std::string::npos);
    CHECK(r.err.find(" output") == std::string::npos);
}
