#include "raster/color_space.h"

#include <array>
#include <cmath>

namespace baryon::raster {

namespace {

// The sRGB encoding of one byte step: byte b is correct for linear values in
// [threshold[b], threshold[b + 1]), where threshold[b] is the linear value whose encoding is
// (b - 0.5) / 255. Rounded up to the next float when the double lies between two, so that
// v >= threshold[b] in float means exactly "v encodes to at least b - 0.5".
struct Tables {
    SrgbTable encode;
    std::array<float, 256> decoded{};

    Tables() {
        std::array<float, 257>& threshold = encode.threshold;
        threshold[0] = 0.0f;
        for (int b = 1; b < 256; ++b) {
            const double t = linear_from_srgb((b - 0.5) / 255.0);
            float f = float(t);
            if (double(f) < t) f = std::nextafter(f, 2.0f);
            threshold[std::size_t(b)] = f;
        }
        threshold[256] = 2.0f;
        int b = 0;
        for (int i = 0; i < SrgbTable::kIndex; ++i) {
            const float lowest = float(i) / float(SrgbTable::kIndex);
            while (lowest >= threshold[std::size_t(b + 1)]) ++b;
            encode.start[std::size_t(i)] = std::uint8_t(b);
        }
        for (int k = 0; k < 256; ++k) decoded[std::size_t(k)] = float(linear_from_srgb(k / 255.0));
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

}  // namespace

const char* to_string(ColorSpace space) {
    return space == ColorSpace::srgb ? "srgb" : "linear";
}

std::optional<ColorSpace> parse_color_space(const std::string& name) {
    if (name == "srgb") return ColorSpace::srgb;
    if (name == "linear") return ColorSpace::linear;
    return std::nullopt;
}

double srgb_from_linear(double v) {
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

double linear_from_srgb(double e) {
    return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

const SrgbTable& srgb_table() {
    return tables().encode;
}

std::uint8_t srgb_byte(float v) {
    return tables().encode.encode(v);
}

float linear_from_srgb_byte(std::uint8_t byte) {
    return tables().decoded[byte];
}

}  // namespace baryon::raster
