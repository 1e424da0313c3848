// The lecture's TriangleIntersect (scenegraph/triangle_intersect.h): exact signed weights on
// known cases, and agreement with the ray caster's watertight test away from edges.
#include <doctest/doctest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <random>

#include "scenegraph/bvh.h"
#include "scenegraph/triangle_intersect.h"

using namespace baryon::scene;

namespace {

Ray make_ray(const glm::vec3& origin, const glm::vec3& direction) {
    Ray r;
    r.origin = origin;
    r.direction = direction;
    return r;
}

const glm::vec3 kP1(0, 0, 0), kP2(4, 0, 0), kP3(0, 4, 0);

}  // namespace

TEST_CASE("the lecture's TriangleIntersect: the plane point's signed weights decide inside") {
    // Straight down onto (1, 1, 0): q = 0.5 p1 + 0.25 p2 + 0.25 p3.
    const TriangleTest in = triangle_test(make_ray({1, 1, 5}, {0, 0, -2}), kP1, kP2, kP3);
    CHECK_FALSE(in.parallel);
    CHECK(in.t == 2.5);
    CHECK(in.point == glm::dvec3(1, 1, 0));
    CHECK(in.barycentric == glm::dvec3(0.5, 0.25, 0.25));
    CHECK(in.normal == glm::dvec3(0, 0, 16));
    CHECK(in.inside);
    CHECK(in.hit());
    CHECK(triangle_intersect(make_ray({1, 1, 5}, {0, 0, -2}), kP1, kP2, kP3) == 2.5f);

    // Beyond the edge p1p2 (y < 0): gamma is negative, the others sum to more than 1.
    const TriangleTest out = triangle_test(make_ray({1, -1, 5}, {0, 0, -1}), kP1, kP2, kP3);
    CHECK(out.barycentric == glm::dvec3(1.0, 0.25, -0.25));
    CHECK_FALSE(out.inside);
    CHECK_FALSE(out.hit());
    CHECK(std::isinf(triangle_intersect(make_ray({1, -1, 5}, {0, 0, -1}), kP1, kP2, kP3)));

    // On the edge p2p3 itself: alpha is exactly 0, which counts as inside.
    const TriangleTest edge = triangle_test(make_ray({2, 2, 1}, {0, 0, -1}), kP1, kP2, kP3);
    CHECK(edge.barycentric == glm::dvec3(0.0, 0.5, 0.5));
    CHECK(edge.inside);

    // Behind the origin: inside the triangle, but t < 0, so no hit (the lecture's t < 0 test).
    const TriangleTest behind = triangle_test(make_ray({1, 1, -3}, {0, 0, -1}), kP1, kP2, kP3);
    CHECK(behind.t == -3.0);
    CHECK(behind.inside);
    CHECK_FALSE(behind.in_range);
    CHECK_FALSE(behind.hit());

    // Parallel to the plane: no t at all.
    const TriangleTest parallel = triangle_test(make_ray({1, 1, 1}, {1, 0, 0}), kP1, kP2, kP3);
    CHECK(parallel.parallel);
    CHECK_FALSE(parallel.inside);
    CHECK(std::isinf(triangle_intersect(make_ray({1, 1, 1}, {1, 0, 0}), kP1, kP2, kP3)));

    // Collinear corners span no plane.
    CHECK(triangle_test(make_ray({1, 1, 1}, {0, 0, -1}), kP1, kP2, {8, 0, 0}).degenerate);
}

TEST_CASE("TriangleIntersect agrees with the watertight test away from edges (seeded rays)") {
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<float> coordinate(-2.0f, 2.0f);
    const auto random_point = [&] {
        return glm::vec3(coordinate(rng), coordinate(rng), coordinate(rng));
    };
    int hits = 0, misses = 0, compared = 0;
    for (int i = 0; i < 10000; ++i) {
        const glm::vec3 p1 = random_point(), p2 = random_point(), p3 = random_point();
        // Aimed at a point of the triangle's plane near it, so that about half of them hit.
        std::uniform_real_distribution<float> weight(-0.5f, 1.0f);
        const glm::vec3 target = p1 + weight(rng) * (p2 - p1) + weight(rng) * (p3 - p1);
        const glm::vec3 origin = random_point() * 2.0f;
        const Ray ray = make_ray(origin, target - origin);
        const TriangleTest reference = triangle_test(ray, p1, p2, p3);
        if (reference.degenerate || reference.parallel) continue;
        // Away from edges and from grazing: every weight clear of 0, the ray clear of the plane.
        const glm::dvec3 n = glm::normalize(reference.normal);
        const double grazing = std::abs(glm::dot(n, glm::normalize(glm::dvec3(ray.direction))));
        const glm::dvec3& b = reference.barycentric;
        if (std::min({std::abs(b.x), std::abs(b.y), std::abs(b.z)}) < 1e-3 || grazing < 1e-2 ||
            std::abs(reference.t) < 1e-3)
            continue;
        ++compared;
        glm::vec3 barycentric;
        float t = 0.0f;
        const bool watertight = intersect_triangle(PreparedRay(ray.origin, ray.direction), p1, p2,
                                                   p3, 0.0f, INFINITY, barycentric, t);
        CAPTURE(i);
        REQUIRE(watertight == reference.hit());
        if (!watertight) {
            ++misses;
            continue;
        }
        ++hits;
        CHECK(t == doctest::Approx(reference.t).epsilon(1e-3));
        for (int k = 0; k < 3; ++k)
            CHECK(barycentric[k] == doctest::Approx(reference.barycentric[k]).epsilon(1e-3));
    }
    // Both outcomes were exercised, many times.
    CHECK(compared > 5000);
    CHECK(hits > 2000);
    CHECK(misses > 2000);
}
