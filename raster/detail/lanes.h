// One vocabulary for a float and for eight of them, so that a shading formula written once as a
// template over T is both the scalar reference (T = float) and the vector path (T = Floats,
// eight lanes in GCC's vector extensions, which GCC and clang compile for any target). Every
// operation is the same IEEE operation lane by lane, so the two give the same bits; the
// byte-equality tests check that the compiler keeps it so.
//
// Floats and FloatMask wrap the raw vectors in structs: a struct that large is passed in memory
// whatever the target, so a helper that the AVX2 and the baseline clone both inline has one ABI.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/vec3.hpp>

#include "core/simd.h"

// The helpers are inlined into each clone, so that each is compiled for that clone's target.
#define BARYON_INLINE inline __attribute__((always_inline))

namespace baryon::raster {

// The pixels of one run, and the vertices lit at once.
constexpr int kShadeRun = 8;

template <class T>
struct Vec3 {
    T x, y, z;
};
// Where a pixel (or sample) is shaded, in NDC.
template <class T>
struct ScreenPoint {
    T x, y;
};

// The scalar side: a mask is a bool.
BARYON_INLINE bool any(bool m) {
    return m;
}
BARYON_INLINE bool all(bool m) {
    return m;
}
BARYON_INLINE float select(bool m, float a, float b) {
    return m ? a : b;
}
BARYON_INLINE float sqrt_of(float v) {
    return std::sqrt(v);
}
// v - floor(v): the fractional part, in [0, 1) for finite v.
BARYON_INLINE float fractional_part(float v) {
    return v - std::floor(v);
}
// highlight += color * pow(base, exponent) where `m`; the power is taken only there.
BARYON_INLINE void add_power(bool m, float base, float exponent, const glm::vec3& color,
                             Vec3<float>& highlight) {
    if (!m) return;
    const float power = std::pow(base, exponent);
    highlight.x += color.x * power;
    highlight.y += color.y * power;
    highlight.z += color.z * power;
}

#if BARYON_SIMD

using VectorFloats = float __attribute__((vector_size(kShadeRun * sizeof(float))));
using VectorInts = std::int32_t __attribute__((vector_size(kShadeRun * sizeof(std::int32_t))));

// Lane i true: all bits set.
struct FloatMask {
    VectorInts v;
};
BARYON_INLINE FloatMask operator!(const FloatMask& a) {
    return {!a.v};
}
BARYON_INLINE FloatMask operator&(const FloatMask& a, const FloatMask& b) {
    return {a.v & b.v};
}
BARYON_INLINE FloatMask operator|(const FloatMask& a, const FloatMask& b) {
    return {a.v | b.v};
}
// Whether any lane is non-zero: the lanes OR-ed as four 64-bit words, a few instructions where
// a test of each lane is a chain of extracts.
BARYON_INLINE bool any(const FloatMask& m) {
    std::uint64_t w[4];
    std::memcpy(w, &m.v, sizeof w);
    return ((w[0] | w[1]) | (w[2] | w[3])) != 0;
}
// Whether every lane is non-zero: no lane is zero.
BARYON_INLINE bool all(const FloatMask& m) {
    return !any(FloatMask{m.v == 0});
}

struct Floats {
    VectorFloats v;
    Floats() = default;
    BARYON_INLINE Floats(float s) : v(VectorFloats{} + s) {}  // every lane s
    BARYON_INLINE Floats(const VectorFloats& lanes) : v(lanes) {}
    BARYON_INLINE static Floats load(const float* p) {
        Floats f;
        std::memcpy(&f.v, p, sizeof f.v);
        return f;
    }
};

BARYON_INLINE Floats operator-(const Floats& a) {
    return {-a.v};
}
// a op b lane by lane, with either side possibly one float for every lane; Result is Floats
// for arithmetic, FloatMask for comparisons.
#define BARYON_FLOATS_OPERATOR(Result, op)                               \
    BARYON_INLINE Result operator op(const Floats& a, const Floats& b) { \
        return {a.v op b.v};                                             \
    }                                                                    \
    BARYON_INLINE Result operator op(const Floats& a, float b) {         \
        return {a.v op b};                                               \
    }                                                                    \
    BARYON_INLINE Result operator op(float a, const Floats& b) {         \
        return {a op b.v};                                               \
    }
BARYON_FLOATS_OPERATOR(Floats, +)
BARYON_FLOATS_OPERATOR(Floats, -)
BARYON_FLOATS_OPERATOR(Floats, *)
BARYON_FLOATS_OPERATOR(Floats, /)
BARYON_FLOATS_OPERATOR(FloatMask, <)
BARYON_FLOATS_OPERATOR(FloatMask, <=)
BARYON_FLOATS_OPERATOR(FloatMask, >)
BARYON_FLOATS_OPERATOR(FloatMask, >=)
BARYON_FLOATS_OPERATOR(FloatMask, ==)
BARYON_FLOATS_OPERATOR(FloatMask, !=)
#undef BARYON_FLOATS_OPERATOR

BARYON_INLINE Floats select(const FloatMask& m, const Floats& a, const Floats& b) {
    return {m.v ? a.v : b.v};
}
// Each lane's square root (the vector extensions have none).
BARYON_INLINE Floats sqrt_of(const Floats& a) {
    Floats r = a;
    for (int i = 0; i < kShadeRun; ++i) r.v[i] = std::sqrt(r.v[i]);
    return r;
}
// Each lane's fractional_part().
BARYON_INLINE Floats fractional_part(const Floats& a) {
    Floats r = a;
    for (int i = 0; i < kShadeRun; ++i) r.v[i] = a.v[i] - std::floor(a.v[i]);
    return r;
}
// The power, like the scalar add_power(), only in the lanes that use it: pow is the costliest
// step of Blinn-Phong and most lanes of a run either all need it or all do not.
BARYON_INLINE void add_power(const FloatMask& m, const Floats& base, float exponent,
                             const glm::vec3& color, Vec3<Floats>& highlight) {
    for (int i = 0; i < kShadeRun; ++i) {
        if (!m.v[i]) continue;
        const float power = std::pow(base.v[i], exponent);
        highlight.x.v[i] += color.x * power;
        highlight.y.v[i] += color.y * power;
        highlight.z.v[i] += color.z * power;
    }
}

#endif  // BARYON_SIMD

// What a comparison of two T gives: bool, or FloatMask.
template <class T>
using MaskOf = decltype(T{} < T{});

// Small vector algebra, in glm's order of operations: dot(a, b) = (ax bx + ay by) + az bz,
// normalize(v) = v * (1 / sqrt(dot(v, v))).
template <class T>
BARYON_INLINE Vec3<T> splat(const glm::vec3& v) {
    return {T(v.x), T(v.y), T(v.z)};
}
template <class T>
BARYON_INLINE glm::vec3 to_glm(const Vec3<T>& v) {
    return {v.x, v.y, v.z};
}
template <class T>
BARYON_INLINE Vec3<T> from_glm(const glm::vec3& v) {
    return {v.x, v.y, v.z};
}
template <class T, class U>
BARYON_INLINE T dot(const Vec3<T>& a, const U& b) {
    return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
template <class T>
BARYON_INLINE Vec3<T> negate(const Vec3<T>& a) {
    return {-a.x, -a.y, -a.z};
}
template <class T, class U>
BARYON_INLINE Vec3<T> times(const Vec3<T>& a, const U& s) {
    return {a.x * s, a.y * s, a.z * s};
}
template <class T>
BARYON_INLINE Vec3<T> select(const MaskOf<T>& m, const Vec3<T>& a, const Vec3<T>& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
// (b0 a0 + b1 a1) + b2 a2 per component: glm's b.x * a[0] + b.y * a[1] + b.z * a[2].
template <class T>
BARYON_INLINE Vec3<T> interpolate(const Vec3<T>& b, const glm::vec3 a[3]) {
    return {(b.x * a[0].x + b.y * a[1].x) + b.z * a[2].x,
            (b.x * a[0].y + b.y * a[1].y) + b.z * a[2].y,
            (b.x * a[0].z + b.y * a[1].z) + b.z * a[2].z};
}
#if BARYON_SIMD
// Lane `lane` of each component of v set to p's.
BARYON_INLINE void set_lane(Vec3<Floats>& v, int lane, const glm::vec3& p) {
    v.x.v[lane] = p.x;
    v.y.v[lane] = p.y;
    v.z.v[lane] = p.z;
}

// Eight points of up to eight triangles, one per lane: each lane's homogeneous edges (the
// triangle's HomogeneousEdges, barycentric.h) and its point in NDC.
struct FragmentLanes {
    Vec3<Floats> edge[3]{};
    Floats x{0.0f}, y{0.0f};
};

// interpolate() with corners that differ per lane: the same operations lane by lane.
BARYON_INLINE Vec3<Floats> interpolate(const Vec3<Floats>& b, const Vec3<Floats> a[3]) {
    return {(b.x * a[0].x + b.y * a[1].x) + b.z * a[2].x,
            (b.x * a[0].y + b.y * a[1].y) + b.z * a[2].y,
            (b.x * a[0].z + b.y * a[1].z) + b.z * a[2].z};
}
#endif
// from - to, normalised: the unit direction from `to` towards `from`.
template <class T>
BARYON_INLINE Vec3<T> unit_towards(const glm::vec3& from, const Vec3<T>& to) {
    const T dx = from.x - to.x, dy = from.y - to.y, dz = from.z - to.z;
    const T inverse = 1.0f / sqrt_of((dx * dx + dy * dy) + dz * dz);
    return {dx * inverse, dy * inverse, dz * inverse};
}

}  // namespace baryon::raster
