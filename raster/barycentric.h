// Barycentric coordinates, the one idea the whole renderer rests on: q = a*p1 + b*p2 + c*p3 with
// a + b + c = 1, and q is inside the triangle exactly when a, b, c >= 0. The same coordinates
// decide coverage and interpolate colours and normals.
#pragma once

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

// Perspective-correct barycentric coordinates, in the triangle's own 3-D space, of the point
// that projects to normalised device coordinates (ndc_x, ndc_y), from the triangle's clip-space
// vertices. This is 2-D homogeneous rasterization (Olano & Greer): with c_i = (x_i, y_i, w_i),
// the weights are proportional to (c_j x c_k) . (ndc_x, ndc_y, 1). It needs no clipped vertices,
// so every fragment of a triangle cut by the near plane is interpolated from the original
// corners, and it holds for orthographic cameras too (w = 1).
inline glm::vec3 perspective_barycentric(const glm::vec4& c1, const glm::vec4& c2,
                                         const glm::vec4& c3, float ndc_x, float ndc_y) {
    const glm::vec3 h1(c1.x, c1.y, c1.w), h2(c2.x, c2.y, c2.w), h3(c3.x, c3.y, c3.w);
    const glm::vec3 q(ndc_x, ndc_y, 1.0f);
    glm::vec3 b(glm::dot(glm::cross(h2, h3), q), glm::dot(glm::cross(h3, h1), q),
                glm::dot(glm::cross(h1, h2), q));
    // Pixel centres on the very edge can land a hair outside through rounding; clamp so that
    // interpolated attributes never extrapolate.
    const float sum = b.x + b.y + b.z;
    if (sum == 0.0f) return glm::vec3(1.0f / 3.0f);
    b /= sum;
    b = glm::max(b, glm::vec3(0.0f));
    return b / (b.x + b.y + b.z);
}

}  // namespace baryon::raster
