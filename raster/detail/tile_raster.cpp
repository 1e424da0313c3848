#include "raster/detail/tile_raster.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "core/simd.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace baryon::raster {

namespace {

#if BARYON_SIMD
constexpr int kBlock = kRasterBlock;  // block edge in pixels, and the lanes of one row

using Lanes = std::int32_t __attribute__((vector_size(kBlock * sizeof(std::int32_t))));
using Floats = float __attribute__((vector_size(kBlock * sizeof(float))));
using WideLanes = std::int64_t __attribute__((vector_size(kBlock * sizeof(std::int64_t))));

// A box of at most this many pixels is walked by the reference loop.
constexpr int kSmallBox = 6;

// The triangle's pixel box in tile coordinates, [lx0, lx1] x [ly0, ly1] inclusive, walked in
// blocks of 8 x 8. Compiled twice, for AVX2 and for baseline x86-64; the loader picks one.
BARYON_TARGET_CLONES void rasterize_blocks(const ScreenTriangle& t, std::uint32_t id, int x0,
                                           int y0, int lx0, int ly0, int lx1, int ly1,
                                           TileBuffer& tile) {
    const Lanes lane = {0, 1, 2, 3, 4, 5, 6, 7};
    std::int64_t step_x[3], step_y[3];
    // An edge steeper than kMaxVectorSlope (limits.h) can exceed 32 bits inside a block it
    // crosses: its lanes are 64-bit, stepped by wide_step.
    bool wide[3];
    WideLanes wide_step[3];
    for (int k = 0; k < 3; ++k) {
        step_x[k] = t.edge[k].a * kSubpixelScale;
        step_y[k] = t.edge[k].b * kSubpixelScale;
        wide[k] = std::abs(t.edge[k].a) + std::abs(t.edge[k].b) >= kMaxVectorSlope;
        wide_step[k] = WideLanes{0, 1, 2, 3, 4, 5, 6, 7} * step_x[k];
    }
    for (int by = ly0; by <= ly1; by += kBlock) {
        const int row_end = std::min(by + kBlock - 1, ly1);
        for (int bx = lx0; bx <= lx1; bx += kBlock) {
            // The block's window of eight columns stays inside the tile; lanes left of bx were
            // done by the previous block and are masked off, as are those right of the box.
            const int ox = std::min(bx, kTileSize - kBlock);
            const Lanes column = ox + lane;
            const Lanes in_box = (column >= bx) & (column <= lx1);

            // Classify the window against each edge by its corners' values.
            std::int64_t origin[3];
            bool partial[3];
            bool outside = false;
            for (int k = 0; k < 3; ++k) {
                origin[k] = t.edge[k].at(pixel_centre(x0 + ox), pixel_centre(y0 + by));
                const std::int64_t dx = step_x[k] * (kBlock - 1), dy = step_y[k] * (kBlock - 1);
                const std::int64_t high =
                    origin[k] + std::max<std::int64_t>(dx, 0) + std::max<std::int64_t>(dy, 0);
                const std::int64_t low =
                    origin[k] + std::min<std::int64_t>(dx, 0) + std::min<std::int64_t>(dy, 0);
                outside |= high < 0;
                partial[k] = low < 0;
            }
            if (outside) continue;

            for (int y = by; y <= row_end; ++y) {
                Lanes covered = in_box;
                for (int k = 0; k < 3; ++k) {
                    if (!partial[k]) continue;
                    const std::int64_t row = origin[k] + step_y[k] * (y - by);
                    if (wide[k])
                        covered &= __builtin_convertvector((row + wide_step[k]) >= 0, Lanes);
                    else
                        covered &= (std::int32_t(row) + std::int32_t(step_x[k]) * lane) >= 0;
                }
                const int image_y = y0 + y;
                const float z_row = t.z_origin + t.z_dy * float(image_y - t.min_y);
                const Floats offset = __builtin_convertvector(x0 + column - t.min_x, Floats);
                const Floats z = z_row + t.z_dx * offset;
                float* depth = tile.depth + y * kTileSize + ox;
                std::uint32_t* ids = tile.triangle + y * kTileSize + ox;
                Floats old_depth;
                Lanes old_ids;
                std::memcpy(&old_depth, depth, sizeof old_depth);
                std::memcpy(&old_ids, ids, sizeof old_ids);
                const Lanes nearer = covered & (z < old_depth);
                const Floats new_depth = nearer ? z : old_depth;
                const Lanes new_ids = nearer ? Lanes{} + std::int32_t(id) : old_ids;
                std::memcpy(depth, &new_depth, sizeof new_depth);
                std::memcpy(ids, &new_ids, sizeof new_ids);
            }
        }
    }
}
#endif  // BARYON_SIMD

}  // namespace

void TileBuffer::clear(std::uint32_t none) {
    std::fill_n(depth, kTileSize * kTileSize, INFINITY);
    std::fill_n(triangle, kTileSize * kTileSize, none);
}

void rasterize_in_tile_reference(const ScreenTriangle& t, std::uint32_t id, int x0, int y0, int x1,
                                 int y1, TileBuffer& tile) {
    for_each_covered_pixel(t, x0, y0, x1, y1, [&](int x, int y, float z) {
        const int p = (y - y0) * kTileSize + (x - x0);
        if (z < tile.depth[p]) {
            tile.depth[p] = z;
            tile.triangle[p] = id;
        }
    });
}

void rasterize_in_tile(const ScreenTriangle& t, std::uint32_t id, int x0, int y0, int x1, int y1,
                       TileBuffer& tile) {
    const int bx0 = std::max(x0, t.min_x), by0 = std::max(y0, t.min_y);
    const int bx1 = std::min(x1 - 1, t.max_x), by1 = std::min(y1 - 1, t.max_y);
    if (bx0 > bx1 || by0 > by1) return;
#if !BARYON_SIMD
    rasterize_in_tile_reference(t, id, x0, y0, x1, y1, tile);
#else
    // A box of a few pixels is cheaper to walk one pixel at a time than to set up as a block.
    if ((bx1 - bx0 + 1) * (by1 - by0 + 1) <= kSmallBox) {
        rasterize_in_tile_reference(t, id, x0, y0, x1, y1, tile);
        return;
    }
    rasterize_blocks(t, id, x0, y0, bx0 - x0, by0 - y0, bx1 - x0, by1 - y0, tile);
#endif
}

namespace {

// The pixels of a box this small are walked once for all samples.
constexpr int kSmallSampleBox = 9;

// step[s][k]: how much edge k's value at sample s of a pixel exceeds its value at the centre.
template <int n>
void sample_steps(const ScreenTriangle& t, const SamplePattern& pattern, std::int64_t step[][3]) {
    for (int s = 0; s < n; ++s)
        for (int k = 0; k < 3; ++k)
            step[s][k] = t.edge[k].a * pattern.offset[s].dx + t.edge[k].b * pattern.offset[s].dy;
}

// Bit s set where t covers sample s of pixel (x, y): the centre's edge values plus the steps.
template <int n>
inline std::uint32_t pixel_coverage(const ScreenTriangle& t, const std::int64_t step[][3], int x,
                                    int y) {
    const std::int64_t px = pixel_centre(x), py = pixel_centre(y);
    const std::int64_t e0 = t.edge[0].at(px, py), e1 = t.edge[1].at(px, py),
                       e2 = t.edge[2].at(px, py);
    std::uint32_t mask = 0;
    for (int s = 0; s < n; ++s)
        mask |= std::uint32_t(((e0 + step[s][0]) | (e1 + step[s][1]) | (e2 + step[s][2])) >= 0)
                << s;
    return mask;
}

// What the depth test of a pixel's samples needs of a triangle: the depth steps per pixel and the
// box corner they are taken from.
struct DepthSteps {
    float dx, dy;
    int min_x, min_y;
    explicit DepthSteps(const ScreenTriangle& t)
        : dx(t.z_dx), dy(t.z_dy), min_x(t.min_x), min_y(t.min_y) {}
    DepthSteps(const SnappedTriangle& t, const DepthPlane& plane)
        : dx(float(plane.dzdx)), dy(float(plane.dzdy)), min_x(t.min_x), min_y(t.min_y) {}
};

// The depth test of a triangle at the samples in `covered` of pixel (x, y), into the planes of
// the tile whose pixel (0, 0) is (x0, y0), each sample's depth as for_each_covered_pixel() gives
// it for the triangle moved to the sample (z_origin[s], sample_depth_origin()).
inline void test_samples(const DepthSteps& t, const float* z_origin, std::uint32_t covered,
                         std::uint32_t id, int x, int y, int x0, int y0, TileBuffer* planes) {
    const float fy = float(y - t.min_y), fx = float(x - t.min_x);
    const int p = (y - y0) * kTileSize + (x - x0);
    for (std::uint32_t mask = covered; mask != 0; mask &= mask - 1) {
        const int s = std::countr_zero(mask);
        const float z_row = z_origin[s] + t.dy * fy;
        const float z = z_row + t.dx * fx;
        if (z < planes[s].depth[p]) {
            planes[s].depth[p] = z;
            planes[s].triangle[p] = id;
        }
    }
}

// sample_depth_origin() of each sample in `samples`.
inline void depth_origins(const DepthPlane& plane, const SamplePattern& pattern,
                          std::uint32_t samples, float* z_origin) {
    for (std::uint32_t mask = samples; mask != 0; mask &= mask - 1) {
        const int s = std::countr_zero(mask);
        z_origin[s] = sample_depth_origin(plane, pattern.offset[s]);
    }
}

// Every sample of each pixel of the box [bx0, bx1] x [by0, by1] (image coordinates, at most
// kSmallSampleBox pixels) for n samples (a constant, so that the loops over samples unroll).
// The depth origins are computed only for the samples that some pixel has covered.
template <int n>
void rasterize_small_samples(const ScreenTriangle& t, const SamplePattern& pattern,
                             std::uint32_t id, int x0, int y0, int bx0, int by0, int bx1, int by1,
                             TileBuffer* planes) {
    std::int64_t step[kMaxSamples][3];
    sample_steps<n>(t, pattern, step);
    std::uint32_t covered[kSmallSampleBox];
    std::uint32_t any = 0;
    int i = 0;
    for (int y = by0; y <= by1; ++y)
        for (int x = bx0; x <= bx1; ++x, ++i) {
            covered[i] = pixel_coverage<n>(t, step, x, y);
            any |= covered[i];
        }
    if (any == 0) return;
    float z_origin[kMaxSamples];
    depth_origins(t.exact, pattern, any, z_origin);
    const DepthSteps steps(t);
    i = 0;
    for (int y = by0; y <= by1; ++y)
        for (int x = bx0; x <= bx1; ++x, ++i)
            test_samples(steps, z_origin, covered[i], id, x, y, x0, y0, planes);
}

// rasterize_small_samples() for 1, 2, 4, 8 and 16 samples, by log2 of the count.
using SmallSampleWalk = void (*)(const ScreenTriangle&, const SamplePattern&, std::uint32_t, int,
                                 int, int, int, int, int, TileBuffer*);
constexpr SmallSampleWalk kSmallSampleWalks[] = {
    rasterize_small_samples<1>, rasterize_small_samples<2>, rasterize_small_samples<4>,
    rasterize_small_samples<8>, rasterize_small_samples<16>};

// The coverage of t's whole box for n samples, as SnappedTriangle::sample_mask holds it.
template <int n>
std::uint64_t box_coverage(const ScreenTriangle& t, const SamplePattern& pattern) {
    std::int64_t step[kMaxSamples][3];
    sample_steps<n>(t, pattern, step);
    std::uint64_t mask = 0;
    int shift = 0;
    for (int y = t.min_y; y <= t.max_y; ++y)
        for (int x = t.min_x; x <= t.max_x; ++x, shift += n)
            mask |= std::uint64_t{pixel_coverage<n>(t, step, x, y)} << shift;
    return mask;
}
#if BARYON_SIMD
// box_coverage<4>() from corner_edges()' values, the four samples of a pixel in the lanes of one
// vector of edge values, stepped from pixel to pixel by adding a * 256: the same integers, so
// the same bits.
BARYON_TARGET_CLONES std::uint64_t corner_coverage_four(const CornerEdges& e,
                                                        const SnappedTriangle& t,
                                                        const SamplePattern& pattern) {
    using Ints = std::int32_t __attribute__((vector_size(4 * sizeof(std::int32_t))));
    using Pairs = std::int32_t __attribute__((vector_size(8 * sizeof(std::int32_t))));
    static_assert(sizeof(SampleOffset) == 2 * sizeof(std::int32_t));
    // The four (dx, dy) pairs in one load, split by axis.
    Pairs pairs;
    std::memcpy(&pairs, pattern.offset, sizeof pairs);
    const Ints offset_x = __builtin_shufflevector(pairs, pairs, 0, 2, 4, 6);
    const Ints offset_y = __builtin_shufflevector(pairs, pairs, 1, 3, 5, 7);
    Ints row[3], step_x[3], step_y[3];
    for (int k = 0; k < 3; ++k) {
        row[k] = e.at_corner[k] + e.a[k] * offset_x + e.b[k] * offset_y;
        step_x[k] = Ints{} + e.a[k] * std::int32_t(kSubpixelScale);
        step_y[k] = Ints{} + e.b[k] * std::int32_t(kSubpixelScale);
    }
    std::uint64_t mask = 0;
    int shift = 0;
    for (int y = t.min_y; y <= t.max_y; ++y) {
        Ints v[3] = {row[0], row[1], row[2]};
        for (int x = t.min_x; x <= t.max_x; ++x, shift += 4) {
            // A lane is covered where no edge value is negative: the sign bit of their OR.
            const Ints any_negative = v[0] | v[1] | v[2];
#if defined(__SSE2__)
            const auto inside = std::uint32_t(~_mm_movemask_ps(__m128(any_negative)) & 15);
#else
            const Ints lanes = (any_negative >= 0) & Ints{1, 2, 4, 8};
            const auto inside = std::uint32_t(lanes[0] | lanes[1] | lanes[2] | lanes[3]);
#endif
            mask |= std::uint64_t(inside) << shift;
            for (int k = 0; k < 3; ++k) v[k] += step_x[k];
        }
        for (int k = 0; k < 3; ++k) row[k] += step_y[k];
    }
    return mask;
}
#endif

#if BARYON_SIMD
// rasterize_sample_mask() at four samples, a pixel's samples in the lanes of one vector: the same
// operations lane by lane as depth_origins() and test_samples(), so the same depths, and every
// sample of a covered pixel written back, with its old value where the triangle loses.
void test_four_samples(const SnappedTriangle& t, const DepthPlane& plane, const DepthSteps& steps,
                       const SamplePattern& pattern, int x0, int y0, int bx0, int by0, int bx1,
                       int by1, TileBuffer* planes) {
    using Doubles = double __attribute__((vector_size(4 * sizeof(double))));
    using Floats = float __attribute__((vector_size(4 * sizeof(float))));
    using Ints = std::int32_t __attribute__((vector_size(4 * sizeof(std::int32_t))));
    Doubles offset_x, offset_y;
    std::memcpy(&offset_x, pattern.dx_pixels, sizeof offset_x);
    std::memcpy(&offset_y, pattern.dy_pixels, sizeof offset_y);
    const Floats z_origin =
        __builtin_convertvector(plane.z0 + plane.dzdx * offset_x + plane.dzdy * offset_y, Floats);
    const Ints bit = {1, 2, 4, 8};
    const Ints id = Ints{} + std::int32_t(t.source);
    const int box_width = t.max_x - t.min_x + 1;
    for (int y = by0; y <= by1; ++y) {
        const Floats z_row = z_origin + steps.dy * float(y - t.min_y);
        for (int x = bx0; x <= bx1; ++x) {
            const int shift = ((y - t.min_y) * box_width + (x - t.min_x)) * 4;
            const auto covered = std::int32_t(t.sample_mask >> shift) & 15;
            if (covered == 0) continue;
            const int p = (y - y0) * kTileSize + (x - x0);
            const Floats z = z_row + steps.dx * float(x - t.min_x);
            const Floats old_depth = {planes[0].depth[p], planes[1].depth[p], planes[2].depth[p],
                                      planes[3].depth[p]};
            const Ints old_id = {
                std::int32_t(planes[0].triangle[p]), std::int32_t(planes[1].triangle[p]),
                std::int32_t(planes[2].triangle[p]), std::int32_t(planes[3].triangle[p])};
            const Ints take = ((covered & bit) != 0) & (z < old_depth);
            const Floats depth = take ? z : old_depth;
            const Ints ids = take ? id : old_id;
            for (int s = 0; s < 4; ++s) {
                planes[s].depth[p] = depth[s];
                planes[s].triangle[p] = std::uint32_t(ids[s]);
            }
        }
    }
}
#endif

using BoxCoverage = std::uint64_t (*)(const ScreenTriangle&, const SamplePattern&);
constexpr BoxCoverage kBoxCoverages[] = {box_coverage<1>, box_coverage<2>, box_coverage<4>,
                                         box_coverage<8>, box_coverage<16>};

}  // namespace

bool resolve_sample_mask(SnappedTriangle& snapped, const SamplePattern& pattern) {
#if BARYON_SIMD
    CornerEdges corner;
    if (pattern.count == 4 && corner_edges(snapped, corner)) {
        snapped.sample_mask = corner_coverage_four(corner, snapped, pattern);
        return snapped.sample_mask != 0;
    }
#endif
    ScreenTriangle t;
    expand_edges(snapped, t);
    snapped.sample_mask = kBoxCoverages[std::countr_zero(unsigned(pattern.count))](t, pattern);
    return snapped.sample_mask != 0;
}

void rasterize_sample_mask(const SnappedTriangle& t, const SamplePattern& pattern, int x0, int y0,
                           int x1, int y1, TileBuffer* planes) {
    const DepthPlane plane = depth_plane(t);
    const DepthSteps steps(t, plane);
    const int bx0 = std::max(x0, int(t.min_x)), by0 = std::max(y0, int(t.min_y));
    const int bx1 = std::min(x1 - 1, int(t.max_x)), by1 = std::min(y1 - 1, int(t.max_y));
#if BARYON_SIMD
    if (pattern.count == 4)
        return test_four_samples(t, plane, steps, pattern, x0, y0, bx0, by0, bx1, by1, planes);
#endif
    const int n = pattern.count;
    const std::uint32_t all = (1u << n) - 1u;
    const int box_width = t.max_x - t.min_x + 1;
    std::uint32_t any = 0;
    for (std::uint64_t m = t.sample_mask; m != 0; m >>= n) any |= std::uint32_t(m & all);
    float z_origin[kMaxSamples];
    depth_origins(plane, pattern, any, z_origin);
    for (int y = by0; y <= by1; ++y)
        for (int x = bx0; x <= bx1; ++x) {
            const int shift = ((y - t.min_y) * box_width + (x - t.min_x)) * n;
            test_samples(steps, z_origin, std::uint32_t(t.sample_mask >> shift) & all, t.source, x,
                         y, x0, y0, planes);
        }
}

void rasterize_samples_in_tile(const ScreenTriangle& t, const SamplePattern& pattern,
                               std::uint32_t id, int x0, int y0, int x1, int y1,
                               TileBuffer* planes) {
    const int bx0 = std::max(x0, t.min_x), by0 = std::max(y0, t.min_y);
    const int bx1 = std::min(x1 - 1, t.max_x), by1 = std::min(y1 - 1, t.max_y);
    if (bx0 > bx1 || by0 > by1) return;
    if ((bx1 - bx0 + 1) * (by1 - by0 + 1) <= kSmallSampleBox)
        return kSmallSampleWalks[std::countr_zero(unsigned(pattern.count))](
            t, pattern, id, x0, y0, bx0, by0, bx1, by1, planes);
    for (int s = 0; s < pattern.count; ++s) {
        ScreenTriangle moved;
        shift_to_sample(t, pattern.offset[s], moved);
        rasterize_in_tile(moved, id, x0, y0, x1, y1, planes[s]);
    }
}

void rasterize_samples_in_tile_reference(const ScreenTriangle& t, const SamplePattern& pattern,
                                         std::uint32_t id, int x0, int y0, int x1, int y1,
                                         TileBuffer* planes) {
    for (int s = 0; s < pattern.count; ++s) {
        ScreenTriangle moved;
        shift_to_sample(t, pattern.offset[s], moved);
        rasterize_in_tile_reference(moved, id, x0, y0, x1, y1, planes[s]);
    }
}

}  // namespace baryon::raster
