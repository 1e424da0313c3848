#include "raster/detail/setup.h"

#include <algorithm>
#include <cmath>

namespace baryon::raster {

namespace {

// With y pointing down and positive orientation, the interior lies to the right of each edge
// a -> b when walking it. A top edge is horizontal with the interior below: it runs towards +x.
// A left edge has the interior to its right while going up the screen: it runs towards -y.
bool is_top_left(std::int64_t dx, std::int64_t dy) {
    return (dy == 0 && dx > 0) || dy < 0;
}

// Depth is affine in screen space: z = sum_i z_i * E_i / area2 (unbiased E_i, here given by its
// coefficients and its value at the box's corner pixel centre), evaluated in double.
DepthPlane plane_through(const float z[3], const std::int64_t a[3], const std::int64_t b[3],
                         const std::int64_t at_corner[3], std::int64_t area2) {
    const double inv_area = 1.0 / double(area2);
    DepthPlane plane;
    for (int i = 0; i < 3; ++i) {
        const double zi = z[i] * inv_area;
        plane.dzdx += zi * double(a[i] * kSubpixelScale);
        plane.dzdy += zi * double(b[i] * kSubpixelScale);
        plane.z0 += zi * double(at_corner[i]);
    }
    return plane;
}

}  // namespace

bool snap_triangle(const glm::vec3 screen[3], int width, int height, bool cull_backfaces,
                   SnappedTriangle& out, const SampleSpread& spread) {
    std::int32_t x[3], y[3];
    for (int i = 0; i < 3; ++i)
        if (!snap_vertex(screen[i], x[i], y[i])) return false;
    const float z[3] = {screen[0].z, screen[1].z, screen[2].z};
    return accept_snapped(x, y, z, width, height, cull_backfaces, out, spread);
}

SampleSpread sample_spread(int samples) {
    SampleSpread spread;
    for (int s = 0; s < samples; ++s) {
        const SampleOffset o = sample_offset(samples, s);
        spread.min_dx = std::min(spread.min_dx, o.dx);
        spread.max_dx = std::max(spread.max_dx, o.dx);
        spread.min_dy = std::min(spread.min_dy, o.dy);
        spread.max_dy = std::max(spread.max_dy, o.dy);
    }
    return spread;
}

void expand_edges(const SnappedTriangle& t, ScreenTriangle& out) {
    const std::int64_t x[3] = {t.x[0], t.x[1], t.x[2]}, y[3] = {t.y[0], t.y[1], t.y[2]};
    const std::int64_t area2 = signed_area2(t.x, t.y);
    out.back_facing = area2 > 0;
    out.min_x = t.min_x;
    out.min_y = t.min_y;
    out.max_x = t.max_x;
    out.max_y = t.max_y;

    // order[] walks the vertices with positive orientation.
    int order[3] = {0, 1, 2};
    if (area2 < 0) std::swap(order[1], order[2]);
    out.area2 = area2 < 0 ? -area2 : area2;

    for (int k = 0; k < 3; ++k) {
        // The edge from order[k+1] to order[k+2] is opposite vertex order[k].
        const int a = order[(k + 1) % 3];
        const int b = order[(k + 2) % 3];
        const std::int64_t dx = x[b] - x[a];
        const std::int64_t dy = y[b] - y[a];
        EdgeFunction& e = out.edge[order[k]];
        e.a = -dy;
        e.b = dx;
        e.c = dy * x[a] - dx * y[a];
        out.bias[order[k]] = is_top_left(dx, dy) ? 0 : 1;
        e.c -= out.bias[order[k]];
    }
}

bool corner_edges(const SnappedTriangle& t, CornerEdges& out) {
    const std::int32_t cx =
        t.min_x * std::int32_t(kSubpixelScale) + std::int32_t(kSubpixelScale / 2);
    const std::int32_t cy =
        t.min_y * std::int32_t(kSubpixelScale) + std::int32_t(kSubpixelScale / 2);
    std::int32_t x[3], y[3];
    for (int i = 0; i < 3; ++i) {
        x[i] = t.x[i] - cx;
        y[i] = t.y[i] - cy;
        if (std::abs(x[i]) >= kCornerEdgeReach || std::abs(y[i]) >= kCornerEdgeReach) return false;
    }
    const std::int32_t signed_area2 = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    // Walking the edges against the caller's order negates each one: E(p) for the edge b -> a
    // is minus that of a -> b, anchored at either end.
    const std::int32_t sign = signed_area2 < 0 ? -1 : 1;
    for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        const std::int32_t dx = sign * (x[b] - x[a]), dy = sign * (y[b] - y[a]);
        out.a[k] = -dy;
        out.b[k] = dx;
        out.at_corner[k] = dy * x[a] - dx * y[a] - (is_top_left(dx, dy) ? 0 : 1);
    }
    return true;
}

void expand_depth(const SnappedTriangle& t, ScreenTriangle& out) {
    const std::int64_t cx = pixel_centre(out.min_x), cy = pixel_centre(out.min_y);
    std::int64_t a[3], b[3], at_corner[3];
    for (int i = 0; i < 3; ++i) {
        const EdgeFunction& e = out.edge[i];
        a[i] = e.a;
        b[i] = e.b;
        at_corner[i] = e.at(cx, cy) + out.bias[i];
    }
    const DepthPlane plane = plane_through(t.z, a, b, at_corner, out.area2);
    out.z_origin = float(plane.z0);
    out.z_dx = float(plane.dzdx);
    out.z_dy = float(plane.dzdy);
    out.exact = plane;
}

DepthPlane depth_plane(const SnappedTriangle& t) {
    // The edges relative to the corner, as in corner_edges() but in 64 bits and unbiased.
    const std::int64_t cx = pixel_centre(t.min_x), cy = pixel_centre(t.min_y);
    std::int64_t x[3], y[3];
    for (int i = 0; i < 3; ++i) {
        x[i] = t.x[i] - cx;
        y[i] = t.y[i] - cy;
    }
    const std::int64_t area2 = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    const std::int64_t sign = area2 < 0 ? -1 : 1;
    std::int64_t a[3], b[3], at_corner[3];
    for (int k = 0; k < 3; ++k) {
        const int from = (k + 1) % 3, to = (k + 2) % 3;
        const std::int64_t dx = sign * (x[to] - x[from]), dy = sign * (y[to] - y[from]);
        a[k] = -dy;
        b[k] = dx;
        at_corner[k] = dy * x[from] - dx * y[from];
    }
    return plane_through(t.z, a, b, at_corner, sign * area2);
}

void shift_to_sample(const ScreenTriangle& t, SampleOffset offset, ScreenTriangle& out) {
    out = t;
    out.z_origin = sample_depth_origin(t, offset);
    for (EdgeFunction& e : out.edge) e.c += e.a * offset.dx + e.b * offset.dy;
}

void expand_triangle(const SnappedTriangle& t, ScreenTriangle& out) {
    expand_edges(t, out);
    expand_depth(t, out);
}

bool resolve_single_pixel(SnappedTriangle& snapped) {
    ScreenTriangle t;
    expand_edges(snapped, t);
    const std::int64_t px = pixel_centre(t.min_x), py = pixel_centre(t.min_y);
    if ((t.edge[0].at(px, py) | t.edge[1].at(px, py) | t.edge[2].at(px, py)) < 0) return false;
    expand_depth(snapped, t);
    // The same arithmetic as for_each_covered_pixel() at the box's corner.
    const float z_row = t.z_origin + t.z_dy * 0.0f;
    snapped.z[0] = z_row + t.z_dx * 0.0f;
    return true;
}

bool setup_triangle(const glm::vec3 screen[3], int width, int height, bool cull_backfaces,
                    ScreenTriangle& out) {
    SnappedTriangle snapped;
    if (!snap_triangle(screen, width, height, cull_backfaces, snapped)) return false;
    expand_triangle(snapped, out);
    return true;
}

}  // namespace baryon::raster
