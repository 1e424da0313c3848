#include "raster/texture_sampling.h"

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "core/simd.h"
#include "raster/detail/lanes.h"

namespace baryon::raster {

float level_of_detail(glm::vec2 duv_dx, glm::vec2 duv_dy, int width, int height) {
    const float w = float(width), h = float(height);
    const float ux = duv_dx.x * w, vx = duv_dx.y * h, uy = duv_dy.x * w, vy = duv_dy.y * h;
    const float rho_x = std::sqrt(ux * ux + vx * vx), rho_y = std::sqrt(uy * uy + vy * vy);
    // std::max would drop a NaN in the second place; a NaN footprint stays NaN (magnification).
    const float rho = rho_x != rho_x || rho_x > rho_y ? rho_x : rho_y;
    return std::log2(rho);
}

namespace {

// How one sample reads the texture, once its level(s) and texels are chosen: for each of up to
// two levels the texel columns x0, x1 and rows y0, y1 and the weights of x1 and y1; `f` the
// weight of the second level. Planned by the same template for one lane (float) and for eight
// (Floats), then read by the same scalar code, so that the two paths agree bit for bit.
struct LevelTaps {
    int level, x0, x1, y0, y1;
    float ax, ay;
};
struct Plan {
    LevelTaps taps[2];
    float f;
    bool linear, two;
};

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

BARYON_INLINE Floats floor_of(const Floats& a) {
    Floats r = a;
    for (int i = 0; i < kShadeRun; ++i) r.v[i] = std::floor(r.v[i]);
    return r;
}
BARYON_INLINE Floats ceil_of(const Floats& a) {
    Floats r = a;
    for (int i = 0; i < kShadeRun; ++i) r.v[i] = std::ceil(r.v[i]);
    return r;
}
BARYON_INLINE Floats abs_of(const Floats& a) {
    Floats r = a;
    for (int i = 0; i < kShadeRun; ++i) r.v[i] = std::fabs(r.v[i]);
    return r;
}
BARYON_INLINE Floats side_of(const float* sides, const Floats& d) {
    Floats r;
    for (int i = 0; i < kShadeRun; ++i) r.v[i] = sides[int(d.v[i])];
    return r;
}
BARYON_INLINE Floats modulo(const Floats& t, const Floats& p) {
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

// The plan of one sample, every field as T; sides[k] are the width and height of level k.
template <class T>
struct PlanOf {
    T d[2], x0[2], x1[2], y0[2], y1[2], ax[2], ay[2], f;
    MaskOf<T> linear, two;
};

template <class T>
BARYON_INLINE void plan(const float* widths, const float* heights, float q, const Sampler& sampler,
                        T u, T v, T lambda, PlanOf<T>& p) {
    choose_levels(lambda, sampler, q, p.d[0], p.d[1], p.f, p.linear, p.two);
    for (int k = 0; k < 2; ++k) {
        if (k == 1 && !any(p.two)) {
            p.d[1] = p.d[0], p.x0[1] = p.x0[0], p.x1[1] = p.x1[0], p.y0[1] = p.y0[0];
            p.y1[1] = p.y1[0], p.ax[1] = p.ax[0], p.ay[1] = p.ay[0];
            break;
        }
        axis_taps(u, side_of(widths, p.d[k]), sampler.wrap_s, p.linear, p.x0[k], p.x1[k], p.ax[k]);
        axis_taps(v, side_of(heights, p.d[k]), sampler.wrap_t, p.linear, p.y0[k], p.y1[k], p.ay[k]);
    }
}

// ---- reading the texels -------------------------------------------------------------------------

BARYON_INLINE glm::vec4 read_level(const TextureLevel& l, bool linear, const LevelTaps& t) {
    if (!linear) return l.at(t.x0, t.y0);
    // GL's weights: (1 - a)(1 - b) t00 + a (1 - b) t10 + (1 - a) b t01 + a b t11.
    const float bx = 1.0f - t.ax, by = 1.0f - t.ay;
    return ((l.at(t.x0, t.y0) * (bx * by) + l.at(t.x1, t.y0) * (t.ax * by)) +
            l.at(t.x0, t.y1) * (bx * t.ay)) +
           l.at(t.x1, t.y1) * (t.ax * t.ay);
}

BARYON_INLINE glm::vec4 read(std::span<const TextureLevel> levels, const Plan& p) {
    const glm::vec4 first = read_level(levels[std::size_t(p.taps[0].level)], p.linear, p.taps[0]);
    if (!p.two) return first;
    const glm::vec4 second = read_level(levels[std::size_t(p.taps[1].level)], p.linear, p.taps[1]);
    return first * (1.0f - p.f) + second * p.f;
}

// The sides of every level as floats, for the planning template; a chain has at most 15 levels.
struct Sides {
    float widths[16], heights[16];
    float q;
    explicit Sides(std::span<const TextureLevel> levels) {
        const std::size_t n = levels.size() < 16 ? levels.size() : 16;
        for (std::size_t k = 0; k < n; ++k)
            widths[k] = float(levels[k].width), heights[k] = float(levels[k].height);
        q = float(n - 1);
    }
};

}  // namespace

glm::vec4 sample(std::span<const TextureLevel> levels, const Sampler& sampler, glm::vec2 uv,
                 float lambda) {
    if (levels.empty()) return glm::vec4(0.0f);
    const Sides sides(levels);
    PlanOf<float> p;
    plan<float>(sides.widths, sides.heights, sides.q, sampler, uv.x, uv.y, lambda, p);
    Plan lane;
    for (int k = 0; k < 2; ++k)
        lane.taps[k] = {int(p.d[k]),  int(p.x0[k]), int(p.x1[k]), int(p.y0[k]),
                        int(p.y1[k]), p.ax[k],      p.ay[k]};
    lane.f = p.f, lane.linear = p.linear, lane.two = p.two;
    return read(levels, lane);
}

glm::vec4 sample(const Texture& texture, const Sampler& sampler, glm::vec2 uv, float lambda) {
    if (uses_mipmaps(sampler.min)) return sample(texture.levels(), sampler, uv, lambda);
    return sample(std::span(&texture.base(), 1), sampler, uv, lambda);
}

#if BARYON_SIMD

BARYON_TARGET_CLONES void sample8(std::span<const TextureLevel> levels, const Sampler& sampler,
                                  const float* u, const float* v, const float* lambda,
                                  glm::vec4* out) {
    if (levels.empty()) {
        for (int i = 0; i < kSampleLanes; ++i) out[i] = glm::vec4(0.0f);
        return;
    }
    const Sides sides(levels);
    PlanOf<Floats> p;
    plan<Floats>(sides.widths, sides.heights, sides.q, sampler, Floats::load(u), Floats::load(v),
                 Floats::load(lambda), p);
    for (int i = 0; i < kSampleLanes; ++i) {
        Plan lane;
        for (int k = 0; k < 2; ++k)
            lane.taps[k] = {int(p.d[k].v[i]),  int(p.x0[k].v[i]), int(p.x1[k].v[i]),
                            int(p.y0[k].v[i]), int(p.y1[k].v[i]), p.ax[k].v[i],
                            p.ay[k].v[i]};
        lane.f = p.f.v[i], lane.linear = p.linear.v[i] != 0, lane.two = p.two.v[i] != 0;
        out[i] = read(levels, lane);
    }
}

#else

void sample8(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
             const float* v, const float* lambda, glm::vec4* out) {
    for (int i = 0; i < kSampleLanes; ++i)
        out[i] = sample(levels, sampler, {u[i], v[i]}, lambda[i]);
}

#endif  // BARYON_SIMD

}  // namespace baryon::raster
