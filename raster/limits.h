// The rasterizer's fixed sizes in one place: sub-pixel precision, the largest image, the guard
// band, tiles and blocks. They depend on each other (the image and the guard band must fit the
// fixed-point range, the edge functions must fit their integers, the blocks must tile a tile),
// and the static_asserts below say how, as Mesa's llvmpipe does in lp_rast.h.
#pragma once

#include <cstdint>
#include <limits>

namespace baryon::raster {

// The largest image side: the fixed-point coordinates and the guard band are sized for it.
// Within it, the memory an image needs is checked as well (render_options.h).
constexpr int kMaxImageDimension = 16384;

// Screen coordinates are snapped to 1/256 pixel.
constexpr int kSubpixelBits = 8;
constexpr std::int64_t kSubpixelScale = std::int64_t{1} << kSubpixelBits;

// How far outside the viewport, in pixels, vertices may lie before the clipper cuts them.
constexpr float kGuardBandPixels = 8192.0f;
// Vertices are kept (by the guard band) within this many pixels of the origin; a vertex beyond
// it cannot be snapped and its triangle is dropped.
constexpr float kMaxScreenCoordinate = 32768.0f;

// Tiles are the unit of parallel work and of the cache-sized visibility buffer; within a tile,
// coverage is decided in square blocks whose rows are one vector of lanes.
constexpr int kTileSize = 64;
constexpr int kRasterBlock = 8;
// Edges steeper than this (|a| + |b| of the edge function, in sub-pixel units: about 4096
// pixels of edge) are tested in 64-bit vector lanes; the others in 32-bit lanes.
constexpr std::int64_t kMaxVectorSlope = std::int64_t{1} << 20;

namespace limits_detail {
constexpr std::int64_t kMaxFixed = std::int64_t(kMaxScreenCoordinate) * kSubpixelScale;
}

// The image plus the guard band on either side fits the snapped range.
static_assert(kMaxImageDimension + kGuardBandPixels <= kMaxScreenCoordinate);
// Snapped coordinates are 32-bit, and so are their differences (the edge steps a and b).
static_assert(2 * limits_detail::kMaxFixed <= std::numeric_limits<std::int32_t>::max());
// An edge function's constant, dy * x - dx * y, and its value a * px + b * py + c at any pixel
// centre in range, fit 64 bits: three terms of (2 * range) * range.
static_assert(3 * (2 * limits_detail::kMaxFixed) * limits_detail::kMaxFixed <
              std::numeric_limits<std::int64_t>::max());
// The covered box is stored in 16-bit pixel coordinates (SnappedTriangle).
static_assert(kMaxImageDimension - 1 <= std::numeric_limits<std::int16_t>::max());
// Blocks tile a tile exactly, so a block's window of lanes never leaves its tile.
static_assert(kTileSize % kRasterBlock == 0 && kTileSize >= kRasterBlock);
// An edge crossing a block takes both signs there, so its values in the block are bounded by its
// spread across the block, (|a| + |b|) * (kRasterBlock - 1) pixel steps: within 32 bits below
// kMaxVectorSlope.
static_assert(kMaxVectorSlope * kSubpixelScale * (kRasterBlock - 1) < (std::int64_t{1} << 31));
// The tiles of the largest image are counted in 32 bits.
static_assert(std::int64_t(kMaxImageDimension / kTileSize) * (kMaxImageDimension / kTileSize) <
              std::numeric_limits<std::int32_t>::max());

}  // namespace baryon::raster
