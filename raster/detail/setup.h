// Triangle setup and coverage: screen coordinates snapped to fixed point (8 sub-pixel bits), edge
// functions in integers, the top-left fill rule. Integer edge functions are what make coverage
// exact: an edge shared by two triangles is evaluated identically from both sides, so each pixel
// centre on it belongs to exactly one of them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>

#include "raster/limits.h"
#include "raster/samples.h"

namespace baryon::raster {

// E(px, py) = a*px + b*py + c in fixed-point units; >= 0 inside. The fill-rule bias is folded
// into c (c is one less on edges that are not top or left, turning >= into >).
struct EdgeFunction {
    std::int64_t a = 0, b = 0, c = 0;
    std::int64_t at(std::int64_t px, std::int64_t py) const { return a * px + b * py + c; }
};

// A triangle's window depth as a plane in double: z0 at the centre of its box's corner pixel
// (min_x, min_y), changing by dzdx and dzdy per pixel step.
struct DepthPlane {
    double z0 = 0.0, dzdx = 0.0, dzdy = 0.0;
};

struct ScreenTriangle {
    EdgeFunction edge[3];    // edge[i] is the edge opposite vertex i (it weighs vertex i)
    std::int64_t bias[3];    // 1 where the edge is not top-left: E + bias is the true value
    std::int64_t area2 = 0;  // twice the area in fixed-point units, > 0
    int min_x = 0, min_y = 0, max_x = -1, max_y = -1;  // covered pixels, inclusive, in viewport
    float z_origin = 0.0f;           // window depth at the centre of pixel (min_x, min_y)
    float z_dx = 0.0f, z_dy = 0.0f;  // depth change per pixel step
    DepthPlane exact;  // the same plane in double, from which the samples' depth origins are taken
    bool back_facing = false;  // clockwise on screen, i.e. seen from behind its geometric normal
};

// What setup keeps of a triangle until its tiles are rasterized: the snapped corners, their
// depths and the covered pixel box, 56 bytes. The edge functions are derived from it per tile
// (expand_triangle), which costs less than writing and reading them back through memory.
struct SnappedTriangle {
    std::int32_t x[3], y[3];  // fixed point, the caller's vertex order
    float z[3];
    std::int16_t min_x, min_y, max_x, max_y;  // inclusive, inside the viewport
    std::uint32_t source;                     // the soup triangle it came from
    // Set by resolve_sample_mask() (tile_raster.h) for a small triangle at several samples: which
    // samples of its box it covers, so that the tiles need no edges for coverage; 0 otherwise.
    std::uint64_t sample_mask;
};

static_assert(sizeof(SnappedTriangle) == 56, "binning writes and reads every byte of it");

// Twice the signed area of the snapped corners; with y down, a triangle that is
// counter-clockwise in OpenGL's y-up window (front-facing) comes out negative here.
inline std::int64_t signed_area2(const std::int32_t x[3], const std::int32_t y[3]) {
    return std::int64_t(x[1] - x[0]) * (y[2] - y[0]) - std::int64_t(y[1] - y[0]) * (x[2] - x[0]);
}
// Clockwise on screen, i.e. seen from behind its geometric normal. Not kept in the triangle:
// the bytes are worth more to the sample mask, and the corners give it again.
inline bool is_back_facing(const SnappedTriangle& t) {
    return signed_area2(t.x, t.y) > 0;
}

// The fixed-point coordinate of the centre of pixel `i`.
inline std::int64_t pixel_centre(int i) {
    return std::int64_t{i} * kSubpixelScale + kSubpixelScale / 2;
}

// llround(v * 256), without the library call: v * 256 is exact in double, and for |v| within
// kMaxScreenCoordinate adding one half is exact too, so truncation rounds halves away from zero
// as llround does.
inline std::int64_t round_to_subpixel(float v) {
    const double d = double(v) * double(kSubpixelScale);
    return static_cast<std::int64_t>(d >= 0.0 ? d + 0.5 : d - 0.5);
}

// A screen position snapped to fixed point; false when it is outside the range that
// kMaxScreenCoordinate allows or its depth is not finite (the triangle is then dropped).
inline bool snap_vertex(const glm::vec3& screen, std::int32_t& x, std::int32_t& y) {
    if (!(std::abs(screen.x) <= kMaxScreenCoordinate) ||
        !(std::abs(screen.y) <= kMaxScreenCoordinate) || !std::isfinite(screen.z))
        return false;
    x = std::int32_t(round_to_subpixel(screen.x));
    y = std::int32_t(round_to_subpixel(screen.y));
    return true;
}

// How far the samples of a pixel lie from its centre, in sub-pixel units (sample_offset()): the
// smallest and largest offsets over the samples, all zero for one sample.
struct SampleSpread {
    std::int32_t min_dx = 0, max_dx = 0, min_dy = 0, max_dy = 0;
};
SampleSpread sample_spread(int samples);

// The pixels of the width x height viewport that have a sample inside the box [lo_x, hi_x] x
// [lo_y, hi_y] (fixed point), inclusive; false when there are none. Sample positions are
// centre + offset with offsets within `spread`, so with no spread these are the pixel centres.
[[gnu::always_inline]] inline bool sample_box(std::int32_t lo_x, std::int32_t hi_x,
                                              std::int32_t lo_y, std::int32_t hi_y,
                                              const SampleSpread& spread, int width, int height,
                                              std::int16_t box[4]) {
    // The first and last pixel centres inside [lo - max offset, hi - min offset]: centres sit at
    // i * 256 + 128, and an arithmetic shift right divides by 256 rounding towards minus
    // infinity.
    constexpr std::int32_t half = std::int32_t(kSubpixelScale / 2);
    constexpr std::int32_t up = std::int32_t(kSubpixelScale) - 1 - half;
    const std::int32_t min_x = std::max(0, (lo_x - spread.max_dx + up) >> kSubpixelBits);
    const std::int32_t min_y = std::max(0, (lo_y - spread.max_dy + up) >> kSubpixelBits);
    const std::int32_t max_x = std::min(width - 1, (hi_x - spread.min_dx - half) >> kSubpixelBits);
    const std::int32_t max_y = std::min(height - 1, (hi_y - spread.min_dy - half) >> kSubpixelBits);
    if (min_x > max_x || min_y > max_y) return false;
    box[0] = std::int16_t(min_x);
    box[1] = std::int16_t(min_y);
    box[2] = std::int16_t(max_x);
    box[3] = std::int16_t(max_y);
    return true;
}

// The accept/reject decision for three snapped corners: false when the triangle has no area,
// covers no sample of the width x height viewport's bounding box (a pixel centre with no
// `spread`), or is back-facing and `cull_backfaces` is set. Otherwise fills `out` (all but
// `source`), its box the pixels with a sample in the bounding box: the union of the boxes of
// the samples, since a thin triangle can cover samples of pixels whose centres it misses.
// Always inlined: the setup loop is compiled once per shader, and with that many callers it was
// left a call per triangle.
[[gnu::always_inline]] inline bool accept_snapped(const std::int32_t x[3], const std::int32_t y[3],
                                                  const float z[3], int width, int height,
                                                  bool cull_backfaces, SnappedTriangle& out,
                                                  const SampleSpread& spread = {}) {
    const std::int64_t area2 = signed_area2(x, y);
    if (area2 == 0) return false;
    if (cull_backfaces && area2 > 0) return false;

    const std::int32_t lo_x = std::min(x[0], std::min(x[1], x[2]));
    const std::int32_t hi_x = std::max(x[0], std::max(x[1], x[2]));
    const std::int32_t lo_y = std::min(y[0], std::min(y[1], y[2]));
    const std::int32_t hi_y = std::max(y[0], std::max(y[1], y[2]));
    std::int16_t box[4];
    if (!sample_box(lo_x, hi_x, lo_y, hi_y, spread, width, height, box)) return false;
    for (int i = 0; i < 3; ++i) {
        out.x[i] = x[i];
        out.y[i] = y[i];
        out.z[i] = z[i];
    }
    out.min_x = box[0];
    out.min_y = box[1];
    out.max_x = box[2];
    out.max_y = box[3];
    out.sample_mask = 0;
    return true;
}

// `screen`: x right and y down in pixels, z window depth in [0, 1]. Returns false (and the
// triangle is dropped) when it has no area after snapping, covers no pixel centre of the
// width x height viewport's bounding box, or is back-facing and `cull_backfaces` is set.
// Vertices are reordered internally so that the edges have positive orientation; the edges still
// weigh the caller's vertices (edge[i] belongs to screen[i]).
bool setup_triangle(const glm::vec3 screen[3], int width, int height, bool cull_backfaces,
                    ScreenTriangle& out);

// setup_triangle() in two steps: snapping and the accept/reject decision, then the edge
// functions and the depth plane. Together they give exactly setup_triangle()'s result.
bool snap_triangle(const glm::vec3 screen[3], int width, int height, bool cull_backfaces,
                   SnappedTriangle& out, const SampleSpread& spread = {});
void expand_triangle(const SnappedTriangle& snapped, ScreenTriangle& out);
// expand_triangle() in its two parts, for callers that may not need the depth plane: the edge
// functions (with area, box and facing), then the depth plane, which needs them.
void expand_edges(const SnappedTriangle& snapped, ScreenTriangle& out);
void expand_depth(const SnappedTriangle& snapped, ScreenTriangle& out);
// expand_depth()'s plane (ScreenTriangle::exact) from the corners alone, without the edge
// functions: what the tiles need of a triangle whose coverage setup has decided (sample_mask).
DepthPlane depth_plane(const SnappedTriangle& snapped);

// A small triangle's edge functions in 32 bits, relative to the centre of its box's corner pixel
// (min_x, min_y): edge k weighs vertex k, with positive orientation as in expand_edges(), and
// at_corner[k] is its value there with the fill-rule bias folded in. The integers are exactly
// expand_edges()' (E is affine, so moving the origin changes no value), which is what lets setup
// decide the sample coverage of a multisampled frame's small triangles without the 64-bit
// expansion.
struct CornerEdges {
    std::int32_t a[3], b[3], at_corner[3];
};
// Coordinates this close to the corner keep every value of a box of up to 16 x 16 pixels (and
// its samples) inside 32 bits: |a|, |b| < 2^14, corner values < 2^28, steps < 2^26.
constexpr std::int32_t kCornerEdgeReach = std::int32_t{1} << 13;
// False, leaving `out` unspecified, when a vertex lies kCornerEdgeReach or more from the corner
// (a triangle much larger than its box, cut by the viewport's side): use expand_edges() then.
bool corner_edges(const SnappedTriangle& t, CornerEdges& out);

// For a triangle whose box is a single pixel (most triangles smaller than a pixel that are not
// dropped outright): false when it does not cover that pixel's centre, so it need not be binned
// at all; otherwise sets z[0] to its depth there, exactly as for_each_covered_pixel() would give
// it, and the tile then needs one depth test and no edges.
bool resolve_single_pixel(SnappedTriangle& snapped);

// `out` = `t` moved by minus `offset`, a sample's offset from the pixel
// centre: it covers the centre of pixel p exactly where `t` covers that sample of p, since the
// move is exact in fixed point (each edge constant gains a * dx + b * dy, the fill-rule bias
// stays). Its box stays t's, which binning made the union of the samples' boxes, and its depth
// plane is t's with the origin evaluated at the moved corner, so that every sample's depth is
// taken from the same corner.
void shift_to_sample(const ScreenTriangle& t, SampleOffset offset, ScreenTriangle& out);
// The depth origin of shift_to_sample()'s triangle: t's depth plane (in double) at the centre of
// its box corner moved by `offset`, rounded to float; t's own z_origin for no offset.
inline float sample_depth_origin(const DepthPlane& plane, SampleOffset offset) {
    constexpr double kPerSubpixel = 1.0 / double(kSubpixelScale);
    return float(plane.z0 + plane.dzdx * (double(offset.dx) * kPerSubpixel) +
                 plane.dzdy * (double(offset.dy) * kPerSubpixel));
}
inline float sample_depth_origin(const ScreenTriangle& t, SampleOffset offset) {
    return sample_depth_origin(t.exact, offset);
}

// Calls visit(x, y, depth) for every pixel of the rectangle [x0, x1) x [y0, y1) whose centre the
// triangle covers. The same function serves the renderer and the coverage tests.
template <class Visit>
inline void for_each_covered_pixel(const ScreenTriangle& t, int x0, int y0, int x1, int y1,
                                   Visit&& visit) {
    const int bx0 = x0 > t.min_x ? x0 : t.min_x;
    const int by0 = y0 > t.min_y ? y0 : t.min_y;
    const int bx1 = x1 - 1 < t.max_x ? x1 - 1 : t.max_x;
    const int by1 = y1 - 1 < t.max_y ? y1 - 1 : t.max_y;
    if (bx0 > bx1 || by0 > by1) return;
    const std::int64_t step0 = t.edge[0].a * kSubpixelScale;
    const std::int64_t step1 = t.edge[1].a * kSubpixelScale;
    const std::int64_t step2 = t.edge[2].a * kSubpixelScale;
    const std::int64_t px = pixel_centre(bx0);
    for (int y = by0; y <= by1; ++y) {
        const std::int64_t py = pixel_centre(y);
        std::int64_t e0 = t.edge[0].at(px, py);
        std::int64_t e1 = t.edge[1].at(px, py);
        std::int64_t e2 = t.edge[2].at(px, py);
        const float z_row = t.z_origin + t.z_dy * float(y - t.min_y);
        for (int x = bx0; x <= bx1; ++x) {
            if ((e0 | e1 | e2) >= 0) visit(x, y, z_row + t.z_dx * float(x - t.min_x));
            e0 += step0;
            e1 += step1;
            e2 += step2;
        }
    }
}

}  // namespace baryon::raster
