// Homogeneous clipping of one triangle, before the perspective divide (so a triangle that passes
// behind the eye is cut, never wrapped around). Planes: near (z >= -w), far (z <= w), and a guard
// band in x and y far outside the viewport, there only so that snapped screen coordinates stay in
// the fixed-point range; triangles are never clipped to the viewport itself.
#pragma once

#include <glm/vec4.hpp>

#include "raster/limits.h"

namespace baryon::raster {

// A triangle clipped by 6 planes has at most 3 + 6 vertices.
constexpr int kMaxClippedVertices = 9;

struct ClipVolume {
    float guard_x = 1.0f;  // inside when |x| <= guard_x * w
    float guard_y = 1.0f;  // inside when |y| <= guard_y * w
};

// The guard band of a width x height viewport: kGuardBandPixels beyond each side, in units of w.
inline ClipVolume guard_band_volume(float width, float height) {
    return {1.0f + 2.0f * kGuardBandPixels / width, 1.0f + 2.0f * kGuardBandPixels / height};
}

constexpr unsigned kAllPlanes = 0x3f;

// Bit i set when `v` is outside plane i (near, far, -x, +x, -y, +y); a triangle is wholly
// outside when the three outcodes share a bit, wholly inside when all are zero. Straight-line
// code, one comparison per plane: this runs for every vertex. `!(d >= 0)` so that NaN counts
// as outside.
inline unsigned outcode(const glm::vec4& v, const ClipVolume& vol) {
    const float gx = vol.guard_x * v.w, gy = vol.guard_y * v.w;
    return unsigned(!(v.z + v.w >= 0.0f)) | unsigned(!(v.w - v.z >= 0.0f)) << 1 |
           unsigned(!(gx + v.x >= 0.0f)) << 2 | unsigned(!(gx - v.x >= 0.0f)) << 3 |
           unsigned(!(gy + v.y >= 0.0f)) << 4 | unsigned(!(gy - v.y >= 0.0f)) << 5;
}

// Sutherland-Hodgman against every plane that `codes` (the OR of the vertex outcodes) says is
// crossed. Writes the convex polygon to `out` and returns its vertex count (0: nothing left).
// An edge crossing a plane is always interpolated from its inside end, so two triangles that
// share the edge get bit-identical new vertices and no crack opens between them.
int clip_triangle(const glm::vec4 in[3], unsigned codes, const ClipVolume& volume,
                  glm::vec4 out[kMaxClippedVertices]);

}  // namespace baryon::raster
