// Hand-made visibility buffers for the tests of what reads one (overlays, the zoom view): the
// coverage of any sample can be set without a rasterizer that produces it.
#pragma once

#include <cstddef>

#include "raster/rasterizer.h"

namespace baryon::test {

// width x height pixels of `samples` samples each, where only background shows (at `depth`).
inline raster::VisibilityBuffer background_visibility(int width, int height, int samples,
                                                      float depth = 1.0f) {
    raster::VisibilityBuffer vis;
    vis.width = width;
    vis.height = height;
    vis.samples = samples;
    vis.depth.assign(std::size_t(width) * std::size_t(height) * std::size_t(samples), depth);
    vis.triangle.assign(vis.depth.size(), raster::kNoTriangle);
    return vis;
}

}  // namespace baryon::test
