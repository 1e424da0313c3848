#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "raster/barycentric.h"

using baryon::raster::barycentric;
using baryon::raster::inside;

namespace {
const glm::vec2 kP1(0.5f, 0.25f), kP2(7.0f, 1.5f), kP3(2.0f, 6.0f);

// An independent inside test: same side of all three edges, in double.
bool same_side_inside(const glm::vec2& q) {
    const auto side = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
        return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    };
    const glm::dvec2 a(kP1), b(kP2), c(kP3), p(q);
    const double s1 = side(a, b, p), s2 = side(b, c, p), s3 = side(c, a, p);
    return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}
}  // namespace

TEST_CASE("barycentric coordinates reproduce the vertices and edge midpoints") {
    CHECK(barycentric(kP1, kP1, kP2, kP3).x == doctest::Approx(1.0f));
    CHECK(barycentric(kP2, kP1, kP2, kP3).y == doctest::Approx(1.0f));
    CHECK(barycentric(kP3, kP1, kP2, kP3).z == doctest::Approx(1.0f));
    const glm::vec3 mid = barycentric((kP2 + kP3) * 0.5f, kP1, kP2, kP3);
    CHECK(mid.x == doctest::Approx(0.0f).epsilon(1e-6));
    CHECK(mid.y == doctest::Approx(0.5f));
    CHECK(mid.z == doctest::Approx(0.5f));
}

TEST_CASE("barycentric coordinates sum to one and rebuild the point") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-5.0f, 12.0f);
    for (int i = 0; i < 1000; ++i) {
        const glm::vec2 q(u(rng), u(rng));
        const glm::vec3 b = barycentric(q, kP1, kP2, kP3);
        CHECK(b.x + b.y + b.z == doctest::Approx(1.0f));
        const glm::vec2 rebuilt = b.x * kP1 + b.y * kP2 + b.z * kP3;
        CHECK(rebuilt.x == doctest::Approx(q.x).epsilon(1e-4));
        CHECK(rebuilt.y == doctest::Approx(q.y).epsilon(1e-4));
    }
}

TEST_CASE("all three coordinates are non-negative exactly for points inside") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-2.0f, 9.0f);
    int in = 0, out = 0;
    for (int i = 0; i < 5000; ++i) {
        const glm::vec2 q(u(rng), u(rng));
        const glm::vec3 b = barycentric(q, kP1, kP2, kP3);
        // Points within rounding distance of an edge can go either way; skip them.
        const float margin = std::min({std::abs(b.x), std::abs(b.y), std::abs(b.z)});
        if (margin < 1e-5f) continue;
        CHECK(inside(b) == same_side_inside(q));
        (inside(b) ? in : out)++;
    }
    CHECK(in > 500);
    CHECK(out > 500);
}

TEST_CASE("perspective barycentrics with w = 1 are the screen-space barycentrics") {
    const glm::vec4 c1(kP1, 0, 1), c2(kP2, 0, 1), c3(kP3, 0, 1);
    const glm::vec2 q(3.0f, 2.0f);
    const glm::vec3 a = baryon::raster::perspective_barycentric(c1, c2, c3, q.x, q.y);
    const glm::vec3 b = barycentric(q, kP1, kP2, kP3);
    CHECK(a.x == doctest::Approx(b.x));
    CHECK(a.y == doctest::Approx(b.y));
    CHECK(a.z == doctest::Approx(b.z));
}

TEST_CASE("perspective barycentrics find the 3-D point that projects to the pixel") {
    // A triangle with very different w per vertex; pick 3-D weights, project, recover them.
    const glm::vec4 c1(-1.0f, -1.0f, 0.5f, 1.0f), c2(4.0f, -2.0f, 6.0f, 8.0f),
        c3(0.0f, 9.0f, 2.0f, 3.0f);
    const glm::vec3 weights(0.2f, 0.5f, 0.3f);
    const glm::vec4 p = weights.x * c1 + weights.y * c2 + weights.z * c3;
    const glm::vec3 got = baryon::raster::perspective_barycentric(c1, c2, c3, p.x / p.w, p.y / p.w);
    CHECK(got.x == doctest::Approx(weights.x));
    CHECK(got.y == doctest::Approx(weights.y));
    CHECK(got.z == doctest::Approx(weights.z));
}
