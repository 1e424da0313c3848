// The resolve of one multisampled pixel: each distinct triangle among its samples is shaded once,
// at shading_point() of the samples where it is visible, and the samples' colours are averaged
// in linear light. The rasterizer and the ray-cast renderer both resolve with this, so a pixel
// means the same in each.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>

#include "raster/rasterizer.h"
#include "raster/samples.h"

namespace baryon::raster {

// ids[s * stride] is the triangle visible at sample s of n (kNoTriangle: background). shade(t,
// point, mask) gives the mean colour of triangle t over the samples in `mask` (bit s for sample
// s), shaded at `point` = shading_point(n, mask) in the pixel (x right, y down, in pixels from
// its top-left corner). Triangles are visited in the order of their first sample, so the sum is
// the same on every run.
template <class Shade>
inline glm::vec3 resolve_samples(const std::uint32_t* ids, std::size_t stride, int n,
                                 const glm::vec3& background, Shade&& shade) {
    glm::vec3 sum(0.0f);
    std::uint32_t done = 0;
    for (int s = 0; s < n; ++s) {
        if (done & (1u << s)) continue;
        const std::uint32_t t = ids[std::size_t(s) * stride];
        std::uint32_t mask = 0;
        for (int k = s; k < n; ++k)
            if (ids[std::size_t(k) * stride] == t) mask |= 1u << k;
        done |= mask;
        const glm::vec3 c = t == kNoTriangle ? background : shade(t, shading_point(n, mask), mask);
        sum += c * float(std::popcount(mask));
    }
    return sum / float(n);
}

}  // namespace baryon::raster
