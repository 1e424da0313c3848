// The teaching scenes of docs/lecture.md (examples/scenes/lecture/) load, render, and show what
// the handout says they show.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "cli_support.h"
#include "raster/image.h"

namespace fs = std::filesystem;
using namespace baryon::test;

namespace {

const fs::path kLecture = fs::path(BARYON_SOURCE_DIR) / "examples/scenes/lecture";

// The shared-edge square seen one world unit per pixel, as in the handout.
// Linear bytes: the colours only tell the two triangles apart.
const std::string kEdgeView =
    " --size 16x16 --orthographic --eye 8,8,5 --target 8,8,0 --color-space linear ";

bool is_orange(const std::uint8_t* p) {
    return p[0] > 200 && p[2] < 60;
}
bool is_blue(const std::uint8_t* p) {
    return p[2] > 200 && p[0] < 60;
}

}  // namespace

TEST_CASE("the lecture's scenes render") {
    for (const char* scene : {"ellipsoid.json", "coarse_sphere.json", "shared_edge.obj"}) {
        CAPTURE(std::string(scene));
        const fs::path out = scratch("lecture.png");
        CHECK(
            run_baryon("render " + (kLecture / scene).string() + " --size 64x48 -o " + out.string())
                .code == 0);
        CHECK(fs::exists(out));
    }
}

TEST_CASE("the ellipsoid is the unit sphere under T(1,1,0) S(1,2,1)") {
    const Run r = run_baryon("info " + (kLecture / "ellipsoid.json").string());
    REQUIRE(r.code == 0);
    CHECK(r.out.find("world bounds: (0, -1, -1) .. (2, 3, 1)") != std::string::npos);
}

TEST_CASE(
    "on the shared edge each renderer draws every pixel once, and they break the tie "
    "differently") {
    const std::string scene = (kLecture / "shared_edge.obj").string();
    const fs::path raster = scratch("edge_raster.png"), raycast = scratch("edge_raycast.png");
    REQUIRE(
        run_baryon("render " + scene + kEdgeView + "--shading unlit -o " + raster.string()).code ==
        0);
    REQUIRE(run_baryon("render " + scene + kEdgeView + "--shading unlit --renderer raycast -o " +
                       raycast.string())
                .code == 0);
    const baryon::raster::Image a = baryon::raster::read_png(raster);
    const baryon::raster::Image b = baryon::raster::read_png(raycast);
    REQUIRE(a.width == 16);
    REQUIRE(b.width == 16);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            CAPTURE(x);
            CAPTURE(y);
            // Row 0 is the top: pixel (x, y) has its centre at world (x + 0.5, 15.5 - y).
            const int wx = x, wy = 15 - y;
            // Every pixel is one triangle's colour: no crack shows the background.
            CHECK((is_orange(a.at(x, y)) || is_blue(a.at(x, y))));
            CHECK((is_orange(b.at(x, y)) || is_blue(b.at(x, y))));
            if (wx > wy) {  // below the diagonal: the lower triangle in both
                CHECK(is_orange(a.at(x, y)));
                CHECK(is_orange(b.at(x, y)));
            } else if (wx < wy) {
                CHECK(is_blue(a.at(x, y)));
                CHECK(is_blue(b.at(x, y)));
            } else {  // the centre is on the shared edge: the top-left rule vs the tie-break
                CHECK(is_orange(a.at(x, y)));
                CHECK(is_blue(b.at(x, y)));
            }
        }
    const Run c =
        run_baryon("render " + scene + kEdgeView + "--crosscheck --crosscheck-threshold 0 -o " +
                   scratch("edge_cc.png").string());
    CHECK(c.code == 0);
    CHECK(c.out.find("256 covered pixels; same triangle 93.7500% (240)") != std::string::npos);
}
