// Coverage and depth test of one triangle inside one tile, into a tile-sized visibility buffer
// that stays in cache while the tile's triangles are drawn.
//
// The triangle's box is walked in 8 x 8 blocks: a block outside one edge is skipped, a block
// inside all three is depth-tested without edge tests, and only blocks an edge crosses are
// tested pixel by pixel, eight pixels of a row at a time in SIMD. The vector code is compiled
// for AVX2 and for baseline x86-64 and picked when the program loads, so the binary runs on any
// x86-64. for_each_covered_pixel() (setup.h) stays the one-pixel-at-a-time reference; both give
// exactly the same pixels and depths. With several samples per pixel, each sample has its own
// plane, drawn by the same code with the triangle moved to the sample.
#pragma once

#include <cstdint>

#include "raster/detail/setup.h"
#include "raster/limits.h"
#include "raster/samples.h"

namespace baryon::raster {

struct TileBuffer {
    alignas(64) float depth[kTileSize * kTileSize];
    alignas(64) std::uint32_t triangle[kTileSize * kTileSize];

    // Every depth to +infinity and every id to `none`.
    void clear(std::uint32_t none);
    std::uint32_t triangle_at(int x, int y) const { return triangle[y * kTileSize + x]; }
    float depth_at(int x, int y) const { return depth[y * kTileSize + x]; }
};

// Draws triangle `t` as `id` into `tile`, whose pixel (0, 0) is the image's (x0, y0) and which
// covers [x0, x1) x [y0, y1) (at most kTileSize each way): where it covers a pixel centre and is
// nearer than what is there (strict less-than, so equal depths keep the earlier triangle), it
// replaces depth and id.
void rasterize_in_tile(const ScreenTriangle& t, std::uint32_t id, int x0, int y0, int x1, int y1,
                       TileBuffer& tile);

// The same through for_each_covered_pixel(), one pixel at a time: the reference in tests.
void rasterize_in_tile_reference(const ScreenTriangle& t, std::uint32_t id, int x0, int y0, int x1,
                                 int y1, TileBuffer& tile);

// The samples of every pixel: how many, and each one's offset from the centre.
struct SamplePattern {
    int count = 1;
    SampleOffset offset[kMaxSamples]{};
    // The same offsets in pixels (offset / kSubpixelScale, exact), split by axis, as the
    // four-sample depth test loads them.
    alignas(32) double dx_pixels[kMaxSamples]{}, dy_pixels[kMaxSamples]{};
    explicit SamplePattern(int samples) : count(samples) {
        for (int s = 0; s < samples; ++s) {
            offset[s] = sample_offset(samples, s);
            dx_pixels[s] = double(offset[s].dx) * (1.0 / double(kSubpixelScale));
            dy_pixels[s] = double(offset[s].dy) * (1.0 / double(kSubpixelScale));
        }
    }
};

// rasterize_in_tile() per sample: triangle `t`, its box the union of the samples' boxes, drawn
// into planes[s] for each sample s of `pattern` as the triangle moved to that sample
// (shift_to_sample()). A box of a few pixels is walked once, testing every sample of each pixel
// from the same edge values, instead of once per sample; the result is the same.
void rasterize_samples_in_tile(const ScreenTriangle& t, const SamplePattern& pattern,
                               std::uint32_t id, int x0, int y0, int x1, int y1,
                               TileBuffer* planes);

// A triangle whose box has at most 64 / n pixels at n > 1 samples has its coverage of every
// sample decided once, in setup (SnappedTriangle::sample_mask); one that covers none is dropped
// there, as one sample drops a one-pixel triangle that misses the centre.
inline bool has_sample_mask(const SnappedTriangle& s, int samples) {
    const int pixels = (s.max_x - s.min_x + 1) * (s.max_y - s.min_y + 1);
    return samples > 1 && pixels * samples <= 64;
}
// Sets snapped.sample_mask to the triangle's coverage of the samples of its box (bit p * n + s
// for sample s of the box's pixel p, counted row by row); false when it covers none.
bool resolve_sample_mask(SnappedTriangle& snapped, const SamplePattern& pattern);
// rasterize_samples_in_tile() of a triangle whose coverage setup has decided (t.sample_mask,
// non-zero), drawn as t.source: the depth test alone, with the same depths, from depth_plane()
// since it needs no edge functions.
void rasterize_sample_mask(const SnappedTriangle& t, const SamplePattern& pattern, int x0, int y0,
                           int x1, int y1, TileBuffer* planes);

// The same, each sample through rasterize_in_tile_reference(): the reference in tests.
void rasterize_samples_in_tile_reference(const ScreenTriangle& t, const SamplePattern& pattern,
                                         std::uint32_t id, int x0, int y0, int x1, int y1,
                                         TileBuffer* planes);

}  // namespace baryon::raster
