#include "raster/texture_sampling.h"

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/simd.h"
#include "raster/detail/lanes.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace baryon::raster {

namespace {

// GL's scale factor rho.
float footprint(glm::vec2 duv_dx, glm::vec2 duv_dy, int width, int height) {
    const float w = float(width), h = float(height);
    const float ux = duv_dx.x * w, vx = duv_dx.y * h, uy = duv_dy.x * w, vy = duv_dy.y * h;
    const float rho_x = std::sqrt(ux * ux + vx * vx), rho_y = std::sqrt(uy * uy + vy * vy);
    // std::max would drop a NaN in the second place; a NaN footprint stays NaN (magnification).
    return rho_x != rho_x || rho_x > rho_y ? rho_x : rho_y;
}

}  // namespace

float level_of_detail(glm::vec2 duv_dx, glm::vec2 duv_dy, int width, int height) {
    return std::log2(footprint(duv_dx, duv_dy, width, height));
}

float sampling_level_of_detail(glm::vec2 duv_dx, glm::vec2 duv_dy, int width, int height) {
    // log2 is positive exactly above 1.
    const float rho = footprint(duv_dx, duv_dy, width, height);
    return rho > 1.0f ? std::log2(rho) : 0.0f;
}

namespace {

// A sample is planned (its level or levels, its texels and their weights) by one template for
// one lane (float) and for eight (Floats), then read by the same scalar code, so that the two
// paths agree bit for bit.

// ---- the vocabulary the planning template is written in -----------------------------------------

BARYON_INLINE float floor_of(float a) {
    return std::floor(a);
}
BARYON_INLINE float ceil_of(float a) {
    return std::ceil(a);
}
BARYON_INLINE float abs_of(float a) {
    return std::fabs(a);
}
BARYON_INLINE float side_of(const float* sides, float d) {
    return sides[int(d)];
}

// Floats in the fast range below are integers of at most 2^23, where the remainder is exact.
constexpr float kExactRange = 0x1p23f;

// t mod p in [0, p) for an integer-valued finite t and an integer p in [1, 32768], exactly: from
// floor(t / p), which can be one off when t / p rounds across an integer (then one step of
// correction); beyond 2^23 by fmod, which is exact but slow.
BARYON_INLINE float modulo_large(float t, float p) {
    const float r = std::fmod(t, p);
    return r < 0.0f ? r + p : r;
}
BARYON_INLINE float modulo(float t, float p) {
    if (!(abs_of(t) < kExactRange)) return modulo_large(t, p);
    float r = t - floor_of(t / p) * p;
    r = r < 0.0f ? r + p : r;
    return r >= p ? r - p : r;
}

#if BARYON_SIMD

// |a| for comparisons (-0 and NaN compare as std::fabs's results do).
BARYON_INLINE Floats abs_of(const Floats& a) {
    return select(a < 0.0f, -a, a);
}
// floor in vector instructions (a lane loop of std::floor stays scalar): below 2^23 the
// truncation, one less where it rounded up; from 2^23 on (and for NaN and the infinities) a
// float is its own floor. A zero takes the sign of `a`, as std::floor's does. Exact, so equal to
// std::floor in every lane.
BARYON_INLINE Floats floor_of(const Floats& a) {
    const FloatMask small = abs_of(a) < kExactRange;
    const Floats inside = select(small, a, Floats(0.0f));
    Floats t = {
        __builtin_convertvector(__builtin_convertvector(inside.v, VectorInts), VectorFloats)};
    t = select(t > inside, t - 1.0f, t);
    t = select(t == 0.0f, a * 0.0f, t);
    return select(small, t, a);
}
// ceil(a) = -floor(-a), exactly, signed zeros included.
BARYON_INLINE Floats ceil_of(const Floats& a) {
    return -floor_of(-a);
}
BARYON_INLINE Floats side_of(const float* sides, const Floats& d) {
    Floats r;
    for (int i = 0; i < kShadeRun; ++i) r.v[i] = sides[int(d.v[i])];
    return r;
}
BARYON_INLINE Floats modulo(const Floats& t, const Floats& p) {
    // Where every lane's t is below 2^23 (so an int holds it exactly) and every period a power
    // of two (a texture's usual size), t mod p is the two's complement t & (p - 1): the one
    // value in [0, p) that the division below also arrives at, found without dividing.
    if (all(abs_of(t) < kExactRange)) {
        const VectorInts ti = __builtin_convertvector(t.v, VectorInts);
        const VectorInts pi = __builtin_convertvector(p.v, VectorInts);
        if (all(FloatMask{(pi & (pi - 1)) == 0}))
            return {__builtin_convertvector(ti & (pi - 1), VectorFloats)};
    }
    Floats r = t - floor_of(t / p) * p;
    r = select(r < 0.0f, r + p, r);
    r = select(r >= p, r - p, r);
    const FloatMask large = !(abs_of(t) < kExactRange);
    if (any(large))
        for (int i = 0; i < kShadeRun; ++i)
            if (large.v[i]) r.v[i] = modulo_large(t.v[i], p.v[i]);
    return r;
}

#endif  // BARYON_SIMD

// ---- planning -----------------------------------------------------------------------------------

// The texels of one axis: i0, i1 (integer-valued) and the weight `a` of i1, for a coordinate `s`
// on a side of `n` texels. NEAREST reads i0 = wrap(floor(s n)); LINEAR i0 = wrap(floor(s n - 1/2)),
// i1 = wrap of the next one, a = frac(s n - 1/2), as GL 4.6 section 8.14.2.
template <class T>
BARYON_INLINE void axis_taps(T s, T n, Wrap wrap, MaskOf<T> linear, T& i0, T& i1, T& a) {
    i0 = i1 = T(0.0f);
    T x = s * n;
    // NaN samples as 0; so does an infinite position (or one s * n overflows) where the texture
    // repeats, while clamping takes it to the edge.
    x = select(x == x, x, T(0.0f));
    if (wrap != Wrap::clamp_to_edge) x = select(abs_of(x) <= FLT_MAX, x, T(0.0f));
    x = x - select(linear, T(0.5f), T(0.0f));
    const T t = floor_of(x);
    a = select(abs_of(x) <= FLT_MAX, x - t, T(0.0f));
    switch (wrap) {
        case Wrap::repeat: {
            const T m = modulo(t, n);
            i0 = m;
            i1 = select(m + 1.0f >= n, T(0.0f), m + 1.0f);
            break;
        }
        case Wrap::mirrored_repeat: {
            // Period 2n: texel m of the first half, 2n - 1 - m of the second (mirrored).
            const T period = n + n, last = period - 1.0f;
            const T m = modulo(t, period);
            const T m1 = select(m + 1.0f >= period, T(0.0f), m + 1.0f);
            i0 = select(m < n, m, last - m);
            i1 = select(m1 < n, m1, last - m1);
            break;
        }
        case Wrap::clamp_to_edge: {
            // Clamped to [-1, n] first, so that the next texel is still exact for huge t.
            const T c = select(t < -1.0f, T(-1.0f), select(t > n, n, t));
            const T c1 = c + 1.0f, top = n - 1.0f;
            i0 = select(c < 0.0f, T(0.0f), select(c > top, top, c));
            i1 = select(c1 < 0.0f, T(0.0f), select(c1 > top, top, c1));
            break;
        }
    }
}

// The level(s) for lambda: d1, d2 (integer-valued), the weight f of d2, whether the texels are
// filtered linearly and whether two levels are blended.
template <class T>
BARYON_INLINE void choose_levels(T lambda, const Sampler& sampler, float q, T& d1, T& d2, T& f,
                                 MaskOf<T>& linear, MaskOf<T>& two) {
    const MaskOf<T> magnify = !(lambda > 0.0f);
    const bool mag_linear = sampler.mag == MagFilter::linear;
    const auto with = [&](bool min_linear) {
        linear = select(magnify, T(mag_linear ? 1.0f : 0.0f), T(min_linear ? 1.0f : 0.0f)) > 0.0f;
    };
    d1 = T(0.0f), d2 = T(0.0f), f = T(0.0f);
    two = T(0.0f) > 0.0f;
    linear = two;
    switch (sampler.min) {
        case MinFilter::nearest:
        case MinFilter::linear:
            with(sampler.min == MinFilter::linear);
            break;
        case MinFilter::nearest_mipmap_nearest:
        case MinFilter::linear_mipmap_nearest: {
            with(sampler.min == MinFilter::linear_mipmap_nearest);
            // GL's nearest level: 0 up to 1/2, then ceil(lambda + 1/2) - 1, q past q + 1/2.
            const T d = select(lambda <= 0.5f, T(0.0f),
                               select(lambda > q + 0.5f, T(q), ceil_of(lambda + 0.5f) - 1.0f));
            d1 = select(magnify, T(0.0f), d);
            d2 = d1;
            break;
        }
        case MinFilter::nearest_mipmap_linear:
        case MinFilter::linear_mipmap_linear: {
            with(sampler.min == MinFilter::linear_mipmap_linear);
            const MaskOf<T> one = magnify | (lambda >= q);
            const T below = floor_of(select(one, T(0.0f), lambda));
            d1 = select(magnify, T(0.0f), select(lambda >= q, T(q), below));
            d2 = select(one, d1, below + 1.0f);
            f = select(one, T(0.0f), lambda - below);
            two = !one;
            break;
        }
    }
}

// Integer lanes: the conversion of an integer-valued float (exact: every value converted here is
// a texel index or a level below 2^15).
BARYON_INLINE int to_int(float a) {
    return int(a);
}
#if BARYON_SIMD
// In a struct, as Floats: one ABI for the AVX2 and the baseline clone.
struct Ints {
    VectorInts v;
};
BARYON_INLINE Ints operator+(const Ints& a, const Ints& b) {
    return {a.v + b.v};
}
BARYON_INLINE Ints operator*(const Ints& a, const Ints& b) {
    return {a.v * b.v};
}
BARYON_INLINE Ints to_int(const Floats& a) {
    return {__builtin_convertvector(a.v, VectorInts)};
}
#endif
template <class T>
using IntsOf = decltype(to_int(T{}));

// The plan of one sample, every field as T (or its integers): per level, the level, the offsets
// of the four texels in it and their weights; the weights of the two levels; whether the texels
// are filtered linearly (else only o00 is read) and whether two levels are blended.
template <class T>
struct PlanOf {
    IntsOf<T> level[2], o00[2], o10[2], o01[2], o11[2];
    T w00[2], w10[2], w01[2], w11[2], f, g;
    MaskOf<T> linear, two;
};

template <class T>
BARYON_INLINE void plan(const float* widths, const float* heights, float q, const Sampler& sampler,
                        T u, T v, T lambda, PlanOf<T>& p) {
    // One level (q = 0): every lane's d is 0 whatever lambda, so the sides are level 0's.
    const auto side = [q](const float* sides, const T& d) {
        return q == 0.0f ? T(sides[0]) : side_of(sides, d);
    };
    T d[2];
    choose_levels(lambda, sampler, q, d[0], d[1], p.f, p.linear, p.two);
    p.g = 1.0f - p.f;
    for (int k = 0; k < 2; ++k) {
        if (k == 1 && !any(p.two)) {
            p.level[1] = p.level[0], p.o00[1] = p.o00[0], p.o10[1] = p.o10[0];
            p.o01[1] = p.o01[0], p.o11[1] = p.o11[0], p.w00[1] = p.w00[0];
            p.w10[1] = p.w10[0], p.w01[1] = p.w01[0], p.w11[1] = p.w11[0];
            break;
        }
        const T w = side(widths, d[k]);
        T x0, x1, ax, y0, y1, ay;
        axis_taps(u, w, sampler.wrap_s, p.linear, x0, x1, ax);
        axis_taps(v, side(heights, d[k]), sampler.wrap_t, p.linear, y0, y1, ay);
        // Offsets in integers: a row times the width reaches 2^28, past a float's exact range.
        const IntsOf<T> row0 = to_int(y0) * to_int(w), row1 = to_int(y1) * to_int(w);
        const IntsOf<T> column0 = to_int(x0), column1 = to_int(x1);
        p.level[k] = to_int(d[k]);
        p.o00[k] = row0 + column0, p.o10[k] = row0 + column1;
        p.o01[k] = row1 + column0, p.o11[k] = row1 + column1;
        // GL's weights: (1 - a)(1 - b) t00 + a (1 - b) t10 + (1 - a) b t01 + a b t11.
        const T bx = 1.0f - ax, by = 1.0f - ay;
        p.w00[k] = bx * by, p.w10[k] = ax * by, p.w01[k] = bx * ay, p.w11[k] = ax * ay;
    }
}

// ---- reading the texels -------------------------------------------------------------------------

// The texels of every level, and their sides as floats for the planning template; a chain has
// at most 15 levels.
struct Chain {
    const glm::vec4* texels[16];
    float widths[16], heights[16];
    float q;
    explicit Chain(std::span<const TextureLevel> levels) {
        const std::size_t n = levels.size() < 16 ? levels.size() : 16;
        for (std::size_t k = 0; k < n; ++k) {
            texels[k] = levels[k].texels.data();
            widths[k] = float(levels[k].width), heights[k] = float(levels[k].height);
        }
        q = float(n - 1);
    }
};

// Lane i of a plan (for one lane, T = float, i is 0 and ignored).
BARYON_INLINE float lane_of(float a, int) {
    return a;
}
BARYON_INLINE int lane_of(int a, int) {
    return a;
}
BARYON_INLINE bool lane_of(bool a, int) {
    return a;
}
#if BARYON_SIMD
BARYON_INLINE float lane_of(const Floats& a, int i) {
    return a.v[i];
}
BARYON_INLINE int lane_of(const Ints& a, int i) {
    return a.v[i];
}
BARYON_INLINE bool lane_of(const FloatMask& a, int i) {
    return a.v[i] != 0;
}
#endif

template <class T>
BARYON_INLINE glm::vec4 read_level(const Chain& chain, const PlanOf<T>& p, int k, bool linear,
                                   int i) {
    const glm::vec4* t = chain.texels[lane_of(p.level[k], i)];
    if (!linear) return t[lane_of(p.o00[k], i)];
    return ((t[lane_of(p.o00[k], i)] * lane_of(p.w00[k], i) +
             t[lane_of(p.o10[k], i)] * lane_of(p.w10[k], i)) +
            t[lane_of(p.o01[k], i)] * lane_of(p.w01[k], i)) +
           t[lane_of(p.o11[k], i)] * lane_of(p.w11[k], i);
}

template <class T>
BARYON_INLINE glm::vec4 read(const Chain& chain, const PlanOf<T>& p, int i) {
    const bool linear = lane_of(p.linear, i);
    const glm::vec4 first = read_level(chain, p, 0, linear, i);
    if (!lane_of(p.two, i)) return first;
    return first * lane_of(p.g, i) + read_level(chain, p, 1, linear, i) * lane_of(p.f, i);
}

}  // namespace

// Cloned too: on the baseline x86-64 target std::floor is a call into libm, with AVX2 one
// instruction; both clones give the same bits.
BARYON_TARGET_CLONES glm::vec4 sample(std::span<const TextureLevel> levels, const Sampler& sampler,
                                      glm::vec2 uv, float lambda) {
    if (levels.empty()) return glm::vec4(0.0f);
    const Chain chain(levels);
    PlanOf<float> p;
    plan<float>(chain.widths, chain.heights, chain.q, sampler, uv.x, uv.y, lambda, p);
    return read(chain, p, 0);
}

glm::vec4 sample(const Texture& texture, const Sampler& sampler, glm::vec2 uv, float lambda) {
    if (uses_mipmaps(sampler.min)) return sample(texture.levels(), sampler, uv, lambda);
    return sample(std::span(&texture.base(), 1), sampler, uv, lambda);
}

namespace {

// Where sample_rgb_lanes() puts channel c of lane i of a run.
constexpr int rgb_index(int i, int c) {
    return 3 * kSampleLanes * (i / kSampleLanes) + kSampleLanes * c + i % kSampleLanes;
}

}  // namespace

#if BARYON_SIMD

BARYON_TARGET_CLONES void sample8(std::span<const TextureLevel> levels, const Sampler& sampler,
                                  const float* u, const float* v, const float* lambda,
                                  glm::vec4* out) {
    if (levels.empty()) {
        for (int i = 0; i < kSampleLanes; ++i) out[i] = glm::vec4(0.0f);
        return;
    }
    const Chain chain(levels);
    PlanOf<Floats> p;
    plan<Floats>(chain.widths, chain.heights, chain.q, sampler, Floats::load(u), Floats::load(v),
                 Floats::load(lambda), p);
    for (int i = 0; i < kSampleLanes; ++i) out[i] = read(chain, p, i);
}

namespace {

// Each lane's texel by its byte offset in a level, found in vector lanes: a texel is 16 bytes
// and a level holds at most kMaxTextureSize^2 = 2^28 of them, so an offset fits 32 bits
// unsigned, and a lane taken out of the register (vmovd, vpextrd) is already the 64-bit offset
// (an int lane would be sign-extended and scaled there).
using VectorUInts =
    std::uint32_t __attribute__((vector_size(kSampleLanes * sizeof(std::uint32_t))));
struct ByteOffsets {  // in a struct, as Ints: one ABI for the AVX2 and the baseline code
    VectorUInts v;
};
BARYON_INLINE ByteOffsets byte_offsets(const Ints& texels) {
    return {VectorUInts(texels.v) << 4};
}
static_assert(sizeof(glm::vec4) == 16 && std::uint64_t(kMaxTextureSize) * kMaxTextureSize * 16 <=
                                             std::uint64_t(UINT32_MAX) + 1);

// Lane i's texel at byte offset `byte`: in the one level of every lane, or in lane i's own level.
BARYON_INLINE const glm::vec4* texel_at(const glm::vec4* base, int, std::uint32_t byte) {
    return reinterpret_cast<const glm::vec4*>(reinterpret_cast<const char*>(base) + byte);
}
BARYON_INLINE const glm::vec4* texel_at(const glm::vec4* const* bases, int i, std::uint32_t byte) {
    return texel_at(bases[i], i, byte);
}

// Where the texels are read with AVX2 intrinsics: GCC on x86-64 (as core/simd.h's clones), in a
// function of its own picked when the CPU has AVX2. The compiler, left to itself, splits the
// transposition below into loads of single channels, three times as many loads.
#if BARYON_AVX2_FUNCTIONS

// texels_lanes() by AVX2: each texel one 16-byte load, lanes i and i + 4 into the halves of one
// register, then a 4 x 4 transposition within the halves. Moves bits only.
// Lane i's texel is at(i) (texel_at() of its base and offset).
// The 4 x 4 transposition within the halves of q[0..3]: the red, green and blue of the four
// texels (r_k g_k b_k a_k | R_k G_k B_k A_k) as (r_0 .. r_3 | R_0 .. R_3) and so on.
__attribute__((target("avx2"))) inline void transpose_avx2(const __m256* q, __m256& r, __m256& g,
                                                           __m256& b) {
    const __m256d rg01 = _mm256_castps_pd(_mm256_unpacklo_ps(q[0], q[1]));  // r0 r1 g0 g1 | ..
    const __m256d ba01 = _mm256_castps_pd(_mm256_unpackhi_ps(q[0], q[1]));  // b0 b1 a0 a1 | ..
    const __m256d rg23 = _mm256_castps_pd(_mm256_unpacklo_ps(q[2], q[3]));
    const __m256d ba23 = _mm256_castps_pd(_mm256_unpackhi_ps(q[2], q[3]));
    r = _mm256_castpd_ps(_mm256_unpacklo_pd(rg01, rg23));
    g = _mm256_castpd_ps(_mm256_unpackhi_pd(rg01, rg23));
    b = _mm256_castpd_ps(_mm256_unpacklo_pd(ba01, ba23));
}
BARYON_INLINE const float* floats_of(const glm::vec4* t) {
    return reinterpret_cast<const float*>(t);
}
template <class At>
__attribute__((target("avx2"))) inline void texels_avx2(const At& at, Vec3<Floats>& out) {
    __m256 q[4], r, g, b;
    for (int i = 0; i < 4; ++i)
        q[i] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(floats_of(at(i)))),
                                    _mm_loadu_ps(floats_of(at(i + 4))), 1);
    // q[i] = (r_i g_i b_i a_i | r_i+4 g_i+4 b_i+4 a_i+4).
    transpose_avx2(q, r, g, b);
    out.x.v = VectorFloats(r), out.y.v = VectorFloats(g), out.z.v = VectorFloats(b);
}
// texel_pairs_lanes() by AVX2: each lane's texel and the next one in memory by one 32-byte load,
// lanes 0..3 and 4..7 transposed within the halves, then the halves regrouped. Moves bits only.
template <class At>
__attribute__((target("avx2"))) inline void texel_pairs_avx2(const At& at, Vec3<Floats>& first,
                                                             Vec3<Floats>& next) {
    __m256 q[8], c[2][3];
    for (int i = 0; i < 8; ++i) q[i] = _mm256_loadu_ps(floats_of(at(i)));
    // q[i] = (lane i's texel | its next); c[h][channel] = (lanes 4h .. 4h + 3 | their next).
    transpose_avx2(q, c[0][0], c[0][1], c[0][2]);
    transpose_avx2(q + 4, c[1][0], c[1][1], c[1][2]);
    Floats* const firsts[3] = {&first.x, &first.y, &first.z};
    Floats* const nexts[3] = {&next.x, &next.y, &next.z};
    for (int k = 0; k < 3; ++k) {
        firsts[k]->v = VectorFloats(_mm256_permute2f128_ps(c[0][k], c[1][k], 0x20));
        nexts[k]->v = VectorFloats(_mm256_permute2f128_ps(c[0][k], c[1][k], 0x31));
    }
}
// floor_of() by one instruction (vroundps rounds toward -inf exactly, -0 and all).
__attribute__((target("avx2"))) inline void floor_avx2(const Floats& a, Floats& out) {
    out.v = VectorFloats(_mm256_floor_ps(__m256(a.v)));
}
// The lanes of a mask (each all ones or zero) as eight bits, by one vmovmskps.
__attribute__((target("avx2"))) inline int mask_bits_avx2(const FloatMask& m) {
    return _mm256_movemask_ps(_mm256_castsi256_ps(__m256i(m.v)));
}
#endif

// all() and any(), or the same by AVX2 (the generic ones OR the lanes as four 64-bit words, eight
// instructions where vmovmskps and a compare are two).
template <bool kAvx2>
BARYON_INLINE bool all_lanes(const FloatMask& m) {
#if BARYON_AVX2_FUNCTIONS
    if constexpr (kAvx2) return mask_bits_avx2(m) == 0xff;
#endif
    return all(m);
}
template <bool kAvx2>
BARYON_INLINE bool any_lanes(const FloatMask& m) {
#if BARYON_AVX2_FUNCTIONS
    if constexpr (kAvx2) return mask_bits_avx2(m) != 0;
#endif
    return any(m);
}

// floor_of(), or the same by AVX2.
template <bool kAvx2>
BARYON_INLINE Floats floor_lanes(const Floats& a) {
#if BARYON_AVX2_FUNCTIONS
    if constexpr (kAvx2) {
        Floats out;
        floor_avx2(a, out);
        return out;
    }
#endif
    return floor_of(a);
}

// The red, green and blue of each lane's texel at offset o (lane i: o.v[i]).
template <bool kAvx2, class Base>
BARYON_INLINE Vec3<Floats> texels_lanes(const Base& base, const Ints& o) {
    const ByteOffsets bytes = byte_offsets(o);
    const auto at = [&](int i) { return texel_at(base, i, bytes.v[i]); };
    Vec3<Floats> out;
#if BARYON_AVX2_FUNCTIONS
    if constexpr (kAvx2) {
        texels_avx2(at, out);
        return out;
    }
#endif
    for (int i = 0; i < kSampleLanes; ++i) set_lane(out, i, glm::vec3(*at(i)));
    return out;
}

// Each lane's texel at offset o of `base` (first) and the texel after it (next).
template <bool kAvx2>
BARYON_INLINE void texel_pairs_lanes(const glm::vec4* base, const Ints& o, Vec3<Floats>& first,
                                     Vec3<Floats>& next) {
    const ByteOffsets bytes = byte_offsets(o);
    const auto at = [&](int i) { return texel_at(base, i, bytes.v[i]); };
#if BARYON_AVX2_FUNCTIONS
    if constexpr (kAvx2) return texel_pairs_avx2(at, first, next);
#endif
    for (int i = 0; i < kSampleLanes; ++i) {
        set_lane(first, i, glm::vec3(at(i)[0]));
        set_lane(next, i, glm::vec3(at(i)[1]));
    }
}

// The bilinear blend of the four texels, t00 .. t11, per channel in glm's order.
BARYON_INLINE Vec3<Floats> blend_lanes(const PlanOf<Floats>& p, int k, const Vec3<Floats>& t00,
                                       const Vec3<Floats>& t10, const Vec3<Floats>& t01,
                                       const Vec3<Floats>& t11) {
    const auto blend = [&](const Floats& a, const Floats& b, const Floats& c, const Floats& d) {
        return ((a * p.w00[k] + b * p.w10[k]) + c * p.w01[k]) + d * p.w11[k];
    };
    return {blend(t00.x, t10.x, t01.x, t11.x), blend(t00.y, t10.y, t01.y, t11.y),
            blend(t00.z, t10.z, t01.z, t11.z)};
}

// GL's bilinear blend of the four texels of level k, per channel in glm's order
// ((t00 w00 + t10 w10) + t01 w01) + t11 w11.
template <bool kAvx2, class Base>
BARYON_INLINE Vec3<Floats> bilinear_lanes(const Base& base, const PlanOf<Floats>& p, int k,
                                          const Vec3<Floats>& t00) {
    const Vec3<Floats> t10 = texels_lanes<kAvx2>(base, p.o10[k]),
                       t01 = texels_lanes<kAvx2>(base, p.o01[k]),
                       t11 = texels_lanes<kAvx2>(base, p.o11[k]);
    return blend_lanes(p, k, t00, t10, t01, t11);
}

// read_level() in lanes: the texel at o00, or the bilinear blend where p.linear.
template <bool kAvx2, class Base>
BARYON_INLINE Vec3<Floats> read_level_lanes(const Base& base, const PlanOf<Floats>& p, int k) {
    const Vec3<Floats> t00 = texels_lanes<kAvx2>(base, p.o00[k]);
    if (!any(p.linear)) return t00;
    return select(p.linear, bilinear_lanes<kAvx2>(base, p, k, t00), t00);
}

template <bool kAvx2>
BARYON_INLINE Vec3<Floats> read_level_lanes(const Chain& chain, bool one_level,
                                            const PlanOf<Floats>& p, int k) {
    if (one_level) return read_level_lanes<kAvx2>(chain.texels[0], p, k);
    const glm::vec4* bases[kSampleLanes];
    for (int i = 0; i < kSampleLanes; ++i) bases[i] = chain.texels[p.level[k].v[i]];
    return read_level_lanes<kAvx2>(bases, p, k);
}

// The three channels to rgb's planes.
BARYON_INLINE void store_planes(const Vec3<Floats>& c, float* rgb) {
    std::memcpy(rgb, &c.x.v, sizeof c.x.v);
    std::memcpy(rgb + kSampleLanes, &c.y.v, sizeof c.y.v);
    std::memcpy(rgb + 2 * kSampleLanes, &c.z.v, sizeof c.z.v);
}

// A level as the short plan (short_group()) reads it.
struct ShortLevel {
    const glm::vec4* texels;
    int width, height;
    float float_width, float_height;
    explicit ShortLevel(const TextureLevel& l)
        : texels(l.texels.data()),
          width(l.width),
          height(l.height),
          float_width(float(l.width)),
          float_height(float(l.height)) {}
    // Sides that are powers of two, where the wrap is t & (n - 1).
    bool powers_of_two() const {
        return (width & (width - 1)) == 0 && (height & (height - 1)) == 0;
    }
};

// What sample_rgb_lanes() decides once for all its groups, from the levels and the sampler.
struct RgbCall {
    std::span<const TextureLevel> levels;
    const Sampler& sampler;
    float q;  // the chain's last level (Chain holds at most 16)
    // REPEAT on both axes: the short plan may apply.
    bool repeat;
    // Every lambda plans level 0 bilinearly (choose_levels() gives linear, d1 = 0 and no
    // second level in every lane): LINEAR both ways, or a linear mipmap filter on one level
    // (q = 0), where GL's level is 0 for every lambda. Then lambda is not looked at.
    bool any_lambda;
    ShortLevel base;  // level 0
    bool base_powers_of_two;
    RgbCall(std::span<const TextureLevel> l, const Sampler& s)
        : levels(l),
          sampler(s),
          q(float((l.size() < 16 ? l.size() : 16) - 1)),
          repeat(s.wrap_s == Wrap::repeat && s.wrap_t == Wrap::repeat),
          base(l[0]),
          base_powers_of_two(base.powers_of_two()) {
        const bool min_linear = s.min == MinFilter::linear ||
                                (q == 0.0f && (s.min == MinFilter::linear_mipmap_nearest ||
                                               s.min == MinFilter::linear_mipmap_linear));
        any_lambda = s.mag == MagFilter::linear && min_linear;
    }
};

// The short plan's taps in level k of p for one level `l` whose sides are powers of two: the
// same numbers as plan() (each step is one of axis_taps() with its selects decided: floor_of()
// is exact in its fast range and the wrap is t & (n - 1)); false, and nothing planned, where a
// lane's texel position |u W| or |v H| is 2^22 or more (or NaN). `inside`: no lane's four texels
// wrap around an edge, so that t10 follows t00 in memory and t01, t11 are one row further on.
template <bool kAvx2>
BARYON_INLINE bool short_taps(const ShortLevel& l, const Floats& u, const Floats& v,
                              PlanOf<Floats>& p, int k, bool& inside) {
    const int width = l.width, height = l.height;
    const Floats x = u * l.float_width, y = v * l.float_height;
    // |x| by its sign bit cleared: one instruction, and the same comparison as abs_of()'s (a NaN
    // stays NaN and fails it).
    const auto magnitude = [](const Floats& a) {
        return Floats{VectorFloats(VectorInts(a.v) & 0x7fffffff)};
    };
    constexpr float kFast = 0x1p22f;
    if (!all_lanes<kAvx2>((magnitude(x) < kFast) & (magnitude(y) < kFast))) return false;
    const auto taps = [](const Floats& position, int n, Ints& i0, Ints& i1, Floats& a) {
        const Floats shifted = position - 0.5f;
        const Floats t = floor_lanes<kAvx2>(shifted);
        a = shifted - t;
        i0 = {to_int(t).v & (n - 1)};
        i1 = {(i0.v + 1) & (n - 1)};
    };
    Ints x0, x1, y0, y1;
    Floats ax, ay;
    taps(x, width, x0, x1, ax);
    taps(y, height, y0, y1, ay);
    const Ints row0{y0.v * width}, row1{y1.v * width};
    p.o00[k] = row0 + x0, p.o10[k] = row0 + x1, p.o01[k] = row1 + x0, p.o11[k] = row1 + x1;
    const Floats bx = 1.0f - ax, by = 1.0f - ay;
    p.w00[k] = bx * by, p.w10[k] = ax * by, p.w01[k] = bx * ay, p.w11[k] = ax * ay;
    inside = all_lanes<kAvx2>(FloatMask{(x1.v != 0) & (y1.v != 0)});
    return true;
}

// Level k of a short plan read: where no lane wraps, each row's two texels by one load per lane.
template <bool kAvx2>
BARYON_INLINE Vec3<Floats> short_level_rgb(const ShortLevel& l, const PlanOf<Floats>& p, int k,
                                           bool inside) {
    if (!inside)
        return bilinear_lanes<kAvx2>(l.texels, p, k, texels_lanes<kAvx2>(l.texels, p.o00[k]));
    Vec3<Floats> t00, t10, t01, t11;
    texel_pairs_lanes<kAvx2>(l.texels, p.o00[k], t00, t10);
    texel_pairs_lanes<kAvx2>(l.texels + l.width, p.o00[k], t01, t11);
    return blend_lanes(p, k, t00, t10, t01, t11);
}

// One group by the short plan, into `out`, where it applies (else false, nothing written): under
// REPEAT, every lane filters linearly in one and the same level d, or blends the same two, d and
// d + 1 (a magnified texture: level 0; a minified one, mostly), whose sides are powers of two.
// choose_levels() decides, as in plan(), and read()'s blend follows: first g + second f.
template <bool kAvx2>
BARYON_INLINE bool short_group(const RgbCall& call, const float* u, const float* v,
                               const float* lambda, float* out) {
    const Floats su = Floats::load(u), sv = Floats::load(v);
    PlanOf<Floats> p;
    bool inside[2];
    if (call.any_lambda) {
        if (!call.base_powers_of_two || !short_taps<kAvx2>(call.base, su, sv, p, 0, inside[0]))
            return false;
        store_planes(short_level_rgb<kAvx2>(call.base, p, 0, inside[0]), out);
        return true;
    }
    Floats d1, d2;
    FloatMask linear, two;
    choose_levels(Floats::load(lambda), call.sampler, call.q, d1, d2, p.f, linear, two);
    const float d = d1.v[0];
    const bool blend = any_lanes<kAvx2>(two);
    if (!all_lanes<kAvx2>(linear) || (blend && !all_lanes<kAvx2>(two)) || any_lanes<kAvx2>(d1 != d))
        return false;
    const ShortLevel first(call.levels[std::size_t(d)]);
    if (!first.powers_of_two() || !short_taps<kAvx2>(first, su, sv, p, 0, inside[0])) return false;
    if (!blend) {
        store_planes(short_level_rgb<kAvx2>(first, p, 0, inside[0]), out);
        return true;
    }
    // Every lane blends d and d + 1 (d2 = d1 + 1 where two levels are blended).
    const ShortLevel second(call.levels[std::size_t(d) + 1]);
    if (!second.powers_of_two() || !short_taps<kAvx2>(second, su, sv, p, 1, inside[1]))
        return false;
    const Vec3<Floats> c = short_level_rgb<kAvx2>(first, p, 0, inside[0]),
                       s = short_level_rgb<kAvx2>(second, p, 1, inside[1]);
    const Floats g = 1.0f - p.f;
    store_planes({c.x * g + s.x * p.f, c.y * g + s.y * p.f, c.z * g + s.z * p.f}, out);
    return true;
}

// One group by the general plan (a Chain, plan(), one or two levels read in lanes).
template <bool kAvx2>
BARYON_INLINE void general_rgb_lanes(std::span<const TextureLevel> levels, const Sampler& sampler,
                                     const float* u, const float* v, const float* lambda,
                                     float* rgb) {
    const Chain chain(levels);
    PlanOf<Floats> p;
    plan<Floats>(chain.widths, chain.heights, chain.q, sampler, Floats::load(u), Floats::load(v),
                 Floats::load(lambda), p);
    const bool one_level = levels.size() == 1;
    Vec3<Floats> c = read_level_lanes<kAvx2>(chain, one_level, p, 0);
    // read(): (first g + second f) per channel where two levels blend, else the first.
    if (any(p.two)) {
        const Vec3<Floats> second = read_level_lanes<kAvx2>(chain, one_level, p, 1);
        c = select(p.two,
                   Vec3<Floats>{c.x * p.g + second.x * p.f, c.y * p.g + second.y * p.f,
                                c.z * p.g + second.z * p.f},
                   c);
    }
    store_planes(c, rgb);
}

// The general plan out of line, so that the loop over the groups stays short; for each target.
__attribute__((noinline)) void general_rgb_baseline(std::span<const TextureLevel> levels,
                                                    const Sampler& sampler, const float* u,
                                                    const float* v, const float* lambda,
                                                    float* rgb) {
    general_rgb_lanes<false>(levels, sampler, u, v, lambda, rgb);
}
#if BARYON_AVX2_FUNCTIONS
// Flattened: every helper inlined into this AVX2 function (texels_avx2() too, which a caller
// compiled for the baseline could not inline).
__attribute__((target("avx2"), flatten, noinline)) void general_rgb_avx2(
    std::span<const TextureLevel> levels, const Sampler& sampler, const float* u, const float* v,
    const float* lambda, float* rgb) {
    general_rgb_lanes<true>(levels, sampler, u, v, lambda, rgb);
}
#endif

template <bool kAvx2>
BARYON_INLINE void general_rgb(std::span<const TextureLevel> levels, const Sampler& sampler,
                               const float* u, const float* v, const float* lambda, float* rgb) {
#if BARYON_AVX2_FUNCTIONS
    if constexpr (kAvx2) return general_rgb_avx2(levels, sampler, u, v, lambda, rgb);
#endif
    general_rgb_baseline(levels, sampler, u, v, lambda, rgb);
}

// sample_rgb_lanes() for one target: AVX2 intrinsics for the texels or none.
template <bool kAvx2>
BARYON_INLINE void rgb_groups(std::span<const TextureLevel> levels, const Sampler& sampler,
                              const float* u, const float* v, const float* lambda, int count,
                              float* rgb) {
    if (levels.empty()) {
        for (int i = 0; i < 3 * count; ++i) rgb[i] = 0.0f;
        return;
    }
    const RgbCall call(levels, sampler);
    for (int g = 0; g < count; g += kSampleLanes) {
        const float *gu = u + g, *gv = v + g, *glambda = lambda + g;
        float* out = rgb + 3 * g;
        if (!call.repeat || !short_group<kAvx2>(call, gu, gv, glambda, out))
            general_rgb<kAvx2>(levels, sampler, gu, gv, glambda, out);
    }
}

// Each target's loop out of line, so that sample_rgb_lanes() is only the choice between them.
__attribute__((noinline)) void rgb_groups_baseline(std::span<const TextureLevel> levels,
                                                   const Sampler& sampler, const float* u,
                                                   const float* v, const float* lambda, int count,
                                                   float* rgb) {
    rgb_groups<false>(levels, sampler, u, v, lambda, count, rgb);
}
#if BARYON_AVX2_FUNCTIONS
__attribute__((target("avx2"), flatten, noinline)) void rgb_groups_avx2(
    std::span<const TextureLevel> levels, const Sampler& sampler, const float* u, const float* v,
    const float* lambda, int count, float* rgb) {
    rgb_groups<true>(levels, sampler, u, v, lambda, count, rgb);
}
#endif

// rgb_groups() for the CPU's target; count a multiple of eight.
void rgb_groups_here(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
                     const float* v, const float* lambda, int count, float* rgb) {
#if BARYON_AVX2_FUNCTIONS
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) return rgb_groups_avx2(levels, sampler, u, v, lambda, count, rgb);
#endif
    rgb_groups_baseline(levels, sampler, u, v, lambda, count, rgb);
}

}  // namespace

void sample_rgb_lanes(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
                      const float* v, const float* lambda, int count, float* rgb) {
    const int full = count > 0 ? count - count % kSampleLanes : 0;
    rgb_groups_here(levels, sampler, u, v, lambda, full, rgb);
    if (full == count || count < 0) return;
    // The last lanes of a run that is not a multiple of eight, padded with the last one.
    float pu[kSampleLanes], pv[kSampleLanes], plambda[kSampleLanes], planes[3 * kSampleLanes];
    for (int i = 0; i < kSampleLanes; ++i) {
        const int from = full + i < count ? full + i : count - 1;
        pu[i] = u[from], pv[i] = v[from], plambda[i] = lambda[from];
    }
    rgb_groups_here(levels, sampler, pu, pv, plambda, kSampleLanes, planes);
    for (int i = full; i < count; ++i)
        for (int c = 0; c < 3; ++c) rgb[rgb_index(i, c)] = planes[kSampleLanes * c + i - full];
}

void sample8_rgb(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
                 const float* v, const float* lambda, float* rgb) {
    rgb_groups_here(levels, sampler, u, v, lambda, kSampleLanes, rgb);
}

#else

void sample8(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
             const float* v, const float* lambda, glm::vec4* out) {
    for (int i = 0; i < kSampleLanes; ++i)
        out[i] = sample(levels, sampler, {u[i], v[i]}, lambda[i]);
}

void sample_rgb_lanes(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
                      const float* v, const float* lambda, int count, float* rgb) {
    for (int i = 0; i < count; ++i) {
        const glm::vec4 c = sample(levels, sampler, {u[i], v[i]}, lambda[i]);
        for (int k = 0; k < 3; ++k) rgb[rgb_index(i, k)] = c[k];
    }
}

void sample8_rgb(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
                 const float* v, const float* lambda, float* rgb) {
    sample_rgb_lanes(levels, sampler, u, v, lambda, kSampleLanes, rgb);
}

#endif  // BARYON_SIMD

}  // namespace baryon::raster
