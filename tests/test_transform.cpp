#include <doctest/doctest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "core/error.h"
#include "scenegraph/transform.h"

using baryon::scene::Transform;

namespace {
// The lecture's 2-D example, embedded in the z = 0 plane: M = translate(1,1) * scale(1,2).
Transform lecture_transform() {
    return Transform::translate({1, 1, 0}) * Transform::scale({1, 2, 1});
}
const glm::vec3 kV(2, 2, 0);
const glm::vec3 kN(-std::sqrt(0.5f), std::sqrt(0.5f), 0);
}  // namespace

TEST_CASE("a normal transformed as a direction is no longer perpendicular (lecture example)") {
    const Transform m = lecture_transform();
    REQUIRE(glm::dot(kV, kN) == doctest::Approx(0.0f));
    const glm::vec3 v = m.direction(kV);
    CHECK(v.x == doctest::Approx(2.0f));
    CHECK(v.y == doctest::Approx(4.0f));
    const glm::vec3 wrong = m.direction(kN);
    CHECK(wrong.x == doctest::Approx(-std::sqrt(0.5f)));
    CHECK(wrong.y == doctest::Approx(std::sqrt(2.0f)));
    CHECK(std::abs(glm::dot(v, wrong)) > 1.0f);
}

TEST_CASE("a normal transformed by the inverse transpose stays perpendicular") {
    const Transform m = lecture_transform();
    const glm::vec3 n = m.normal(kN);
    CHECK(glm::dot(m.direction(kV), n) == doctest::Approx(0.0f).epsilon(1e-6));
    // Same direction as the textbook inverse transpose.
    const glm::vec3 reference = glm::transpose(glm::inverse(m.linear())) * kN;
    CHECK(glm::dot(glm::normalize(n), glm::normalize(reference)) == doctest::Approx(1.0f));
}

TEST_CASE("directions ignore translation, positions do not") {
    const Transform t = Transform::translate({5, -3, 2});
    const glm::vec3 d = t.direction({1, 2, 3});
    CHECK(d == glm::vec3(1, 2, 3));
    const glm::vec3 p = t.point({1, 2, 3});
    CHECK(p == glm::vec3(6, -1, 5));
    CHECK(t.normal({0, 1, 0}) == glm::vec3(0, 1, 0));
}

TEST_CASE("the inverse maps points back and composes to the identity") {
    const Transform m = Transform::translate({1, 2, 3}) *
                        Transform::rotate(0.7f, glm::normalize(glm::vec3(1, 1, 0))) *
                        Transform::scale({2, 0.5f, 3});
    const Transform inv = m.inverse();
    const glm::vec3 p(0.3f, -1.2f, 4.0f);
    const glm::vec3 back = inv.point(m.point(p));
    CHECK(back.x == doctest::Approx(p.x));
    CHECK(back.y == doctest::Approx(p.y));
    CHECK(back.z == doctest::Approx(p.z));
    const glm::mat4 identity = (m * inv).matrix();
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            CHECK(identity[c][r] == doctest::Approx(c == r ? 1.0f : 0.0f).epsilon(1e-5));
}

TEST_CASE("a mirror flips handedness and its normals still face outward") {
    const Transform mirror = Transform::scale({-1, 1, 1});
    CHECK(mirror.flips_handedness());
    CHECK_FALSE(Transform::scale({2, 3, 4}).flips_handedness());
    // The +X normal of a surface becomes the -X normal of the mirrored surface.
    CHECK(glm::normalize(mirror.normal({1, 0, 0})).x == doctest::Approx(-1.0f));
}

TEST_CASE("a singular transform is recorded, its normals stay finite, and it cannot be inverted") {
    const Transform flat = Transform::scale({1, 0, 1});
    CHECK(flat.is_singular());
    const glm::vec3 n = flat.normal({0, 1, 0});
    CHECK(std::isfinite(n.x));
    CHECK(std::isfinite(n.y));
    CHECK(n.y > 0.0f);  // a surface squashed into y = 0 faces +Y
    CHECK_THROWS_AS(flat.inverse(), baryon::Error);
    CHECK_FALSE(Transform::scale(glm::vec3(1e-3f)).is_singular());
}

TEST_CASE("the cofactor matrix equals det times the inverse transpose") {
    const glm::mat3 a(glm::vec3(2, 1, 0), glm::vec3(-1, 3, 1), glm::vec3(0.5f, 0, 4));
    const glm::mat3 expected = glm::determinant(a) * glm::transpose(glm::inverse(a));
    const glm::mat3 got = baryon::scene::cofactor(a);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) CHECK(got[c][r] == doctest::Approx(expected[c][r]));
}

namespace {
// A seeded random affine transform: a rotation about a random axis, a scale of 0.2..5 per axis
// (one in four mirrored), a translation within 10.
Transform random_transform(std::mt19937& rng) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), size(0.2f, 5.0f);
    glm::vec3 axis(unit(rng), unit(rng), unit(rng));
    if (glm::length(axis) < 0.1f) axis = glm::vec3(0, 1, 0);
    glm::vec3 s(size(rng), size(rng), size(rng));
    if (rng() % 4 == 0) s.x = -s.x;
    return Transform::translate(10.0f * glm::vec3(unit(rng), unit(rng), unit(rng))) *
           Transform::rotate(3.0f * unit(rng), glm::normalize(axis)) * Transform::scale(s);
}

void check_near(const glm::vec3& a, const glm::vec3& b, float tolerance) {
    CHECK(glm::length(a - b) <= tolerance * (1.0f + glm::length(b)));
}
}  // namespace

TEST_CASE("apply_inverse takes points and directions back, on seeded random transforms") {
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) {
        const Transform m = random_transform(rng);
        REQUIRE_FALSE(m.is_singular());
        const glm::vec3 p(0.3f * float(i % 7), -1.2f, 4.0f - 0.1f * float(i));
        check_near(m.apply_inverse_point(m.point(p)), p, 1e-5f);
        check_near(m.apply_inverse_direction(m.direction(p)), p, 1e-5f);
        // Translation moves points, never directions.
        check_near(m.apply_inverse_point(m.point(p)) - m.apply_inverse_point(m.point(glm::vec3(0))),
                   m.apply_inverse_direction(m.direction(p)), 1e-5f);
    }
}

TEST_CASE("a ray taken into model space keeps t: the same t names the same point in both") {
    std::mt19937 rng(8);
    for (int i = 0; i < 200; ++i) {
        const Transform m = random_transform(rng);
        baryon::scene::Ray world;
        world.origin = glm::vec3(1.0f, 2.0f, 3.0f) * float(i % 5);
        world.direction = glm::vec3(0.5f, -2.0f, 0.25f + float(i % 3));  // not unit length
        world.t_min = 0.5f;
        world.t_max = 40.0f;
        const baryon::scene::Ray model = m.apply_inverse(world);
        CHECK(model.t_min == world.t_min);
        CHECK(model.t_max == world.t_max);
        for (const float t : {0.0f, 0.5f, 3.0f, 17.0f}) {
            const glm::vec3 there = m.point(model.origin + t * model.direction);
            check_near(there, world.origin + t * world.direction, 2e-5f);
        }
        // Not renormalised: the model direction's length is |M_L^-1 d|, whatever it is.
        check_near(m.direction(model.direction), world.direction, 1e-5f);
    }
}

TEST_CASE("apply_inverse applies the stored M^-1 itself, bit for bit") {
    const Transform m = Transform::translate({1, 2, 3}) *
                        Transform::rotate(0.7f, glm::normalize(glm::vec3(1, 1, 0))) *
                        Transform::scale({2, 0.5f, 3});
    const glm::vec3 p(0.3f, -1.2f, 4.0f), d(0.1f, 0.9f, -0.4f);
    const glm::mat4& inv = m.inverse_matrix();
    CHECK(m.apply_inverse_point(p) == glm::vec3(inv * glm::vec4(p, 1.0f)));
    CHECK(m.apply_inverse_direction(d) == glm::mat3(inv) * d);
    const baryon::scene::Ray model = m.apply_inverse(baryon::scene::Ray{p, d, 0.0f, 1.0f});
    CHECK(model.origin == m.apply_inverse_point(p));
    CHECK(model.direction == m.apply_inverse_direction(d));
}

TEST_CASE("inverse() swaps the two matrices: nothing is inverted twice") {
    std::mt19937 rng(9);
    for (int i = 0; i < 50; ++i) {
        const Transform m = random_transform(rng);
        const Transform inv = m.inverse();
        CHECK(inv.matrix() == m.inverse_matrix());
        CHECK(inv.inverse_matrix() == m.matrix());
        CHECK(inv.inverse().matrix() == m.matrix());  // exactly M, not M^-1^-1 rounded
        CHECK(inv.determinant() == doctest::Approx(1.0f / m.determinant()).epsilon(1e-4));
        CHECK(inv.flips_handedness() == m.flips_handedness());
        // The inverse's normals are those of M^-1: perpendicular to its directions.
        const glm::vec3 v(1, 2, -1), n(2, -1, 0);  // v . n = 0
        CHECK(glm::dot(inv.direction(v), inv.normal(n)) ==
              doctest::Approx(0.0f).scale(glm::length(inv.direction(v)) *
                                          glm::length(inv.normal(n))));
    }
}

TEST_CASE("a singular transform's apply_inverse gives zeros, never NaNs") {
    const Transform flat = Transform::translate({1, 2, 3}) * Transform::scale({1, 0, 1});
    REQUIRE(flat.is_singular());
    CHECK(flat.apply_inverse_point({1, 1, 1}) == glm::vec3(0.0f));
    CHECK(flat.apply_inverse_direction({1, 1, 1}) == glm::vec3(0.0f));
    const baryon::scene::Ray model = flat.apply_inverse(baryon::scene::Ray{{1, 1, 1}, {0, 0, -1}});
    CHECK(model.origin == glm::vec3(0.0f));
    CHECK(model.direction == glm::vec3(0.0f));
    const Transform not_finite(glm::mat4(std::nanf("")));
    CHECK(not_finite.is_singular());
    CHECK(not_finite.apply_inverse_point({1, 1, 1}) == glm::vec3(0.0f));
}
