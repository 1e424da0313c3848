// The fast paths against their references: the block-and-SIMD tile rasterizer against the
// one-pixel-at-a-time loop, two-sided vertex lighting against two one-sided calls, and a frame
// drawn without keeping the visibility buffer against one that keeps it.
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "core/error.h"
#include "core/simd.h"
#include "golden_scenes.h"
#include "raster/detail/shade_run.h"
#include "raster/detail/shaders.h"
#include "raster/detail/shading.h"
#include "raster/detail/tile_raster.h"
#include "raster/lighting.h"
#include "raster/rasterizer.h"

using namespace baryon;
using namespace baryon::raster;

namespace {

// Draws the same triangles into two tile buffers, by the fast path and by the reference.
struct TilePair {
    TileBuffer fast, reference;
    int x0, y0, x1, y1;
    TilePair(int x0_, int y0_, int x1_, int y1_) : x0(x0_), y0(y0_), x1(x1_), y1(y1_) {
        fast.clear(kNoTriangle);
        reference.clear(kNoTriangle);
    }
    void draw(const glm::vec3 screen[3], std::uint32_t id, int width, int height) {
        ScreenTriangle t;
        if (!setup_triangle(screen, width, height, false, t)) return;
        rasterize_in_tile(t, id, x0, y0, x1, y1, fast);
        rasterize_in_tile_reference(t, id, x0, y0, x1, y1, reference);
    }
    bool identical() const {
        return std::memcmp(fast.triangle, reference.triangle, sizeof fast.triangle) == 0 &&
               std::memcmp(fast.depth, reference.depth, sizeof fast.depth) == 0;
    }
    int covered() const {
        int n = 0;
        for (std::uint32_t id : fast.triangle) n += id != kNoTriangle;
        return n;
    }
};

// Two coloured lights from different sides, so that both sides of a surface get light.
Lighting two_lights() {
    Lighting lighting;
    lighting.lights = {{{0.4f, 0.8f, 0.45f}, {1.0f, 0.9f, 0.8f}},
                       {{-0.7f, 0.1f, -0.2f}, {0.3f, 0.3f, 0.6f}}};
    return normalized(lighting);
}

}  // namespace

TEST_CASE("the block rasterizer matches the reference pixel for pixel, depth for depth") {
    std::mt19937 rng(20261213);
    // Triangles of every size class: sub-pixel, a few pixels, tile-sized, larger than the tile,
    // and long slivers; the tile is a full one and a cut-off one at the image's corner.
    const float scales[] = {0.7f, 3.0f, 12.0f, 40.0f, 150.0f, 3000.0f};
    const glm::ivec4 tiles[] = {{64, 64, 128, 128}, {192, 128, 200, 135}};
    const int width = 200, height = 135;
    int total_covered = 0;
    for (const glm::ivec4& tile : tiles) {
        for (const float scale : scales) {
            TilePair pair(tile.x, tile.y, tile.z, tile.w);
            std::uniform_real_distribution<float> centre_x(float(tile.x) - 8, float(tile.z) + 8);
            std::uniform_real_distribution<float> centre_y(float(tile.y) - 8, float(tile.w) + 8);
            std::uniform_real_distribution<float> offset(-scale, scale);
            std::uniform_real_distribution<float> depth(0.0f, 1.0f);
            for (std::uint32_t id = 0; id < 300; ++id) {
                const glm::vec2 c(centre_x(rng), centre_y(rng));
                glm::vec3 screen[3];
                for (auto& v : screen)
                    v = glm::vec3(c.x + offset(rng), c.y + offset(rng), depth(rng));
                if (id % 7 == 0) screen[2] = glm::vec3(glm::vec2(screen[0]) + 1e-3f, depth(rng));
                pair.draw(screen, id, width, height);
            }
            CAPTURE(scale);
            CHECK(pair.identical());
            total_covered += pair.covered();
        }
    }
    CHECK(total_covered > 1000);  // the comparison saw real coverage
}

TEST_CASE("steep edges beyond the 32-bit lanes take 64-bit lanes and still match") {
    TilePair pair(0, 0, 64, 64);
    // Edges spanning thousands of pixels (the guard band allows them) take the 64-bit lanes.
    const glm::vec3 a[3] = {
        {-8000.0f, -7000.5f, 0.5f}, {9000.25f, 30.0f, 0.25f}, {10.0f, 9000.0f, 0.75f}};
    const glm::vec3 b[3] = {{32.3f, -9000.0f, 0.1f}, {33.1f, 9000.0f, 0.1f}, {40.0f, 10.0f, 0.1f}};
    pair.draw(a, 1, 64, 64);
    pair.draw(b, 2, 64, 64);
    CHECK(pair.identical());
    CHECK(pair.covered() == 64 * 64);
}

TEST_CASE("two-sided lighting equals lighting each side alone, bit for bit") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const Lighting lighting = two_lights();
    Material m;
    m.specular = 0.6f;
    m.shininess = 37.0f;
    for (int i = 0; i < 2000; ++i) {
        const glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
        const glm::vec3 v = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
        const glm::vec3 albedo(0.5f + 0.5f * u(rng), 0.7f, 0.2f);
        glm::vec3 front, back;
        blinn_phong_two_sided(m, albedo, n, v, lighting, front, back);
        const glm::vec3 expect_front = blinn_phong(m, albedo, n, v, lighting);
        const glm::vec3 expect_back = blinn_phong(m, albedo, -n, v, lighting);
        REQUIRE(std::memcmp(&front, &expect_front, sizeof front) == 0);
        REQUIRE(std::memcmp(&back, &expect_back, sizeof back) == 0);
    }
}

TEST_CASE("a frame drawn without keeping visibility is the same image") {
    const test::GoldenScene g = test::default_scene();
    RenderOptions options;
    options.width = 211;
    options.height = 157;
    options.threads = 2;
    for (const ShadingMode mode : {ShadingMode::gouraud, ShadingMode::phong, ShadingMode::depth}) {
        options.shading = mode;
        Renderer keeping(2), streaming(2);
        streaming.set_keep_visibility(false);
        Image a, b;
        keeping.render(g.soup, g.camera, g.lighting, options, a);
        streaming.render(g.soup, g.camera, g.lighting, options, b);
        CHECK(a.pixels == b.pixels);
        CHECK(keeping.visibility().width == options.width);
        // The depth view needs the whole frame's visibility, so it is kept there regardless.
        CHECK((streaming.visibility().width == 0) == (mode != ShadingMode::depth));
    }
}

TEST_CASE("a triangle with a one-pixel box is resolved in setup exactly as the loop draws it") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> position(2.0f, 30.0f), offset(-0.7f, 0.7f), depth(0, 1);
    int single = 0, kept = 0;
    for (int i = 0; i < 20000; ++i) {
        const glm::vec2 c(position(rng), position(rng));
        glm::vec3 screen[3];
        for (auto& v : screen) v = glm::vec3(c.x + offset(rng), c.y + offset(rng), depth(rng));
        SnappedTriangle s;
        if (!snap_triangle(screen, 32, 32, false, s)) continue;
        if (s.min_x != s.max_x || s.min_y != s.max_y) continue;
        ++single;
        ScreenTriangle t;
        expand_triangle(s, t);
        int covered = 0;
        float z_loop = 0.0f;
        for_each_covered_pixel(t, 0, 0, 32, 32, [&](int, int, float z) {
            ++covered;
            z_loop = z;
        });
        const bool resolved = resolve_single_pixel(s);
        REQUIRE(resolved == (covered == 1));
        if (resolved) {
            ++kept;
            REQUIRE(std::memcmp(&s.z[0], &z_loop, sizeof z_loop) == 0);
        }
    }
    CHECK(single > 1000);
    CHECK(kept > 100);
    CHECK(kept < single);  // both outcomes were seen
}

#if BARYON_SIMD
namespace {

// One triangle, whose corners the shading tests then move and colour.
TriangleSoup one_triangle_soup() {
    TriangleSoup soup;
    soup.positions = {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)};
    soup.triangles = {glm::uvec3(0, 1, 2)};
    soup.object_ids = {0};
    soup.material_ids = {0};
    return soup;
}

}  // namespace

TEST_CASE("eight pixels shaded together give the bytes of eight pixels shaded alone") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f), w(0.3f, 4.0f), colour(-0.2f, 1.3f);
    TriangleSoup soup = one_triangle_soup();
    const ShadingInputs in(soup, Camera{}, Lighting::default_lighting());
    int lit_pixels = 0;
    for (int run = 0; run < 3000; ++run) {
        const glm::vec4 c[3] = {{u(rng), u(rng), u(rng), w(rng)},
                                {u(rng), u(rng), u(rng), w(rng)},
                                {u(rng), u(rng), u(rng), w(rng)}};
        const HomogeneousEdges edges = homogeneous_edges(c[0], c[1], c[2]);
        const glm::vec3 corners[3] = {{colour(rng), colour(rng), colour(rng)},
                                      {colour(rng), colour(rng), colour(rng)},
                                      {colour(rng), colour(rng), colour(rng)}};
        float ndc_x[kShadeRun];
        const float start = u(rng), step = 0.01f * w(rng);
        for (int i = 0; i < kShadeRun; ++i) ndc_x[i] = start + step * float(i);
        const float ndc_y = u(rng);
        std::uint8_t together[3 * kShadeRun], alone[3 * kShadeRun];
        GouraudShader::shade_run(in, triangle_of<GouraudShader>(in, 0, false, corners), edges,
                                 ndc_x, ndc_y, kShadeRun, together);
        for (int i = 0; i < kShadeRun; ++i) {
            const glm::vec3 b = perspective_barycentric(edges, glm::vec3(ndc_x[i], ndc_y, 1.0f));
            write_color(alone + 3 * i,
                        shade_point<GouraudShader>(in, 0, b, {ndc_x[i], ndc_y}, false, corners));
            lit_pixels += alone[3 * i] > 0 && alone[3 * i] < 255;
        }
        REQUIRE(std::memcmp(together, alone, sizeof alone) == 0);
    }
    CHECK(lit_pixels > 1000);  // not only clamped values were compared
}
#endif

TEST_CASE("large triangles kept outside the bins still draw in triangle order") {
    // Triangles of every size, some covering the whole image (kept in the chunk's list of large
    // triangles, not in the tiles' bins), many overlapping at nearly equal depths. Each is
    // rendered alone to learn its coverage and depths; together, every pixel must show the
    // first triangle, in soup order, whose depth there is strictly the smallest.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> centre(-1.2f, 1.2f), depth(-0.2f, 0.2f);
    const float sizes[] = {0.02f, 0.2f, 3.0f};
    TriangleSoup soup;
    for (int i = 0; i < 60; ++i) {
        const float size = sizes[i % 3];
        std::uniform_real_distribution<float> offset(-size, size);
        const glm::vec2 c(centre(rng), centre(rng));
        const float z = (i % 4 == 0) ? 0.0f : depth(rng);  // a quarter share one plane
        for (int k = 0; k < 3; ++k)
            soup.positions.push_back(glm::vec3(c.x + offset(rng), c.y + offset(rng), z));
        soup.triangles.push_back(glm::uvec3(3 * i, 3 * i + 1, 3 * i + 2));
    }
    soup.object_ids.assign(soup.triangles.size(), 0);
    soup.material_ids.assign(soup.triangles.size(), 0);
    Camera camera;
    camera.projection = Projection::orthographic;
    camera.eye = {0.0f, 0.0f, 5.0f};
    camera.ortho_height = 2.0f;
    RenderOptions options;
    options.width = 640;
    options.height = 480;
    options.shading = ShadingMode::unlit;
    Renderer renderer(2);
    Image image;

    const std::size_t pixels = std::size_t(options.width) * options.height;
    std::vector<float> best_depth(pixels, INFINITY);
    std::vector<std::uint32_t> expected(pixels, kNoTriangle);
    for (std::uint32_t t = 0; t < soup.triangles.size(); ++t) {
        TriangleSoup alone = soup;
        alone.triangles = {soup.triangles[t]};
        alone.object_ids = {0};
        alone.material_ids = {0};
        renderer.render(alone, camera, Lighting::default_lighting(), options, image);
        const VisibilityBuffer& v = renderer.visibility();
        for (std::size_t p = 0; p < pixels; ++p)
            if (v.triangle[p] != kNoTriangle && v.depth[p] < best_depth[p]) {
                best_depth[p] = v.depth[p];
                expected[p] = t;
            }
    }
    renderer.render(soup, camera, Lighting::default_lighting(), options, image);
    CHECK(renderer.visibility().triangle == expected);
    std::set<std::uint32_t> shown(expected.begin(), expected.end());
    CHECK(shown.size() > 10);  // many triangles take part, large and small
}

#if BARYON_SIMD
TEST_CASE("eight vertices lit together give the bits of eight vertices lit alone") {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const Lighting lighting = two_lights();
    Material m;
    m.base_color = {0.8f, 0.4f, 0.2f};
    m.specular = 0.5f;
    m.shininess = 29.0f;
    const glm::vec3 eye(0.3f, 1.5f, 4.0f), ortho_view = glm::normalize(glm::vec3(0.1f, 0.2f, 1.0f));
    for (int round = 0; round < 500; ++round) {
        glm::vec3 p[kShadeRun], n[kShadeRun], colors[kShadeRun], together[2 * kShadeRun];
        for (int i = 0; i < kShadeRun; ++i) {
            p[i] = 3.0f * glm::vec3(u(rng), u(rng), u(rng));
            n[i] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
            colors[i] = glm::vec3(0.5f + 0.5f * u(rng), 1.0f, 0.5f + 0.5f * u(rng));
        }
        if (round % 10 == 0) n[3] = glm::vec3(NAN);   // a broken normal
        if (round % 10 == 1) n[5] = glm::vec3(0.0f);  // lit by neither side
        const bool orthographic = round % 2 == 1;
        const bool tinted = round % 3 != 0;
        light_vertices_two_sided(m, lighting, p, n, tinted ? colors : nullptr, eye,
                                 orthographic ? &ortho_view : nullptr, together);
        for (int i = 0; i < kShadeRun; ++i) {
            const glm::vec3 view = orthographic ? ortho_view : glm::normalize(eye - p[i]);
            const glm::vec3 albedo = m.base_color * (tinted ? colors[i] : glm::vec3(1.0f));
            glm::vec3 front, back;
            blinn_phong_two_sided(m, albedo, n[i], view, lighting, front, back);
            REQUIRE(std::memcmp(&front, &together[2 * i], sizeof front) == 0);
            REQUIRE(std::memcmp(&back, &together[2 * i + 1], sizeof back) == 0);
        }
    }
}
#endif

TEST_CASE("the renderer's parallel soup check refuses what validate() refuses, with its message") {
    // Large enough for many blocks, with a fault late in the vertices and one early in the
    // triangles: the vertex fault is the one reported, as validate() reports it.
    TriangleSoup soup;
    const std::size_t n = 200000;
    for (std::size_t i = 0; i < n; ++i) soup.positions.push_back(glm::vec3(float(i % 7), 0, 0));
    for (std::size_t i = 0; i + 2 < n; i += 3)
        soup.triangles.push_back(glm::uvec3(i, i + 1, i + 2));
    soup.object_ids.assign(soup.triangles.size(), 0);
    soup.material_ids.assign(soup.triangles.size(), 0);
    soup.materials = {Material{}};
    soup.vertex_materials.assign(n, 0);
    RenderOptions options;
    options.width = 32;
    options.height = 32;
    Renderer renderer(2);
    Image image;
    const auto message_of = [&](const auto& f) -> std::string {
        try {
            f();
        } catch (const baryon::Error& e) {
            return e.what();
        }
        return "";
    };
    const auto both = [&] {
        const std::string serial = message_of([&] { validate(soup); });
        const std::string parallel = message_of(
            [&] { renderer.render(soup, Camera{}, Lighting::default_lighting(), options, image); });
        CHECK(serial == parallel);
        return serial;
    };
    CHECK(both().empty());
    soup.triangles[10].y = std::uint32_t(n);
    soup.positions[n - 5].x = NAN;
    CHECK(both().find("position 199995") != std::string::npos);
    soup.positions[n - 5].x = 0.0f;
    CHECK(both().find("triangle 10 uses vertex 200000") != std::string::npos);
    soup.triangles[10].y = 31;
    // A vertex no triangle uses still may not name a material that does not exist.
    soup.positions.push_back(glm::vec3(0.0f));
    soup.vertex_materials.push_back(3);
    CHECK(both().find("vertex 200000 has material 3 of 1") != std::string::npos);
}

#if BARYON_SIMD
TEST_CASE("eight pixels shaded together in phong give the bytes of eight pixels shaded alone") {
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.5f, 3.0f);
    Lighting lighting;
    lighting.lights = {{{0.4f, 0.8f, 0.45f}, {1.0f, 0.9f, 0.8f}},
                       {{-0.6f, 0.2f, 0.7f}, {0.4f, 0.4f, 0.7f}}};
    int lit_pixels = 0;
    for (int round = 0; round < 1200; ++round) {
        TriangleSoup soup;
        for (int k = 0; k < 3; ++k)
            soup.positions.push_back(2.0f * glm::vec3(u(rng), u(rng), u(rng)));
        const bool normals = round % 5 != 0, colors = round % 3 == 0;
        if (normals) {
            for (int k = 0; k < 3; ++k)
                soup.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng))));
            if (round % 7 == 1) soup.normals = {{0, 0, 1}, {0, 0, -1}, {0, 0, 1}};  // may vanish
        }
        if (colors)
            for (int k = 0; k < 3; ++k)
                soup.colors.push_back(glm::vec3(0.5f + 0.5f * u(rng), 0.8f, 0.5f + 0.5f * u(rng)));
        soup.triangles = {glm::uvec3(0, 1, 2)};
        soup.object_ids = {0};
        soup.material_ids = {0};
        Material m;
        m.base_color = {0.9f, 0.5f, 0.3f};
        m.specular = round % 4 == 0 ? 0.0f : 0.6f;
        m.shininess = 20.0f + 10.0f * w(rng);
        soup.materials = {m};
        Camera camera;
        camera.eye = {u(rng), u(rng), 5.0f};
        if (round % 2 == 1) camera.projection = Projection::orthographic;
        const ShadingInputs in(soup, camera, lighting);

        const glm::vec4 c[3] = {{u(rng), u(rng), u(rng), w(rng)},
                                {u(rng), u(rng), u(rng), w(rng)},
                                {u(rng), u(rng), u(rng), w(rng)}};
        const HomogeneousEdges edges = homogeneous_edges(c[0], c[1], c[2]);
        const bool back_facing = round % 3 == 1;
        const PhongShader::Triangle t = triangle_of<PhongShader>(in, 0, back_facing, nullptr);
        float ndc_x[kShadeRun];
        const float start = u(rng), step = 0.02f * w(rng);
        for (int i = 0; i < kShadeRun; ++i) ndc_x[i] = start + step * float(i);
        const float ndc_y = u(rng);
        std::uint8_t together[3 * kShadeRun], alone[3 * kShadeRun];
        PhongShader::shade_run(in, t, edges, ndc_x, ndc_y, kShadeRun, together);
        for (int i = 0; i < kShadeRun; ++i) {
            const glm::vec3 b = perspective_barycentric(edges, glm::vec3(ndc_x[i], ndc_y, 1.0f));
            write_color(alone + 3 * i, shade_point<PhongShader>(in, 0, b, {ndc_x[i], ndc_y},
                                                                back_facing, nullptr));
            lit_pixels += alone[3 * i] > 0 && alone[3 * i] < 255;
        }
        CAPTURE(round);
        REQUIRE(std::memcmp(together, alone, sizeof alone) == 0);
    }
    CHECK(lit_pixels > 1000);
}
#endif

#if BARYON_SIMD
namespace {

// Shader's eight-wide shade of triangle 0 at eight pixel centres along a random row, against its
// one-pixel shade of each; `c` are the triangle's clip-space corners. Returns how many pixels had
// a first byte strictly between 0 and 255.
template <class Shader>
int check_eight_wide(const ShadingInputs& in, const glm::vec4 c[3], bool back_facing,
                     std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.5f, 3.0f);
    glm::vec3 corners[3] = {{0.9f, 0.1f, 0.4f}, {0.2f, 0.8f, 0.3f}, {0.5f, 0.5f, 1.1f}};
    if constexpr (Shader::kCorners) Shader::light_corners(in, 0, back_facing, corners);
    const auto tri = triangle_of<Shader>(in, 0, back_facing, corners);
    const HomogeneousEdges edges = homogeneous_edges(c[0], c[1], c[2]);
    // A run of three groups: through the tile loop's shade_run() where the shader has runs.
    constexpr int n = 3 * kShadeRun;
    float ndc_x[n];
    const float start = u(rng), step = 0.02f * w(rng);
    for (int i = 0; i < n; ++i) ndc_x[i] = start + step * float(i);
    const float ndc_y = u(rng);
    std::uint8_t together[3 * n], alone[3 * n];
    if constexpr (Shader::kRuns)
        Shader::shade_run(in, tri, edges, ndc_x, ndc_y, n, together);
    else
        shade_groups<Shader>(in, tri, edges, ndc_x, ndc_y, n, together);
    int shaded = 0;
    for (int i = 0; i < n; ++i) {
        const glm::vec3 b = perspective_barycentric(edges, glm::vec3(ndc_x[i], ndc_y, 1.0f));
        write_color(alone + 3 * i,
                    shade_point<Shader>(in, 0, b, {ndc_x[i], ndc_y}, back_facing, corners),
                    in.encoding);
        shaded += alone[3 * i] > 0 && alone[3 * i] < 255;
    }
    REQUIRE(std::memcmp(together, alone, sizeof alone) == 0);
    return shaded;
}

}  // namespace

TEST_CASE("every shader's eight-wide shade gives the bytes of its one-pixel shade") {
    // One template per shader serves both widths; this checks what the compiler made of the
    // vector instance, for every mode, including those whose runs the tile loop does not use.
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.5f, 3.0f);
    TriangleSoup soup;
    for (int k = 0; k < 3; ++k) {
        soup.positions.push_back(2.0f * glm::vec3(u(rng), u(rng), u(rng)));
        soup.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng))));
        soup.colors.push_back(glm::vec3(0.5f + 0.5f * u(rng), 0.8f, 0.5f + 0.5f * u(rng)));
    }
    soup.triangles = {glm::uvec3(0, 1, 2)};
    soup.object_ids = {0};
    soup.material_ids = {0};
    Material m;
    m.specular = 0.6f;
    m.shininess = 31.0f;
    soup.materials = {m};
    Camera camera;
    camera.eye = {0.2f, 0.3f, 5.0f};
    ShadingInputs in(soup, camera, two_lights());
    in.set_depth_range({3.0f, 7.0f});
    int shaded = 0;
    for (const ShadingMode mode : kShadingModes) {
        dispatch(mode, [&](auto shader) {
            using Shader = typename decltype(shader)::type;
            for (int round = 0; round < 300; ++round) {
                // Both encodings: sRGB is looked up per lane, linear rounded in lanes.
                in.encoding = round % 3 == 0 ? ColorSpace::linear : ColorSpace::srgb;
                const glm::vec4 c[3] = {{u(rng), u(rng), u(rng), w(rng)},
                                        {u(rng), u(rng), u(rng), w(rng)},
                                        {u(rng), u(rng), u(rng), w(rng)}};
                CAPTURE(to_string(mode));
                CAPTURE(round);
                shaded += check_eight_wide<Shader>(in, c, round % 2 == 1, rng);
            }
        });
    }
    CHECK(shaded > 5000);  // not only clamped values were compared
}
#endif

#if BARYON_SIMD
TEST_CASE("textured shaders' eight-wide shade gives the bytes of their one-pixel shade") {
    // The texel is sampled by sample8() in lanes and sample() alone, at a level of detail from
    // the same derivatives; every filter of the sampler is tried.
    std::mt19937 rng(41);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.5f, 3.0f), t(-2.0f, 3.0f);
    TextureLevel level;
    level.width = 16;
    level.height = 8;
    for (int i = 0; i < 16 * 8; ++i)
        level.texels.push_back({0.1f + 0.8f * (0.5f + 0.5f * u(rng)), 0.5f + 0.4f * u(rng),
                                0.3f + 0.2f * u(rng), 1.0f});
    const auto texture = std::make_shared<const Texture>("test texels", std::move(level));
    TriangleSoup soup;
    for (int k = 0; k < 3; ++k) {
        soup.positions.push_back(2.0f * glm::vec3(u(rng), u(rng), u(rng)));
        soup.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng))));
        soup.colors.push_back(glm::vec3(0.5f + 0.5f * u(rng), 0.8f, 0.5f + 0.5f * u(rng)));
        soup.uvs.push_back({t(rng), t(rng)});
    }
    soup.triangles = {glm::uvec3(0, 1, 2)};
    soup.object_ids = {0};
    soup.material_ids = {0};
    Material m;
    m.specular = 0.6f;
    m.shininess = 31.0f;
    m.base_color_texture.texture = texture;
    m.base_color_texture.transform.rotation = 0.3f;
    soup.materials = {m};
    Camera camera;
    camera.eye = {0.2f, 0.3f, 5.0f};
    const MinFilter filters[] = {MinFilter::nearest, MinFilter::linear,
                                 MinFilter::nearest_mipmap_nearest,
                                 MinFilter::linear_mipmap_linear};
    int shaded = 0;
    for (const ShadingMode mode : {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong,
                                   ShadingMode::unlit, ShadingMode::mip_level}) {
        dispatch(mode, [&](auto shader) {
            using Shader = typename decltype(shader)::type;
            for (int round = 0; round < 200; ++round) {
                soup.materials[0].base_color_texture.sampler.min = filters[round % 4];
                soup.materials[0].base_color_texture.sampler.mag =
                    round % 3 == 0 ? MagFilter::nearest : MagFilter::linear;
                ShadingInputs in(soup, camera, two_lights());
                in.affine_textures = round % 5 == 0;
                in.ndc_per_pixel = {2.0f / 64.0f, -2.0f / 48.0f};
                const glm::vec4 c[3] = {{u(rng), u(rng), u(rng), w(rng)},
                                        {u(rng), u(rng), u(rng), w(rng)},
                                        {u(rng), u(rng), u(rng), w(rng)}};
                in.clip = c;
                CAPTURE(to_string(mode));
                CAPTURE(round);
                shaded += check_eight_wide<Shader>(in, c, round % 2 == 1, rng);
            }
        });
    }
    CHECK(shaded > 4000);
}
#endif

#if BARYON_SIMD
TEST_CASE("unlit runs give the bytes of pixels shaded alone, with and without vertex colours") {
    // Without colours (and untextured) the run writes the material's colour without taking b.
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f), w(0.3f, 4.0f), colour(-0.2f, 1.3f);
    TriangleSoup soup = one_triangle_soup();
    soup.materials = {Material{}};
    int runs = 0;
    for (int round = 0; round < 2000; ++round) {
        soup.colors.clear();
        if (round % 2 == 1)
            for (int k = 0; k < 3; ++k)
                soup.colors.push_back({colour(rng), colour(rng), colour(rng)});
        soup.materials[0].base_color = {colour(rng), colour(rng), colour(rng)};
        ShadingInputs in(soup, Camera{}, Lighting::default_lighting());
        in.encoding = round % 3 == 0 ? ColorSpace::linear : ColorSpace::srgb;
        const glm::vec4 c[3] = {{u(rng), u(rng), u(rng), w(rng)},
                                {u(rng), u(rng), u(rng), w(rng)},
                                {u(rng), u(rng), u(rng), w(rng)}};
        const HomogeneousEdges edges = homogeneous_edges(c[0], c[1], c[2]);
        float ndc_x[kShadeRun];
        const float start = u(rng), step = 0.01f * w(rng);
        for (int i = 0; i < kShadeRun; ++i) ndc_x[i] = start + step * float(i);
        const float ndc_y = u(rng);
        std::uint8_t together[3 * kShadeRun], alone[3 * kShadeRun];
        UnlitShader::shade_run(in, triangle_of<UnlitShader>(in, 0, false, nullptr), edges, ndc_x,
                               ndc_y, kShadeRun, together);
        for (int i = 0; i < kShadeRun; ++i) {
            const glm::vec3 b = perspective_barycentric(edges, glm::vec3(ndc_x[i], ndc_y, 1.0f));
            write_color(alone + 3 * i,
                        shade_point<UnlitShader>(in, 0, b, {ndc_x[i], ndc_y}, false, nullptr),
                        in.encoding);
        }
        CAPTURE(round);
        REQUIRE(std::memcmp(together, alone, sizeof alone) == 0);
        ++runs;
    }
    CHECK(runs == 2000);
}

TEST_CASE("eight colours encoded together give the bytes of write_color, for every float") {
    // sRGB for every float of [2^-14, 1] (the encode table's range; below it every byte is 0),
    // then both encodings for every 4099th bit pattern of all 2^32 and the special values.
    long different = 0;
    float rgb[3 * kShadeRun];
    std::uint8_t together[3 * kShadeRun];
    const auto check = [&](ColorSpace space) {
        write_planes(rgb, space, together);
        for (int i = 0; i < kShadeRun; ++i)
            for (int c = 0; c < 3; ++c)
                different += together[3 * i + c] != encode_byte(rgb[kShadeRun * c + i], space);
    };
    const std::uint32_t first = std::bit_cast<std::uint32_t>(0x1p-14f);
    const std::uint32_t end = std::bit_cast<std::uint32_t>(1.0f) + 1;
    for (std::uint32_t bits = first; bits < end; bits += 3 * kShadeRun) {
        for (int k = 0; k < 3 * kShadeRun; ++k)
            rgb[k] = std::bit_cast<float>(std::min(bits + std::uint32_t(k), end - 1));
        check(ColorSpace::srgb);
    }
    std::vector<float> others;
    for (std::uint64_t bits = 0; bits < (1ull << 32); bits += 4099)
        others.push_back(std::bit_cast<float>(std::uint32_t(bits)));
    for (const float v :
         {0.0f, -0.0f, 1.0f, 0.5f, 2.0f, std::numeric_limits<float>::infinity(),
          -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
          0x1p-14f, std::numeric_limits<float>::denorm_min()})
        others.push_back(v);
    for (const ColorSpace space : {ColorSpace::srgb, ColorSpace::linear})
        for (std::size_t k = 0; k < others.size(); k += 3 * kShadeRun) {
            for (std::size_t j = 0; j < 3 * kShadeRun; ++j)
                rgb[j] = others[std::min(k + j, others.size() - 1)];
            check(space);
        }
    CHECK(different == 0);
}
#endif
