// The ray-cast renderer with several samples per pixel: one ray per standard sample position
// into the sample planes of the visibility buffer, each pixel shaded once per visible triangle
// and its samples averaged in linear light before the one encode, as the rasterizer does.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "golden_scenes.h"
#include "pixel_camera.h"
#include "raster/color_space.h"
#include "raster/rasterizer.h"
#include "raster/samples.h"
#include "scenegraph/raycast_renderer.h"

using namespace baryon;
using raster::ShadingMode;
using baryon::test::pixel_camera;

namespace {

struct Cast {
    raster::Image image;
    raster::VisibilityBuffer vis;
};

Cast ray_cast(const scene::Scene& graph, const raster::Camera& camera,
              const raster::Lighting& lighting, const raster::RenderOptions& o) {
    const scene::Flattened flat = scene::flatten(graph);
    const scene::RaycastScene rays(graph);
    Cast c;
    scene::render_raycast(rays, flat, camera, lighting, o, c.image, c.vis);
    return c;
}

raster::RenderOptions options(int samples, ShadingMode mode = ShadingMode::phong, int w = 128,
                              int h = 96) {
    raster::RenderOptions o;
    o.width = w;
    o.height = h;
    o.shading = mode;
    o.samples = samples;
    o.threads = 2;
    return o;
}

// Where sample s of pixel (x, y) lies on the plane z = 0 under pixel_camera(), from the
// standard positions alone: GL's numbers are measured up from the pixel's lower-left corner,
// which in world units is (x, h - y - 1).
glm::dvec2 sample_in_world(int n, int s, int x, int y, int h) {
    const glm::vec2 gl = raster::standard_sample_positions(n)[std::size_t(s)];
    return {double(x) + double(gl.x), double(h - y - 1) + double(gl.y)};
}

// A mesh of counter-clockwise triangles in the plane z = 0, each its own material.
scene::Scene flat_mesh(const std::vector<glm::vec3>& positions,
                       const std::vector<glm::uvec3>& triangles) {
    scene::Scene s;
    scene::Mesh mesh;
    mesh.positions = positions;
    mesh.triangles = triangles;
    s.add_instance(s.add_node("mesh"), s.add_mesh(std::move(mesh)));
    return s;
}

// The signed distance of q from the line a -> b, positive on its left, in double.
double side(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& q) {
    const glm::dvec2 d = b - a;
    return (d.x * (q.y - a.y) - d.y * (q.x - a.x)) / std::sqrt(d.x * d.x + d.y * d.y);
}

// The triangle of `mesh` (counter-clockwise, z = 0) that holds q, by exact inside tests in
// double; `on_edge` when q lies within `eps` of an edge of the one holding it, where the fill
// rule, not geometry, decides. kNoTriangle where none holds it.
std::uint32_t owner(const std::vector<glm::vec3>& p, const std::vector<glm::uvec3>& triangles,
                    const glm::dvec2& q, double eps, bool& on_edge) {
    on_edge = false;
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec3 i = triangles[t];
        const glm::dvec2 a(p[i.x]), b(p[i.y]), c(p[i.z]);
        const double d = std::min({side(a, b, q), side(b, c, q), side(c, a, q)});
        if (d < -eps) continue;
        on_edge = d <= eps;
        return t;
    }
    return raster::kNoTriangle;
}

// Checks every sample of a pixel_camera() ray-cast of `triangles` against exact ownership:
// away from the edges the owner, on an edge some one triangle (never a crack). Returns the
// number of samples that lay on an edge.
int check_ownership(const std::vector<glm::vec3>& p, const std::vector<glm::uvec3>& triangles,
                    int n, int w, int h) {
    raster::RenderOptions o = options(n, ShadingMode::unlit, w, h);
    const Cast c = ray_cast(flat_mesh(p, triangles), pixel_camera(w, h),
                            raster::Lighting::default_lighting(), o);
    REQUIRE(c.vis.samples == n);
    REQUIRE(c.vis.triangle.size() == std::size_t(w) * h * n);
    int on_edges = 0;
    for (int s = 0; s < n; ++s)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                bool on_edge = false;
                const std::uint32_t expected =
                    owner(p, triangles, sample_in_world(n, s, x, y, h), 1e-4, on_edge);
                const std::uint32_t seen = c.vis.triangle_at(x, y, s);
                CAPTURE(n);
                CAPTURE(s);
                CAPTURE(x);
                CAPTURE(y);
                if (on_edge) {
                    ++on_edges;
                    CHECK(seen != raster::kNoTriangle);
                } else {
                    CHECK(seen == expected);
                }
            }
    return on_edges;
}

bool same_bytes(const raster::Image& a, const raster::Image& b, int x, int y) {
    return std::equal(a.at(x, y), a.at(x, y) + 3, b.at(x, y));
}

}  // namespace

TEST_CASE("ray-cast samples: two triangles sharing an edge own each sample as the geometry says") {
    const int w = 24, h = 16;
    std::mt19937 random(13);
    std::uniform_real_distribution<float> out(0.5f, 6.0f);
    for (const int n : {2, 4, 8, 16}) {
        // A square beyond the view cut along its diagonal y = x, which runs through sample
        // positions at 16x (and every pixel corner): each of those samples is drawn by one
        // triangle.
        const std::vector<glm::vec3> square = {{-8, -8, 0}, {32, -8, 0}, {32, 32, 0}, {-8, 32, 0}};
        const int on_diagonal = check_ownership(square, {{0, 1, 2}, {0, 2, 3}}, n, w, h);
        if (n == 16) CHECK(on_diagonal > 0);
        // Quadrilaterals beyond the view on every side, cut along a slanted diagonal.
        for (int k = 0; k < 6; ++k) {
            const std::vector<glm::vec3> quad = {
                {-out(random), -out(random), 0},
                {float(w) + out(random), -out(random), 0},
                {float(w) + out(random), float(h) + out(random), 0},
                {-out(random), float(h) + out(random), 0}};
            const int on_edges = check_ownership(quad, {{0, 1, 2}, {0, 2, 3}}, n, w, h);
            CHECK(on_edges <= 2);
        }
    }
}

TEST_CASE("ray-cast samples: a fan of triangles around a vertex leaves no sample twice or empty") {
    const int w = 20, h = 20;
    std::mt19937 random(7);
    for (int k = 0; k < 8; ++k) {
        std::uniform_real_distribution<float> centre(4.0f, 16.0f), turn(0.0f, 6.2831853f);
        std::vector<glm::vec3> p = {{centre(random), centre(random), 0.0f}};
        const int spokes = 3 + k;
        const float start = turn(random);
        for (int i = 0; i < spokes; ++i) {
            const float a = start + 6.2831853f * float(i) / float(spokes);
            p.push_back(p[0] + glm::vec3(100.0f * std::cos(a), 100.0f * std::sin(a), 0.0f));
        }
        std::vector<glm::uvec3> fan;
        for (int i = 0; i < spokes; ++i)
            fan.push_back({0u, std::uint32_t(1 + i), std::uint32_t(1 + (i + 1) % spokes)});
        for (const int n : {4, 16}) check_ownership(p, fan, n, w, h);
    }
}

TEST_CASE(
    "ray-cast samples: a pixel one triangle shows at every sample is shaded as at one sample") {
    const test::GoldenScene g = test::sphere(24, 12);
    for (const raster::ColorSpace space : {raster::ColorSpace::linear, raster::ColorSpace::srgb})
        for (const ShadingMode mode : {ShadingMode::phong, ShadingMode::gouraud, ShadingMode::flat,
                                       ShadingMode::barycentric}) {
            raster::RenderOptions o = options(1, mode);
            o.color_space = space;
            const Cast one = ray_cast(g.graph, g.camera, g.lighting, o);
            for (const int n : {4, 16}) {
                o.samples = n;
                const Cast many = ray_cast(g.graph, g.camera, g.lighting, o);
                CAPTURE(n);
                CAPTURE(raster::to_string(mode));
                CHECK(many.image.encoding == space);
                int pure = 0, mixed = 0;
                for (int y = 0; y < o.height; ++y)
                    for (int x = 0; x < o.width; ++x) {
                        const std::uint32_t t = one.vis.triangle_at(x, y);
                        bool same = t != raster::kNoTriangle;
                        for (int s = 0; s < n && same; ++s)
                            same = many.vis.triangle_at(x, y, s) == t;
                        if (!same) {
                            mixed += many.vis.triangle_at(x, y, 0) != raster::kNoTriangle;
                            continue;
                        }
                        ++pure;
                        CAPTURE(x);
                        CAPTURE(y);
                        CHECK(same_bytes(one.image, many.image, x, y));
                    }
                CHECK(pure > 2000);
                CHECK(mixed > 300);
            }
        }
}

TEST_CASE("ray-cast samples: a half-covered pixel is the mean of the two colours in linear light") {
    // A red unlit rectangle over the left of the image up to x = 8.5 on a blue background: in
    // column 8 two of the four samples (x + 0.375 and x + 0.125) are red, two blue, and at 16x
    // eight of the sixteen.
    const int w = 12, h = 8;
    scene::Scene s =
        flat_mesh({{-4, -4, 0}, {8.5f, -4, 0}, {8.5f, 12, 0}, {-4, 12, 0}}, {{0, 1, 2}, {0, 2, 3}});
    s.meshes[0].material = s.add_material(test::material({1.0f, 0.0f, 0.0f}));
    for (const int n : {4, 16})
        for (const raster::ColorSpace space :
             {raster::ColorSpace::srgb, raster::ColorSpace::linear}) {
            raster::RenderOptions o = options(n, ShadingMode::unlit, w, h);
            o.background = {0.0f, 0.0f, 1.0f};
            o.color_space = space;
            const Cast c = ray_cast(s, pixel_camera(w, h), raster::Lighting::default_lighting(), o);
            const std::uint8_t half = raster::encode_byte(0.5f, space);
            CHECK(int(half) == (space == raster::ColorSpace::srgb ? 188 : 128));
            for (int y = 0; y < h; ++y) {
                CAPTURE(y);
                const std::uint8_t* inside = c.image.at(7, y);
                CHECK((inside[0] == 255 && inside[1] == 0 && inside[2] == 0));
                const std::uint8_t* edge = c.image.at(8, y);
                CHECK(std::abs(int(edge[0]) - int(half)) <= 1);
                CHECK(int(edge[1]) == 0);
                CHECK(std::abs(int(edge[2]) - int(half)) <= 1);
                const std::uint8_t* outside = c.image.at(9, y);
                CHECK((outside[0] == 0 && outside[1] == 0 && outside[2] == 255));
            }
        }
}

TEST_CASE("ray-cast samples: the image is the same for 1, 2 and 3 threads") {
    const test::GoldenScene g = test::default_scene();
    for (const int n : {4, 16})
        for (const bool wireframe : {false, true}) {
            raster::RenderOptions o = options(n, ShadingMode::phong, 96, 72);
            o.wireframe = wireframe;
            std::vector<raster::Image> images;
            for (const int threads : {1, 2, 3}) {
                o.threads = threads;
                images.push_back(ray_cast(g.graph, g.camera, g.lighting, o).image);
            }
            CAPTURE(n);
            CHECK(images[0].pixels == images[1].pixels);
            CHECK(images[0].pixels == images[2].pixels);
        }
}

TEST_CASE("ray-cast samples: edges are smoothed, one sample is not") {
    // Unlit on black: at one sample every pixel is the sphere's red or black; at 4x the
    // silhouette's pixels take values in between.
    const test::GoldenScene g = test::sphere(24, 12);
    raster::RenderOptions o = options(1, ShadingMode::unlit);
    o.background = {0.0f, 0.0f, 0.0f};
    o.color_space = raster::ColorSpace::linear;
    const int red = raster::to_byte(0.85f);
    const auto between = [&](const raster::Image& image) {
        int count = 0;
        for (int y = 0; y < o.height; ++y)
            for (int x = 0; x < o.width; ++x) count += image.at(x, y)[0] % red != 0;
        return count;
    };
    CHECK(between(ray_cast(g.graph, g.camera, g.lighting, o).image) == 0);
    o.samples = 4;
    CHECK(between(ray_cast(g.graph, g.camera, g.lighting, o).image) > 100);
}
