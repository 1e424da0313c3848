// Multisampling: the standard sample positions, and where a pixel is shaded when its triangle
// covers only some of its samples.
//
// The positions are the standard patterns of Direct3D 11 and Vulkan for 2, 4, 8 and 16 samples
// (multiples of 1/16 pixel), placed as OpenGL places them: standard_sample_positions() gives
// what GL_SAMPLE_POSITION reports in Mesa's llvmpipe, measured from the pixel's lower-left corner
// with y up. Baryon's rows run top-down (row 0 is the top of the PNG, as OpenGL's image is after
// reading it back and flipping the rows), so in a pixel of Baryon's image sample s sits at
// (x, 1 - y): the Direct3D pattern mirrored vertically. One sample is the pixel centre, which is
// what a render without multisampling tests.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <span>

#include "raster/limits.h"

namespace baryon::raster {

constexpr int kMaxSamples = 16;

// 1, 2, 4, 8 or 16.
constexpr bool is_sample_count(int n) {
    return n == 1 || n == 2 || n == 4 || n == 8 || n == 16;
}

// GL_SAMPLE_POSITION of sample i for n samples: x right and y up from the pixel's lower-left
// corner, in [0, 1). Empty for a count that is not is_sample_count().
std::span<const glm::vec2> standard_sample_positions(int n);

// Sample s of n in Baryon's pixel coordinates: x right and y down from the pixel's top-left
// corner, in pixels ((0.5, 0.5) is the centre).
glm::vec2 sample_point(int n, int s);

// Sample s of n as an offset from the pixel centre in sub-pixel units (kSubpixelScale per
// pixel), x right and y down. Exact: the positions are multiples of 1/16 pixel. A triangle
// covers sample s of pixel p exactly when the triangle moved by minus this offset covers p's
// centre, so each sample is tested by the same fixed-point edge functions and top-left rule as
// a pixel centre.
struct SampleOffset {
    std::int32_t dx = 0, dy = 0;
};
SampleOffset sample_offset(int n, int s);

// Where a pixel is shaded for a triangle that is visible at the samples in `mask` (bit s for
// sample s) of n, in Baryon's pixel coordinates: the centre (0.5, 0.5) when the triangle is
// visible at every sample, otherwise the centroid of the samples where it is (GL's centroid
// interpolation). The centroid of covered samples lies inside the triangle, which is convex, so
// attributes are interpolated and never extrapolated past an edge; and a pixel the triangle
// covers wholly is shaded where a render without multisampling shades it.
glm::vec2 shading_point(int n, std::uint32_t mask);

}  // namespace baryon::raster
