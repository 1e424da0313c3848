// How a linear colour becomes the bytes of an image: the sRGB transfer curve of IEC 61966-2-1,
// or the linear values themselves. Shading and the resolve of samples happen in linear light;
// only the final write encodes. Also the colours people type: "#rrggbb" is sRGB, as on the web.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <string_view>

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

// A colour of what is set on a finished image for people to read (captions, panel labels and
// borders, text and its halo) as a byte. Such colours are display values, not light: they name
// the byte the screen shows, round(v * 255), in either encoding, and are blended with the
// image's bytes as they stand. So a caption or a label looks the same on an sRGB and on a linear
// image, as a user interface does; encoding them would make the caption strip's 0.06 a light
// grey (byte 69) on sRGB images and keep it near black (byte 15) on linear ones.
inline std::uint8_t display_byte(float v) {
    return to_byte(v);
}

namespace detail {

// The tables of srgb_byte() and linear_from_srgb_byte(), computed by the compiler (constant
// initialisation: no code runs before they are ready, and reading them costs no check of a
// guard). step_up[b] is the smallest float whose sRGB byte is b (step_up[0] = 0; step_up[256]
// lies beyond 1). bucket_byte[i] is the byte of i / kBuckets: sRGB bytes are at least
// 1 / (255 * 12.92) apart in linear light, wider than a bucket, so a value's byte is its
// bucket's byte or the next one. A constant table, not state: it is the same for every render.
struct SrgbTables {
    static constexpr int kBuckets = 4096;
    std::array<float, 257> step_up;
    std::array<std::uint8_t, kBuckets> bucket_byte;
    std::array<float, 256> decoded;  // the linear value of each byte

    // The same bytes looked up by a float's bits in one load, for eight lanes at once
    // (srgb_byte_from_bits()): entry i covers the floats whose bits >> kEncodeShift are
    // kEncodeFirst + i, 2^16 consecutive floats (7 mantissa bits: 128 entries per octave, from
    // 2^-14 up to 1). No entry holds more than one step of the byte (checked as the table is
    // made), so an entry is the byte b at the entry's first float in its low 8 bits and, above
    // them, how far into the entry (in the float's low 16 bits) the byte becomes b + 1
    // (0x10000: not in this entry). Every float below 2^-14 lies below step_up[1] (byte 0).
    static constexpr int kEncodeShift = 16;
    static constexpr std::uint32_t kEncodeFirst = (127u - 14u) << (23 - kEncodeShift);
    static constexpr std::uint32_t kEncodeEnd = 127u << (23 - kEncodeShift);  // 1.0f
    std::array<std::uint32_t, kEncodeEnd - kEncodeFirst> encode;
};
extern const SrgbTables kSrgbTables;

}  // namespace detail

// A linear component as an sRGB byte, correctly rounded: the byte nearest to
// 255 * srgb_from_linear(v) (0.5 gives 188), clamped (NaN gives 0). Exact for every float (the
// curve evaluated in long double decides), at the cost of one multiply, two loads and one
// compare: cheap enough for every channel of every pixel.
inline std::uint8_t srgb_byte(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    const detail::SrgbTables& t = detail::kSrgbTables;
    // v * kBuckets is exact (a power of two) and below kBuckets, so the bucket is floor of it.
    const std::uint8_t b = t.bucket_byte[static_cast<unsigned>(v * float(t.kBuckets))];
    return static_cast<std::uint8_t>(b + (v >= t.step_up[b + 1u] ? 1 : 0));
}

// srgb_byte(v) from the bits of v by one load of SrgbTables::encode, without a branch: the
// form that eight lanes compute at once (shade_run.h), defined here beside its reference so
// that both read one table. Equal to srgb_byte() for every float (tested for all of [2^-14, 1]).
inline std::uint8_t srgb_byte_from_bits(std::uint32_t bits) {
    using T = detail::SrgbTables;
    // Sign set (negative, -0, negative NaN): 0; at or above 1.0f (and +inf, +NaN): 255 or 0.
    if (bits >> 31) return 0;
    if (bits >= 0x3f800000u) return bits > 0x7f800000u ? 0 : 255;
    const std::uint32_t index = bits >> T::kEncodeShift;
    if (index < T::kEncodeFirst) return 0;
    const std::uint32_t entry = detail::kSrgbTables.encode[index - T::kEncodeFirst];
    return static_cast<std::uint8_t>((entry & 0xffu) + ((bits & 0xffffu) >= (entry >> 8) ? 1 : 0));
}

// The linear value of an sRGB byte: linear_from_srgb(byte / 255) rounded to the nearest float.
inline float linear_from_srgb_byte(std::uint8_t byte) {
    return detail::kSrgbTables.decoded[byte];
}

inline std::uint8_t encode_byte(float v, ColorSpace space) {
    return space == ColorSpace::srgb ? srgb_byte(v) : to_byte(v);
}
inline float decode_byte(std::uint8_t byte, ColorSpace space) {
    return space == ColorSpace::srgb ? linear_from_srgb_byte(byte) : float(byte) / 255.0f;
}

// A colour written as "#rrggbb" or "#rgb" (hex digits in either case; "#rgb" doubles each
// digit, "#f80" is "#ff8800", as in CSS): sRGB bytes, returned as linear components
// (linear_from_srgb_byte). Anything else, alpha included ("#rrggbbaa"), gives nullopt.
std::optional<glm::vec3> linear_from_hex(std::string_view text);

// What linear_from_hex() reads, for messages.
inline constexpr const char* kHexColorForms = "\"#rrggbb\" or \"#rgb\" (sRGB, hex digits)";

}  // namespace baryon::raster
