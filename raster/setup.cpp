#include "raster/setup.h"

#include <algorithm>
#include <cmath>

namespace baryon::raster {

namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    std::int64_t q = a / b;
    if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
    return q;
}

// With y pointing down and positive orientation, the interior lies to the right of each edge
// a -> b when walking it. A top edge is horizontal with the interior below: it runs towards +x.
// A left edge has the interior to its right while going up the screen: it runs towards -y.
// llround(v * 256), without the library call: v * 256 is exact in double, and for |v| within the
// guard band adding one half is exact too, so truncation rounds halves away from zero as
// llround does.
std::int64_t round_to_subpixel(float v) {
    const double d = double(v) * double(kSubpixelScale);
    return static_cast<std::int64_t>(d >= 0.0 ? d + 0.5 : d - 0.5);
}

bool is_top_left(std::int64_t dx, std::int64_t dy) {
    return (dy == 0 && dx > 0) || dy < 0;
}

}  // namespace

bool snap_triangle(const glm::vec3 screen[3], int width, int height, bool cull_backfaces,
                   SnappedTriangle& out) {
    std::int64_t x[3], y[3];
    for (int i = 0; i < 3; ++i) {
        if (!(std::abs(screen[i].x) <= kMaxScreenCoordinate) ||
            !(std::abs(screen[i].y) <= kMaxScreenCoordinate) || !std::isfinite(screen[i].z))
            return false;
        x[i] = round_to_subpixel(screen[i].x);
        y[i] = round_to_subpixel(screen[i].y);
    }

    // Twice the signed area; with y down, a triangle that is counter-clockwise in OpenGL's
    // y-up window (front-facing) comes out negative here.
    const std::int64_t signed_area2 = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    if (signed_area2 == 0) return false;
    out.back_facing = signed_area2 > 0;
    if (cull_backfaces && out.back_facing) return false;

    const std::int64_t half = kSubpixelScale / 2;
    const std::int64_t lo_x = std::min({x[0], x[1], x[2]});
    const std::int64_t hi_x = std::max({x[0], x[1], x[2]});
    const std::int64_t lo_y = std::min({y[0], y[1], y[2]});
    const std::int64_t hi_y = std::max({y[0], y[1], y[2]});
    const std::int64_t min_x =
        std::max<std::int64_t>(0, floor_div(lo_x - half + kSubpixelScale - 1, kSubpixelScale));
    const std::int64_t min_y =
        std::max<std::int64_t>(0, floor_div(lo_y - half + kSubpixelScale - 1, kSubpixelScale));
    const std::int64_t max_x =
        std::min<std::int64_t>(width - 1, floor_div(hi_x - half, kSubpixelScale));
    const std::int64_t max_y =
        std::min<std::int64_t>(height - 1, floor_div(hi_y - half, kSubpixelScale));
    if (min_x > max_x || min_y > max_y) return false;
    for (int i = 0; i < 3; ++i) {
        out.x[i] = std::int32_t(x[i]);
        out.y[i] = std::int32_t(y[i]);
        out.z[i] = screen[i].z;
    }
    out.min_x = std::int16_t(min_x);
    out.min_y = std::int16_t(min_y);
    out.max_x = std::int16_t(max_x);
    out.max_y = std::int16_t(max_y);
    return true;
}

void expand_triangle(const SnappedTriangle& t, ScreenTriangle& out) {
    const std::int64_t x[3] = {t.x[0], t.x[1], t.x[2]}, y[3] = {t.y[0], t.y[1], t.y[2]};
    const std::int64_t signed_area2 = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    out.back_facing = t.back_facing;
    out.min_x = t.min_x;
    out.min_y = t.min_y;
    out.max_x = t.max_x;
    out.max_y = t.max_y;

    // order[] walks the vertices with positive orientation.
    int order[3] = {0, 1, 2};
    if (signed_area2 < 0) std::swap(order[1], order[2]);
    out.area2 = signed_area2 < 0 ? -signed_area2 : signed_area2;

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

    // Depth is affine in screen space: z = sum_i z_i * E_i / area2 (unbiased E). Its plane is
    // evaluated in double and stored relative to the bounding box corner.
    const double inv_area = 1.0 / double(out.area2);
    double dzdx = 0.0, dzdy = 0.0, z0 = 0.0;
    const std::int64_t cx = pixel_centre(out.min_x), cy = pixel_centre(out.min_y);
    for (int i = 0; i < 3; ++i) {
        const EdgeFunction& e = out.edge[i];
        const double zi = t.z[i] * inv_area;
        dzdx += zi * double(e.a * kSubpixelScale);
        dzdy += zi * double(e.b * kSubpixelScale);
        z0 += zi * double(e.at(cx, cy) + out.bias[i]);
    }
    out.z_origin = float(z0);
    out.z_dx = float(dzdx);
    out.z_dy = float(dzdy);
}

bool setup_triangle(const glm::vec3 screen[3], int width, int height, bool cull_backfaces,
                    ScreenTriangle& out) {
    SnappedTriangle snapped;
    if (!snap_triangle(screen, width, height, cull_backfaces, snapped)) return false;
    expand_triangle(snapped, out);
    return true;
}

}  // namespace baryon::raster
