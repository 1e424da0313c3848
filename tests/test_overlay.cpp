// Overlays: what the scene graph makes (normals, frames, rays, boxes, names) and how the
// rasterizer draws it (depth test, near-plane clipping, thread-count independence, agreement
// between the two renderers), and the render command's overlay flags.
#include <doctest/doctest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "golden_scenes.h"
#include "raster/overlay.h"
#include "raster/rasterizer.h"
#include "scenegraph/overlays.h"
#include "scenegraph/pose.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"
#include "visibility_support.h"

using namespace baryon;
using namespace baryon::test;

namespace {

// A grey square in the plane z = 0, two units wide, seen from (0, 0, 3).
struct Wall {
    raster::TriangleSoup soup;
    raster::Camera camera;
    raster::RenderOptions options;
};

Wall wall() {
    Wall w;
    w.soup.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    w.soup.triangles = {{0, 1, 2}, {0, 2, 3}};
    w.soup.object_ids = {0, 0};
    w.soup.material_ids = {0, 0};
    w.camera.eye = {0, 0, 3};
    w.camera.near = 0.5f;
    w.camera.far = 10.0f;
    w.options.width = 64;
    w.options.height = 64;
    w.options.shading = raster::ShadingMode::unlit;
    w.options.threads = 1;
    return w;
}

std::size_t changed_pixels(const raster::Image& a, const raster::Image& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); i += 3)
        n += a.pixels[i] != b.pixels[i] || a.pixels[i + 1] != b.pixels[i + 1] ||
             a.pixels[i + 2] != b.pixels[i + 2];
    return n;
}

bool same_pixel(const raster::Image& a, const raster::Image& b, int x, int y) {
    return std::equal(a.at(x, y), a.at(x, y) + 3, b.at(x, y));
}

raster::Overlay red_line(glm::vec3 from, glm::vec3 to) {
    raster::Overlay o;
    o.lines.push_back({from, to, glm::vec3(1, 0, 0), false});
    return o;
}

}  // namespace

TEST_CASE("an overlay behind a surface is hidden by the depth test and shown by on_top") {
    const Wall w = wall();
    raster::Renderer renderer(1);
    renderer.set_keep_visibility(true);
    raster::Image base;
    renderer.render(w.soup, w.camera, raster::Lighting::default_lighting(), w.options, base);
    const raster::Overlay behind = red_line({-0.5f, 0, -1}, {0.5f, 0, -1});
    const raster::Overlay in_front = red_line({-0.5f, 0, 0.5f}, {0.5f, 0, 0.5f});

    raster::OverlayStyle style;
    raster::Image hidden = base;
    raster::draw_overlay(hidden, renderer.visibility(), w.camera, behind, style, nullptr);
    CHECK(changed_pixels(base, hidden) == 0);

    raster::Image front = base;
    raster::draw_overlay(front, renderer.visibility(), w.camera, in_front, style, nullptr);
    CHECK(changed_pixels(base, front) > 20);

    style.on_top = true;
    raster::Image on_top = base;
    raster::draw_overlay(on_top, raster::VisibilityBuffer{}, w.camera, behind, style, nullptr);
    CHECK(changed_pixels(base, on_top) > 20);
    CHECK(on_top.at(32, 32)[0] > 200);  // red over the middle of the wall
    CHECK(on_top.at(32, 32)[1] < 60);
}

TEST_CASE("a segment from the surface outwards is not cut by the surface it starts on") {
    // A normal starts exactly on its surface: the depth tolerance keeps its first pixels.
    const Wall w = wall();
    raster::Renderer renderer(1);
    raster::Image image;
    renderer.render(w.soup, w.camera, raster::Lighting::default_lighting(), w.options, image);
    const raster::Image base = image;
    raster::Overlay o;
    o.lines.push_back({{0.3f, 0.3f, 0.0f}, {0.3f, 0.3f, 1.0f}, glm::vec3(1, 0, 0), false});
    raster::draw_overlay(image, renderer.visibility(), w.camera, o, raster::OverlayStyle{},
                         nullptr);
    // The start projects to pixel (x, y) = (32 + 0.3 / 0.4142 / 3 * 32, ...) = (39.7, 24.3).
    CHECK_FALSE(same_pixel(base, image, 39, 24));
}

TEST_CASE("a segment crossing behind the eye is clipped at the near plane, not smeared") {
    raster::Camera camera;
    camera.eye = {0, 0, 0};
    camera.target = {0, 0, -1};
    camera.near = 0.1f;
    camera.far = 100.0f;
    raster::Image blank(64, 64);
    std::fill(blank.pixels.begin(), blank.pixels.end(), std::uint8_t(40));
    raster::OverlayStyle style;
    style.on_top = true;
    // From in front, right of the eye, to behind it: the visible part runs from near the centre
    // to the right edge. Projected without clipping, the point behind the eye lands on the left.
    raster::Image image = blank;
    raster::draw_overlay(image, {}, camera, red_line({0.3f, 0, -5}, {0.3f, 0, 5}), style, nullptr);
    std::size_t left = 0, right = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            if (!same_pixel(blank, image, x, y)) (x < 32 ? left : right)++;
    CHECK(left == 0);
    CHECK(right > 20);
    // Wholly behind the eye: nothing at all.
    raster::Image behind = blank;
    raster::draw_overlay(behind, {}, camera, red_line({-1, 0, 1}, {1, 0, 3}), style, nullptr);
    CHECK(changed_pixels(blank, behind) == 0);
}

TEST_CASE("overlays are drawn anti-aliased: partly covered pixels blend") {
    const Wall w = wall();
    raster::Image blank(64, 64);
    raster::OverlayStyle style;
    style.on_top = true;
    style.halo_opacity = 0.0f;  // the colour's own coverage only
    raster::Image image = blank;
    // A slanted white line: along it, pixels from full white to faint.
    raster::Overlay o;
    o.lines.push_back({{-0.8f, -0.5f, 0}, {0.8f, 0.3f, 0}, glm::vec3(1), false});
    raster::draw_overlay(image, {}, w.camera, o, style, nullptr);
    int full = 0, partial = 0;
    for (std::size_t i = 0; i < image.pixels.size(); i += 3) {
        full += image.pixels[i] == 255;
        partial += image.pixels[i] > 0 && image.pixels[i] < 255;
    }
    CHECK(full > 10);
    CHECK(partial > 10);
}

TEST_CASE("an overlaid render is the same for 1 and 4 threads") {
    const GoldenScene coarse = sphere(12, 6);
    raster::Overlay overlay = scene::vertex_normals(coarse.soup, 0.3f);
    overlay.append(scene::face_normals(coarse.soup, 0.3f));
    raster::Image images[2];
    for (int i = 0; i < 2; ++i) {
        raster::RenderOptions o;
        o.width = 96;
        o.height = 72;
        o.threads = i == 0 ? 1 : 4;
        raster::Renderer renderer(o.threads);
        renderer.render(coarse.soup, coarse.camera, coarse.lighting, o, images[i]);
        raster::draw_overlay(images[i], renderer.visibility(), coarse.camera, overlay,
                             raster::OverlayStyle{}, nullptr);
    }
    CHECK(images[0].pixels == images[1].pixels);
}

TEST_CASE("depth-tested overlays agree between the rasterizer and the ray caster") {
    // Where both renderers show the same pixel, the overlay drawn over each (each with its own
    // visibility buffer) shows the same pixel too, up to a few pixels along silhouettes.
    const GoldenScene coarse = sphere(12, 6);
    const scene::Flattened flat = scene::flatten(coarse.graph);
    raster::Overlay overlay = scene::vertex_normals(flat.soup, 0.3f);
    overlay.append(scene::face_normals(flat.soup, 0.3f));
    raster::RenderOptions o;
    o.width = 128;
    o.height = 96;
    o.threads = 2;
    // Linear bytes: the claim is where the overlay lands, whatever the encoding.
    o.color_space = raster::ColorSpace::linear;
    raster::Renderer renderer(o.threads);
    raster::Image raster_base, ray_base;
    renderer.render(flat.soup, coarse.camera, coarse.lighting, o, raster_base);
    const scene::RaycastScene caster(coarse.graph);
    raster::VisibilityBuffer ray_vis;
    scene::render_raycast(caster, flat, coarse.camera, coarse.lighting, o, ray_base, ray_vis);
    raster::Image raster_over = raster_base, ray_over = ray_base;
    raster::draw_overlay(raster_over, renderer.visibility(), coarse.camera, overlay,
                         raster::OverlayStyle{}, nullptr);
    raster::draw_overlay(ray_over, ray_vis, coarse.camera, overlay, raster::OverlayStyle{},
                         nullptr);
    std::size_t overlaid = 0, disagree = 0;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            if (!same_pixel(raster_base, ray_base, x, y)) continue;
            const bool a = !same_pixel(raster_base, raster_over, x, y);
            overlaid += a;
            disagree += !same_pixel(raster_over, ray_over, x, y);
        }
    CHECK(overlaid > 300);
    CHECK(double(disagree) <= 0.01 * double(overlaid));
}

TEST_CASE("the ray overlay ends where the ray caster hits, with both normals from there") {
    const GoldenScene world = default_scene();
    const scene::RaycastScene caster(world.graph);
    scene::Ray ray;
    ray.origin = {0.0f, 5.0f, 0.0f};
    ray.direction = {0.0f, -2.0f, 0.0f};
    const scene::RayOverlay r = scene::ray_overlay(caster, ray, raster::bounds(world.soup), 0.5f);
    const auto hit = caster.raycast(ray);
    REQUIRE(hit);
    REQUIRE(r.hit);
    CHECK(r.end == hit->position);
    REQUIRE(r.overlay.lines.size() == 3);
    CHECK(r.overlay.lines[0].from == ray.origin);
    CHECK(r.overlay.lines[0].to == hit->position);
    CHECK(glm::length(r.overlay.lines[1].to - r.overlay.lines[1].from) == doctest::Approx(0.5f));
    CHECK(glm::dot(glm::normalize(r.overlay.lines[1].to - hit->position), hit->geometric_normal) ==
          doctest::Approx(1.0f));
    CHECK(glm::dot(glm::normalize(r.overlay.lines[2].to - hit->position), hit->shading_normal) ==
          doctest::Approx(1.0f));

    // The same end point as `baryon pick` prints for the same ray.
    const Run pick = run_baryon("pick --ray 0,5,0,0,-2,0 --json");
    REQUIRE(pick.code == 0);
    const nlohmann::json j = nlohmann::json::parse(pick.out);
    REQUIRE(j["hit"].get<bool>());
    CHECK(j["position"][0].get<float>() == r.end.x);
    CHECK(j["position"][1].get<float>() == r.end.y);
    CHECK(j["position"][2].get<float>() == r.end.z);

    // A miss runs to the far end of the scene's box along the ray.
    scene::Ray miss;
    miss.origin = {0.0f, 20.0f, 0.0f};
    miss.direction = {1.0f, 0.0f, 0.0f};
    const raster::Bounds box = raster::bounds(world.soup);
    const scene::RayOverlay m = scene::ray_overlay(caster, miss, box, 0.5f);
    CHECK_FALSE(m.hit);
    CHECK(m.end.x == doctest::Approx(box.hi.x));
    CHECK(m.overlay.lines.size() == 1);
    CHECK(m.overlay.lines[0].arrow);
}

TEST_CASE("the hit dot of a ray overlay lands on the pixel of the hit") {
    const GoldenScene world = default_scene();
    const scene::RaycastScene caster(world.graph);
    raster::RenderOptions o;
    o.width = 160;
    o.height = 120;
    o.threads = 1;
    // The ray through pixel (100, 70) hits what that pixel shows; its dot is drawn there.
    const scene::Ray ray = scene::pixel_ray(world.camera, o.width, o.height, 100.5f, 70.5f);
    const scene::RayOverlay r = scene::ray_overlay(caster, ray, raster::bounds(world.soup), 0.3f);
    REQUIRE(r.hit);
    raster::Renderer renderer(1);
    raster::Image image;
    renderer.render(world.soup, world.camera, world.lighting, o, image);
    raster::Overlay dot_only;
    dot_only.points = r.overlay.points;
    dot_only.points.erase(dot_only.points.begin() + 1, dot_only.points.end());  // the hit
    raster::draw_overlay(image, renderer.visibility(), world.camera, dot_only,
                         raster::OverlayStyle{}, nullptr);
    const std::uint8_t* p = image.at(100, 70);
    CHECK(p[0] == 255);
    CHECK(p[1] == 255);
    CHECK(p[2] == 255);
}

TEST_CASE("a frame's axes are as long as the node's world scale along them") {
    scene::Scene s;
    const scene::NodeId parent = s.add_node("parent", scene::LocalTransform::from_trs({1, 2, 3}));
    const glm::quat turn = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 1, 0)));
    s.add_node("child", scene::LocalTransform::from_trs({0, 1, 0}, turn, {2.0f, 1.0f, 0.5f}),
               parent);
    const raster::Overlay all = scene::node_axes(s, {}, 1.5f);
    CHECK(all.lines.size() == 6);
    const raster::Overlay child = scene::node_axes(s, scene::find_nodes(s, "child"), 1.5f);
    REQUIRE(child.lines.size() == 3);
    const float expected[3] = {3.0f, 1.5f, 0.75f};
    for (int i = 0; i < 3; ++i) {
        CHECK(child.lines[i].from.x == doctest::Approx(1.0f));
        CHECK(child.lines[i].from.y == doctest::Approx(3.0f));
        CHECK(glm::length(child.lines[i].to - child.lines[i].from) == doctest::Approx(expected[i]));
        CHECK(child.lines[i].arrow);
    }
    CHECK(child.lines[0].color == scene::overlay_color::axis_x);
    CHECK(child.lines[2].color == scene::overlay_color::axis_z);
    // Perpendicular in world space: a rotation and a scale along the node's own axes.
    CHECK(glm::dot(child.lines[0].to - child.lines[0].from,
                   child.lines[1].to - child.lines[1].from) == doctest::Approx(0.0f).epsilon(1e-5));
}

TEST_CASE("a node's frame and name are drawn once per path that reaches it") {
    scene::Scene s;
    const scene::NodeId a = s.add_node("a", scene::LocalTransform::from_trs({-1, 0, 0}));
    const scene::NodeId b = s.add_node("b", scene::LocalTransform::from_trs({1, 0, 0}));
    const scene::NodeId shared = s.add_node("shared", {}, a);
    s.nodes[b].children.push_back(shared);
    const raster::Overlay frames = scene::node_axes(s, scene::find_nodes(s, "shared"), 1.0f);
    REQUIRE(frames.lines.size() == 6);
    CHECK(frames.lines[0].from.x == doctest::Approx(-1.0f));
    CHECK(frames.lines[3].from.x == doctest::Approx(1.0f));
    const raster::Overlay names = scene::node_labels(s);
    CHECK(names.labels.size() == 4);  // a, a/shared, b, b/shared
    const raster::Overlay some = scene::node_labels(s, scene::find_nodes(s, "shared"));
    REQUIRE(some.labels.size() == 2);  // a/shared, b/shared
    CHECK(some.labels[0].text == "shared");
}

TEST_CASE("normals overlays: every N-th vertex, face normals perpendicular, 5% default length") {
    const GoldenScene coarse = sphere(12, 6);
    const raster::TriangleSoup& soup = coarse.soup;
    // One normal per surface point: the sphere's 2 poles and 5 rings of 12, not its texture
    // seam copies (the pole copies and each ring's repeated seam vertex).
    const std::size_t points = 2 + 12 * 5;
    CHECK(soup.positions.size() > points);
    CHECK(scene::vertex_normals(soup, 1.0f).lines.size() == points);
    CHECK(scene::vertex_normals(soup, 1.0f, 4).lines.size() == (points + 3) / 4);
    const raster::Overlay faces = scene::face_normals(soup, 0.2f);
    REQUIRE(faces.lines.size() == soup.triangles.size());
    for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
        const glm::uvec3 i = soup.triangles[t];
        const glm::vec3 n = faces.lines[t].to - faces.lines[t].from;
        CHECK(glm::length(n) == doctest::Approx(0.2f));
        CHECK(glm::dot(n, soup.positions[i.y] - soup.positions[i.x]) ==
              doctest::Approx(0.0f).epsilon(1e-5));
    }
    const raster::Bounds box = raster::bounds(soup);
    CHECK(scene::default_overlay_length(soup) ==
          doctest::Approx(0.05f * glm::length(box.hi - box.lo)));
    raster::TriangleSoup no_normals = soup;
    no_normals.normals.clear();
    CHECK(scene::vertex_normals(no_normals, 1.0f).lines.empty());
}

TEST_CASE("instance bounds are each instance's world box") {
    const GoldenScene boxes = near_plane_crossing();
    const scene::Flattened flat = scene::flatten(boxes.graph);
    const raster::Overlay o = scene::instance_bounds(flat);
    CHECK(o.lines.size() == 12 * flat.instances.size());
    // box_0: a unit cube at (0, 0.5, 0).
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (int e = 12; e < 24; ++e) {
        lo = glm::min(lo, glm::min(o.lines[e].from, o.lines[e].to));
        hi = glm::max(hi, glm::max(o.lines[e].from, o.lines[e].to));
    }
    CHECK(lo.x == doctest::Approx(-0.5f));
    CHECK(lo.y == doctest::Approx(0.0f));
    CHECK(hi.y == doctest::Approx(1.0f));
}

TEST_CASE("render --overlay: every kind, with either renderer, and labels and captions") {
    const fs::path out = scratch("overlay.png");
    for (const std::string flags :
         {"--overlay normals=3 --overlay face-normals", "--overlay axes --overlay-on-top",
          "--overlay axes=base,hand --axis-length 0.5",
          "--overlay ray=0,5,0,0,-1,0 --overlay bounds",
          "--overlay labels --label 0,1,0=here --caption 'a caption'"}) {
        for (const std::string renderer : {"raster", "raycast"}) {
            CAPTURE(flags);
            CAPTURE(renderer);
            const Run r = run_baryon("render --size 64x48 --renderer " + renderer + " " + flags +
                                     " -o " + out.string());
            CHECK(r.code == 0);
            CHECK(r.err == "");
            CHECK(fs::exists(out));
        }
    }
}

TEST_CASE("render --overlay changes only what it draws, the same way at any thread count") {
    const fs::path plain = scratch("plain.png"), one = scratch("one.png"), two = scratch("two.png");
    REQUIRE(run_baryon("render --size 96x72 -o " + plain.string()).code == 0);
    const std::string overlay = " --size 96x72 --overlay axes=lower_arm --overlay-on-top ";
    REQUIRE(run_baryon("render --threads 1" + overlay + "-o " + one.string()).code == 0);
    REQUIRE(run_baryon("render --threads 2" + overlay + "-o " + two.string()).code == 0);
    const raster::Image a = raster::read_png(plain), b = raster::read_png(one),
                        c = raster::read_png(two);
    CHECK(b.pixels == c.pixels);
    const std::size_t changed = changed_pixels(a, b);
    CHECK(changed > 20);
    CHECK(changed < 96 * 72 / 10);
}

TEST_CASE("render --caption puts a strip under the image and each comparison panel") {
    const fs::path plain = scratch("plain.png"), captioned = scratch("captioned.png");
    REQUIRE(run_baryon("render --size 96x72 -o " + plain.string()).code == 0);
    REQUIRE(run_baryon("render --size 96x72 --caption 'the arm' -o " + captioned.string()).code ==
            0);
    const raster::Image a = raster::read_png(plain), b = raster::read_png(captioned);
    CHECK(b.width == 96);
    CHECK(b.height > 72 + 12);
    CHECK(std::equal(a.pixels.begin(), a.pixels.end(), b.pixels.begin()));

    const fs::path panels = scratch("panels.png"), captions = scratch("captions.png");
    REQUIRE(
        run_baryon("render --size 64x48 --compare-shading flat,phong -o " + panels.string()).code ==
        0);
    const Run r = run_baryon(
        "render --size 64x48 --compare-shading flat,phong --overlay face-normals "
        "--compare-captions flat,phong --caption both -o " +
        captions.string());
    REQUIRE(r.code == 0);
    const raster::Image p = raster::read_png(panels), q = raster::read_png(captions);
    CHECK(q.width == p.width);
    CHECK(q.height > p.height + 24);  // a strip per panel and one under both
    // Both panels carry the overlay: each differs from its plain render.
    std::size_t left = 0, right = 0;
    for (int y = 2; y < 50; ++y)
        for (int x = 2; x < p.width - 2; ++x)
            if (!same_pixel(p, q, x, y)) (x < p.width / 2 ? left : right)++;
    CHECK(left > 10);
    CHECK(right > 10);
}

TEST_CASE("render: bad overlay and text flags exit 2 and write nothing") {
    const fs::path out = scratch("bad.png");
    for (const std::string flags :
         {"--overlay",
          "--overlay sparkles",
          "--overlay normals=0",
          "--overlay normals=x",
          "--overlay face-normals=2",
          "--overlay bounds=1",
          "--overlay ray=1,2,3",
          "--overlay ray=0,0,0,0,0,0",
          "--overlay ray=a,0,0,0,1,0",
          "--overlay axes=",
          "--overlay axes=base,,hand",
          "--overlay labels=",
          "--overlay labels=nowhere",
          "--normal-length 0",
          "--normal-length -1",
          "--axis-length nan",
          "--label 1,2,3",
          "--label 1,2=x",
          "--caption a --caption b",
          "--compare-captions a,b",
          "--compare-shading flat,phong --compare-captions a",
          "--compare-shading flat,phong --caption a --caption b --caption c",
          "--font-size 2",
          "--font ''",
          "--crosscheck --overlay normals",
          "--crosscheck --caption x"}) {
        CAPTURE(flags);
        const Run r = run_baryon("render --size 32x24 " + flags + " -o " + out.string());
        CHECK(r.code == 2);
        CHECK(r.out == "");
        CHECK(r.err.find("baryon") != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("render --overlay axes with an unknown node exits 2 naming the closest ones") {
    const fs::path out = scratch("axes.png");
    const Run r = run_baryon("render --size 32x24 --overlay axes=base,lower_am -o " + out.string());
    CHECK(r.code == 2);
    CHECK(r.err.find("lower_am") != std::string::npos);
    CHECK(r.err.find("lower_arm") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}

TEST_CASE("render with text and no font exits 1 with no output") {
    const fs::path out = scratch("text.png");
    const fs::path not_a_font = scratch("not_a_font.ttf");
    {
        std::ofstream f(not_a_font);
        f << "this is not a TrueType font, only some text long enough to look like a header";
    }
    for (const std::string& how : {std::string("BARYON_FONT=/nonexistent/DejaVuSans.ttf "),
                                   "BARYON_FONT=" + not_a_font.string() + " "}) {
        for (const std::string flags :
             {"--caption hello", "--label 0,1,0=hi", "--overlay labels"}) {
            CAPTURE(how);
            CAPTURE(flags);
            const Run r =
                run_baryon_env(how, "render --size 32x24 " + flags + " -o " + out.string());
            CHECK(r.code == 1);
            CHECK(r.out == "");
            CHECK(r.err.find("font") != std::string::npos);
            CHECK_FALSE(fs::exists(out));
        }
    }
    const Run flag =
        run_baryon("render --size 32x24 --font /nonexistent.ttf --caption x -o " + out.string());
    CHECK(flag.code == 1);
    CHECK(flag.err.find("/nonexistent.ttf") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    // Without text no font is needed, whatever BARYON_FONT says.
    CHECK(run_baryon_env("BARYON_FONT=/nonexistent.ttf ",
                         "render --size 32x24 --overlay normals -o " + out.string())
              .code == 0);
}

TEST_CASE("render with overlays and labels: the rasterizer and the ray caster give one image") {
    const fs::path a = scratch("raster.png"), b = scratch("raycast.png");
    const std::string flags =
        "builtin:sphere:200 --size 160x120 --shading flat --overlay normals --overlay "
        "face-normals --normal-length 0.3 --label 0,1.2,0=top --color-space linear ";
    REQUIRE(run_baryon("render " + flags + "-o " + a.string()).code == 0);
    REQUIRE(run_baryon("render --renderer raycast " + flags + "-o " + b.string()).code == 0);
    const raster::Image x = raster::read_png(a), y = raster::read_png(b);
    CHECK(changed_pixels(x, y) <= std::size_t(x.width * x.height) / 500);
}

TEST_CASE("render --compare normal-transform with --overlay normals draws each panel's normals") {
    // Unlit, so both panels' images are the same but for the overlay: the normals moved as
    // directions (left) and by the inverse transpose (right) cover different pixels.
    const fs::path plain = scratch("plain.png"), drawn = scratch("drawn.png");
    const std::string cmd = "render " + std::string(BARYON_SOURCE_DIR) +
                            "/examples/scenes/ellipsoid.json --size 80x80 --shading unlit "
                            "--compare normal-transform=direction,inverse-transpose ";
    REQUIRE(run_baryon(cmd + "-o " + plain.string()).code == 0);
    REQUIRE(run_baryon(cmd + "--overlay normals=4 --overlay-on-top -o " + drawn.string()).code ==
            0);
    const raster::Image p = raster::read_png(plain), d = raster::read_png(drawn);
    REQUIRE(p.width == d.width);
    std::size_t marked = 0, differ = 0;
    for (int y = 2; y < 82; ++y)
        for (int x = 0; x < 80; ++x) {
            const bool left = !same_pixel(p, d, 2 + x, y), right = !same_pixel(p, d, 84 + x, y);
            marked += left || right;
            differ += left != right;
        }
    CHECK(marked > 100);
    CHECK(differ > marked / 10);
}

TEST_CASE("a mark is weighted by the fraction of samples where it is not behind the surface") {
    const Wall w = wall();
    raster::Image blank(64, 64);
    std::fill(blank.pixels.begin(), blank.pixels.end(), std::uint8_t(0));
    raster::OverlayStyle style;
    style.halo_opacity = 0.0f;  // the colour's own coverage only
    raster::Overlay o;
    o.lines.push_back({{-0.8f, 0.02f, 0.5f}, {0.8f, 0.02f, 0.5f}, glm::vec3(1), false});
    const raster::VisibilityBuffer clear = background_visibility(64, 64, 4);
    // Depth 0 is the near plane: a surface there hides the mark at that sample.
    raster::VisibilityBuffer half = clear, all = clear;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int s = 0; s < 4; ++s) {
                all.triangle[all.index(x, y, s)] = 0;
                all.depth[all.index(x, y, s)] = 0.0f;
                if (s < 2) {
                    half.triangle[half.index(x, y, s)] = 0;
                    half.depth[half.index(x, y, s)] = 0.0f;
                }
            }
    raster::Image free = blank, halved = blank, hidden = blank;
    raster::draw_overlay(free, clear, w.camera, o, style, nullptr);
    raster::draw_overlay(halved, half, w.camera, o, style, nullptr);
    raster::draw_overlay(hidden, all, w.camera, o, style, nullptr);
    CHECK(changed_pixels(blank, hidden) == 0);
    int compared = 0;
    for (std::size_t i = 0; i < free.pixels.size(); i += 3) {
        if (free.pixels[i] == 0) continue;
        ++compared;
        CHECK(std::abs(int(halved.pixels[i]) - int(free.pixels[i]) / 2) <= 1);
    }
    CHECK(compared > 40);
}

TEST_CASE("overlays blend in linear light on an sRGB image and in bytes on a linear one") {
    const Wall w = wall();
    raster::OverlayStyle style;
    style.on_top = true;
    style.halo_opacity = 0.0f;
    raster::Overlay o;
    o.lines.push_back({{-0.8f, -0.5f, 0}, {0.8f, 0.3f, 0}, glm::vec3(1), false});
    // The same dark linear grey, 0.05, encoded both ways.
    raster::Image linear(64, 64), srgb(64, 64);
    srgb.encoding = raster::ColorSpace::srgb;
    std::fill(linear.pixels.begin(), linear.pixels.end(), raster::to_byte(0.05f));
    std::fill(srgb.pixels.begin(), srgb.pixels.end(), raster::srgb_byte(0.05f));
    const raster::Image linear_base = linear, srgb_base = srgb;
    raster::draw_overlay(linear, {}, w.camera, o, style, nullptr);
    raster::draw_overlay(srgb, {}, w.camera, o, style, nullptr);
    const float a0 = raster::decode_byte(linear_base.pixels[0], raster::ColorSpace::linear);
    const float v0 = raster::decode_byte(srgb_base.pixels[0], raster::ColorSpace::srgb);
    int partial = 0, unlike_byte_blend = 0;
    for (std::size_t i = 0; i < linear.pixels.size(); ++i) {
        // Both images hold the same light, within a byte step of each encoding.
        const float a = raster::decode_byte(linear.pixels[i], raster::ColorSpace::linear);
        const float b = raster::decode_byte(srgb.pixels[i], raster::ColorSpace::srgb);
        CHECK(std::abs(a - b) < 0.008f);
        if (linear.pixels[i] == linear_base.pixels[i] || linear.pixels[i] >= 250) continue;
        ++partial;
        // The linear image is blended in its bytes, alpha of the way to white; the sRGB one
        // decoded, blended by the same alpha and encoded.
        const float alpha = (a - a0) / (1.0f - a0);
        CHECK(std::abs(int(srgb.pixels[i]) - int(raster::srgb_byte(v0 + (1.0f - v0) * alpha))) <=
              3);
        // What blending the encoded bytes directly would have given.
        const float e0 = float(srgb_base.pixels[i]) / 255.0f;
        unlike_byte_blend +=
            std::abs(int(srgb.pixels[i]) - int(raster::to_byte(e0 + (1.0f - e0) * alpha))) > 4;
    }
    CHECK(partial > 10);
    CHECK(unlike_byte_blend > 5);
}

TEST_CASE(
    "a mark's colour is a display colour: wholly covered pixels get its bytes in either "
    "encoding") {
    const Wall w = wall();
    raster::OverlayStyle style;
    style.on_top = true;
    style.halo_opacity = 0.0f;
    style.line_width = 4.0f;
    raster::Overlay o;
    const glm::vec3 magenta(1.0f, 0.35f, 0.9f);
    o.lines.push_back({{-0.8f, 0.0f, 0}, {0.8f, 0.0f, 0}, magenta, false});
    raster::Image linear(64, 64), srgb(64, 64);
    srgb.encoding = raster::ColorSpace::srgb;
    std::fill(linear.pixels.begin(), linear.pixels.end(), std::uint8_t(30));
    std::fill(srgb.pixels.begin(), srgb.pixels.end(), std::uint8_t(30));
    raster::draw_overlay(linear, {}, w.camera, o, style, nullptr);
    raster::draw_overlay(srgb, {}, w.camera, o, style, nullptr);
    const std::uint8_t bytes[3] = {raster::to_byte(magenta.x), raster::to_byte(magenta.y),
                                   raster::to_byte(magenta.z)};
    int whole = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            if (std::equal(bytes, bytes + 3, linear.at(x, y))) {
                ++whole;
                CHECK(std::equal(bytes, bytes + 3, srgb.at(x, y)));
            }
    CHECK(whole > 40);
}
