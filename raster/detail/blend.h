// The blend of a mark (an overlay's line, a dot, the zoom view's grid) into one pixel of an
// encoded image. A mark's colour is a display colour, like text: a pixel the mark covers wholly
// gets the colour's own bytes in either encoding, so the overlay palette looks the same on a
// linear and on an sRGB image. A pixel it covers in part is mixed in linear light: on an sRGB
// image the pixel and the colour are decoded, mixed by the coverage and encoded again, so a
// half-covered pixel of a white line gets half the light, not half the byte value.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "raster/color_space.h"

namespace baryon::raster {

class MarkBlend {
  public:
    explicit MarkBlend(ColorSpace encoding) : encoding_(encoding) {}

    // p[0..2] moved towards `color` by `alpha` in [0, 1].
    void operator()(std::uint8_t* p, const glm::vec3& color, float alpha) {
        if (encoding_ == ColorSpace::linear) {
            // The bytes themselves, as they always were: byte-identical output at one sample.
            for (int c = 0; c < 3; ++c) {
                const float v = float(p[c]) / 255.0f;
                p[c] = to_byte(v + (color[c] - v) * alpha);
            }
            return;
        }
        // Marks come in runs of one colour: decode it once per run.
        if (color != color_) {
            color_ = color;
            for (int c = 0; c < 3; ++c) linear_[c] = linear_from_srgb_byte(to_byte(color[c]));
        }
        for (int c = 0; c < 3; ++c) {
            const float v = linear_from_srgb_byte(p[c]);
            p[c] = srgb_byte(v + (linear_[c] - v) * alpha);
        }
    }

  private:
    ColorSpace encoding_;
    glm::vec3 color_{-1.0f};
    glm::vec3 linear_{0.0f};
};

}  // namespace baryon::raster
