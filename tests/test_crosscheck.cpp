// The rasterizer checked by the ray caster: both decide, for every pixel centre, which triangle
// is visible, by entirely different routes (integer edge functions in screen space vs. rays
// taken into each instance's model space). They must agree almost everywhere.
#include <doctest/doctest.h>

#include <filesystem>

#include "golden_scenes.h"
#include "raster/crosscheck.h"
#include "raster/rasterizer.h"
#include "scenegraph/io/load.h"
#include "scenegraph/raycast_renderer.h"

using namespace baryon;
using namespace baryon::test;

namespace {

raster::Crosscheck check(const scene::Scene& graph, const raster::Camera& camera,
                         const raster::Lighting& lighting, int w = 256, int h = 192) {
    const scene::Flattened flat = scene::flatten(graph);
    raster::RenderOptions o;
    o.width = w;
    o.height = h;
    o.threads = 2;
    raster::Renderer renderer(2);
    raster::Image a, b;
    renderer.render(flat.soup, camera, lighting, o, a);
    const scene::RaycastScene rays(graph);
    raster::VisibilityBuffer ray_visibility;
    scene::render_raycast(rays, flat, camera, lighting, o, b, ray_visibility);
    return raster::crosscheck(renderer.visibility(), ray_visibility, flat.soup, camera);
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
          std::pair{"near_plane", near_plane_crossing()}})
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
