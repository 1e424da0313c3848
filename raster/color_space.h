// How a linear colour becomes the bytes of an image: the sRGB transfer curve of IEC 61966-2-1,
// or the linear values themselves. Shading and the resolve of samples happen in linear light;
// only the final write encodes.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace baryon::raster {

enum class ColorSpace { srgb, linear };

const char* to_string(ColorSpace space);
std::optional<ColorSpace> parse_color_space(const std::string& name);

// The sRGB curve and its inverse on [0, 1], in double: 12.92 v below 0.0031308, else
// 1.055 v^(1/2.4) - 0.055.
double srgb_from_linear(double v);
double linear_from_srgb(double e);

// A linear component as a byte: round(v * 255), clamped to [0, 1] first (NaN gives 0).
inline std::uint8_t to_byte(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return static_cast<std::uint8_t>(v * 255.0f + 0.5f);
}

// The tables behind srgb_byte(): threshold[b] is the smallest float that encodes to at least
// byte b (threshold[0] is 0, threshold[256] beyond 1), and start[i] the byte of the smallest
// float in [i / kIndex, (i + 1) / kIndex). Bytes are at least 1 / (255 * 12.92) apart in linear
// light, wider than 1 / kIndex, so a value is at most one step above its bucket's start; two
// branch-free steps are taken to be safe. Loops that encode many values fetch the table once
// (srgb_table()) and inline encode().
struct SrgbTable {
    static constexpr int kIndex = 4096;
    std::array<float, 257> threshold{};
    std::array<std::uint8_t, kIndex> start{};

    std::uint8_t encode(float v) const {
        if (!(v > 0.0f)) return 0;
        if (v >= 1.0f) return 255;
        int b = start[std::size_t(v * float(kIndex))];
        b += v >= threshold[std::size_t(b + 1)];
        b += v >= threshold[std::size_t(b + 1)];
        return std::uint8_t(b);
    }
};
const SrgbTable& srgb_table();

// A linear component as an sRGB byte, correctly rounded: the byte nearest to
// 255 * srgb_from_linear(v) (0.5 gives 188), clamped (NaN gives 0). Exact for every float:
// srgb_table().encode(v).
std::uint8_t srgb_byte(float v);

// The linear value of an sRGB byte (a table of 256).
float linear_from_srgb_byte(std::uint8_t byte);

inline std::uint8_t encode_byte(float v, ColorSpace space) {
    return space == ColorSpace::srgb ? srgb_byte(v) : to_byte(v);
}
inline float decode_byte(std::uint8_t byte, ColorSpace space) {
    return space == ColorSpace::srgb ? linear_from_srgb_byte(byte) : float(byte) / 255.0f;
}

}  // namespace baryon::raster
