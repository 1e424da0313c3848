// Barycentric coordinates, the one idea the whole renderer rests on: q = a*p1 + b*p2 + c*p3 with
// a + b + c = 1, and q is inside the triangle exactly when a, b, c >= 0. The same coordinates
// decide coverage and interpolate colours and normals.
#pragma once

#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace baryon::raster {

// Coordinates of `q` with respect to the 2-D triangle (p1, p2, p3) as ratios of signed areas.
// A degenerate triangle gives (NaN-free) zeros.
inline glm::vec3 barycentric(const glm::vec2& q, const glm::vec2& p1, const glm::vec2& p2,
                             const glm::vec2& p3) {
    const auto cross = [](const glm::vec2& u, const glm::vec2& v) { return u.x * v.y - u.y * v.x; };
    const float area = cross(p2 - p1, p3 - p1);
    if (area == 0.0f) return glm::vec3(0.0f);
    const float b = cross(q - p1, p3 - p1) / area;
    const float c = cross(p2 - p1, q - p1) / area;
    return glm::vec3(1.0f - b - c, b, c);
}

inline bool inside(const glm::vec3& bary) {
    return bary.x >= 0.0f && bary.y >= 0.0f && bary.z >= 0.0f;
}

// The three edges of a triangle in 2-D homogeneous form, from its clip-space corners
// c_i = (x_i, y_i, w_i): e_i = c_j x c_k for (i, j, k) cyclic. In normalised device coordinates
// q = (ndc_x, ndc_y, 1), e_i . q = 0 is the line through the projected edge opposite corner i,
// and e_i . q is proportional to corner i's perspective-correct barycentric weight (Olano &
// Greer, "Triangle scan conversion using 2D homogeneous coordinates"). No divide by w is
// needed, so this holds for triangles that cross the plane of the eye, and for orthographic
// cameras (w = 1).
struct HomogeneousEdges {
    glm::vec3 e[3];
};

inline HomogeneousEdges homogeneous_edges(const glm::vec4& c1, const glm::vec4& c2,
                                          const glm::vec4& c3) {
    const glm::vec3 h1(c1.x, c1.y, c1.w), h2(c2.x, c2.y, c2.w), h3(c3.x, c3.y, c3.w);
    return {{glm::cross(h2, h3), glm::cross(h3, h1), glm::cross(h1, h2)}};
}

// Perspective-correct barycentric coordinates, in the triangle's own 3-D space, of the point
// that projects to `q` = (ndc_x, ndc_y, 1). Every fragment of a triangle cut by the near plane
// is interpolated from the original corners, so clipping never has to carry attributes.
inline glm::vec3 perspective_barycentric(const HomogeneousEdges& edges, const glm::vec3& q) {
    glm::vec3 b(glm::dot(edges.e[0], q), glm::dot(edges.e[1], q), glm::dot(edges.e[2], q));
    // Pixel centres on the very edge can land a hair outside through rounding; clamp so that
    // interpolated attributes never extrapolate.
    const float sum = b.x + b.y + b.z;
    if (sum == 0.0f) return glm::vec3(1.0f / 3.0f);
    b /= sum;
    b = glm::max(b, glm::vec3(0.0f));
    return b / (b.x + b.y + b.z);
}

inline glm::vec3 perspective_barycentric(const glm::vec4& c1, const glm::vec4& c2,
                                         const glm::vec4& c3, float ndc_x, float ndc_y) {
    return perspective_barycentric(homogeneous_edges(c1, c2, c3), glm::vec3(ndc_x, ndc_y, 1.0f));
}

// Distance in pixels from `q` (normalised device coordinates) to the projected line of edge
// `e`, in a viewport of 2 * half_width by 2 * half_height pixels.
inline float edge_distance_pixels(const glm::vec3& e, const glm::vec3& q, float half_width,
                                  float half_height) {
    const float gx = e.x / half_width, gy = e.y / half_height;
    const float length = std::sqrt(gx * gx + gy * gy);
    return length > 0.0f ? std::abs(glm::dot(e, q)) / length : 1e30f;
}

}  // namespace baryon::raster
