// The blend of a mark (an overlay's line, a dot, the zoom view's grid) into one pixel of an
// encoded image, in linear light: the bytes are decoded by the image's encoding, mixed with the
// mark's linear colour and encoded again, so a half-covered sRGB pixel gets half the light.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "raster/color_space.h"

namespace baryon::raster {

// p[0..2] moved towards `color` (linear) by `alpha` in [0, 1].
inline void blend_pixel(std::uint8_t* p, const glm::vec3& color, float alpha, ColorSpace encoding) {
    if (encoding == ColorSpace::linear) {
        // The linear path by itself, as it always was: byte-identical output at one sample.
        for (int c = 0; c < 3; ++c) {
            const float v = float(p[c]) / 255.0f;
            p[c] = to_byte(v + (color[c] - v) * alpha);
        }
        return;
    }
    for (int c = 0; c < 3; ++c) {
        const float v = linear_from_srgb_byte(p[c]);
        p[c] = srgb_byte(v + (color[c] - v) * alpha);
    }
}

}  // namespace baryon::raster
