#include "raster/color_space.h"

#include <bit>
#include <cmath>
#include <stdexcept>

namespace baryon::raster {

namespace {

// The sRGB decoding curve in long double, written so that the compiler can evaluate it: x^2.4
// is x^2 times the fifth root of x^2, found by Newton's iteration (std::pow is not constexpr).
// Newton's step for y^5 = a from above stays above the root and falls monotonically, so the
// loop ends when a step no longer falls, at the root to the last bits of a long double.
constexpr long double fifth_root(long double a) {
    long double y = 1.0L;  // a <= 1 here, so the root is at most 1: start above it
    for (int i = 0; i < 200; ++i) {
        const long double y4 = (y * y) * (y * y);
        const long double next = (4.0L * y + a / y4) / 5.0L;
        if (!(next < y)) break;
        y = next;
    }
    return y;
}

constexpr long double decode(long double e) {
    if (e <= 0.04045L) return e / 12.92L;
    const long double x = (e + 0.055L) / 1.055L;
    return (x * x) * fifth_root(x * x);
}

// The bits of step_up[b] (b <= 256).
constexpr std::uint32_t step_up_bits(const detail::SrgbTables& t, int b) {
    return std::bit_cast<std::uint32_t>(t.step_up[std::size_t(b)]);
}

// The smallest float not below t, for t in (0, 1].
constexpr float float_at_or_above(long double t) {
    float f = static_cast<float>(t);
    if (static_cast<long double>(f) < t)
        f = std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) + 1u);  // the next float up
    return f;
}

// SrgbTables::encode from step_up: each entry's byte at its first float, and where in the entry
// the next step is, if it has one. A throw stops the compilation.
constexpr void fill_encode_table(detail::SrgbTables& t) {
    using T = detail::SrgbTables;
    constexpr std::uint32_t kSpan = 1u << T::kEncodeShift;
    if (!(t.step_up[1] > std::bit_cast<float>(T::kEncodeFirst << T::kEncodeShift)))
        throw std::logic_error("a float below the sRGB encode table is not byte 0");
    int b = 0;
    for (std::uint32_t i = 0; i < T::kEncodeEnd - T::kEncodeFirst; ++i) {
        const std::uint32_t first = (T::kEncodeFirst + i) << T::kEncodeShift;
        while (std::bit_cast<float>(first) >= t.step_up[std::size_t(b + 1)]) ++b;
        const std::uint32_t step = std::bit_cast<std::uint32_t>(t.step_up[std::size_t(b + 1)]);
        const std::uint32_t offset = step - first < kSpan ? step - first : kSpan;
        if (offset < kSpan && step_up_bits(t, b + 2) - first < kSpan)
            throw std::logic_error("an sRGB encode entry holds two steps");
        t.encode[i] = std::uint32_t(b) | offset << 8;
    }
}

constexpr detail::SrgbTables make_srgb_tables() {
    detail::SrgbTables t{};
    // Byte b is the nearest to 255 * encode(v) once that reaches b - 0.5 (round half up), so
    // it starts where v reaches decode((b - 0.5) / 255).
    t.step_up[0] = 0.0f;
    for (int b = 1; b < 256; ++b)
        t.step_up[std::size_t(b)] = float_at_or_above(decode((b - 0.5L) / 255.0L));
    t.step_up[256] = 2.0f;
    int b = 0;
    for (int i = 0; i < t.kBuckets; ++i) {
        const float lowest = float(i) / float(t.kBuckets);
        while (lowest >= t.step_up[std::size_t(b + 1)]) ++b;
        t.bucket_byte[std::size_t(i)] = std::uint8_t(b);
        // srgb_byte() looks one step past a bucket's byte, never two: a bucket holds at most
        // one step. A throw here stops the compilation.
        const float highest = float(i + 1) / float(t.kBuckets);
        if (b + 2 < 257 && t.step_up[std::size_t(b + 2)] < highest)
            throw std::logic_error("an sRGB bucket holds two steps");
    }
    for (int k = 0; k < 256; ++k) t.decoded[std::size_t(k)] = float(decode(k / 255.0L));
    fill_encode_table(t);
    return t;
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

}  // namespace

namespace detail {
constinit const SrgbTables kSrgbTables = make_srgb_tables();
}  // namespace detail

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

std::optional<glm::vec3> linear_from_hex(std::string_view text) {
    if (text.empty() || text[0] != '#' || (text.size() != 7 && text.size() != 4))
        return std::nullopt;
    const std::size_t digits = text.size() == 7 ? 2 : 1;
    glm::vec3 out;
    for (int c = 0; c < 3; ++c) {
        int byte = 0;
        for (std::size_t k = 0; k < 2; ++k) {
            // "#rgb": each digit stands for itself twice.
            const int d = hex_digit(text[1 + std::size_t(c) * digits + (digits == 2 ? k : 0)]);
            if (d < 0) return std::nullopt;
            byte = byte * 16 + d;
        }
        out[c] = linear_from_srgb_byte(std::uint8_t(byte));
    }
    return out;
}

}  // namespace baryon::raster
