// The sRGB encoder and decoder against the IEC 61966-2-1 formula evaluated in long double: every
// step of the byte, millions of seeded random floats, the round trip of every byte; and the hex
// colours that people type.
#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "raster/color_space.h"

using namespace baryon::raster;

namespace {

// The curve as the standard writes it, in long double: the reference every byte is held to.
long double encode_reference(long double v) {
    return v <= 0.0031308L ? 12.92L * v : 1.055L * std::pow(v, 1.0L / 2.4L) - 0.055L;
}
long double decode_reference(long double e) {
    return e <= 0.04045L ? e / 12.92L : std::pow((e + 0.055L) / 1.055L, 2.4L);
}

// The correctly rounded byte of a float in [0, 1]: the nearest to 255 * encode (half up).
int reference_byte(float v) {
    return int(std::floor(255.0L * encode_reference(static_cast<long double>(v)) + 0.5L));
}

float next_down(float f) {
    return std::nextafter(f, -1.0f);
}

}  // namespace

TEST_CASE("srgb_byte is correctly rounded at every step of the byte") {
    for (int b = 1; b < 256; ++b) {
        CAPTURE(b);
        // The float nearest to where the byte steps up, and its neighbours on both sides: the
        // first of them to reach b is where the encoder must step.
        const float threshold = float(decode_reference((b - 0.5L) / 255.0L));
        float f = threshold;
        for (int k = 0; k < 4; ++k) f = next_down(f);
        for (int k = 0; k < 9; ++k, f = std::nextafter(f, 2.0f)) {
            CAPTURE(f);
            CHECK(int(srgb_byte(f)) == reference_byte(f));
        }
        // The step itself: b at the table's float, b - 1 one float below.
        const float step = detail::kSrgbTables.step_up[std::size_t(b)];
        CHECK(reference_byte(step) == b);
        CHECK(reference_byte(next_down(step)) == b - 1);
        CHECK(int(srgb_byte(step)) == b);
        CHECK(int(srgb_byte(next_down(step))) == b - 1);
    }
}

TEST_CASE("srgb_byte is correctly rounded for millions of seeded random floats in [0, 1]") {
    std::mt19937 random(20261217);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    // Uniform in value (most of them bright), and uniform in bit pattern (most of them dark,
    // down to the subnormals), so that both ends of the curve are crowded.
    std::uniform_int_distribution<std::uint32_t> bits(0, std::bit_cast<std::uint32_t>(1.0f));
    int wrong = 0;
    for (int i = 0; i < 2'000'000; ++i) {
        const float a = uniform(random);
        const float b = std::bit_cast<float>(bits(random));
        if (int(srgb_byte(a)) != reference_byte(a) && ++wrong <= 5) FAIL_CHECK("at " << a);
        if (int(srgb_byte(b)) != reference_byte(b) && ++wrong <= 5) FAIL_CHECK("at " << b);
    }
    CHECK(wrong == 0);
}

TEST_CASE("srgb_byte is right at the first and last float of every bucket of its table") {
    constexpr int kBuckets = detail::SrgbTables::kBuckets;
    for (int i = 0; i < kBuckets; ++i) {
        const float first = float(i) / float(kBuckets);
        const float last = next_down(float(i + 1) / float(kBuckets));
        CAPTURE(i);
        CHECK(int(srgb_byte(first)) == reference_byte(first));
        CHECK(int(srgb_byte(last)) == reference_byte(last));
    }
}

TEST_CASE("srgb_byte gives 188 for 0.5, clamps to 0 and 255, and reads NaN as 0") {
    CHECK(srgb_byte(0.5f) == 188);
    CHECK(srgb_byte(0.0f) == 0);
    CHECK(srgb_byte(-0.0f) == 0);
    CHECK(srgb_byte(1.0f) == 255);
    CHECK(srgb_byte(next_down(1.0f)) == 255);
    CHECK(srgb_byte(1.5f) == 255);
    CHECK(srgb_byte(std::numeric_limits<float>::infinity()) == 255);
    CHECK(srgb_byte(-0.25f) == 0);
    CHECK(srgb_byte(-std::numeric_limits<float>::infinity()) == 0);
    CHECK(srgb_byte(std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(srgb_byte(std::numeric_limits<float>::denorm_min()) == 0);
    // The linear segment: 12.92 * v * 255 reaches 0.5 at v = 0.5 / 3294.6.
    CHECK(srgb_byte(0.5f / 3294.6f * 1.001f) == 1);
    CHECK(srgb_byte(0.5f / 3294.6f * 0.999f) == 0);
}

TEST_CASE("srgb_byte never decreases as the linear value grows") {
    // Steps strictly increase, one per byte, and a fine sweep never goes down.
    for (int b = 1; b < 256; ++b)
        CHECK(detail::kSrgbTables.step_up[std::size_t(b)] >
              detail::kSrgbTables.step_up[std::size_t(b - 1)]);
    int previous = 0;
    bool monotonic = true;
    for (int i = 0; i <= 1 << 22; ++i) {
        const int byte = srgb_byte(float(i) / float(1 << 22));
        monotonic = monotonic && byte >= previous && byte <= previous + 1;
        previous = byte;
    }
    CHECK(monotonic);
    CHECK(previous == 255);
}

TEST_CASE("decoding an sRGB byte and encoding it again gives every byte back") {
    for (int b = 0; b < 256; ++b) {
        CAPTURE(b);
        CHECK(int(srgb_byte(linear_from_srgb_byte(std::uint8_t(b)))) == b);
        CHECK(int(encode_byte(decode_byte(std::uint8_t(b), ColorSpace::srgb), ColorSpace::srgb)) ==
              b);
        CHECK(int(encode_byte(decode_byte(std::uint8_t(b), ColorSpace::linear),
                              ColorSpace::linear)) == b);
    }
}

TEST_CASE("linear_from_srgb_byte is the decoding formula rounded to the nearest float") {
    for (int b = 0; b < 256; ++b) {
        CAPTURE(b);
        CHECK(linear_from_srgb_byte(std::uint8_t(b)) == float(decode_reference(b / 255.0L)));
    }
    CHECK(linear_from_srgb_byte(0) == 0.0f);
    CHECK(linear_from_srgb_byte(255) == 1.0f);
    CHECK(linear_from_srgb_byte(128) == doctest::Approx(0.2158605).epsilon(1e-6));
}

TEST_CASE("the double-precision curve agrees with the long-double reference") {
    for (int i = 0; i <= 1000; ++i) {
        const double v = i / 1000.0;
        CHECK(srgb_from_linear(v) == doctest::Approx(double(encode_reference(v))).epsilon(1e-14));
        CHECK(linear_from_srgb(v) == doctest::Approx(double(decode_reference(v))).epsilon(1e-14));
    }
}

TEST_CASE("hex colours are sRGB bytes read as linear components") {
    const auto grey = linear_from_hex("#808080");
    REQUIRE(grey);
    CHECK(grey->x == linear_from_srgb_byte(128));
    CHECK(grey->x == doctest::Approx(0.2158605).epsilon(1e-6));
    CHECK(grey->y == grey->x);
    CHECK(grey->z == grey->x);

    const auto orange = linear_from_hex("#FF8000");
    REQUIRE(orange);
    CHECK(orange->x == 1.0f);
    CHECK(orange->y == linear_from_srgb_byte(0x80));
    CHECK(orange->z == 0.0f);
    // Upper and lower case alike; "#rgb" doubles each digit, as CSS does.
    CHECK(*linear_from_hex("#ff8000") == *orange);
    CHECK(*linear_from_hex("#f80") == *linear_from_hex("#ff8800"));
    CHECK(*linear_from_hex("#0aF") == *linear_from_hex("#00aaff"));
    CHECK(*linear_from_hex("#000") == glm::vec3(0.0f));
    CHECK(*linear_from_hex("#ffffff") == glm::vec3(1.0f));
    // Each channel is its own byte.
    const glm::vec3 c = *linear_from_hex("#123456");
    CHECK(c.x == linear_from_srgb_byte(0x12));
    CHECK(c.y == linear_from_srgb_byte(0x34));
    CHECK(c.z == linear_from_srgb_byte(0x56));
}

TEST_CASE("malformed hex colours are refused") {
    for (const char* bad : {"", "#", "808080", "#80808", "#8080800", "#12345g", "#ggg", "#80808080",
                            "# 80808", "#+12345", "#-12345", "0x808080", "#80 80 80", "##80808"}) {
        CAPTURE(bad);
        CHECK_FALSE(linear_from_hex(bad));
    }
}

TEST_CASE("display_byte writes a user-interface colour as the same byte in either encoding") {
    // A caption strip of 0.06 is byte 15 on every image: not encoded (which would be 69 in sRGB).
    CHECK(display_byte(0.06f) == 15);
    CHECK(display_byte(0.06f) == to_byte(0.06f));
    CHECK(srgb_byte(0.06f) == 69);
    CHECK(display_byte(0.0f) == 0);
    CHECK(display_byte(1.0f) == 255);
}

TEST_CASE("srgb_byte_from_bits equals srgb_byte at every edge of its table and every step") {
    // The byte never decreases (tested above), so agreeing at each entry's first and last
    // float and around every step of the byte is agreeing everywhere in [2^-14, 1); the vector
    // encode is held to srgb_byte for every float of that range (test_tile_raster.cpp). Then
    // every 4099th bit pattern of all 2^32 and the special values.
    using T = detail::SrgbTables;
    long different = 0, compared = 0;
    const auto check = [&](std::uint32_t bits) {
        ++compared;
        different += srgb_byte_from_bits(bits) != srgb_byte(std::bit_cast<float>(bits));
    };
    for (std::uint32_t i = T::kEncodeFirst; i < T::kEncodeEnd; ++i) {
        check(i << T::kEncodeShift);
        check(((i + 1) << T::kEncodeShift) - 1);
    }
    for (int b = 1; b < 256; ++b) {
        const std::uint32_t step = std::bit_cast<std::uint32_t>(detail::kSrgbTables.step_up[b]);
        for (std::uint32_t d = 0; d < 5; ++d) check(step - 2 + d);
    }
    for (std::uint64_t bits = 0; bits < (1ull << 32); bits += 4099) check(std::uint32_t(bits));
    for (const float v :
         {0.0f, -0.0f, 1.0f, 2.0f, std::numeric_limits<float>::infinity(),
          -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
          0x1p-14f, next_down(0x1p-14f), std::numeric_limits<float>::denorm_min()})
        check(std::bit_cast<std::uint32_t>(v));
    CHECK(compared > 1000000);
    CHECK(different == 0);
}
