// The depth view's grey ramp: by default it spans the visible depths; a given range
// (RenderOptions::depth_range, --depth-range NEAR,FAR) is linear in view depth, white at NEAR and
// black at FAR, in the rasterizer and in the ray caster alike.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "golden_scenes.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"

using namespace baryon;
using raster::ShadingMode;

namespace {

raster::RenderOptions depth_options(std::optional<raster::DepthRange> range = std::nullopt) {
    raster::RenderOptions o;
    o.width = 96;
    o.height = 72;
    o.shading = ShadingMode::depth;
    o.threads = 2;
    o.depth_range = range;
    return o;
}

// The two renderers, on the same scene, camera and options.
raster::Image rasterized(const test::GoldenScene& g, const raster::RenderOptions& o,
                         raster::VisibilityBuffer* vis = nullptr) {
    raster::Renderer renderer(o.threads);
    raster::Image image;
    renderer.render(g.soup, g.camera, g.lighting, o, image);
    if (vis) *vis = renderer.visibility();
    return image;
}

raster::Image ray_cast(const test::GoldenScene& g, const raster::RenderOptions& o,
                       raster::VisibilityBuffer* vis = nullptr) {
    const scene::RaycastScene rays(g.graph);
    const scene::Flattened flat = scene::flatten(g.graph);
    raster::Image image;
    raster::VisibilityBuffer visibility;
    scene::render_raycast(rays, flat, g.camera, g.lighting, o, image, visibility);
    if (vis) *vis = visibility;
    return image;
}

// A floor seen straight from above at height 5: every pixel at view depth 5.
test::GoldenScene floor_from_above() {
    scene::Scene s;
    scene::Mesh floor = scene::make_plane(40.0f, 2);
    floor.material = s.add_material(test::material({0.5f, 0.5f, 0.5f}));
    s.add_instance(s.add_node("floor"), s.add_mesh(std::move(floor)));
    raster::Camera camera;
    camera.eye = {0.0f, 5.0f, 0.0f};
    camera.target = {0.0f, 0.0f, 0.0f};
    camera.up = {0.0f, 0.0f, -1.0f};
    camera.near = 1.0f;
    camera.far = 20.0f;
    raster::TriangleSoup soup = scene::flatten(s).soup;
    return {std::move(s), std::move(soup), camera, raster::Lighting::default_lighting()};
}

int centre_grey(const raster::Image& image) {
    return image.at(image.width / 2, image.height / 2)[0];
}

}  // namespace

TEST_CASE("the depth view given its visible range is byte-identical to the default depth view") {
    const test::GoldenScene g = test::default_scene();
    for (const bool raycast : {false, true}) {
        CAPTURE(raycast);
        raster::VisibilityBuffer vis;
        const raster::Image automatic =
            raycast ? ray_cast(g, depth_options(), &vis) : rasterized(g, depth_options(), &vis);
        raster::DepthRange visible{-1.0f, -1.0f};
        raster::visible_depth_range(vis, g.camera, visible.near, visible.far);
        REQUIRE(visible.near > 0.0f);
        REQUIRE(visible.far > visible.near);
        const raster::Image given =
            raycast ? ray_cast(g, depth_options(visible)) : rasterized(g, depth_options(visible));
        CHECK(automatic.pixels == given.pixels);
        // A narrower range is another picture.
        const raster::DepthRange narrow{visible.near + 1.0f, visible.far - 3.0f};
        const raster::Image narrowed =
            raycast ? ray_cast(g, depth_options(narrow)) : rasterized(g, depth_options(narrow));
        CHECK(automatic.pixels != narrowed.pixels);
    }
}

TEST_CASE("a depth range paints white at NEAR, black at FAR, and is linear in view depth") {
    const test::GoldenScene g = floor_from_above();
    for (const bool raycast : {false, true}) {
        CAPTURE(raycast);
        const auto grey = [&](float near, float far) {
            const raster::RenderOptions o = depth_options(raster::DepthRange{near, far});
            return centre_grey(raycast ? ray_cast(g, o) : rasterized(g, o));
        };
        CHECK(grey(5.0f, 10.0f) == 255);  // the floor at NEAR
        CHECK(grey(0.0f, 5.0f) == 0);     // at FAR
        CHECK(grey(6.0f, 9.0f) == 255);   // nearer than NEAR: clamped to white
        CHECK(grey(1.0f, 4.0f) == 0);     // farther than FAR: clamped to black
        // Halfway, whichever range puts it halfway; a quarter of the way is lighter.
        const int half = grey(0.0f, 10.0f);
        CHECK(half > 0);
        CHECK(half < 255);
        CHECK(grey(4.0f, 6.0f) == half);
        CHECK(grey(2.5f, 7.5f) == half);
        CHECK(grey(0.0f, 20.0f) > half);
    }
}

TEST_CASE("a depth range that is not 0 <= near < far, all finite, is refused") {
    const test::GoldenScene g = floor_from_above();
    for (const raster::DepthRange bad :
         {raster::DepthRange{5.0f, 5.0f}, raster::DepthRange{6.0f, 5.0f},
          raster::DepthRange{-1.0f, 5.0f}, raster::DepthRange{0.0f, INFINITY},
          raster::DepthRange{NAN, 1.0f}}) {
        CAPTURE(bad.near);
        CAPTURE(bad.far);
        CHECK_THROWS_AS(raster::check_options(depth_options(bad)), Error);
        CHECK_THROWS_AS(rasterized(g, depth_options(bad)), Error);
        CHECK_THROWS_AS(ray_cast(g, depth_options(bad)), Error);
    }
}

TEST_CASE("--depth-range renders the depth view with that range, a bad range is exit 2") {
    using namespace baryon::test;
    const std::filesystem::path plain = scratch("depth.png"), ranged = scratch("ranged.png");
    REQUIRE(run_baryon("render --shading depth --size 64x48 -o " + plain.string()).code == 0);
    REQUIRE(
        run_baryon("render --shading depth --size 64x48 --depth-range 6,13 -o " + ranged.string())
            .code == 0);
    CHECK(raster::read_png(plain).pixels != raster::read_png(ranged).pixels);
    for (const char* range :
         {"5,5", "6,5", "-1,5", "1,inf", "nan,3", "1", "1,2,3", "a,b", ",", "1,"}) {
        CAPTURE(std::string(range));
        const std::filesystem::path out = scratch("bad.png");
        const Run r = run_baryon(std::string("render --shading depth --depth-range=") + range +
                                 " -o " + out.string());
        CHECK(r.code == 2);
        CHECK(r.err.find("--depth-range") != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}
