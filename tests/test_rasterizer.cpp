// End-to-end properties of the renderer: interpolation, clipping, depth, shading, threads.
#include <doctest/doctest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <set>

#include "core/error.h"
#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"

using namespace baryon;
using raster::ShadingMode;

namespace {

raster::TriangleSoup soup_of(std::vector<glm::vec3> positions, std::vector<glm::uvec3> triangles,
                             std::vector<glm::vec3> colors = {}) {
    raster::TriangleSoup soup;
    soup.positions = std::move(positions);
    soup.triangles = std::move(triangles);
    soup.colors = std::move(colors);
    soup.object_ids.assign(soup.triangles.size(), 0);
    soup.material_ids.assign(soup.triangles.size(), 0);
    raster::Material white;
    white.base_color = glm::vec3(1.0f);
    soup.materials = {white};
    return soup;
}

raster::Camera camera_at_origin(float near = 0.1f, float far = 1000.0f) {
    raster::Camera c;
    c.eye = {0, 0, 0};
    c.target = {0, 0, -1};
    c.near = near;
    c.far = far;
    c.fov_y_degrees = 90.0f;
    return c;
}

raster::RenderOptions options(int w, int h, ShadingMode mode, int threads = 1) {
    raster::RenderOptions o;
    o.width = w;
    o.height = h;
    o.shading = mode;
    o.background = glm::vec3(0.0f);
    o.threads = threads;
    return o;
}

std::size_t covered(const raster::VisibilityBuffer& v) {
    std::size_t n = 0;
    for (auto t : v.triangle) n += t != raster::kNoTriangle;
    return n;
}

// A lit sphere with a highlight, as the scene graph would hand it over.
raster::TriangleSoup sphere_soup(int segments, int rings) {
    scene::Scene s;
    raster::Material m;
    m.base_color = {0.8f, 0.3f, 0.2f};
    m.specular = 0.8f;
    m.shininess = 20.0f;
    scene::Mesh mesh = scene::make_uv_sphere(1.0f, segments, rings);
    mesh.material = s.add_material(m);
    s.add_instance(s.add_node("sphere"), s.add_mesh(std::move(mesh)));
    return scene::flatten(s).soup;
}

raster::Camera sphere_camera() {
    raster::Camera c;
    c.eye = {0, 0, 3.5f};
    c.near = 0.5f;
    c.far = 10.0f;
    return c;
}

}  // namespace

TEST_CASE("interpolation is perspective-correct: a receding quad shows its 3-D midpoint") {
    // A floor y = -1 from z = -1 to z = -21; the attribute (red) runs 0 at the near edge to 1 at
    // the far edge. Along the image's centre column, each pixel must show the value at the 3-D
    // point its ray hits, not the value at the screen-space fraction.
    const raster::TriangleSoup soup =
        soup_of({{-4, -1, -1}, {4, -1, -1}, {4, -1, -21}, {-4, -1, -21}}, {{0, 1, 2}, {0, 2, 3}},
                {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}});
    const int size = 201;
    raster::Renderer renderer(1);
    raster::Image image;
    // Linear bytes: the attribute's value is read back from the pixels.
    raster::RenderOptions o = options(size, size, ShadingMode::unlit);
    o.color_space = raster::ColorSpace::linear;
    renderer.render(soup, camera_at_origin(), {}, o, image);
    int checked = 0;
    double worst_affine_error = 0.0;
    for (int y = size / 2 + 1; y < size; ++y) {
        if (renderer.visibility().triangle_at(size / 2, y) == raster::kNoTriangle) continue;
        // The ray through this pixel centre (fov 90: tan = 1) hits y = -1 at depth z.
        const double ndc_y = 1.0 - (y + 0.5) * 2.0 / size;
        const double z = 1.0 / ndc_y;  // = -1 / (-ndc_y) * -1: the hit's z (negative)
        const double expected = (-z - 1.0) / 20.0;
        if (expected < 0.0 || expected > 1.0) continue;
        CHECK(std::abs(image.color(size / 2, y).x - expected) <= 1.0 / 255.0 + 1e-6);
        // What an affine (screen-space) interpolation would have shown at this row.
        const double near_row = 1.0, far_row = 1.0 / 21.0;  // |ndc_y| of the two edges
        const double affine = (near_row - (-ndc_y)) / (near_row - far_row);
        worst_affine_error = std::max(worst_affine_error, std::abs(affine - expected));
        ++checked;
    }
    CHECK(checked > 40);
    CHECK(worst_affine_error > 0.3);  // the test would catch an affine interpolator
}

TEST_CASE("a triangle crossing the near plane renders only its visible part") {
    // A huge floor triangle reaching behind the eye. Pixels must be covered exactly where the
    // ray through the pixel centre hits it in front of the eye: no streaks, no wrap-around.
    const raster::TriangleSoup soup =
        soup_of({{-60, -1, 30}, {60, -1, 30}, {0, -1, -80}}, {{0, 1, 2}});
    const int w = 160, h = 120;
    raster::Renderer renderer(2);
    raster::Image image;
    raster::Camera camera = camera_at_origin(0.1f, 1000.0f);
    renderer.render(soup, camera, {}, options(w, h, ShadingMode::unlit), image);
    const float aspect = float(w) / h;
    int mismatches = 0, hits = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double ndc_x = (x + 0.5) * 2.0 / w - 1.0, ndc_y = 1.0 - (y + 0.5) * 2.0 / h;
            const glm::dvec3 dir(ndc_x * aspect, ndc_y, -1.0);  // fov 90
            bool expected = false;
            if (dir.y < 0) {
                const double t = -1.0 / dir.y;
                const glm::dvec2 p(dir.x * t, dir.z * t);
                const auto side = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 q) {
                    return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
                };
                const glm::dvec2 a(-60, 30), b(60, 30), c(0, -80);
                const double s1 = side(a, b, p), s2 = side(b, c, p), s3 = side(c, a, p);
                expected = (s1 <= 0 && s2 <= 0 && s3 <= 0) || (s1 >= 0 && s2 >= 0 && s3 >= 0);
            }
            const bool got = renderer.visibility().triangle_at(x, y) != raster::kNoTriangle;
            mismatches += expected != got;
            hits += got;
        }
    CHECK(hits > w * h / 4);
    CHECK(mismatches <= w);  // at most a pixel row of disagreement along the horizon
    // Nothing at all above the horizon.
    for (int y = 0; y < h / 2 - 1; ++y)
        for (int x = 0; x < w; ++x)
            REQUIRE(renderer.visibility().triangle_at(x, y) == raster::kNoTriangle);
}

TEST_CASE("a triangle wholly behind the eye renders nothing") {
    const raster::TriangleSoup soup = soup_of({{-5, -5, 1}, {5, -5, 2}, {0, 5, 3}}, {{0, 1, 2}});
    raster::Renderer renderer(1);
    raster::Image image;
    renderer.render(soup, camera_at_origin(), {}, options(64, 64, ShadingMode::unlit), image);
    CHECK(covered(renderer.visibility()) == 0);
}

TEST_CASE("huge off-screen triangles neither overflow nor crack") {
    // Two triangles forming a quad 1e6 units wide in front of the camera cover every pixel once.
    const float s = 1e6f;
    const raster::TriangleSoup soup =
        soup_of({{-s, -s, -5}, {s, -s, -5}, {s, s, -5}, {-s, s, -5}}, {{0, 1, 2}, {0, 2, 3}});
    raster::Renderer renderer(2);
    raster::Image image;
    renderer.render(soup, camera_at_origin(), {}, options(97, 83, ShadingMode::unlit), image);
    CHECK(covered(renderer.visibility()) == std::size_t(97) * 83);
}

TEST_CASE("drawing A then B and B then A gives identical images") {
    // Two interpenetrating triangles of different colours.
    const std::vector<glm::vec3> pos = {{-2, -1, -4}, {2, -1, -4}, {0, 2, -8},
                                        {-2, 1, -8},  {2, 1, -8},  {0, -2, -3}};
    const std::vector<glm::vec3> col = {{1, 0, 0}, {1, 0, 0}, {1, 0, 0},
                                        {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    const raster::TriangleSoup ab = soup_of(pos, {{0, 1, 2}, {3, 4, 5}}, col);
    const raster::TriangleSoup ba = soup_of(pos, {{3, 4, 5}, {0, 1, 2}}, col);
    const auto o = options(128, 128, ShadingMode::unlit);
    const raster::Image first = raster::render(ab, camera_at_origin(), {}, o);
    const raster::Image second = raster::render(ba, camera_at_origin(), {}, o);
    CHECK(first.pixels == second.pixels);
    // Both colours are visible: the triangles really intersect.
    std::set<std::uint8_t> reds, blues;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) {
            reds.insert(first.at(x, y)[0]);
            blues.insert(first.at(x, y)[2]);
        }
    CHECK(reds.count(255));
    CHECK(blues.count(255));
}

TEST_CASE("flat shading is constant over each face") {
    const raster::TriangleSoup soup = sphere_soup(16, 8);
    raster::Renderer renderer(2);
    raster::Image image;
    renderer.render(soup, sphere_camera(), raster::Lighting::default_lighting(),
                    options(200, 200, ShadingMode::flat), image);
    std::vector<int> first_pixel(soup.triangle_count(), -1);
    int faces = 0;
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 200; ++x) {
            const auto t = renderer.visibility().triangle_at(x, y);
            if (t == raster::kNoTriangle) continue;
            if (first_pixel[t] < 0) {
                first_pixel[t] = y * 200 + x;
                ++faces;
                continue;
            }
            const std::uint8_t* a = image.at(first_pixel[t] % 200, first_pixel[t] / 200);
            const std::uint8_t* b = image.at(x, y);
            REQUIRE((a[0] == b[0] && a[1] == b[1] && a[2] == b[2]));
        }
    CHECK(faces > 40);
}

TEST_CASE("gouraud and phong differ on a coarse sphere with a highlight") {
    const raster::TriangleSoup soup = sphere_soup(10, 6);
    const auto lighting = raster::Lighting::default_lighting();
    const raster::Image g =
        raster::render(soup, sphere_camera(), lighting, options(200, 200, ShadingMode::gouraud));
    const raster::Image p =
        raster::render(soup, sphere_camera(), lighting, options(200, 200, ShadingMode::phong));
    int differing = 0, largest = 0;
    for (std::size_t i = 0; i < g.pixels.size(); ++i) {
        const int d = std::abs(int(g.pixels[i]) - int(p.pixels[i]));
        differing += d > 8;
        largest = std::max(largest, d);
    }
    CHECK(differing > 200);
    CHECK(largest > 40);
    // Phong's highlight is brighter than Gouraud's, which the coarse vertices miss.
    int brightest_g = 0, brightest_p = 0;
    for (std::size_t i = 0; i < g.pixels.size(); ++i) {
        brightest_g = std::max(brightest_g, int(g.pixels[i]));
        brightest_p = std::max(brightest_p, int(p.pixels[i]));
    }
    CHECK(brightest_p >= brightest_g);
}

TEST_CASE("the image and visibility are the same for 1, 2 and 8 threads") {
    const scene::Scene s = scene::make_default_scene();
    const scene::Flattened flat = scene::flatten(s);
    for (ShadingMode mode :
         {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong, ShadingMode::unlit}) {
        raster::Image reference;
        std::vector<std::uint32_t> reference_ids;
        for (int threads : {1, 2, 8}) {
            raster::Renderer renderer(threads);
            raster::Image image;
            renderer.render(flat.soup, *s.camera, *s.lighting, options(300, 200, mode), image);
            if (threads == 1) {
                reference = image;
                reference_ids = renderer.visibility().triangle;
                CHECK(covered(renderer.visibility()) > 300 * 200 / 2);
            } else {
                CHECK(image.pixels == reference.pixels);
                CHECK(renderer.visibility().triangle == reference_ids);
            }
        }
    }
}

TEST_CASE("back-face culling removes exactly the triangles seen from behind") {
    const raster::TriangleSoup soup = sphere_soup(16, 8);
    raster::Renderer renderer(1);
    raster::Image with, without;
    auto o = options(120, 120, ShadingMode::unlit);
    renderer.render(soup, sphere_camera(), {}, o, without);
    const auto ids_without = renderer.visibility().triangle;
    o.cull_backfaces = true;
    renderer.render(soup, sphere_camera(), {}, o, with);
    // A closed sphere seen from outside shows only front faces, so culling changes nothing.
    CHECK(renderer.visibility().triangle == ids_without);
    // From inside, every face is seen from behind.
    raster::Camera inside = sphere_camera();
    inside.eye = {0, 0, 0.2f};
    inside.near = 0.01f;
    renderer.render(soup, inside, {}, o, with);
    CHECK(covered(renderer.visibility()) == 0);
}

TEST_CASE("bad options, cameras and soups are refused with baryon::Error") {
    const raster::TriangleSoup soup = soup_of({{0, 0, -2}, {1, 0, -2}, {0, 1, -2}}, {{0, 1, 2}});
    CHECK_THROWS_AS(raster::render(soup, camera_at_origin(), {}, options(0, 10, ShadingMode::flat)),
                    Error);
    raster::Camera bad = camera_at_origin();
    bad.target = bad.eye;
    CHECK_THROWS_AS(raster::render(soup, bad, {}, options(10, 10, ShadingMode::flat)), Error);
    raster::TriangleSoup broken = soup;
    broken.triangles[0].z = 7;
    CHECK_THROWS_AS(
        raster::render(broken, camera_at_origin(), {}, options(10, 10, ShadingMode::flat)), Error);
    broken = soup;
    broken.positions[1].x = NAN;
    CHECK_THROWS_AS(
        raster::render(broken, camera_at_origin(), {}, options(10, 10, ShadingMode::flat)), Error);
}
