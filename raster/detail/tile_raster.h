// Coverage and depth test of one triangle inside one tile, into a tile-sized visibility buffer
// that stays in cache while the tile's triangles are drawn.
//
// The triangle's box is walked in 8 x 8 blocks: a block outside one edge is skipped, a block
// inside all three is depth-tested without edge tests, and only blocks an edge crosses are
// tested pixel by pixel, eight pixels of a row at a time in SIMD. The vector code is compiled
// for AVX2 and for baseline x86-64 and picked when the program loads, so the binary runs on any
// x86-64. for_each_covered_pixel() (setup.h) stays the one-pixel-at-a-time reference; both give
// exactly the same pixels and depths.
#pragma once

#include <cstdint>

#include "raster/detail/setup.h"
#include "raster/limits.h"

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

}  // namespace baryon::raster
