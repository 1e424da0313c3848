// Golden images: a fixed set of scenes x modes rendered and compared with the reference PNGs in
// golden/ by baryon/testing/golden.h. On a mismatch the actual image and an expected | actual |
// diff image are written to the build folder and their paths printed.
// `BARYON_UPDATE_GOLDEN=1 make test` rewrites the references whose pixels changed; a missing
// reference fails (it is never created silently).
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "baryon/testing/doctest.h"
#include "golden_scenes.h"
#include "raster/caption.h"
#include "raster/compare.h"
#include "raster/overlay.h"
#include "raster/panels.h"
#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/load.h"
#include "scenegraph/overlays.h"
#include "scenegraph/primitives.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"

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
const baryon::testing::GoldenOptions kGolden{2.0f / 255.0f, 0, 0.0005};

// golden/NAME.png; a failure's images go to the build folder's tmp/golden/.
void check_golden(const std::string& name, const raster::Image& actual) {
    baryon::testing::GoldenOptions options = kGolden;
    options.output_dir = fs::path(BARYON_TEST_TMP) / "golden";
    BARYON_CHECK_GOLDEN(actual, fs::path(BARYON_SOURCE_DIR) / "golden" / (name + ".png"), options);
}

const ShadingMode kLitModes[] = {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong,
                                 ShadingMode::unlit};

void check_all_modes(const std::string& name, const GoldenScene& scene) {
    for (ShadingMode mode : kLitModes) {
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

TEST_CASE("golden: a skinned tube bent at its middle joint, in phong and gouraud") {
    check_golden("bent_tube_phong", render(bent_tube(), options(ShadingMode::phong)));
    check_golden("bent_tube_gouraud", render(bent_tube(), options(ShadingMode::gouraud)));
}

TEST_CASE("golden: every golden scene multisampled at 4x in phong, and the default at 16x") {
    raster::RenderOptions o = options(ShadingMode::phong);
    o.samples = 4;
    check_golden("default_phong_4x", render(default_scene(), o));
    check_golden("sphere_coarse_phong_4x", render(sphere(12, 6), o));
    check_golden("sphere_fine_phong_4x", render(sphere(64, 32), o));
    check_golden("instanced_phong_4x", render(instanced(), o));
    check_golden("near_plane_phong_4x", render(near_plane_crossing(), o));
    o.samples = 16;
    check_golden("default_phong_16x", render(default_scene(), o));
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

namespace {

// The lecture's normal-transform picture, from the scene file the README's command renders: the
// same ellipsoid with its normals moved as directions (wrong) and by the inverse transpose.
raster::Image ellipsoid_panels(std::initializer_list<scene::NormalTransform> hows) {
    const scene::Scene s =
        scene::load_scene(fs::path(BARYON_SOURCE_DIR) / "examples/scenes/ellipsoid.json");
    std::vector<raster::Image> panels;
    std::vector<std::string> labels;
    for (const scene::NormalTransform how : hows) {
        GoldenScene g{
            {}, scene::flatten(s, scene::FlattenOptions{0, how}).soup, *s.camera, *s.lighting};
        panels.push_back(render(g, options(ShadingMode::phong, 400, 300)));
        labels.push_back(std::string("normal-transform=") + scene::to_string(how));
    }
    return raster::compose_panels(panels, labels, int(panels.size()));
}

}  // namespace

TEST_CASE("golden: an ellipsoid's normals moved as directions beside the inverse transpose") {
    check_golden("teach_normal_transform",
                 ellipsoid_panels({scene::NormalTransform::direction,
                                   scene::NormalTransform::inverse_transpose}));
}

TEST_CASE("golden: an ellipsoid's normals left in model space (normal-transform none)") {
    check_golden("teach_normal_transform_none", ellipsoid_panels({scene::NormalTransform::none}));
}

TEST_CASE("golden: the depth view with a chosen range") {
    // teach_depth's view with a range chosen around the arm and the tori, so that the ground
    // plane's far end no longer flattens their greys.
    raster::RenderOptions ranged = options(ShadingMode::depth);
    ranged.depth_range = raster::DepthRange{6.0f, 13.0f};
    check_golden("teach_depth_range", render(default_scene(), ranged));
}

TEST_CASE("a golden comparison fails for a perturbed image") {
    // The check itself must be able to fail: a render with one mode swapped is not its golden.
    const GoldenScene coarse = sphere(12, 6);
    const raster::Image flat = render(coarse, options(ShadingMode::flat));
    const raster::Image phong = render(coarse, options(ShadingMode::phong));
    const raster::Tolerance tolerance = baryon::testing::tolerance(kGolden);
    CHECK_FALSE(raster::within(raster::compare(flat, phong, tolerance.threshold), tolerance));
    raster::Image nudged = phong;
    nudged.at(100, 100)[0] ^= 0x40;
    CHECK(raster::within(raster::compare(phong, nudged, tolerance.threshold), tolerance));
    for (int i = 0; i < 200; ++i) nudged.at(i, 96)[1] ^= 0x40;
    CHECK_FALSE(raster::within(raster::compare(phong, nudged, tolerance.threshold), tolerance));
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

namespace {

// The shared-edge picture: two triangles of a square, split along its diagonal, with the
// square's corners on pixel centres of an 8x8 image, so that the diagonal and all four sides
// run through pixel centres. Which pixels each triangle gets is decided by the rasterizer's
// top-left rule and by the ray caster's watertight tie-break, each triangle alone.
constexpr int kEdgeImage = 8;
// Screen (x right, y down) to world (x right, y up) for the camera below: world y = 8 - row.
const glm::vec3 kTopLeft(1.5f, 6.5f, 0), kTopRight(6.5f, 6.5f, 0), kBottomRight(6.5f, 1.5f, 0),
    kBottomLeft(1.5f, 1.5f, 0);

raster::Camera edge_camera() {
    raster::Camera c;
    c.eye = glm::vec3(4, 4, 10);
    c.target = glm::vec3(4, 4, 0);
    c.projection = raster::Projection::orthographic;
    c.ortho_height = 8.0f;
    c.near = 1.0f;
    c.far = 20.0f;
    return c;
}

// Per pixel: 1 where the triangle (a, b, c) covers the pixel centre.
using Mask = std::vector<std::uint8_t>;

Mask raster_mask(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    raster::TriangleSoup soup;
    soup.positions = {a, b, c};
    soup.triangles = {glm::uvec3(0, 1, 2)};
    soup.object_ids = {0};
    soup.material_ids = {0};
    raster::Renderer renderer(1);
    raster::Image image;
    renderer.render(soup, edge_camera(), raster::Lighting::default_lighting(),
                    options(ShadingMode::unlit, kEdgeImage, kEdgeImage), image);
    Mask mask(kEdgeImage * kEdgeImage);
    for (int y = 0; y < kEdgeImage; ++y)
        for (int x = 0; x < kEdgeImage; ++x)
            mask[y * kEdgeImage + x] =
                renderer.visibility().triangle_at(x, y) != raster::kNoTriangle;
    return mask;
}

Mask raycast_mask(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    scene::Scene s;
    scene::Mesh mesh;
    mesh.positions = {a, b, c};
    mesh.triangles = {glm::uvec3(0, 1, 2)};
    s.add_instance(s.add_node("triangle"), s.add_mesh(mesh));
    const scene::RaycastScene rays(s);
    const scene::PixelRays pixels(edge_camera(), kEdgeImage, kEdgeImage);
    Mask mask(kEdgeImage * kEdgeImage);
    for (int y = 0; y < kEdgeImage; ++y)
        for (int x = 0; x < kEdgeImage; ++x)
            mask[y * kEdgeImage + x] = rays.intersect(pixels.ray(x + 0.5f, y + 0.5f)).has_value();
    return mask;
}

// The two masks magnified: each pixel a 40x40 cell in the colour of the triangle that owns its
// centre (orange: the upper right one, blue: the lower left one; light grey: neither; red:
// both, which must never happen), a grid between cells, the triangles' edges as dark lines and
// every pixel centre as a dot (white where it lies on an edge, so the decided ones stand out).
raster::Image edge_diagram(const Mask& upper, const Mask& lower) {
    constexpr int kCell = 40;
    const int size = kEdgeImage * kCell;
    raster::Image image(size, size);
    const auto paint = [&](int x, int y, glm::vec3 colour) {
        if (x < 0 || y < 0 || x >= size || y >= size) return;
        std::uint8_t* p = image.at(x, y);
        for (int k = 0; k < 3; ++k) p[k] = std::uint8_t(colour[k] * 255.0f + 0.5f);
    };
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const int i = (y / kCell) * kEdgeImage + x / kCell;
            const glm::vec3 colour = upper[i] && lower[i] ? glm::vec3(0.9f, 0.1f, 0.1f)
                                     : upper[i]           ? glm::vec3(0.95f, 0.6f, 0.2f)
                                     : lower[i]           ? glm::vec3(0.3f, 0.55f, 0.9f)
                                                          : glm::vec3(0.88f);
            const bool grid = x % kCell == 0 || y % kCell == 0;
            paint(x, y, grid ? colour * 0.8f : colour);
        }
    // Screen coordinates (pixels, y down) to the picture's.
    const auto segment = [&](glm::vec2 from, glm::vec2 to) {
        for (int s = 0; s <= 4 * size; ++s) {
            const glm::vec2 p = (from + (to - from) * (float(s) / float(4 * size))) * float(kCell);
            for (int dy = -1; dy <= 0; ++dy)
                for (int dx = -1; dx <= 0; ++dx)
                    paint(int(p.x) + dx, int(p.y) + dy, glm::vec3(0.15f));
        }
    };
    const glm::vec2 tl(1.5f, 1.5f), tr(6.5f, 1.5f), br(6.5f, 6.5f), bl(1.5f, 6.5f);
    segment(tl, tr);
    segment(tr, br);
    segment(br, bl);
    segment(bl, tl);
    segment(tl, br);
    for (int cy = 0; cy < kEdgeImage; ++cy)
        for (int cx = 0; cx < kEdgeImage; ++cx) {
            const bool inside_box = cx >= 1 && cx <= 6 && cy >= 1 && cy <= 6;
            const bool on_edge =
                inside_box && (cx == 1 || cx == 6 || cy == 1 || cy == 6 || cx == cy);
            const int px = cx * kCell + kCell / 2, py = cy * kCell + kCell / 2;
            const int r = on_edge ? 4 : 2;
            for (int dy = -r; dy <= r; ++dy)
                for (int dx = -r; dx <= r; ++dx)
                    if (dx * dx + dy * dy <= r * r)
                        paint(px + dx, py + dy,
                              on_edge && dx * dx + dy * dy >= (r - 1) * (r - 1) ? glm::vec3(0.1f)
                              : on_edge                                         ? glm::vec3(1.0f)
                                                                                : glm::vec3(0.2f));
        }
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

TEST_CASE(
    "shared edge pixels are covered exactly once, by the top-left rule and by the ray caster") {
    // The upper right and the lower left triangle of the square, both counter-clockwise.
    const Mask raster_upper = raster_mask(kTopLeft, kBottomRight, kTopRight);
    const Mask raster_lower = raster_mask(kTopLeft, kBottomLeft, kBottomRight);
    const Mask ray_upper = raycast_mask(kTopLeft, kBottomRight, kTopRight);
    const Mask ray_lower = raycast_mask(kTopLeft, kBottomLeft, kBottomRight);
    int diagonal_raster_upper = 0, diagonal_ray_upper = 0;
    for (int y = 0; y < kEdgeImage; ++y)
        for (int x = 0; x < kEdgeImage; ++x) {
            CAPTURE(x);
            CAPTURE(y);
            const int i = y * kEdgeImage + x;
            // Never both; every centre strictly inside the square (the diagonal's too) by one.
            CHECK_FALSE((raster_upper[i] && raster_lower[i]));
            CHECK_FALSE((ray_upper[i] && ray_lower[i]));
            if (x > 1 && x < 6 && y > 1 && y < 6) {
                CHECK(raster_upper[i] + raster_lower[i] == 1);
                CHECK(ray_upper[i] + ray_lower[i] == 1);
            }
            if (x == y && x > 1 && x < 6) {
                diagonal_raster_upper += raster_upper[i];
                diagonal_ray_upper += ray_upper[i];
            }
            // The top-left rule: centres on the square's top and left sides are in, centres on
            // its bottom and right sides are out (corners shared with them too).
            const bool in_square = x >= 1 && x <= 6 && y >= 1 && y <= 6;
            if (in_square && (x == 6 || y == 6)) CHECK(raster_upper[i] + raster_lower[i] == 0);
            if (in_square && x < 6 && y < 6) CHECK(raster_upper[i] + raster_lower[i] == 1);
            // The ray caster, looking down -z here: as if the ray moved up and to the right, so
            // the bottom and left sides are in, the top and right ones out.
            if (in_square && (y == 1 || x == 6)) CHECK(ray_upper[i] + ray_lower[i] == 0);
            if (in_square && x < 6 && y > 1) CHECK(ray_upper[i] + ray_lower[i] == 1);
        }
    // The diagonal goes wholly to one side under each rule (which side is the rule's choice).
    CHECK((diagonal_raster_upper == 0 || diagonal_raster_upper == 4));
    CHECK((diagonal_ray_upper == 0 || diagonal_ray_upper == 4));
    // Labelled in the rows outside the square, which hold no decision.
    raster::Image raster_panel = edge_diagram(raster_upper, raster_lower);
    raster::Image ray_panel = edge_diagram(ray_upper, ray_lower);
    raster::draw_label(raster_panel, 6, 294, "top and left sides in");
    raster::draw_label(ray_panel, 6, 294, "bottom and left sides in");
    check_golden("teach_shared_edge",
                 raster::compose_panels({raster_panel, ray_panel},
                                        {"rasterizer: top-left rule", "ray caster: watertight"}, 2,
                                        8, glm::vec3(1.0f)));
}

namespace {

// A scene file rendered through its own camera and lights, or through `camera` when it has none
// (the glTF sample models carry no camera).
raster::Image render_file(const fs::path& path, const raster::RenderOptions& o,
                          const std::optional<raster::Camera>& camera = std::nullopt) {
    const scene::Scene s = scene::load_scene(path);
    GoldenScene g{{},
                  scene::flatten(s).soup,
                  camera ? *camera : *s.camera,
                  s.lighting ? *s.lighting : raster::Lighting::default_lighting()};
    return render(g, o);
}

const fs::path kSampleModels = "/usr/share/assimp/models/glTF2";

raster::Camera box_camera() {
    raster::Camera camera;
    camera.eye = {1.5f, 1.2f, 2.2f};
    camera.target = {0.0f, 0.0f, 0.0f};
    camera.near = 0.1f;
    camera.far = 20.0f;
    return camera;
}

fs::path checker_floor() {
    return fs::path(BARYON_SOURCE_DIR) / "examples/scenes/checker_floor.json";
}

}  // namespace

TEST_CASE("golden: textured glTF sample models") {
    const fs::path box = kSampleModels / "BoxTextured-glTF/BoxTextured.gltf";
    check_golden("textured_box_phong", render_file(box, options(ShadingMode::phong), box_camera()));
    raster::RenderOptions four = options(ShadingMode::phong);
    four.samples = 4;
    check_golden("textured_box_phong_4x", render_file(box, four, box_camera()));
    check_golden("textured_box_uv", render_file(box, options(ShadingMode::uv), box_camera()));
    raster::Camera front;
    front.eye = {0.0f, 0.0f, 3.2f};
    front.target = {0.0f, 0.0f, 0.0f};
    front.near = 0.1f;
    front.far = 20.0f;
    check_golden("texture_transform",
                 render_file(kSampleModels / "textureTransform/TextureTransformTest.gltf",
                             options(ShadingMode::unlit, 320, 240), front));
}

TEST_CASE("golden: a checkered floor, affine beside perspective-correct, and its mip levels") {
    std::vector<raster::Image> panels;
    std::vector<std::string> labels;
    for (const raster::TextureInterpolation how :
         {raster::TextureInterpolation::affine, raster::TextureInterpolation::perspective}) {
        raster::RenderOptions o = options(ShadingMode::phong, 320, 214);
        o.texture_interpolation = how;
        panels.push_back(render_file(checker_floor(), o));
        labels.push_back(std::string("texture-interpolation=") + raster::to_string(how));
    }
    check_golden("teach_texture_interpolation", raster::compose_panels(panels, labels, 2));
    check_golden("teach_mip_level",
                 render_file(checker_floor(), options(ShadingMode::mip_level, 320, 214)));
}

TEST_CASE("golden: a checkered plane crossing the near plane") {
    // The floor runs from behind the eye to the horizon: its triangles are clipped at the near
    // plane, and their texture coordinates still come from the unclipped corners.
    raster::Camera camera;
    camera.eye = {0.3f, 1.0f, 0.0f};
    camera.target = {0.0f, 0.2f, -4.0f};
    camera.near = 0.3f;
    camera.far = 60.0f;
    check_golden("textured_near_plane",
                 render_file(checker_floor(), options(ShadingMode::phong, 320, 214), camera));
}
