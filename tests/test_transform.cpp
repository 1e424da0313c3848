#include <doctest/doctest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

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
