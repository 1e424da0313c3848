#include "raster/detail/clip.h"

#include <utility>

namespace baryon::raster {

namespace {

constexpr int kPlaneCount = 6;

// Signed distance to plane `i`; >= 0 is inside.
float distance(const glm::vec4& v, int i, const ClipVolume& vol) {
    switch (i) {
        case 0:
            return v.z + v.w;  // near
        case 1:
            return v.w - v.z;  // far
        case 2:
            return vol.guard_x * v.w + v.x;
        case 3:
            return vol.guard_x * v.w - v.x;
        case 4:
            return vol.guard_y * v.w + v.y;
        default:
            return vol.guard_y * v.w - v.y;
    }
}

glm::vec4 intersect(const glm::vec4& inside, float d_in, const glm::vec4& outside, float d_out) {
    const float t = d_in / (d_in - d_out);
    return inside + (outside - inside) * t;
}

}  // namespace

int clip_triangle(const glm::vec4 in[3], unsigned codes, const ClipVolume& volume,
                  glm::vec4 out[kMaxClippedVertices]) {
    glm::vec4 buffer[2][kMaxClippedVertices];
    glm::vec4* src = buffer[0];
    glm::vec4* dst = buffer[1];
    int count = 3;
    for (int k = 0; k < 3; ++k) src[k] = in[k];

    for (int plane = 0; plane < kPlaneCount && count > 0; ++plane) {
        if (!(codes & (1u << plane))) continue;
        int written = 0;
        for (int k = 0; k < count; ++k) {
            const glm::vec4& a = src[k];
            const glm::vec4& b = src[(k + 1) % count];
            const float da = distance(a, plane, volume);
            const float db = distance(b, plane, volume);
            const bool a_in = da >= 0.0f;
            const bool b_in = db >= 0.0f;
            // A convex polygon gains at most one vertex per plane; rounding can make a sliver
            // slightly non-convex, so the bound is checked rather than assumed.
            if (written + int(a_in) + int(a_in != b_in) > kMaxClippedVertices) return 0;
            if (a_in) dst[written++] = a;
            if (a_in && !b_in) dst[written++] = intersect(a, da, b, db);
            if (!a_in && b_in) dst[written++] = intersect(b, db, a, da);
        }
        count = written;
        std::swap(src, dst);
    }
    for (int k = 0; k < count; ++k) out[k] = src[k];
    return count;
}

}  // namespace baryon::raster
