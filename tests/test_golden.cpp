// Golden images: a fixed set of scenes x modes rendered and compared with the reference PNGs in
// golden/. On a mismatch the actual image and a difference image are written to the build
// folder and their paths printed. `BARYON_UPDATE_GOLDEN=1 make test` rewrites the references;
// a missing reference fails (it is never created silently).
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "golden_scenes.h"
#include "raster/caption.h"
#include "raster/compare.h"
#include "raster/overlay.h"
#include "raster/panels.h"
#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/overlays.h"
#include "scenegraph/primitives.h"
#include "scenegraph/raycast.h"

using namespace baryon;
using raster::ShadingMode;
namespace fs = std::filesystem;
using namespace baryon::test;

namespace {

raster::RenderOptions options(ShadingMode mode, int w = 256, int h = 192) {
    raster::RenderOptions o;
    o.width = w;
    o.height = h;
    o.shading = mode;
    o.threads = 2;
    return o;
}

raster::Image render(const GoldenScene& g, const raster::RenderOptions& o) {
    raster::Renderer renderer(o.threads);
    raster::Image image;
    renderer.render(g.soup, g.camera, g.lighting, o, image);
    return image;
}

// Debug and Release builds give identical bits today (no FMA contraction, no fast-math); the
// tolerance leaves room only for last-bit differences of libm between machines.
const raster::Tolerance kTolerance{2.0f / 255.0f, std::nullopt, 0.0005};

void check_golden(const std::string& name, const raster::Image& actual) {
    const fs::path golden = fs::path(BARYON_SOURCE_DIR) / "golden" / (name + ".png");
    const char* update = std::getenv("BARYON_UPDATE_GOLDEN");
    if (update && std::string(update) == "1") {
        raster::write_png(actual, golden);
        MESSAGE("updated " << golden.string());
        return;
    }
    if (!fs::exists(golden)) {
        FAIL_CHECK("missing golden " << golden.string()
                                     << " (create it with BARYON_UPDATE_GOLDEN=1 make test)");
        return;
    }
    const raster::Image expected = raster::read_png(golden);
    REQUIRE(expected.width == actual.width);
    REQUIRE(expected.height == actual.height);
    const raster::ImageDifference d = raster::compare(expected, actual, kTolerance.threshold);
    if (raster::within(d, kTolerance)) return;
    const fs::path dir = fs::path(BARYON_TEST_TMP) / "golden";
    fs::create_directories(dir);
    const fs::path actual_path = dir / (name + ".actual.png");
    const fs::path diff_path = dir / (name + ".diff.png");
    raster::write_png(actual, actual_path);
    raster::write_png(
        raster::side_by_side(expected, actual,
                             raster::difference_image(expected, actual, kTolerance.threshold)),
        diff_path);
    FAIL_CHECK(name << ": " << d.bad_pixels << " pixels differ by more than "
                    << kTolerance.threshold << " (largest " << d.max_difference << ", PSNR "
                    << d.psnr_db << " dB)\n  expected: " << golden.string()
                    << "\n  actual:   " << actual_path.string()
                    << "\n  diff:     " << diff_path.string() << " (expected | actual | diff)");
}

const ShadingMode kLitModes[] = {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong,
                                 ShadingMode::unlit};

void check_all_modes(const std::string& name, const GoldenScene& scene) {
    for (ShadingMode mode : kLitModes) {
        CAPTURE(raster::to_string(mode));
        check_golden(name + "_" + raster::to_string(mode), render(scene, options(mode)));
    }
}

}  // namespace

TEST_CASE("golden: the default scene in every lit mode") {
    check_all_modes("default", default_scene());
}

TEST_CASE("golden: a coarse sphere in every lit mode") {
    check_all_modes("sphere_coarse", sphere(12, 6));
}

TEST_CASE("golden: a fine sphere in every lit mode") {
    check_all_modes("sphere_fine", sphere(64, 32));
}

TEST_CASE("golden: an instanced scene in every lit mode") {
    check_all_modes("instanced", instanced());
}

TEST_CASE("golden: a scene crossing the near plane in every lit mode") {
    check_all_modes("near_plane", near_plane_crossing());
}

TEST_CASE("golden: the teaching views") {
    const GoldenScene coarse = sphere(12, 6);
    const GoldenScene world = default_scene();
    check_golden("teach_barycentric", render(coarse, options(ShadingMode::barycentric)));
    check_golden("teach_normal", render(world, options(ShadingMode::normal)));
    check_golden("teach_depth", render(world, options(ShadingMode::depth)));
    raster::RenderOptions wire = options(ShadingMode::phong);
    wire.wireframe = true;
    check_golden("teach_wireframe", render(coarse, wire));
    wire.shading = ShadingMode::barycentric;
    wire.wireframe_color = glm::vec3(1.0f);
    check_golden("teach_barycentric_wireframe", render(world, wire));

    std::vector<raster::Image> panels;
    std::vector<std::string> labels;
    for (ShadingMode mode : {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong}) {
        panels.push_back(render(coarse, options(mode, 160, 160)));
        labels.push_back(raster::to_string(mode));
    }
    check_golden("teach_compare_shading", raster::compose_panels(panels, labels, 3));
}

TEST_CASE("a golden comparison fails for a perturbed image") {
    // The check itself must be able to fail: a render with one mode swapped is not its golden.
    const GoldenScene coarse = sphere(12, 6);
    const raster::Image flat = render(coarse, options(ShadingMode::flat));
    const raster::Image phong = render(coarse, options(ShadingMode::phong));
    CHECK_FALSE(raster::within(raster::compare(flat, phong, kTolerance.threshold), kTolerance));
    raster::Image nudged = phong;
    nudged.at(100, 100)[0] ^= 0x40;
    CHECK(raster::within(raster::compare(phong, nudged, kTolerance.threshold), kTolerance));
    for (int i = 0; i < 200; ++i) nudged.at(i, 96)[1] ^= 0x40;
    CHECK_FALSE(raster::within(raster::compare(phong, nudged, kTolerance.threshold), kTolerance));
}

// Overlays and text over the same scenes: drawn after shading, with the visibility buffer the
// render kept for the depth test.
namespace {

const raster::Font& test_font() {
    static const raster::Font font = raster::Font::load(raster::find_font(std::nullopt));
    return font;
}

raster::Image render_overlaid(const GoldenScene& g, const raster::RenderOptions& o,
                              const raster::Overlay& overlay, bool on_top) {
    raster::Renderer renderer(o.threads);
    renderer.set_keep_visibility(true);
    raster::Image image;
    renderer.render(g.soup, g.camera, g.lighting, o, image);
    raster::OverlayStyle style;
    style.on_top = on_top;
    style.text.pixel_height = raster::default_text_height(o.height);
    raster::draw_overlay(image, renderer.visibility(), g.camera, overlay, style, &test_font());
    return image;
}

}  // namespace

TEST_CASE("golden: vertex and face normals over a coarse sphere") {
    const GoldenScene coarse = sphere(12, 6);
    raster::Overlay overlay = scene::vertex_normals(coarse.soup, 0.35f);
    overlay.append(scene::face_normals(coarse.soup, 0.25f));
    check_golden("overlay_normals",
                 render_overlaid(coarse, options(ShadingMode::flat), overlay, false));
}

TEST_CASE("golden: the robot arm's joint frames, drawn on top") {
    const GoldenScene world = default_scene();
    std::vector<scene::NodeId> joints;
    for (const char* name : {"robot", "base", "lower_arm", "upper_arm", "hand"})
        joints.push_back(*world.graph.find(name));
    check_golden("overlay_axes",
                 render_overlaid(world, options(ShadingMode::phong),
                                 scene::node_axes(world.graph, joints, 0.9f), true));
}

TEST_CASE("golden: a picked ray with its hit point and both normals") {
    // On the coarse sphere, flat shaded: the geometric normal (magenta) of the facet the ray hits
    // and the interpolated shading normal (cyan) at the hit differ visibly.
    const GoldenScene coarse = sphere(12, 6);
    const scene::RaycastScene caster(coarse.graph);
    scene::Ray ray;
    ray.origin = {-0.3f, 0.75f, 2.0f};
    ray.direction = {-0.42f, -0.28f, -1.55f};
    const scene::RayOverlay r = scene::ray_overlay(caster, ray, raster::bounds(coarse.soup), 0.5f);
    REQUIRE(r.hit);
    check_golden("overlay_ray",
                 render_overlaid(coarse, options(ShadingMode::flat), r.overlay, false));
}

TEST_CASE("golden: node names at their origins, and a caption") {
    // The boxes' names sit at their centres, inside them: drawn on top.
    const GoldenScene boxes = near_plane_crossing();
    check_golden("overlay_labels", render_overlaid(boxes, options(ShadingMode::phong),
                                                   scene::node_labels(boxes.graph), true));
    raster::CaptionStyle style;
    style.text.pixel_height = raster::default_text_height(192);
    const GoldenScene coarse = sphere(12, 6);
    check_golden("caption",
                 raster::add_caption(render(coarse, options(ShadingMode::gouraud)),
                                     "Gouraud: lit at the vertices, colours interpolated",
                                     test_font(), style));
}

TEST_CASE("golden: each instance's world box") {
    const GoldenScene cones = instanced();
    check_golden("overlay_bounds",
                 render_overlaid(cones, options(ShadingMode::phong),
                                 scene::instance_bounds(scene::flatten(cones.graph)), false));
}
