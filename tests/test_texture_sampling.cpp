// Texture sampling against closed forms: texel centres under NEAREST and LINEAR, the wrap modes
// at negative, large and non-finite coordinates, the level of detail of 1:1 and 2^k mappings,
// GL's choice of magnification, mip level and blend; and the eight-wide path against the scalar
// reference, bit for bit, on seeded random inputs.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "raster/texture.h"
#include "raster/texture_sampling.h"

using namespace baryon::raster;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

TextureLevel random_level(int w, int h, std::mt19937& rng) {
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    TextureLevel l;
    l.width = w, l.height = h;
    l.texels.resize(std::size_t(w) * std::size_t(h));
    for (auto& t : l.texels) t = {value(rng), value(rng), value(rng), value(rng)};
    return l;
}

TextureLevel uniform_level(int w, int h, glm::vec4 c) {
    TextureLevel l;
    l.width = w, l.height = h;
    l.texels.assign(std::size_t(w) * std::size_t(h), c);
    return l;
}

Sampler sampler_of(Wrap s, Wrap t, MagFilter mag, MinFilter min) {
    Sampler out;
    out.wrap_s = s, out.wrap_t = t, out.mag = mag, out.min = min;
    return out;
}

constexpr Wrap kWraps[] = {Wrap::repeat, Wrap::clamp_to_edge, Wrap::mirrored_repeat};
constexpr MinFilter kMins[] = {MinFilter::nearest,
                               MinFilter::linear,
                               MinFilter::nearest_mipmap_nearest,
                               MinFilter::linear_mipmap_nearest,
                               MinFilter::nearest_mipmap_linear,
                               MinFilter::linear_mipmap_linear};

glm::vec4 at(const TextureLevel& l, glm::vec2 uv, Sampler s, float lambda = 0.0f) {
    return sample(std::span(&l, 1), s, uv, lambda);
}

// A chain of uniform levels 8x8 .. 1x1, level k of colour (k, 10 k, 0, 1).
std::vector<TextureLevel> uniform_chain() {
    std::vector<TextureLevel> levels;
    for (int k = 0, side = 8; side >= 1; ++k, side /= 2)
        levels.push_back(uniform_level(side, side, {float(k), 10.0f * float(k), 0.0f, 1.0f}));
    return levels;
}

}  // namespace

TEST_CASE("NEAREST at a texel centre gives that texel exactly, in every wrap mode and size") {
    std::mt19937 rng(1);
    for (const int w : {1, 3, 7, 8}) {
        for (const int h : {1, 5, 4}) {
            const TextureLevel l = random_level(w, h, rng);
            for (const Wrap wrap : kWraps) {
                const Sampler s = sampler_of(wrap, wrap, MagFilter::nearest, MinFilter::nearest);
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const glm::vec2 uv((float(x) + 0.5f) / float(w),
                                           (float(y) + 0.5f) / float(h));
                        CHECK(at(l, uv, s) == l.at(x, y));
                        CHECK(at(l, uv, s, 3.0f) == l.at(x, y));  // minified, level 0 only
                    }
            }
        }
    }
}

TEST_CASE("LINEAR at a texel centre gives the texel, half-way between two gives their mean") {
    std::mt19937 rng(2);
    const TextureLevel l = random_level(8, 4, rng);
    const Sampler s = sampler_of(Wrap::repeat, Wrap::repeat, MagFilter::linear, MinFilter::linear);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) {
            const float cu = (float(x) + 0.5f) / 8.0f, cv = (float(y) + 0.5f) / 4.0f;
            CHECK(at(l, {cu, cv}, s) == l.at(x, y));
            // Half-way to the next column (wrapping at the right edge).
            const glm::vec4 mean = (l.at(x, y) + l.at((x + 1) % 8, y)) * 0.5f;
            const glm::vec4 got = at(l, {float(x + 1) / 8.0f, cv}, s);
            for (int c = 0; c < 4; ++c) CHECK(got[c] == doctest::Approx(mean[c]).epsilon(1e-6));
        }
}

TEST_CASE("REPEAT has period 1 at negative and large coordinates") {
    std::mt19937 rng(3);
    const TextureLevel l = random_level(8, 4, rng);
    for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear}) {
        const Sampler s = sampler_of(Wrap::repeat, Wrap::repeat, mag, MinFilter::linear);
        for (int i = 0; i < 200; ++i) {
            // Dyadic coordinates with few bits, so that uv + k is exact.
            const glm::vec2 uv(float(rng() % 64) / 64.0f, float(rng() % 64) / 64.0f);
            const float k = float(int(rng() % 2001) - 1000);
            CHECK(at(l, uv + glm::vec2(k, -k), s) == at(l, uv, s));
        }
        // Up to 2^22 texels, where u W - 1/2 is still exact.
        CHECK(at(l, {524288.375f, 0.125f}, s) == at(l, {0.375f, 0.125f}, s));
    }
    // Past 2^23 texels a float has no fraction left, and the texel is still exact: a huge
    // integer u W is a multiple of the width, so column 0 (LINEAR: with weight 1).
    for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear}) {
        const Sampler s = sampler_of(Wrap::repeat, Wrap::repeat, mag, MinFilter::linear);
        CHECK(at(l, {3.0e7f, -3.0e7f}, s) == l.at(0, 0));
        CHECK(at(l, {1.0e30f, -1.0e30f}, s) == l.at(0, 0));
        CHECK(at(l, {-3.0e38f, 3.0e38f}, s) == at(l, {0.0f, 0.0f}, s));  // u W overflows: 0
    }
    const Sampler n = sampler_of(Wrap::repeat, Wrap::repeat, MagFilter::nearest, MinFilter::linear);
    CHECK(at(l, {1048576.375f, 0.125f}, n) == l.at(3, 0));
    CHECK(at(l, {-1048576.375f + 1.0f, 0.125f}, n) == l.at(5, 0));
}

TEST_CASE("MIRRORED_REPEAT has period 2 and mirrors about every integer") {
    std::mt19937 rng(4);
    const TextureLevel l = random_level(8, 8, rng);
    for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear}) {
        const Sampler s =
            sampler_of(Wrap::mirrored_repeat, Wrap::mirrored_repeat, mag, MinFilter::linear);
        for (int i = 0; i < 200; ++i) {
            const glm::vec2 uv(float(rng() % 64) / 64.0f + 1.0f / 128.0f,
                               float(rng() % 64) / 64.0f + 1.0f / 128.0f);
            const float k = 2.0f * float(int(rng() % 1001) - 500);
            CHECK(at(l, uv + glm::vec2(k, k), s) == at(l, uv, s));
            // Mirrored, LINEAR adds the same four products in another order: equal to rounding.
            const glm::vec4 here = at(l, uv, s), mirrored = at(l, -uv, s),
                            across = at(l, glm::vec2(2.0f) - uv, s);
            for (int c = 0; c < 4; ++c) {
                CHECK(mirrored[c] == doctest::Approx(here[c]).epsilon(1e-6));
                CHECK(across[c] == doctest::Approx(here[c]).epsilon(1e-6));
            }
            if (mag == MagFilter::nearest) CHECK(mirrored == here);
        }
        // The second period's first texel is the first period's last one, flipped.
        const Sampler n = sampler_of(Wrap::mirrored_repeat, Wrap::mirrored_repeat,
                                     MagFilter::nearest, MinFilter::nearest);
        CHECK(at(l, {1.0f + 1.0f / 16.0f, 1.0f / 16.0f}, n) == l.at(7, 0));
        CHECK(at(l, {-1.0f / 16.0f, 1.0f / 16.0f}, n) == l.at(0, 0));
    }
}

TEST_CASE("CLAMP_TO_EDGE gives the edge texels outside [0, 1]") {
    std::mt19937 rng(5);
    const TextureLevel l = random_level(8, 4, rng);
    for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear}) {
        const Sampler s =
            sampler_of(Wrap::clamp_to_edge, Wrap::clamp_to_edge, mag, MinFilter::linear);
        for (const float far : {1.5f, 7.0f, 1.0e9f, 3.0e38f, kInf}) {
            CHECK(at(l, {-far, 0.125f}, s) == l.at(0, 0));
            CHECK(at(l, {far, 0.125f}, s) == l.at(7, 0));
            CHECK(at(l, {-far, far}, s) == l.at(0, 3));
            CHECK(at(l, {far, -far}, s) == l.at(7, 0));
        }
        // Inside half a texel of the edge, LINEAR blends the edge texel with itself.
        CHECK(at(l, {0.0f, 0.125f}, s) == l.at(0, 0));
        CHECK(at(l, {1.0f, 0.125f}, s) == l.at(7, 0));
    }
}

TEST_CASE("NaN samples as 0 in every mode, and so do infinities where the texture repeats") {
    std::mt19937 rng(6);
    const TextureLevel l = random_level(5, 3, rng);
    for (const Wrap wrap : kWraps)
        for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear}) {
            const Sampler s = sampler_of(wrap, wrap, mag, MinFilter::linear);
            for (const float bad : {kNaN, kInf, -kInf}) {
                if (wrap == Wrap::clamp_to_edge && bad == bad) continue;  // the edge: see above
                CHECK(at(l, {bad, 0.0f}, s) == at(l, {0.0f, 0.0f}, s));
                CHECK(at(l, {0.0f, bad}, s) == at(l, {0.0f, 0.0f}, s));
                CHECK(at(l, {bad, bad}, s) == at(l, {0.0f, 0.0f}, s));
            }
        }
}

TEST_CASE("sampling's level of detail skips the logarithm of magnification and samples the same") {
    // A random 16 x 16 chain, footprints from a quarter to four texels per pixel (so both sides
    // of 1, and exactly 1), every filter: the texels are those of the exact lambda.
    std::mt19937 rng(9);
    std::vector<TextureLevel> chain;
    for (int side = 16; side >= 1; side /= 2) chain.push_back(random_level(side, side, rng));
    std::uniform_real_distribution<float> scale(0.25f, 4.0f), coordinate(-2.0f, 3.0f);
    int magnified = 0, minified = 0;
    for (int round = 0; round < 3000; ++round) {
        const float texel = 1.0f / 16.0f;
        const glm::vec2 dx(round % 7 == 0 ? texel : scale(rng) * texel, 0.0f);
        const glm::vec2 dy(0.0f, scale(rng) * texel * (round % 5 == 0 ? 0.0f : 1.0f));
        const float exact = level_of_detail(dx, dy, 16, 16);
        const float lambda = sampling_level_of_detail(dx, dy, 16, 16);
        CAPTURE(round);
        CHECK(lambda == (exact > 0.0f ? exact : 0.0f));
        (exact > 0.0f ? minified : magnified) += 1;
        const glm::vec2 uv(coordinate(rng), coordinate(rng));
        for (const MinFilter min : kMins)
            for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear}) {
                const Sampler s = sampler_of(Wrap::repeat, Wrap::mirrored_repeat, mag, min);
                const glm::vec4 a = sample(chain, s, uv, exact), b = sample(chain, s, uv, lambda);
                CHECK(std::memcmp(&a, &b, sizeof a) == 0);
            }
    }
    CHECK(magnified > 200);
    CHECK(minified > 500);
    CHECK(sampling_level_of_detail({kNaN, 0.0f}, {0.0f, 0.0f}, 64, 64) == 0.0f);
    CHECK(sampling_level_of_detail({0.0f, 0.0f}, {0.0f, 0.0f}, 64, 64) == 0.0f);
}

TEST_CASE("the level of detail is 0 for a 1:1 mapping and k for a 2^k minification") {
    for (const int w : {1, 64, 1024, 16384}) {
        const float texel = 1.0f / float(w);
        CHECK(level_of_detail({texel, 0.0f}, {0.0f, texel}, w, w) == 0.0f);
        for (int k = 0; k <= 14; ++k) {
            const float d = std::ldexp(texel, k);
            CHECK(level_of_detail({d, 0.0f}, {0.0f, d}, w, w) == float(k));
            CHECK(level_of_detail({0.0f, d}, {d, 0.0f}, w, w) == float(k));
            // Magnified by 2^k: -k.
            const float m = std::ldexp(texel, -k);
            CHECK(level_of_detail({m, 0.0f}, {0.0f, m}, w, w) == -float(k));
        }
    }
    // The larger of the two axes decides; the texture's own aspect scales each coordinate.
    CHECK(level_of_detail({1.0f / 64.0f, 0.0f}, {0.0f, 8.0f / 64.0f}, 64, 64) == 3.0f);
    CHECK(level_of_detail({1.0f / 64.0f, 0.0f}, {0.0f, 1.0f / 16.0f}, 64, 16) == 0.0f);
    CHECK(level_of_detail({0.6f / 64.0f, 0.8f / 64.0f}, {0.0f, 0.0f}, 64, 64) ==
          doctest::Approx(0.0f));
    CHECK(level_of_detail({0.0f, 0.0f}, {0.0f, 0.0f}, 64, 64) == -kInf);
    CHECK(std::isnan(level_of_detail({kNaN, 0.0f}, {0.0f, 0.0f}, 64, 64)));
    CHECK(std::isnan(level_of_detail({0.0f, 0.0f}, {kNaN, 0.0f}, 64, 64)));
}

TEST_CASE("lambda <= 0 magnifies with the mag filter, lambda > 0 minifies with the min filter") {
    // Level 0 where NEAREST and LINEAR differ; level 1 of another colour.
    TextureLevel zero = uniform_level(2, 2, glm::vec4(0.0f));
    zero.texels[1] = glm::vec4(1.0f);
    const std::vector<TextureLevel> levels = {zero, uniform_level(1, 1, glm::vec4(5.0f))};
    const glm::vec2 uv(0.5f, 0.25f);  // half-way between texels 0 and 1 of the top row
    const Sampler s = sampler_of(Wrap::clamp_to_edge, Wrap::clamp_to_edge, MagFilter::nearest,
                                 MinFilter::linear_mipmap_nearest);
    for (const float lambda : {0.0f, -0.0f, -3.0f, -kInf, kNaN})
        CHECK(sample(levels, s, uv, lambda) == glm::vec4(1.0f));  // NEAREST: texel 1
    CHECK(sample(levels, s, uv, 0.25f) == glm::vec4(0.5f));       // LINEAR in level 0
    CHECK(sample(levels, s, uv, 1.0f) == glm::vec4(5.0f));        // level 1
    Sampler linear = s;
    linear.mag = MagFilter::linear;
    CHECK(sample(levels, linear, uv, 0.0f) == glm::vec4(0.5f));
}

TEST_CASE("*_MIPMAP_NEAREST picks level 0 up to 1/2, then ceil(lambda + 1/2) - 1, at most q") {
    const std::vector<TextureLevel> levels = uniform_chain();  // q = 3
    for (const MinFilter min :
         {MinFilter::nearest_mipmap_nearest, MinFilter::linear_mipmap_nearest}) {
        const Sampler s = sampler_of(Wrap::repeat, Wrap::repeat, MagFilter::linear, min);
        const auto level = [&](float lambda) { return sample(levels, s, {0.3f, 0.7f}, lambda).x; };
        CHECK(level(0.25f) == 0.0f);
        CHECK(level(0.5f) == 0.0f);
        CHECK(level(0.5001f) == 1.0f);
        CHECK(level(1.0f) == 1.0f);
        CHECK(level(1.5f) == 1.0f);
        CHECK(level(1.5001f) == 2.0f);
        CHECK(level(3.5f) == 3.0f);
        CHECK(level(3.6f) == 3.0f);
        CHECK(level(1.0e30f) == 3.0f);
        CHECK(level(kInf) == 3.0f);
    }
}

TEST_CASE("*_MIPMAP_LINEAR blends floor(lambda) and the next level by frac(lambda)") {
    const std::vector<TextureLevel> levels = uniform_chain();
    for (const MinFilter min :
         {MinFilter::nearest_mipmap_linear, MinFilter::linear_mipmap_linear}) {
        const Sampler s = sampler_of(Wrap::repeat, Wrap::repeat, MagFilter::linear, min);
        const auto got = [&](float lambda) { return sample(levels, s, {0.3f, 0.7f}, lambda); };
        for (int k = 0; k <= 3; ++k) CHECK(got(float(k)).y == 10.0f * float(k));
        CHECK(got(0.25f).x == doctest::Approx(0.25f));
        CHECK(got(1.75f).x == doctest::Approx(1.75f));
        CHECK(got(1.75f).y == doctest::Approx(17.5f));
        CHECK(got(2.5f).x == doctest::Approx(2.5f));
        CHECK(got(3.0f).x == 3.0f);
        CHECK(got(7.0f).x == 3.0f);
        CHECK(got(kInf).x == 3.0f);
        CHECK(got(1.0e30f).x == 3.0f);
    }
}

TEST_CASE("NEAREST and LINEAR minification read level 0 only, whatever lambda") {
    const std::vector<TextureLevel> levels = uniform_chain();
    for (const MinFilter min : {MinFilter::nearest, MinFilter::linear}) {
        const Sampler s = sampler_of(Wrap::repeat, Wrap::repeat, MagFilter::linear, min);
        for (const float lambda : {0.5f, 2.0f, 3.0f, 100.0f, kInf})
            CHECK(sample(levels, s, {0.3f, 0.7f}, lambda).x == 0.0f);
    }
}

TEST_CASE("a 2^k minification of a checker of 64-texel squares reads mip level k") {
    TextureCache cache;
    const auto t = cache.builtin("builtin:checker:4", "m");  // 256 x 256
    const Sampler s;                                         // REPEAT, LINEAR_MIPMAP_LINEAR
    for (int k = 0; k <= 8; ++k) {
        CAPTURE(k);
        const float d = std::ldexp(1.0f / 256.0f, k);
        const float lambda = level_of_detail({d, 0.0f}, {0.0f, d}, 256, 256);
        REQUIRE(lambda == float(k));
        const TextureLevel& level = t->levels()[std::size_t(k)];
        const int n = level.width;
        // A texel centre of level k.
        const glm::vec2 uv((1.0f + 0.5f) / float(n), (0.0f + 0.5f) / float(n));
        const glm::vec4 got = sample(*t, s, uv, lambda);
        CHECK(got == level.at(1 % n, 0));
        if (k >= 7) CHECK(got == glm::vec4(0.40625f, 0.40625f, 0.40625f, 1.0f));
    }
}

TEST_CASE("sample8 gives the scalar sample's bits in every lane, on seeded random inputs") {
    std::mt19937 rng(20261222);
    std::uniform_real_distribution<float> near(-3.0f, 3.0f), lambdas(-2.0f, 16.0f);
    const float specials[] = {0.0f,     -0.0f,          0.5f,    1.0f,     -1.0f,   0x1p23f,
                              -0x1p23f, 0x1p24f + 2.0f, 1.0e10f, -1.0e10f, 3.0e38f, kInf,
                              -kInf,    kNaN,           1e-30f,  0.999999f};
    const auto coordinate = [&](int w) {
        switch (rng() % 6) {
            case 0:
                return specials[rng() % std::size(specials)];
            case 1:
                return (float(rng() % 64) + 0.5f) / float(w);  // a texel centre
            case 2:
                return float(int(rng() % 200) - 100) / float(w);  // a texel edge
            case 3:
                return near(rng) * 1000.0f;
            default:
                return near(rng);
        }
    };
    const auto lambda_of = [&] {
        switch (rng() % 5) {
            case 0:
                return specials[rng() % std::size(specials)];
            case 1:
                return float(int(rng() % 34) - 8) * 0.5f;  // integers and halves
            default:
                return lambdas(rng);
        }
    };
    long compared = 0, different = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const int w = 1 + int(rng() % 40), h = 1 + int(rng() % 40);
        std::vector<TextureLevel> chain = {random_level(w, h, rng)};
        const Texture texture("t", chain[0]);
        const std::vector<TextureLevel>& levels = texture.levels();
        for (const Wrap ws : kWraps)
            for (const Wrap wt : kWraps)
                for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear})
                    for (const MinFilter min : kMins) {
                        const Sampler s = sampler_of(ws, wt, mag, min);
                        float u[8], v[8], lambda[8];
                        for (int i = 0; i < 8; ++i)
                            u[i] = coordinate(w), v[i] = coordinate(h), lambda[i] = lambda_of();
                        glm::vec4 out[8];
                        sample8(levels, s, u, v, lambda, out);
                        for (int i = 0; i < 8; ++i) {
                            const glm::vec4 one = sample(levels, s, {u[i], v[i]}, lambda[i]);
                            ++compared;
                            if (std::memcmp(&one, &out[i], sizeof one) != 0) {
                                ++different;
                                CAPTURE(w);
                                CAPTURE(h);
                                CAPTURE(u[i]);
                                CAPTURE(v[i]);
                                CAPTURE(lambda[i]);
                                CHECK(out[i] == one);
                            }
                            CHECK(std::isfinite(one.x));
                        }
                    }
    }
    CHECK(compared == 60L * 108 * 8);
    CHECK(different == 0);
}

namespace {

// Whether rgb (count lanes in sample_rgb_lanes()'s layout) holds the colour bits of sample() in
// every lane; counts the channels compared.
void check_rgb_planes(std::span<const TextureLevel> levels, const Sampler& s, const float* u,
                      const float* v, const float* lambda, int count, const float* rgb,
                      long& compared, long& different) {
    for (int i = 0; i < count; ++i) {
        const glm::vec4 one = sample(levels, s, {u[i], v[i]}, lambda[i]);
        for (int c = 0; c < 3; ++c) {
            const float got = rgb[24 * (i / 8) + 8 * c + i % 8];
            ++compared;
            if (std::memcmp(&one[c], &got, sizeof got) != 0) {
                ++different;
                CAPTURE(levels[0].width);
                CAPTURE(levels[0].height);
                CAPTURE(u[i]);
                CAPTURE(v[i]);
                CAPTURE(lambda[i]);
                CHECK(got == one[c]);
            }
        }
    }
}

}  // namespace

TEST_CASE("sample8_rgb and sample_rgb_lanes give the scalar sample's colour bits in every lane") {
    // Sides that are powers of two (where a bilinear REPEAT sample of level 0 takes the short
    // plan) and others; magnified lanes mostly, and positions on both sides of 2^22 texels,
    // where the short plan gives way to the general one. Runs of 8 to 64 lanes, some along a
    // row (neighbours share texels, few wrap: each row's pair of texels read at once) and some
    // at random (most groups hold a lane that wraps or leaves the short plan); lambdas at random
    // or along a slow ramp (one level or one pair of levels in most groups: the short plan).
    std::mt19937 rng(20261223);
    std::uniform_real_distribution<float> near(-3.0f, 3.0f), lambdas(-4.0f, 6.0f);
    const int sides[] = {1, 2, 4, 16, 64, 256, 3, 5, 12, 40};
    long compared = 0, different = 0, lanes = 0, untouched = 0, padded = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const int w = sides[rng() % std::size(sides)], h = sides[rng() % std::size(sides)];
        const Texture texture("t", random_level(w, h, rng));
        const auto coordinate = [&](int n) {
            switch (rng() % 6) {
                case 0:
                    return (float(int(rng() % 200) - 100) + 0.5f) / float(n);  // a texel centre
                case 1:
                    return float(int(rng() % 200) - 100) / float(n);  // a texel edge
                case 2:
                    return 0x1p22f / float(n) * (rng() % 2 ? 1.0f : -1.0f) *
                           (1.0f + near(rng) * 1e-6f);  // about 2^22 texels either way
                case 3:
                    return near(rng) * 1000.0f;
                default:
                    return near(rng);
            }
        };
        for (const Wrap ws : kWraps)
            for (const Wrap wt : kWraps)
                for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear})
                    for (const MinFilter min : kMins) {
                        const Sampler s = sampler_of(ws, wt, mag, min);
                        // A mipmapping sampler on level 0 alone too: then every lambda reads
                        // level 0, which the short plan knows without looking at lambda.
                        const bool base_only = !uses_mipmaps(min) || rng() % 4 == 0;
                        const std::span<const TextureLevel> levels =
                            base_only ? std::span<const TextureLevel>(&texture.base(), 1)
                                      : std::span<const TextureLevel>(texture.levels());
                        for (int round = 0; round < 4; ++round) {
                            // Multiples of eight mostly, any count from 1 to 64 in round 2.
                            const int count =
                                round == 2 ? 1 + int(rng() % 64) : 8 * (1 + int(rng() % 8));
                            float u[64], v[64], lambda[64], rgb[3 * 64];
                            const bool row = round % 2 == 1;
                            const float u0 = near(rng), v0 = near(rng), du = near(rng) * 0.004f;
                            // Lambdas of one level (and its blend with the next) across a
                            // group mostly, from a slow ramp, as a shaded run's: magnified,
                            // minified past the last level, or near an integer or a half.
                            const float ramp[] = {-1.0f, lambdas(rng) + 6.0f, float(rng() % 9),
                                                  float(rng() % 9) + 0.5f};
                            const float lambda0 = ramp[rng() % 4], dl = near(rng) * 0.002f;
                            for (int i = 0; i < count; ++i) {
                                u[i] = row ? u0 + float(i) * du : coordinate(w);
                                v[i] = row ? v0 : coordinate(h);
                                lambda[i] = round == 0 ? lambdas(rng) : lambda0 + float(i) * dl;
                            }
                            if (round == 3) {
                                sample8_rgb(levels, s, u, v, lambda, rgb);
                                check_rgb_planes(levels, s, u, v, lambda, 8, rgb, compared,
                                                 different);
                                lanes += 8;
                                continue;
                            }
                            // A last group of fewer than eight lanes leaves the other
                            // entries as they were.
                            std::fill(std::begin(rgb), std::end(rgb), -7.0f);
                            sample_rgb_lanes(levels, s, u, v, lambda, count, rgb);
                            check_rgb_planes(levels, s, u, v, lambda, count, rgb, compared,
                                             different);
                            for (int i = count; i < (count + 7) / 8 * 8; ++i)
                                for (int c = 0; c < 3; ++c)
                                    untouched += rgb[24 * (i / 8) + 8 * c + i % 8] == -7.0f;
                            padded += 3 * ((count + 7) / 8 * 8 - count);
                            lanes += count;
                        }
                    }
    }
    CHECK(compared == 3 * lanes);
    CHECK(lanes > 40L * 108 * 4 * 8);
    CHECK(padded > 0);
    CHECK(untouched == padded);
    CHECK(different == 0);
}

TEST_CASE("sample_rgb_lanes of a magnified row takes each row's texel pair, wrapping or not") {
    // A 4 x 2 texture of texels (i, 10 j, 100 (i + j), 1): at v = 1/2, half-way between the rows,
    // lanes at u = (i + 1/2 + 1/4) / 4 blend columns i and i + 1 (mod 4) by 1/4 in each row; the
    // last column blends with the first (not the texel after it in memory).
    TextureLevel level;
    level.width = 4, level.height = 2;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i)
            level.texels.push_back({float(i), 10.0f * float(j), 100.0f * float(i + j), 1.0f});
    const Sampler s = sampler_of(Wrap::repeat, Wrap::repeat, MagFilter::linear, MinFilter::linear);
    float u[16], v[16], lambda[16], rgb[48];
    for (int i = 0; i < 16; ++i) {
        // Group 0: columns 0..2 only (no lane wraps); group 1: column 3 too.
        const int column = i < 8 ? i % 3 : 3 - i % 2;
        u[i] = (float(column) + 0.5f + 0.25f) / 4.0f, v[i] = 0.5f, lambda[i] = 0.0f;
    }
    sample_rgb_lanes(std::span(&level, 1), s, u, v, lambda, 16, rgb);
    for (int i = 0; i < 16; ++i) {
        const int column = i < 8 ? i % 3 : 3 - i % 2, next = (column + 1) % 4;
        CAPTURE(i);
        const float* group = rgb + 24 * (i / 8);
        const float red = 0.75f * float(column) + 0.25f * float(next);  // exact: small dyadics
        CHECK(group[i % 8] == red);
        CHECK(group[8 + i % 8] == 5.0f);
        CHECK(group[16 + i % 8] == 100.0f * red + 50.0f);
    }
}

TEST_CASE("sample_rgb_lanes of no levels is 0 in every lane, and only there") {
    float u[16], v[16], lambda[16], rgb[48];
    for (int i = 0; i < 16; ++i) u[i] = v[i] = 0.5f, lambda[i] = 0.0f;
    std::fill(std::begin(rgb), std::end(rgb), 1.0f);
    sample_rgb_lanes({}, Sampler{}, u, v, lambda, 13, rgb);
    for (int k = 0; k < 48; ++k) {
        CAPTURE(k);
        // Group 1 holds lanes 8 .. 12: entries 24 + 8 c + 0 .. 4.
        CHECK(rgb[k] == (k < 24 || (k - 24) % 8 < 5 ? 0.0f : 1.0f));
    }
}

TEST_CASE("where the level of detail does not matter, every lambda samples the same bits") {
    // level_of_detail_matters() is false for LINEAR/LINEAR and NEAREST/NEAREST without mipmaps:
    // the shaders then leave lambda 0 and take no derivatives.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> near(-3.0f, 3.0f), lambdas(-20.0f, 20.0f);
    const TextureLevel level = random_level(13, 8, rng);
    int unaffected = 0;
    for (const MagFilter mag : {MagFilter::nearest, MagFilter::linear})
        for (const MinFilter min : kMins) {
            const Sampler s = sampler_of(Wrap::repeat, Wrap::mirrored_repeat, mag, min);
            if (level_of_detail_matters(s)) {
                CHECK((uses_mipmaps(min) ||
                       (mag == MagFilter::linear) != (min == MinFilter::linear)));
                continue;
            }
            ++unaffected;
            for (int k = 0; k < 2000; ++k) {
                const glm::vec2 uv(near(rng), near(rng));
                const glm::vec4 at_zero = at(level, uv, s, 0.0f);
                for (const float lambda : {lambdas(rng), kInf, -kInf, kNaN}) {
                    const glm::vec4 other = at(level, uv, s, lambda);
                    REQUIRE(std::memcmp(&at_zero, &other, sizeof other) == 0);
                }
            }
        }
    CHECK(unaffected == 2);
}
