// The viewport: how a width x height image sits in normalised device coordinates. Pixel centres
// are at (x + 0.5, y + 0.5) with row 0 at the top of the image, NDC x runs left to right and
// NDC y bottom to top over [-1, 1], and window depth is NDC z mapped to [0, 1]. The rasterizer,
// the overlays and the ray caster all take the convention from here, so a pixel means the same
// point in each of them.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace baryon::raster {

struct Viewport {
    float width = 1.0f, height = 1.0f;

    Viewport() = default;
    Viewport(int w, int h) : width(float(w)), height(float(h)) {}

    // The aspect ratio the camera projects with.
    float aspect() const { return width / height; }
    float half_width() const { return 0.5f * width; }
    float half_height() const { return 0.5f * height; }

    // The centre of pixel column or row i, in pixels.
    static float centre(int i) { return float(i) + 0.5f; }
    // NDC x of the centres of column x and NDC y of those of row y.
    float ndc_x(int x) const { return centre(x) / half_width() - 1.0f; }
    float ndc_y(int y) const { return 1.0f - centre(y) / half_height(); }
    // The point (px, py) in pixels as (NDC x, NDC y, 1), the form the homogeneous edges of
    // barycentric.h take: any point of a pixel, such as a sample or a shading point.
    glm::vec3 ndc_point(float px, float py) const {
        return {px / half_width() - 1.0f, 1.0f - py / half_height(), 1.0f};
    }
    // NDC of the point (px, py) in pixels, in double, for unprojecting rays exactly.
    glm::dvec2 ndc(double px, double py) const {
        return {2.0 * px / double(width) - 1.0, 1.0 - 2.0 * py / double(height)};
    }

    // Window coordinates of a clip-space point: x right and y down in pixels, z in [0, 1]; one
    // reciprocal of w for all three.
    glm::vec3 to_window(const glm::vec4& c) const {
        const float inv_w = 1.0f / c.w;
        return glm::vec3((c.x * inv_w * 0.5f + 0.5f) * width, (0.5f - c.y * inv_w * 0.5f) * height,
                         c.z * inv_w * 0.5f + 0.5f);
    }
    // The window depth of a single clip-space point, z divided by w directly (it can differ from
    // to_window(c).z in the last bit).
    static float window_depth(const glm::vec4& c) { return c.z / c.w * 0.5f + 0.5f; }
};

}  // namespace baryon::raster
