// Coverage by integer edge functions and the top-left rule: shared edges never double-cover or
// crack. Counted with the same for_each_covered_pixel the renderer uses.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include <glm/vec2.hpp>

#include "raster/detail/setup.h"

using namespace baryon::raster;

namespace {

constexpr int kSize = 64;

struct CoverageCount {
    std::vector<int> count = std::vector<int>(kSize * kSize, 0);
    void add(const glm::vec2& a, const glm::vec2& b, const glm::vec2& c) {
        const glm::vec3 screen[3] = {{a, 0.5f}, {b, 0.5f}, {c, 0.5f}};
        ScreenTriangle t;
        if (!setup_triangle(screen, kSize, kSize, false, t)) return;
        for_each_covered_pixel(t, 0, 0, kSize, kSize,
                               [&](int x, int y, float) { ++count[y * kSize + x]; });
    }
    int at(int x, int y) const { return count[y * kSize + x]; }
};

// Inside test for a convex polygon with vertices snapped as the rasterizer snaps them, in double;
// returns the signed distance in pixels of a pixel centre to the nearest edge (> 0 inside).
double inside_distance(const std::vector<glm::vec2>& poly, int x, int y) {
    const auto snap = [](float v) { return std::llround(double(v) * 256.0) / 256.0; };
    double best = 1e30;
    double orientation = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const glm::vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        orientation += (snap(a.x) * snap(b.y) - snap(b.x) * snap(a.y));
    }
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const double ax = snap(poly[i].x), ay = snap(poly[i].y);
        const double bx = snap(poly[(i + 1) % poly.size()].x),
                     by = snap(poly[(i + 1) % poly.size()].y);
        const double px = x + 0.5, py = y + 0.5;
        double d = ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) / std::hypot(bx - ax, by - ay);
        if (orientation < 0) d = -d;
        best = std::min(best, d);
    }
    return best;
}

}  // namespace

TEST_CASE("pixels on the shared diagonal of a square are covered exactly once") {
    // Vertices on pixel centres: every centre on the diagonal lies exactly on the shared edge.
    CoverageCount c;
    const glm::vec2 a(4.5f, 4.5f), b(40.5f, 4.5f), d(40.5f, 40.5f), e(4.5f, 40.5f);
    c.add(a, b, d);
    c.add(a, d, e);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const bool in_square = x >= 4 && x <= 40 && y >= 4 && y <= 40;
            const int expected_max = 1;
            CHECK(c.at(x, y) <= expected_max);
            // Top and left sides of the square are in, bottom and right are out.
            const bool expected = x >= 4 && x < 40 && y >= 4 && y < 40;
            if (in_square) CHECK(c.at(x, y) == int(expected));
        }
}

TEST_CASE("two triangles sharing an edge cover their union exactly once at sub-pixel offsets") {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<float> offset(0.0f, 1.0f);
    std::uniform_real_distribution<float> coord(6.0f, 58.0f);
    for (int trial = 0; trial < 200; ++trial) {
        const glm::vec2 shared_a(coord(rng), coord(rng)), shared_b(coord(rng), coord(rng));
        const glm::vec2 left(coord(rng), coord(rng)), right(coord(rng), coord(rng));
        // Keep only quads that are convex with the two apexes on opposite sides.
        const auto side = [&](glm::vec2 p) {
            return (shared_b.x - shared_a.x) * (p.y - shared_a.y) -
                   (shared_b.y - shared_a.y) * (p.x - shared_a.x);
        };
        if (side(left) * side(right) >= 0) continue;
        const glm::vec2 shift(offset(rng), offset(rng));
        CoverageCount c;
        c.add(shared_a + shift, shared_b + shift, left + shift);
        c.add(shared_b + shift, shared_a + shift, right + shift);
        const std::vector<glm::vec2> tri1 = {shared_a + shift, shared_b + shift, left + shift};
        const std::vector<glm::vec2> tri2 = {shared_b + shift, shared_a + shift, right + shift};
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                REQUIRE(c.at(x, y) <= 1);
                // A centre clearly inside either triangle, or on the shared edge between them,
                // must be covered: no crack.
                const double d1 = inside_distance(tri1, x, y), d2 = inside_distance(tri2, x, y);
                if (d1 > 1e-6 || d2 > 1e-6) REQUIRE(c.at(x, y) == 1);
                if (d1 < -1e-6 && d2 < -1e-6) REQUIRE(c.at(x, y) == 0);
            }
    }
}

TEST_CASE("a fan of thin triangles around one vertex covers every pixel exactly once") {
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> offset(0.0f, 1.0f);
    for (int trial = 0; trial < 20; ++trial) {
        const glm::vec2 centre(32.0f + offset(rng), 32.0f + offset(rng));
        const int slices = 64 + trial * 8;
        std::vector<glm::vec2> rim;
        for (int i = 0; i < slices; ++i) {
            const float angle = 6.2831853f * float(i) / float(slices);
            rim.push_back(centre + 27.0f * glm::vec2(std::cos(angle), std::sin(angle)));
        }
        CoverageCount c;
        for (int i = 0; i < slices; ++i) c.add(centre, rim[i], rim[(i + 1) % slices]);
        int covered = 0;
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                REQUIRE(c.at(x, y) <= 1);
                const double d = inside_distance(rim, x, y);
                if (d > 1e-6) REQUIRE(c.at(x, y) == 1);
                if (d < -1e-6) REQUIRE(c.at(x, y) == 0);
                covered += c.at(x, y);
            }
        CHECK(covered > 2000);
    }
}

TEST_CASE("degenerate and off-screen triangles cover nothing") {
    CoverageCount c;
    c.add({1, 1}, {30, 30}, {60, 60});                      // collinear
    c.add({5, 5}, {5, 5}, {5, 5});                          // a point
    c.add({-50, -50}, {-10, -50}, {-30, -10});              // wholly off-screen
    c.add({10.1f, 10.1f}, {10.2f, 10.1f}, {10.1f, 10.2f});  // misses every pixel centre
    for (int v : c.count) CHECK(v == 0);
}

TEST_CASE("winding does not change coverage, only the facing flag") {
    const glm::vec3 ccw[3] = {{3.3f, 4.1f, 0.5f}, {20.7f, 30.2f, 0.5f}, {40.2f, 6.6f, 0.5f}};
    const glm::vec3 cw[3] = {ccw[0], ccw[2], ccw[1]};
    ScreenTriangle a, b;
    REQUIRE(setup_triangle(ccw, kSize, kSize, false, a));
    REQUIRE(setup_triangle(cw, kSize, kSize, false, b));
    CHECK(a.back_facing != b.back_facing);
    std::vector<int> ca(kSize * kSize, 0), cb(kSize * kSize, 0);
    for_each_covered_pixel(a, 0, 0, kSize, kSize,
                           [&](int x, int y, float) { ca[y * kSize + x]++; });
    for_each_covered_pixel(b, 0, 0, kSize, kSize,
                           [&](int x, int y, float) { cb[y * kSize + x]++; });
    CHECK(ca == cb);
    CHECK_FALSE(setup_triangle(a.back_facing ? ccw : cw, kSize, kSize, true, a));
}
