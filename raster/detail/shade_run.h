// Eight neighbouring pixels of one row that show the same triangle, shaded together: the
// perspective-correct barycentric coordinates, the shader's shade<Floats>() and the write of the
// bytes, each the same operations in the same order as perspective_barycentric(),
// shade<float>() and write_color() on each pixel, so the bytes are identical to the one-pixel
// path. A shader with kRuns defines its shade_run() in shade_run.cpp as shade_lanes() of itself,
// compiled for AVX2 and for the baseline and picked when the program loads. Nothing here exists
// when BARYON_SIMD is 0.
#pragma once

#include <cstdint>

#include "raster/barycentric.h"
#include "raster/detail/lanes.h"
#include "raster/detail/shaders.h"

namespace baryon::raster {

#if BARYON_SIMD

// perspective_barycentric() from the dot products b[i] = dot(e_i, q) of the three edges with the
// point, lane by lane.
BARYON_INLINE Vec3<Floats> normalized_barycentric(Floats b[3]) {
    const Floats sum = (b[0] + b[1]) + b[2];
    const FloatMask degenerate = sum == 0.0f;
    for (int i = 0; i < 3; ++i) {
        b[i] = b[i] / sum;
        b[i] = select(b[i] < 0.0f, Floats(0.0f), b[i]);  // glm::max(v, 0): (v < 0) ? 0 : v
    }
    const Floats clamped_sum = (b[0] + b[1]) + b[2];
    for (int i = 0; i < 3; ++i) b[i] = select(degenerate, Floats(1.0f / 3.0f), b[i] / clamped_sum);
    return {b[0], b[1], b[2]};
}

// perspective_barycentric() of the eight pixel centres (ndc_x[i], ndc_y) in lanes.
BARYON_INLINE Vec3<Floats> barycentric_lanes(const HomogeneousEdges& edges, const float* ndc_x,
                                             float ndc_y) {
    const Floats qx = Floats::load(ndc_x);
    // dot(e, q) with q = (x, y, 1), summed as glm sums: (e.x*x + e.y*y) + e.z*1.
    Floats b[3];
    for (int i = 0; i < 3; ++i) {
        const glm::vec3& e = edges.e[i];
        b[i] = (e.x * qx + e.y * ndc_y) + e.z * 1.0f;
    }
    return normalized_barycentric(b);
}

// perspective_barycentric() of each lane's point in its own triangle.
BARYON_INLINE Vec3<Floats> barycentric_lanes(const FragmentLanes& f) {
    Floats b[3];
    for (int i = 0; i < 3; ++i) {
        const Vec3<Floats>& e = f.edge[i];
        b[i] = (e.x * f.x + e.y * f.y) + e.z * 1.0f;
    }
    return normalized_barycentric(b);
}

// to_byte() per lane: NaN and v <= 0 give 0, v >= 1 gives 255, else v * 255 + 0.5 truncated.
// (Raw vectors go in and out by reference: by value their ABI would differ between the clones.)
BARYON_INLINE void byte_lanes(const Floats& f, VectorInts& out) {
    const VectorFloats& v = f.v;
    const VectorFloats scaled = v * 255.0f + 0.5f;
    const VectorInts truncated = __builtin_convertvector(
        v > 0.0f ? (v >= 1.0f ? VectorFloats{} : scaled) : VectorFloats{}, VectorInts);
    out = v > 0.0f ? (v >= 1.0f ? VectorInts{} + 255 : truncated) : VectorInts{};
}

// write_color() of eight pixels, encoded in `space`. sRGB is looked up lane by lane with
// srgb_byte() as the scalar path does, so both give the same bytes by construction.
BARYON_INLINE void write_lanes(const Vec3<Floats>& color, ColorSpace space, std::uint8_t* out) {
    if (space == ColorSpace::srgb) {
        for (int i = 0; i < kShadeRun; ++i) {
            out[3 * i + 0] = srgb_byte(color.x.v[i]);
            out[3 * i + 1] = srgb_byte(color.y.v[i]);
            out[3 * i + 2] = srgb_byte(color.z.v[i]);
        }
        return;
    }
    VectorInts r, g, b;
    byte_lanes(color.x, r);
    byte_lanes(color.y, g);
    byte_lanes(color.z, b);
    for (int i = 0; i < kShadeRun; ++i) {
        out[3 * i + 0] = std::uint8_t(r[i]);
        out[3 * i + 1] = std::uint8_t(g[i]);
        out[3 * i + 2] = std::uint8_t(b[i]);
    }
}

// Shader's colours of the eight pixel centres (ndc_x[i], ndc_y) of triangle `tri`, whose
// homogeneous edges are `edges`, as 8 RGB pixels to `out`, encoded in in.encoding.
template <class Shader>
BARYON_INLINE void shade_lanes(const ShadingInputs& in, const typename Shader::Triangle& tri,
                               const HomogeneousEdges& edges, const float* ndc_x, float ndc_y,
                               std::uint8_t* out) {
    const ScreenPoint<Floats> q{Floats::load(ndc_x), Floats(ndc_y)};
    write_lanes(Shader::template shade<Floats>(in, tri, barycentric_lanes(edges, ndc_x, ndc_y), q),
                in.encoding, out);
}

#endif  // BARYON_SIMD

}  // namespace baryon::raster
