#include "scenegraph/triangle_intersect.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace baryon::scene {

TriangleTest triangle_test(const Ray& ray, const glm::vec3& p1_, const glm::vec3& p2_,
                           const glm::vec3& p3_) {
    const glm::dvec3 p1(p1_), p2(p2_), p3(p3_), o(ray.origin), d(ray.direction);
    TriangleTest test;

    // Plane p = PlaneContaining(tgl): the points q with n . q = n . p1, for the normal n.
    const glm::dvec3 n = glm::cross(p2 - p1, p3 - p1);
    test.normal = n;
    const double n_dot_n = glm::dot(n, n);  // (twice the triangle's area) squared
    if (!(n_dot_n > 0.0)) {
        test.degenerate = true;
        return test;
    }

    // float t = IntersectionDistance(r, p): n . (o + t d) = n . p1, so t = n . (p1 - o) / n . d.
    // A ray parallel to the plane (n . d = 0, or so near 0 that t overflows) never meets it.
    const double n_dot_d = glm::dot(n, d);
    const double t = n_dot_d == 0.0 ? INFINITY : glm::dot(n, p1 - o) / n_dot_d;
    if (!std::isfinite(t)) {
        test.parallel = true;
        return test;
    }
    test.t = t;
    test.point = o + test.t * d;
    test.in_range = test.t >= double(ray.t_min) && test.t <= double(ray.t_max);

    // (alpha, beta, gamma) = BarycentricCoordinates(r(t), tgl): each weight is the signed area of
    // the triangle the point makes with the edge opposite that corner, over the whole area (the
    // sign from the side of the edge the point is on, measured along n).
    const glm::dvec3& q = test.point;
    test.barycentric.x = glm::dot(n, glm::cross(p3 - p2, q - p2)) / n_dot_n;
    test.barycentric.y = glm::dot(n, glm::cross(p1 - p3, q - p3)) / n_dot_n;
    test.barycentric.z = glm::dot(n, glm::cross(p2 - p1, q - p1)) / n_dot_n;

    // if (alpha < 0 or beta < 0 or gamma < 0) return infinity; else return t.
    test.inside =
        test.barycentric.x >= 0.0 && test.barycentric.y >= 0.0 && test.barycentric.z >= 0.0;
    return test;
}

float triangle_intersect(const Ray& ray, const glm::vec3& p1, const glm::vec3& p2,
                         const glm::vec3& p3) {
    const TriangleTest test = triangle_test(ray, p1, p2, p3);
    return test.hit() ? float(test.t) : INFINITY;
}

}  // namespace baryon::scene
