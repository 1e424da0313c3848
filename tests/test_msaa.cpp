// Multisampling: the standard sample positions, coverage per sample by the same exact edge rules
// as pixel centres, the resolve of mixed pixels in linear light, and determinism.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <numbers>
#include <random>
#include <vector>

#include "baryon/testing/doctest.h"
#include "golden_scenes.h"
#include "raster/color_space.h"
#include "raster/detail/setup.h"
#include "raster/detail/tile_raster.h"
#include "raster/rasterizer.h"
#include "raster/samples.h"

using namespace baryon;
using namespace baryon::raster;

namespace {

// Direct3D 11's standard patterns (the same numbers as Vulkan's standard sample locations), as
// offsets from the pixel centre in 1/16 pixel, x right and y down, from the D3D11 functional
// specification's table of D3D11_STANDARD_MULTISAMPLE_PATTERN positions.
struct D3DPattern {
    int n;
    std::vector<glm::ivec2> offsets;
};
const D3DPattern kD3DPatterns[] = {
    {1, {{0, 0}}},
    {2, {{4, 4}, {-4, -4}}},
    {4, {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}}},
    {8, {{1, -3}, {-1, 3}, {5, 1}, {-3, -5}, {-5, 5}, {-7, -1}, {3, 7}, {7, -7}}},
    {16,
     {{1, 1},
      {-1, -3},
      {-3, 2},
      {4, -1},
      {-5, -2},
      {2, 5},
      {5, 3},
      {3, -5},
      {-2, 6},
      {0, -7},
      {-4, -6},
      {-6, 4},
      {-8, 0},
      {7, -4},
      {6, 7},
      {-7, -8}}},
};

// An orthographic camera over a size x size image whose world units are pixels: world (x, y)
// is screen (x, size - y), so a triangle's screen corners are chosen directly.
Camera pixel_camera(int size) {
    Camera c;
    const float half = 0.5f * float(size);
    c.eye = glm::vec3(half, half, 10.0f);
    c.target = glm::vec3(half, half, 0.0f);
    c.projection = Projection::orthographic;
    c.ortho_height = float(size);
    c.near = 1.0f;
    c.far = 20.0f;
    return c;
}

// Screen (x right, y down, pixels) to the world of pixel_camera().
glm::vec3 at_screen(int size, float x, float y, float depth = 0.0f) {
    return glm::vec3(x, float(size) - y, -depth);
}

RenderOptions options(int size, int samples, ShadingMode mode = ShadingMode::unlit) {
    RenderOptions o;
    o.width = o.height = size;
    o.samples = samples;
    o.shading = mode;
    o.threads = 1;
    return o;
}

// A soup of unlit triangles, one material (base colour) per triangle.
struct Soup {
    TriangleSoup soup;
    void add(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& color) {
        const auto v = static_cast<std::uint32_t>(soup.positions.size());
        soup.positions.insert(soup.positions.end(), {a, b, c});
        soup.triangles.push_back(glm::uvec3(v, v + 1, v + 2));
        soup.object_ids.push_back(0);
        soup.material_ids.push_back(static_cast<std::uint32_t>(soup.materials.size()));
        Material m;
        m.base_color = color;
        m.unlit = true;
        soup.materials.push_back(m);
    }
};

const int kCounts[] = {1, 2, 4, 8, 16};

}  // namespace

TEST_CASE("every standard pattern's positions are the documented D3D11 and Vulkan ones") {
    for (const D3DPattern& pattern : kD3DPatterns) {
        CAPTURE(pattern.n);
        const auto gl = standard_sample_positions(pattern.n);
        REQUIRE(gl.size() == pattern.offsets.size());
        for (int s = 0; s < pattern.n; ++s) {
            CAPTURE(s);
            const glm::ivec2 d = pattern.offsets[std::size_t(s)];
            // D3D measures from the top-left with y down; GL reports the same numbers from the
            // bottom-left with y up (llvmpipe's GL_SAMPLE_POSITION).
            CHECK(gl[std::size_t(s)].x == float(8 + d.x) / 16.0f);
            CHECK(gl[std::size_t(s)].y == float(8 + d.y) / 16.0f);
            // In Baryon's top-down pixel the GL position is mirrored: the D3D pattern flipped.
            const glm::vec2 p = sample_point(pattern.n, s);
            CHECK(p.x == float(8 + d.x) / 16.0f);
            CHECK(p.y == 1.0f - float(8 + d.y) / 16.0f);
            const SampleOffset o = sample_offset(pattern.n, s);
            CHECK(o.dx == d.x * 16);
            CHECK(o.dy == -d.y * 16);
        }
    }
    for (int n : {0, 3, 5, 32}) CHECK(standard_sample_positions(n).empty());
}

TEST_CASE("a triangle covers sample s exactly where its edges are non-negative at the sample") {
    // An oracle written from the definition, against what the tile rasterizer makes of the
    // triangle at each sample (the small-box walk, the SIMD blocks and the reference loop),
    // depth for depth between the fast path and the reference.
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> corner(-6.0f, 70.0f), near(-1.5f, 1.5f);
    std::vector<TileBuffer> fast(kMaxSamples), reference(kMaxSamples);
    int covered = 0;
    for (int round = 0; round < 600; ++round) {
        const int n = kCounts[round % 5];
        const SamplePattern pattern(n);
        glm::vec3 screen[3];
        for (glm::vec3& v : screen) {
            const float x = corner(rng), y = corner(rng);
            v = glm::vec3(x, y, 0.25f + 0.004f * (x + y));
        }
        if (round % 4 == 1) screen[2] = screen[1] + glm::vec3(0.3f, 40.0f, 0.0f);  // slivers
        if (round % 4 == 2)  // small ones, a few pixels across
            for (int k = 1; k < 3; ++k) screen[k] = screen[0] + glm::vec3(near(rng), near(rng), 0);
        SnappedTriangle snapped;
        if (!snap_triangle(screen, kTileSize, kTileSize, false, snapped, sample_spread(n)))
            continue;
        ScreenTriangle t;
        expand_triangle(snapped, t);
        for (int s = 0; s < n; ++s) {
            fast[std::size_t(s)].clear(kNoTriangle);
            reference[std::size_t(s)].clear(kNoTriangle);
        }
        rasterize_samples_in_tile(t, pattern, 7, 0, 0, kTileSize, kTileSize, fast.data());
        rasterize_samples_in_tile_reference(t, pattern, 7, 0, 0, kTileSize, kTileSize,
                                            reference.data());
        for (int s = 0; s < n; ++s) {
            CAPTURE(round);
            CAPTURE(s);
            const TileBuffer& f = fast[std::size_t(s)];
            const TileBuffer& r = reference[std::size_t(s)];
            REQUIRE(std::memcmp(f.depth, r.depth, sizeof f.depth) == 0);
            REQUIRE(std::memcmp(f.triangle, r.triangle, sizeof f.triangle) == 0);
            const SampleOffset o = pattern.offset[s];
            for (int y = 0; y < kTileSize; ++y)
                for (int x = 0; x < kTileSize; ++x) {
                    const std::int64_t px = pixel_centre(x) + o.dx, py = pixel_centre(y) + o.dy;
                    bool inside = true;
                    for (const EdgeFunction& e : t.edge) inside &= e.at(px, py) >= 0;
                    REQUIRE(inside == (f.triangle_at(x, y) == 7));
                    covered += inside;
                }
        }
    }
    CHECK(covered > 100000);
}

TEST_CASE("at one sample the sample path draws what the one-sample path draws") {
    // The per-sample code with one sample at the centre is the rasterizer without samples.
    std::mt19937 rng(29);
    std::uniform_real_distribution<float> corner(-6.0f, 70.0f);
    const SamplePattern one(1);
    for (int round = 0; round < 200; ++round) {
        glm::vec3 screen[3];
        for (glm::vec3& v : screen) v = glm::vec3(corner(rng), corner(rng), 0.5f);
        ScreenTriangle t;
        SnappedTriangle snapped;
        if (!snap_triangle(screen, kTileSize, kTileSize, false, snapped)) continue;
        expand_triangle(snapped, t);
        TileBuffer direct, sampled;
        direct.clear(kNoTriangle);
        sampled.clear(kNoTriangle);
        rasterize_in_tile(t, 3, 0, 0, kTileSize, kTileSize, direct);
        rasterize_samples_in_tile(t, one, 3, 0, 0, kTileSize, kTileSize, &sampled);
        REQUIRE(std::memcmp(direct.depth, sampled.depth, sizeof direct.depth) == 0);
        REQUIRE(std::memcmp(direct.triangle, sampled.triangle, sizeof direct.triangle) == 0);
    }
}

TEST_CASE("two triangles sharing an edge cover each sample exactly once, for every count") {
    // Seeded random fans around a point in the image whose outer corners lie far outside it:
    // every sample of the image is inside the fan, so each must be covered by exactly one of
    // its triangles, each drawn alone.
    constexpr int size = 24;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> inside(2.0f, 22.0f), unit(0.0f, 1.0f);
    for (int n : kCounts) {
        for (int fan = 0; fan < 6; ++fan) {
            CAPTURE(n);
            CAPTURE(fan);
            const glm::vec2 centre(inside(rng), inside(rng));
            // Angles with gaps below 2 pi / 3: the outer polygon contains the whole image.
            std::vector<float> angles;
            const int spokes = 5 + fan % 4;
            const float base = 2.0f * std::numbers::pi_v<float> * unit(rng);
            for (int k = 0; k < spokes; ++k)
                angles.push_back(base + 2.0f * std::numbers::pi_v<float> *
                                            (float(k) + 0.4f * unit(rng)) / float(spokes));
            std::vector<int> count(std::size_t(size) * size * n, 0);
            for (int k = 0; k < spokes; ++k) {
                const float a0 = angles[std::size_t(k)];
                const float a1 = angles[std::size_t((k + 1) % spokes)];
                const float r = 4.0f * size;
                Soup soup;
                soup.add(at_screen(size, centre.x, centre.y),
                         at_screen(size, centre.x + r * std::cos(a0), centre.y + r * std::sin(a0)),
                         at_screen(size, centre.x + r * std::cos(a1), centre.y + r * std::sin(a1)),
                         glm::vec3(1.0f));
                Renderer renderer(1);
                Image image;
                renderer.render(soup.soup, pixel_camera(size), Lighting::default_lighting(),
                                options(size, n), image);
                const VisibilityBuffer& v = renderer.visibility();
                REQUIRE(v.samples == n);
                for (int s = 0; s < n; ++s)
                    for (int y = 0; y < size; ++y)
                        for (int x = 0; x < size; ++x)
                            count[v.index(x, y, s)] += v.triangle_at(x, y, s) != kNoTriangle;
            }
            const auto [lo, hi] = std::minmax_element(count.begin(), count.end());
            CHECK(*lo == 1);
            CHECK(*hi == 1);
        }
    }
}

TEST_CASE("a sliver between pixel centres is missed at 1x and covers samples at 4x") {
    constexpr int size = 16;
    Soup soup;
    // A thin vertical sliver from x = 5.6 to 5.95: no centre (x + 0.5) inside, but 4x samples
    // at x + 0.625 and x + 0.875 are.
    soup.add(at_screen(size, 5.6f, 1.0f), at_screen(size, 5.6f, 15.0f),
             at_screen(size, 5.95f, 8.0f), glm::vec3(1.0f));
    for (int n : {1, 4}) {
        Renderer renderer(1);
        Image image;
        renderer.render(soup.soup, pixel_camera(size), Lighting::default_lighting(),
                        options(size, n), image);
        const VisibilityBuffer& v = renderer.visibility();
        int covered = 0;
        for (std::uint32_t t : v.triangle) covered += t != kNoTriangle;
        if (n == 1) CHECK(covered == 0);
        if (n == 4) CHECK(covered > 4);
    }
}

TEST_CASE("a half-covered pixel at 4x has the average of the two colours within one byte") {
    // Two triangles meet on the vertical line x = 8.5, through the centres of column 8: two of
    // the 4x samples of that column (x + 0.125 and x + 0.375) lie left of it, two right.
    constexpr int size = 16;
    const glm::vec3 left(0.9f, 0.2f, 0.05f), right(0.1f, 0.6f, 0.95f);
    Soup soup;
    soup.add(at_screen(size, -4, -4), at_screen(size, -4, 20), at_screen(size, 8.5f, -4), left);
    soup.add(at_screen(size, 8.5f, -4), at_screen(size, -4, 20), at_screen(size, 8.5f, 20), left);
    soup.add(at_screen(size, 8.5f, -4), at_screen(size, 8.5f, 20), at_screen(size, 20, -4), right);
    soup.add(at_screen(size, 20, -4), at_screen(size, 8.5f, 20), at_screen(size, 20, 20), right);
    for (const ColorSpace space : {ColorSpace::srgb, ColorSpace::linear}) {
        RenderOptions o = options(size, 4);
        o.color_space = space;
        const Image image = render(soup.soup, pixel_camera(size), Lighting::default_lighting(), o);
        CHECK(image.encoding == space);
        const glm::vec3 mean = 0.5f * (left + right);  // in linear light
        for (int y = 0; y < size; ++y) {
            CAPTURE(y);
            for (int c = 0; c < 3; ++c) {
                CAPTURE(c);
                CHECK(std::abs(int(image.at(8, y)[c]) - int(encode_byte(mean[c], space))) <= 1);
                CHECK(image.at(7, y)[c] == encode_byte(left[c], space));
                CHECK(image.at(9, y)[c] == encode_byte(right[c], space));
            }
        }
    }
}

TEST_CASE("a pixel half covered by a triangle is shaded at the centroid of its samples") {
    // A triangle whose colour varies across the pixel: the mixed pixel's colour is the
    // triangle's colour at the centroid of its covered samples, averaged with the background.
    constexpr int size = 16;
    TriangleSoup soup;
    soup.positions = {at_screen(size, -4, -4), at_screen(size, -4, 20), at_screen(size, 8.5f, 8)};
    soup.colors = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(1.0f)};
    soup.triangles = {glm::uvec3(0, 1, 2)};
    soup.object_ids = {0};
    soup.material_ids = {0};
    Material m;
    m.base_color = glm::vec3(1.0f);
    soup.materials = {m};
    RenderOptions o = options(size, 4);
    o.color_space = ColorSpace::linear;
    o.background = glm::vec3(0.0f);
    Renderer renderer(1);
    Image image;
    renderer.render(soup, pixel_camera(size), Lighting::default_lighting(), o, image);
    // Along the two slanted edges the pixels are mixed: each is compared with the colour at the
    // centroid of its covered samples, weighted by their share.
    const VisibilityBuffer& v = renderer.visibility();
    int checked = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            std::uint32_t mask = 0;
            for (int s = 0; s < 4; ++s)
                if (v.triangle_at(x, y, s) == 0) mask |= 1u << s;
            if (mask == 0 || mask == 15) continue;
            // The colour is linear in screen x for this triangle: 0 at x = -4, 1 at x = 8.5.
            const glm::vec2 p = shading_point(4, mask);
            const float at_centroid = (float(x) + p.x + 4.0f) / 12.5f;
            const float expected = at_centroid * float(std::popcount(mask)) / 4.0f;
            CAPTURE(x);
            CAPTURE(y);
            CHECK(std::abs(int(image.at(x, y)[0]) - int(to_byte(expected))) <= 1);
            ++checked;
        }
    CHECK(checked > 8);
}

TEST_CASE("multisampled frames are byte-identical for 1, 2 and 3 threads at 4x and 16x") {
    const test::GoldenScene g = test::default_scene();
    for (int n : {4, 16}) {
        for (const bool wireframe : {false, true}) {
            RenderOptions o;
            o.width = 230;
            o.height = 150;
            o.samples = n;
            o.wireframe = wireframe;
            Image reference;
            std::vector<std::uint32_t> reference_ids;
            std::vector<float> reference_depth;
            for (int threads : {1, 2, 3}) {
                o.threads = threads;
                Renderer renderer(threads);
                Image image;
                renderer.render(g.soup, g.camera, g.lighting, o, image);
                CAPTURE(n);
                CAPTURE(threads);
                if (threads == 1) {
                    reference = image;
                    reference_ids = renderer.visibility().triangle;
                    reference_depth = renderer.visibility().depth;
                    REQUIRE(reference_ids.size() == std::size_t(230) * 150 * n);
                } else {
                    CHECK(image.pixels == reference.pixels);
                    CHECK(renderer.visibility().triangle == reference_ids);
                    CHECK(renderer.visibility().depth == reference_depth);
                }
            }
        }
    }
}

TEST_CASE("interior pixels at 4x keep the bytes of 1x, only edges change") {
    // A pixel whose samples all show one triangle is shaded at its centre exactly as without
    // multisampling, so 4x differs from 1x only on silhouettes and triangle edges.
    const test::GoldenScene g = test::sphere(64, 32);
    RenderOptions o;
    o.width = 200;
    o.height = 160;
    o.threads = 2;
    Renderer renderer(2);
    Image one, four;
    renderer.render(g.soup, g.camera, g.lighting, o, one);
    const std::vector<std::uint32_t> one_ids = renderer.visibility().triangle;
    o.samples = 4;
    renderer.render(g.soup, g.camera, g.lighting, o, four);
    const VisibilityBuffer& v = renderer.visibility();
    int uniform = 0, mixed = 0;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            bool same = true;
            for (int s = 1; s < 4; ++s) same &= v.triangle_at(x, y, s) == v.triangle_at(x, y, 0);
            if (!same) {
                ++mixed;
                continue;
            }
            if (v.triangle_at(x, y, 0) != one_ids[std::size_t(y) * o.width + x]) continue;
            ++uniform;
            REQUIRE(std::memcmp(one.at(x, y), four.at(x, y), 3) == 0);
        }
    CHECK(uniform > 10000);
    CHECK(mixed > 500);
}

TEST_CASE("the wireframe at 4x has the ink of the 1x wireframe, in more shades") {
    // Drawn at the sample rate, a wire covers a share of each pixel's samples: the picture keeps
    // the wire's total strength and gains intermediate values along it.
    const test::GoldenScene g = test::sphere(12, 6);
    RenderOptions o;
    o.width = 160;
    o.height = 120;
    o.shading = ShadingMode::unlit;
    o.color_space = ColorSpace::linear;
    o.background = glm::vec3(0.0f);
    o.wireframe = true;
    o.wireframe_color = glm::vec3(1.0f);
    // In the blue channel: the sphere's unlit colour has little blue, the white wire all of it.
    double ink[2] = {0, 0};
    int shades[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
        o.samples = i == 0 ? 1 : 4;
        const Image image = render(g.soup, g.camera, g.lighting, o);
        std::vector<int> seen(256, 0);
        for (int y = 0; y < o.height; ++y)
            for (int x = 0; x < o.width; ++x) {
                const int b = image.at(x, y)[2];
                ink[i] += b;
                seen[std::size_t(b)] = 1;
            }
        shades[i] = std::count(seen.begin(), seen.end(), 1);
    }
    CHECK(ink[1] == doctest::Approx(ink[0]).epsilon(0.1));
    CHECK(shades[1] > shades[0]);
}

TEST_CASE("the shading point is the centroid of the covered samples, the centre when all are") {
    for (const int n : kCounts) {
        const std::uint32_t all = (1u << n) - 1u;
        for (std::uint32_t mask = 1; mask <= all; mask += n == 16 ? 97u : 1u) {
            glm::vec2 sum(0.0f);
            for (int s = 0; s < n; ++s)
                if (mask & (1u << s)) sum += sample_point(n, s);
            const glm::vec2 expected =
                mask == all ? glm::vec2(0.5f) : sum / float(std::popcount(mask));
            CAPTURE(n);
            CAPTURE(mask);
            const glm::vec2 p = shading_point(n, mask);
            REQUIRE(p.x == expected.x);
            REQUIRE(p.y == expected.y);
        }
        CHECK(shading_point(n, 0) == glm::vec2(0.5f));
    }
}

TEST_CASE("corner edges are the expanded edge functions moved to the box's corner") {
    // corner_edges() against expand_edges() for triangles of every size and orientation: the
    // same coefficients, and the same (biased) value at the corner pixel's centre; refused
    // exactly when a vertex is kCornerEdgeReach or more from that centre.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> corner(-40.0f, 104.0f);
    std::uniform_real_distribution<float> scale(0.0f, 1.0f);
    int accepted = 0, refused = 0;
    for (int round = 0; round < 20000; ++round) {
        // Spans from a fraction of a pixel to far beyond the 64-pixel viewport.
        const float reach = std::pow(2.0f, 12.0f * scale(rng)) / 8.0f;
        std::uniform_real_distribution<float> offset(-reach, reach);
        glm::vec3 screen[3];
        screen[0] = glm::vec3(corner(rng), corner(rng), 0.5f);
        for (int k = 1; k < 3; ++k)
            screen[k] = screen[0] + glm::vec3(offset(rng), offset(rng), 0.0f);
        SnappedTriangle snapped;
        if (!snap_triangle(screen, kTileSize, kTileSize, false, snapped, sample_spread(4)))
            continue;
        ScreenTriangle t;
        expand_edges(snapped, t);
        const std::int64_t cx = pixel_centre(t.min_x), cy = pixel_centre(t.min_y);
        bool near = true;
        for (int i = 0; i < 3; ++i)
            near = near && std::abs(snapped.x[i] - cx) < kCornerEdgeReach &&
                   std::abs(snapped.y[i] - cy) < kCornerEdgeReach;
        CornerEdges e;
        CAPTURE(round);
        REQUIRE(corner_edges(snapped, e) == near);
        if (!near) {
            ++refused;
            continue;
        }
        ++accepted;
        for (int k = 0; k < 3; ++k) {
            CAPTURE(k);
            REQUIRE(e.a[k] == t.edge[k].a);
            REQUIRE(e.b[k] == t.edge[k].b);
            REQUIRE(e.at_corner[k] == t.edge[k].at(cx, cy));
        }
    }
    CHECK(accepted > 2000);
    CHECK(refused > 1000);
}

TEST_CASE("depth_plane() is expand_depth()'s plane, bit for bit") {
    // From the corners alone, for triangles of every size and orientation, near the viewport and
    // far out along its sides.
    std::mt19937 rng(47);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int checked = 0;
    for (int round = 0; round < 20000; ++round) {
        const float reach = round % 4 == 0 ? 3000.0f : round % 4 == 1 ? 60.0f : 3.0f;
        const glm::vec3 base(unit(rng) * 200.0f - 20.0f, unit(rng) * 200.0f - 20.0f, unit(rng));
        glm::vec3 screen[3];
        for (glm::vec3& v : screen)
            v = base + glm::vec3((unit(rng) - 0.5f) * reach, (unit(rng) - 0.5f) * reach,
                                 (unit(rng) - 0.5f) * 0.2f);
        SnappedTriangle snapped;
        if (!snap_triangle(screen, 160, 160, false, snapped)) continue;
        ScreenTriangle t;
        expand_triangle(snapped, t);
        const DepthPlane plane = depth_plane(snapped);
        CAPTURE(round);
        REQUIRE(std::memcmp(&plane, &t.exact, sizeof plane) == 0);
        ++checked;
    }
    CHECK(checked > 10000);
}

TEST_CASE("a small triangle's samples decided in setup draw what the per-sample walk draws") {
    // resolve_sample_mask() and rasterize_sample_mask() against the reference, one plane per
    // sample, over planes that already hold depths near the triangle's, so that the depth test
    // decides some samples either way; a triangle that setup drops covers no sample at all.
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> corner(-2.0f, 66.0f), near(-1.6f, 1.6f),
        depth(0.2f, 0.5f);
    std::vector<TileBuffer> masked(kMaxSamples), reference(kMaxSamples), alone(kMaxSamples);
    int drawn = 0, dropped = 0, lost = 0, won = 0;
    for (int round = 0; round < 4000; ++round) {
        const int n = kCounts[1 + round % 4];
        const SamplePattern pattern(n);
        glm::vec3 screen[3];
        screen[0] = glm::vec3(corner(rng), corner(rng), 0.3f);
        for (int k = 1; k < 3; ++k)
            screen[k] = screen[0] + glm::vec3(near(rng), near(rng), 0.1f * near(rng));
        SnappedTriangle snapped;
        if (!snap_triangle(screen, kTileSize, kTileSize, false, snapped, sample_spread(n)) ||
            !has_sample_mask(snapped, n))
            continue;
        snapped.source = 5;
        ScreenTriangle t;
        expand_triangle(snapped, t);
        for (int s = 0; s < n; ++s) {
            TileBuffer& m = masked[std::size_t(s)];
            m.clear(kNoTriangle);
            for (int p = 0; p < kTileSize * kTileSize; p += 1 + p % 3) {
                m.depth[p] = depth(rng);
                m.triangle[p] = 9;
            }
            reference[std::size_t(s)] = m;
            alone[std::size_t(s)].clear(kNoTriangle);
        }
        rasterize_samples_in_tile_reference(t, pattern, 5, 0, 0, kTileSize, kTileSize,
                                            reference.data());
        rasterize_samples_in_tile_reference(t, pattern, 5, 0, 0, kTileSize, kTileSize,
                                            alone.data());
        CAPTURE(round);
        if (resolve_sample_mask(snapped, pattern)) {
            rasterize_sample_mask(snapped, pattern, 0, 0, kTileSize, kTileSize, masked.data());
            ++drawn;
        } else {
            ++dropped;
        }
        for (int s = 0; s < n; ++s) {
            CAPTURE(s);
            const TileBuffer& m = masked[std::size_t(s)];
            const TileBuffer& r = reference[std::size_t(s)];
            REQUIRE(std::memcmp(m.depth, r.depth, sizeof m.depth) == 0);
            REQUIRE(std::memcmp(m.triangle, r.triangle, sizeof m.triangle) == 0);
            // Where the triangle covers the sample, the depth test went either way.
            for (int p = 0; p < kTileSize * kTileSize; ++p) {
                if (alone[std::size_t(s)].triangle[p] != 5) continue;
                lost += m.triangle[p] == 9;
                won += m.triangle[p] == 5 && (p % 3 == 0 || p % 3 == 1);
            }
        }
    }
    CHECK(lost > 500);
    CHECK(won > 500);
    CHECK(drawn > 500);
    CHECK(dropped > 100);
}
