// Anti-aliased marks in screen space, over any canvas that blends a pixel: a round-capped stroke
// (the overlays' lines, the zoom view's triangle edges), a filled dot, and the clipping of a
// segment to a rectangle. A canvas has width(),
// height(), blend(x, y, colour, alpha) and mark(x, y, z, coverage, colour, opacity), which may
// depth-test before it blends.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace baryon::raster {

// A point on screen: pixels (row 0 at the top, centres at +0.5) and window depth.
struct ScreenPoint {
    glm::vec2 p;
    float z;
};

// A round-capped stroke of the given radius from a to b, walked along its major axis: per
// column (or row) only the few pixels within reach of the segment are visited.
template <class Canvas>
void stroke(Canvas& canvas, const ScreenPoint& a, const ScreenPoint& b, float radius,
            const glm::vec3& color, float opacity) {
    const bool steep = std::abs(b.p.y - a.p.y) > std::abs(b.p.x - a.p.x);
    const int major_size = steep ? canvas.height() : canvas.width();
    const int minor_size = steep ? canvas.width() : canvas.height();
    const float ua = steep ? a.p.y : a.p.x, ub = steep ? b.p.y : b.p.x;
    const float va = steep ? a.p.x : a.p.y, vb = steep ? b.p.x : b.p.y;
    const float du = ub - ua, dv = vb - va;
    const float slope = du != 0.0f ? dv / du : 0.0f;
    const float reach = radius + 0.5f;  // coverage is clamp(reach - distance, 0, 1)
    // A pixel centre within `reach` of the segment lies within this of its line along the minor
    // axis (exactly so beside the segment, and beyond its ends within reach of the end).
    const float extent = reach * std::sqrt(1.0f + slope * slope);
    const glm::vec2 d = b.p - a.p;
    const float len2 = glm::dot(d, d);
    const float inv_len2 = len2 > 0.0f ? 1.0f / len2 : 0.0f;
    const int u0 = std::max(0, int(std::floor(std::min(ua, ub) - reach)));
    const int u1 = std::min(major_size, int(std::ceil(std::max(ua, ub) + reach)) + 1);
    for (int iu = u0; iu < u1; ++iu) {
        const float uc = float(iu) + 0.5f;
        const float t = du != 0.0f ? std::clamp((uc - ua) / du, 0.0f, 1.0f) : 0.0f;
        const float vc = va + t * dv;
        const int v0 = std::max(0, int(std::ceil(vc - extent - 0.5f)));
        const int v1 = std::min(minor_size, int(std::floor(vc + extent - 0.5f)) + 1);
        for (int iv = v0; iv < v1; ++iv) {
            const int x = steep ? iv : iu, y = steep ? iu : iv;
            // nearest_on(), with the segment's constants hoisted out of the loop.
            const glm::vec2 q(float(x) + 0.5f, float(y) + 0.5f);
            const float s = std::clamp(glm::dot(q - a.p, d) * inv_len2, 0.0f, 1.0f);
            const glm::vec2 off = q - (a.p + s * d);
            const float dist2 = glm::dot(off, off);
            if (dist2 >= reach * reach) continue;
            canvas.mark(x, y, a.z + s * (b.z - a.z), reach - std::sqrt(dist2), color, opacity);
        }
    }
}

// A dot of the given radius, drawn whole: whether it shows was decided at its centre, so a point
// on a silhouette is not half eaten by the surface curving towards the eye beside it.
template <class Canvas>
void fill_dot(Canvas& canvas, const ScreenPoint& c, float radius, const glm::vec3& color,
              float opacity) {
    const float reach = radius + 0.5f;
    const int x0 = std::max(0, int(std::floor(c.p.x - reach)));
    const int x1 = std::min(canvas.width(), int(std::ceil(c.p.x + reach)) + 1);
    const int y0 = std::max(0, int(std::floor(c.p.y - reach)));
    const int y1 = std::min(canvas.height(), int(std::ceil(c.p.y + reach)) + 1);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const float d = glm::length(glm::vec2(float(x) + 0.5f, float(y) + 0.5f) - c.p);
            const float coverage = std::min(reach - d, 1.0f);
            if (coverage > 0.0f) canvas.blend(x, y, color, coverage * opacity);
        }
}

// Liang-Barsky: cuts the screen segment to [lo, hi] (depth interpolated with it, which is exact
// in screen space). False when nothing is left; `end_cut` when b was moved.
inline bool clip_rect(ScreenPoint& a, ScreenPoint& b, const glm::vec2& lo, const glm::vec2& hi,
                      bool& end_cut) {
    const glm::vec2 d = b.p - a.p;
    float t0 = 0.0f, t1 = 1.0f;
    const float p[4] = {-d.x, d.x, -d.y, d.y};
    const float q[4] = {a.p.x - lo.x, hi.x - a.p.x, a.p.y - lo.y, hi.y - a.p.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0f) {
            if (q[i] < 0.0f) return false;
            continue;
        }
        const float t = q[i] / p[i];
        if (p[i] < 0.0f)
            t0 = std::max(t0, t);
        else
            t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
    const ScreenPoint from = a;
    end_cut = t1 < 1.0f;
    a = {from.p + t0 * d, from.z + t0 * (b.z - from.z)};
    b = {from.p + t1 * d, from.z + t1 * (b.z - from.z)};
    return true;
}

}  // namespace baryon::raster
