// The lecture's TriangleIntersect, written as the lecture writes it: the plane containing the
// triangle, the ray's parameter t where it meets that plane, then the barycentric coordinates of
// that point; inside when all three are >= 0. It is the reference, not the ray caster's test:
// `pick --triangle` prints its steps, and the tests check that the watertight test the ray
// caster uses (scenegraph/bvh.h) agrees with it away from edges. On an edge the two may differ:
// here a weight of exactly 0 counts as inside for both triangles that share the edge, while the
// watertight test gives the edge to exactly one of them.
#pragma once

#include <glm/vec3.hpp>

#include "scenegraph/raycast.h"

namespace baryon::scene {

// Every step of the test, for printing.
struct TriangleTest {
    bool degenerate = false;  // the corners are collinear: the triangle spans no plane
    bool parallel = false;    // the ray runs parallel to the plane: it never meets it at one t
    glm::dvec3 normal{0.0};   // n = (p2 - p1) x (p3 - p1), the plane's normal (not unit)
    double t = 0.0;           // where the ray meets the plane: r(t) = o + t d is on it
    glm::dvec3 point{0.0};    // r(t)
    // Signed (alpha, beta, gamma) of r(t): r(t) = alpha p1 + beta p2 + gamma p3, summing to 1.
    glm::dvec3 barycentric{0.0};
    bool inside = false;    // alpha, beta, gamma >= 0 (the point is in the triangle)
    bool in_range = false;  // t in [ray.t_min, ray.t_max] (in front of the origin by default)
    bool hit() const { return inside && in_range; }
};

// In double, so that the printed weights are right to the last digit of a float.
TriangleTest triangle_test(const Ray& ray, const glm::vec3& p1, const glm::vec3& p2,
                           const glm::vec3& p3);

// The lecture's Float TriangleIntersect(Ray r, Triangle tgl): t where the ray meets the triangle,
// or infinity when it misses (parallel, behind the origin or beyond t_max, or outside).
float triangle_intersect(const Ray& ray, const glm::vec3& p1, const glm::vec3& p2,
                         const glm::vec3& p3);

}  // namespace baryon::scene
