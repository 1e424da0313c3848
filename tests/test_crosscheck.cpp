// The rasterizer checked by the ray caster: both decide, for every sample of every pixel (the
// pixel centre at one sample), which triangle is visible, by entirely different routes (integer
// edge functions in screen space vs. rays taken into each instance's model space). They must
// agree almost everywhere, at every sample count.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "golden_scenes.h"
#include "raster/barycentric.h"
#include "raster/compare.h"
#include "raster/crosscheck.h"
#include "raster/rasterizer.h"
#include "raster/samples.h"
#include "raster/viewport.h"
#include "scenegraph/io/load.h"
#include "scenegraph/raycast_renderer.h"

using namespace baryon;
using namespace baryon::test;

namespace {

// Both renderers' images and visibility at the same options.
struct Both {
    raster::Image raster_image, ray_image;
    raster::VisibilityBuffer raster_visibility, ray_visibility;
    raster::Crosscheck check;
};

Both render_both(const scene::Scene& graph, const raster::Camera& camera,
                 const raster::Lighting& lighting, const raster::RenderOptions& o) {
    const scene::Flattened flat = scene::flatten(graph);
    raster::Renderer renderer(2);
    Both both;
    renderer.render(flat.soup, camera, lighting, o, both.raster_image);
    both.raster_visibility = renderer.visibility();
    const scene::RaycastScene rays(graph);
    scene::render_raycast(rays, flat, camera, lighting, o, both.ray_image, both.ray_visibility);
    both.check = raster::crosscheck(both.raster_visibility, both.ray_visibility, flat.soup, camera);
    return both;
}

raster::RenderOptions sized(int w, int h, int samples = 1) {
    raster::RenderOptions o;
    o.width = w;
    o.height = h;
    o.samples = samples;
    o.threads = 2;
    return o;
}

raster::Crosscheck check(const scene::Scene& graph, const raster::Camera& camera,
                         const raster::Lighting& lighting, int w = 256, int h = 192,
                         int samples = 1) {
    return render_both(graph, camera, lighting, sized(w, h, samples)).check;
}

void require_agreement(const char* name, const raster::Crosscheck& c) {
    CAPTURE(name);
    CAPTURE(c.covered);
    CAPTURE(c.same_triangle);
    CHECK(c.covered > 1000);
    CHECK(c.agreement >= 0.999);
    CHECK(c.object_agreement >= 0.999);
    CHECK(c.max_depth_difference < 1e-2);
}

}  // namespace

TEST_CASE("rasterizer and ray caster agree on the golden scenes") {
    for (const auto& [name, g] :
         {std::pair{"default", default_scene()}, std::pair{"sphere_coarse", sphere(12, 6)},
          std::pair{"sphere_fine", sphere(64, 32)}, std::pair{"instanced", instanced()},
          std::pair{"near_plane", near_plane_crossing()}, std::pair{"bent_tube", bent_tube()}})
        require_agreement(name, check(g.graph, g.camera, g.lighting));
}

TEST_CASE("rasterizer and ray caster agree on every example scene") {
    const std::filesystem::path dir = std::filesystem::path(BARYON_SOURCE_DIR) / "examples/scenes";
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".json") continue;
        const scene::Scene s = scene::load_scene(entry.path());
        const scene::Flattened flat = scene::flatten(s);
        const raster::Bounds box = raster::bounds(flat.soup);
        const raster::Camera camera =
            raster::choose_camera(s.camera, box.lo, box.hi, 256.0f / 192.0f, {});
        require_agreement(
            entry.path().filename().c_str(),
            check(s, camera, s.lighting.value_or(raster::Lighting::default_lighting())));
        ++count;
    }
    CHECK(count >= 3);
}

TEST_CASE("rasterizer and ray caster agree through an orthographic camera") {
    const GoldenScene g = default_scene();
    raster::Camera camera = g.camera;
    camera.projection = raster::Projection::orthographic;
    camera.ortho_height = 8.0f;
    require_agreement("default, orthographic", check(g.graph, camera, g.lighting));
}

TEST_CASE("the cross-check reports disagreement when the two renderers see different things") {
    const GoldenScene g = sphere(12, 6);
    const scene::Flattened flat = scene::flatten(g.graph);
    raster::RenderOptions o;
    o.width = 128;
    o.height = 96;
    raster::Renderer renderer(1);
    raster::Image a, b;
    renderer.render(flat.soup, g.camera, g.lighting, o, a);
    const raster::VisibilityBuffer first = renderer.visibility();
    raster::Camera moved = g.camera;
    moved.eye.x += 0.3f;
    renderer.render(flat.soup, moved, g.lighting, o, b);
    const raster::Crosscheck c =
        raster::crosscheck(first, renderer.visibility(), flat.soup, g.camera);
    CHECK(c.agreement < 0.9);
    CHECK(c.disagreement.width == 128);
}

TEST_CASE("the pixel ray goes through the pixel centre of the rasterizer's projection") {
    const GoldenScene g = default_scene();
    const int w = 320, h = 240;
    const glm::mat4 clip_from_world = g.camera.clip_from_world(float(w) / float(h));
    for (const glm::vec2 pixel :
         {glm::vec2(0.5f, 0.5f), glm::vec2(160.5f, 120.5f), glm::vec2(319.5f, 10.5f)}) {
        const scene::Ray ray = scene::pixel_ray(g.camera, w, h, pixel.x, pixel.y);
        CHECK(glm::length(ray.direction) == doctest::Approx(1.0f));
        for (float t : {ray.t_min, 0.5f * (ray.t_min + ray.t_max), ray.t_max}) {
            const glm::vec4 clip =
                clip_from_world * glm::vec4(ray.origin + t * ray.direction, 1.0f);
            CHECK((clip.x / clip.w * 0.5f + 0.5f) * w == doctest::Approx(pixel.x).epsilon(1e-3));
            CHECK((0.5f - clip.y / clip.w * 0.5f) * h == doctest::Approx(pixel.y).epsilon(1e-3));
        }
        // t_min and t_max are where the ray crosses the near and far planes.
        const glm::vec3 forward = glm::normalize(g.camera.target - g.camera.eye);
        CHECK(glm::dot(ray.t_min * ray.direction, forward) == doctest::Approx(g.camera.near));
        CHECK(glm::dot(ray.t_max * ray.direction, forward) == doctest::Approx(g.camera.far));
    }
}

TEST_CASE("the cross-check counts samples and paints each pixel with its worst sample") {
    // Two pixels of four samples; triangles 0 and 1 are one object, triangle 2 another.
    raster::TriangleSoup soup;
    soup.object_ids = {0, 0, 1};
    const std::uint32_t none = raster::kNoTriangle;
    const auto buffer = [](std::vector<std::uint32_t> ids, std::vector<float> depth) {
        raster::VisibilityBuffer v;
        v.width = 2;
        v.height = 1;
        v.samples = 4;
        v.triangle = std::move(ids);
        v.depth = std::move(depth);
        return v;
    };
    // Sample-major: pixel 0's samples are at 0, 2, 4, 6 and pixel 1's at 1, 3, 5, 7.
    // Pixel 0: background in both, the same triangle, another of the same object, one only.
    // Pixel 1: the same triangle three times (one 0.25 deeper), then another object.
    const raster::VisibilityBuffer a =
        buffer({none, 0, 0, 0, 0, 0, 0, 0}, {1, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f});
    const raster::VisibilityBuffer b =
        buffer({none, 0, 0, 0, 1, 0, none, 2}, {1, 0.5f, 0.5f, 0.5f, 0.5f, 0.75f, 1, 0.5f});
    raster::Camera camera;
    camera.projection = raster::Projection::orthographic;
    camera.near = 1.0f;
    camera.far = 3.0f;
    const raster::Crosscheck c = raster::crosscheck(a, b, soup, camera);
    CHECK(c.samples == 4);
    CHECK(c.covered == 7);
    CHECK(c.same_triangle == 4);
    CHECK(c.same_object == 5);
    CHECK(c.agreement == doctest::Approx(4.0 / 7.0));
    // Window depth 0.5 and 0.75 of an orthographic camera from 1 to 3: view depths 2 and 2.5.
    CHECK(c.max_depth_difference == doctest::Approx(0.5));
    const std::uint8_t* blue = c.disagreement.at(0, 0);
    const std::uint8_t* red = c.disagreement.at(1, 0);
    CHECK((blue[2] > 200 && blue[0] < 100));
    CHECK((red[0] > 200 && red[2] < 100));
    // At one sample per pixel a pixel is its one sample.
    raster::VisibilityBuffer one = a, other = b;
    one.samples = other.samples = 1;
    one.width = other.width = 8;
    const raster::Crosscheck d = raster::crosscheck(one, other, soup, camera);
    CHECK(d.covered == 7);
    CHECK(d.same_triangle == 4);
    const std::uint8_t grey[3] = {115, 115, 115}, orange[3] = {255, 153, 26};
    CHECK(std::equal(grey, grey + 3, d.disagreement.at(1, 0)));
    CHECK(std::equal(orange, orange + 3, d.disagreement.at(4, 0)));
    const std::uint8_t* black = d.disagreement.at(0, 0);
    CHECK((black[0] == 0 && black[1] == 0 && black[2] == 0));
    // Buffers of different sample counts are not compared.
    raster::VisibilityBuffer twice = b;
    twice.samples = 2;
    twice.width = 4;
    CHECK_THROWS_AS(raster::crosscheck(a, twice, soup, camera), Error);
}

// The samples where the two renderers see different triangles but neither of them sees its
// triangle's edge within 1/256 pixel: a disagreement that the two fill rules (the rasterizer's
// on vertices snapped to 1/256 pixel, the ray caster's watertight test on the exact ones) do not
// explain.
std::size_t disagreements_off_edges(const Both& both, const raster::TriangleSoup& soup,
                                    const raster::Camera& camera) {
    const raster::VisibilityBuffer& a = both.raster_visibility;
    const raster::Viewport viewport(a.width, a.height);
    const glm::mat4 clip_from_world = camera.clip_from_world(viewport.aspect());
    const auto edge_distance = [&](std::uint32_t t, const glm::vec3& q) {
        if (t == raster::kNoTriangle) return INFINITY;
        const glm::uvec3 idx = soup.triangles[t];
        const raster::HomogeneousEdges edges =
            raster::homogeneous_edges(clip_from_world * glm::vec4(soup.positions[idx.x], 1.0f),
                                      clip_from_world * glm::vec4(soup.positions[idx.y], 1.0f),
                                      clip_from_world * glm::vec4(soup.positions[idx.z], 1.0f));
        float d = INFINITY;
        for (const glm::vec3& e : edges.e)
            d = std::min(d, raster::edge_distance_pixels(e, q, viewport.half_width(),
                                                         viewport.half_height()));
        return d;
    };
    std::size_t off = 0;
    for (int s = 0; s < a.samples; ++s)
        for (int y = 0; y < a.height; ++y)
            for (int x = 0; x < a.width; ++x) {
                const std::uint32_t ta = a.triangle_at(x, y, s);
                const std::uint32_t tb = both.ray_visibility.triangle_at(x, y, s);
                if (ta == tb) continue;
                const glm::vec2 p = raster::sample_point(a.samples, s);
                const glm::vec3 q((float(x) + p.x) / viewport.half_width() - 1.0f,
                                  1.0f - (float(y) + p.y) / viewport.half_height(), 1.0f);
                off += std::min(edge_distance(ta, q), edge_distance(tb, q)) > 1.0f / 256.0f;
            }
    return off;
}

TEST_CASE("rasterizer and ray caster agree per sample at 4x and 16x, differing only at edges") {
    // At every count they agree at all but a few samples, each of them within 1/256 pixel of an
    // edge of a triangle one of them sees there. Not always at a larger share than at one
    // sample: 16x puts a sample on the pixel's left side, so a mesh edge along a pixel boundary
    // (the spheres' meridian through the image centre) is an exact tie at every pixel it runs
    // through, which the two fill rules break differently (see the shared edge below).
    const auto agree_at_every_count =
        [](const std::string& name, const scene::Scene& graph, const raster::Camera& camera,
           const raster::Lighting& lighting, int w, int h, double least) {
            CAPTURE(name);
            const scene::Flattened flat = scene::flatten(graph);
            std::size_t one = 0;
            for (const int n : {1, 4, 16}) {
                CAPTURE(n);
                const Both both = render_both(graph, camera, lighting, sized(w, h, n));
                const raster::Crosscheck& c = both.check;
                CAPTURE(c.agreement);
                CAPTURE(c.object_agreement);
                CHECK(c.samples == n);
                if (n == 1) one = c.covered;
                // About n samples for each covered pixel.
                CHECK(double(c.covered) > 0.95 * double(n) * double(one));
                CHECK(c.agreement >= least);
                CHECK(c.object_agreement >= least);
                CHECK(c.max_depth_difference < 1e-2);
                CHECK(disagreements_off_edges(both, flat.soup, camera) == 0);
            }
        };
    for (const auto& [name, g] :
         {std::pair{"default", default_scene()}, std::pair{"sphere_coarse", sphere(12, 6)},
          std::pair{"sphere_fine", sphere(64, 32)}, std::pair{"instanced", instanced()},
          std::pair{"near_plane", near_plane_crossing()}})
        agree_at_every_count(name, g.graph, g.camera, g.lighting, 256, 192, 0.998);
    // The lecture's scenes, each through its own camera.
    const std::filesystem::path lecture =
        std::filesystem::path(BARYON_SOURCE_DIR) / "examples/scenes/lecture";
    for (const char* file : {"ellipsoid.json", "coarse_sphere.json", "triangle.json"}) {
        const scene::Scene s = scene::load_scene(lecture / file);
        const raster::Bounds box = raster::bounds(scene::flatten(s).soup);
        const raster::Camera camera =
            raster::choose_camera(s.camera, box.lo, box.hi, 256.0f / 192.0f, {});
        agree_at_every_count(file, s, camera,
                             s.lighting.value_or(raster::Lighting::default_lighting()), 256, 192,
                             0.998);
    }
    // The shared-edge square one world unit per pixel: at one sample the two renderers break
    // the tie on the diagonal's 16 pixel centres differently (the top-left rule against the ray
    // caster's tie-break); no standard position of 4x lies on the diagonal, so there they agree
    // everywhere.
    const scene::Scene square = scene::load_scene(lecture / "shared_edge.obj");
    raster::Camera edge_view;
    edge_view.projection = raster::Projection::orthographic;
    edge_view.eye = {8, 8, 5};
    edge_view.target = {8, 8, 0};
    edge_view.ortho_height = 16.0f;
    edge_view.near = 1.0f;
    edge_view.far = 10.0f;
    const raster::Lighting light = raster::Lighting::default_lighting();
    CHECK(check(square, edge_view, light, 16, 16, 1).same_triangle == 240);
    CHECK(check(square, edge_view, light, 16, 16, 4).agreement == 1.0);
    agree_at_every_count("shared_edge.obj", square, edge_view, light, 16, 16, 0.9375);
}

TEST_CASE(
    "the ray-cast image at 4x and 16x is the rasterizer's: close everywhere, the same where they "
    "agree at every sample") {
    struct View {
        raster::ShadingMode mode;
        int samples;
        bool wireframe;
    };
    const View views[] = {{raster::ShadingMode::phong, 4, false},
                          {raster::ShadingMode::gouraud, 4, false},
                          {raster::ShadingMode::barycentric, 4, false},
                          {raster::ShadingMode::phong, 4, true},
                          {raster::ShadingMode::phong, 16, true}};
    for (const auto& [name, g] :
         {std::pair{"default", default_scene()}, std::pair{"sphere_fine", sphere(64, 32)},
          std::pair{"instanced", instanced()}, std::pair{"near_plane", near_plane_crossing()}})
        for (const View& view : views) {
            const std::string scene_name = name;  // a copy: a lambda may not capture a binding
            CAPTURE(scene_name);
            CAPTURE(std::string(raster::to_string(view.mode)));
            CAPTURE(view.samples);
            CAPTURE(view.wireframe);
            raster::RenderOptions o = sized(256, 192, view.samples);
            o.shading = view.mode;
            o.wireframe = view.wireframe;
            const Both both = render_both(g.graph, g.camera, g.lighting, o);
            CHECK(both.ray_image.encoding == both.raster_image.encoding);
            const raster::ImageDifference d =
                raster::compare(both.raster_image, both.ray_image, 1.0f / 255.0f);
            CHECK(d.psnr_db > 45.0);
            std::size_t agreeing = 0, equal = 0;
            int largest = 0;
            for (int y = 0; y < o.height; ++y)
                for (int x = 0; x < o.width; ++x) {
                    bool agree = true;
                    for (int s = 0; s < o.samples; ++s)
                        agree = agree && both.raster_visibility.triangle_at(x, y, s) ==
                                             both.ray_visibility.triangle_at(x, y, s);
                    if (!agree) continue;
                    ++agreeing;
                    const std::uint8_t *p = both.raster_image.at(x, y),
                                       *q = both.ray_image.at(x, y);
                    equal += std::equal(p, p + 3, q);
                    for (int k = 0; k < 3; ++k) largest = std::max(largest, std::abs(p[k] - q[k]));
                }
            CAPTURE(agreeing);
            CAPTURE(equal);
            CHECK(agreeing > std::size_t(o.width * o.height) * 99 / 100);
            // Where both see the same triangles, each pixel is shaded at the same points by the
            // same code; only the pure pixels' barycentrics come by another route (the ray's hit
            // against the plane's), and differ in the last bits.
            CHECK(largest <= 1);
            CHECK(equal >= agreeing * 999 / 1000);
        }
}

TEST_CASE("render --crosscheck --samples 4 checks both renderers at every sample") {
    const std::filesystem::path out = scratch("crosscheck4.png");
    const Run r = run_baryon("render --crosscheck --samples 4 --size 128x96 -o " + out.string());
    CHECK(r.code == 0);
    CHECK(r.out.find("covered samples (4 per pixel); same triangle") != std::string::npos);
    CHECK(r.out.find("agree") != std::string::npos);
    const raster::Image image = raster::read_png(out);
    CHECK(image.width == 128);
    const Run one = run_baryon("render --crosscheck --size 128x96 -o " + out.string());
    CHECK(one.out.find("covered pixels; same triangle") != std::string::npos);
}
