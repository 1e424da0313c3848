// Neighbouring pixels of one row that show the same triangle, shaded together eight at a time: the
// perspective-correct barycentric coordinates, the shader's shade<Floats>() and the write of the
// bytes, each the same operations in the same order as perspective_barycentric(),
// shade<float>() and write_color() on each pixel, so the bytes are identical to the one-pixel
// path. A shader with kRuns defines its shade_run() in shade_run.cpp from shade_groups() (and
// shade_textured_groups() for a textured triangle, whose run samples all its texels at once),
// compiled for AVX2 and for the baseline and picked when the program loads. Nothing here exists
// when BARYON_SIMD is 0.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "raster/barycentric.h"
#include "raster/color_space.h"
#include "raster/detail/lanes.h"
#include "raster/detail/shaders.h"
#include "raster/limits.h"
#include "raster/texture_sampling.h"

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

// srgb_byte() per lane, as srgb_byte_from_bits() computes it: one load of the encode table per
// lane and no branch. Signed comparisons suffice: a float with its sign set is a negative int.
BARYON_INLINE void srgb_lanes(const Floats& f, VectorInts& out) {
    using T = detail::SrgbTables;
    const VectorInts bits = (VectorInts)f.v;  // the same 32 bytes, as ints
    constexpr std::int32_t kFirst = std::int32_t(T::kEncodeFirst << T::kEncodeShift);
    constexpr std::int32_t kOne = 0x3f800000, kInfinity = 0x7f800000;
    const VectorInts in_table = (bits >= kFirst) & (bits < kOne);
    const VectorInts index =
        in_table ? (bits >> T::kEncodeShift) - std::int32_t(T::kEncodeFirst) : VectorInts{};
    VectorInts entry;
    for (int i = 0; i < kShadeRun; ++i)
        entry[i] = std::int32_t(detail::kSrgbTables.encode[index[i]]);
    // A true comparison is -1: subtracting it adds the step.
    const VectorInts byte = (entry & 0xff) - ((bits & 0xffff) >= (entry >> 8));
    const VectorInts top = (bits >= kOne) & (bits <= kInfinity);
    out = in_table ? byte : (top ? VectorInts{} + 255 : VectorInts{});
}

// Eight pixels' bytes r, g, b (each 0..255 in its lane) to 24 bytes RGBRGB...: each pixel as
// one int r | g << 8 | b << 16; the three low bytes of each int packed within each half of the
// vector (12 bytes a half), then stored as the 16 bytes of dwords 0, 1, 2, 4 and the 8 of 5, 6.
BARYON_INLINE void store_rgb_lanes(const VectorInts& r, const VectorInts& g, const VectorInts& b,
                                   std::uint8_t* out) {
    using Bytes32 = std::uint8_t __attribute__((vector_size(32)));
    const Bytes32 pixels = Bytes32(r | (g << 8) | (b << 16));
    const Bytes32 halves =
        __builtin_shufflevector(pixels, pixels, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 3, 7, 11,
                                15, 16, 17, 18, 20, 21, 22, 24, 25, 26, 28, 29, 30, 19, 23, 27, 31);
    const VectorInts words = VectorInts(halves);
    using Words4 = std::int32_t __attribute__((vector_size(16)));
    using Words2 = std::int32_t __attribute__((vector_size(8)));
    const Words4 head = __builtin_shufflevector(words, words, 0, 1, 2, 4);
    const Words2 tail = __builtin_shufflevector(words, words, 5, 6);
    std::memcpy(out, &head, sizeof head);
    std::memcpy(out + sizeof head, &tail, sizeof tail);
}

// write_color() of eight pixels, encoded in `space`: the same bytes as the scalar path (sRGB by
// srgb_lanes(), equal to srgb_byte() for every float).
BARYON_INLINE void write_lanes(const Vec3<Floats>& color, ColorSpace space, std::uint8_t* out) {
    VectorInts r, g, b;
    if (space == ColorSpace::srgb) {
        srgb_lanes(color.x, r);
        srgb_lanes(color.y, g);
        srgb_lanes(color.z, b);
    } else {
        byte_lanes(color.x, r);
        byte_lanes(color.y, g);
        byte_lanes(color.z, b);
    }
    store_rgb_lanes(r, g, b, out);
}

// write_lanes() of eight colours given as planes (rgb[8 c + i]: channel c of pixel i), compiled
// for AVX2 and the baseline as the runs are: how the tests hold the vector encode to the scalar
// one for every float.
void write_planes(const float* rgb, ColorSpace space, std::uint8_t* out);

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

// The most pixels a textured run samples at once (a run lies within one row of a tile).
inline constexpr int kSampledRun = kTileSize;

// shade_groups() of a textured triangle, up to kSampledRun pixels: the barycentric coordinates
// and texture coordinates of every group first, then the texels of all of them, then each group
// shaded with its own (Texturing::sampled). The same operations on the same values as
// shade_lanes() of each group, so the same bytes.
template <class Shader>
BARYON_INLINE void shade_sampled_groups(const ShadingInputs& in,
                                        const typename Shader::Triangle& tri,
                                        const HomogeneousEdges& edges, const float* ndc_x,
                                        float ndc_y, int count, std::uint8_t* out) {
    const shader_parts::Texturing& texturing = tri.texturing;
    const TextureBinding& binding = *texturing.binding;
    alignas(32) float b[3][kSampledRun], u[kSampledRun], v[kSampledRun], lambda[kSampledRun];
    alignas(32) float rgb[3 * kSampledRun];
    for (int i = 0; i < count; i += kShadeRun) {
        const Vec3<Floats> bi = barycentric_lanes(edges, ndc_x + i, ndc_y);
        std::memcpy(b[0] + i, &bi.x.v, sizeof bi.x.v);
        std::memcpy(b[1] + i, &bi.y.v, sizeof bi.y.v);
        std::memcpy(b[2] + i, &bi.z.v, sizeof bi.z.v);
        shader_parts::texel_coordinates(in, binding, texturing.uvs, bi,
                                        {Floats::load(ndc_x + i), Floats(ndc_y)}, u + i, v + i,
                                        lambda + i);
    }
    const std::span<const TextureLevel> levels = shader_parts::sampled_levels(binding);
    sample_rgb_lanes(levels, binding.sampler, u, v, lambda, count, rgb);
    typename Shader::Triangle sampled = tri;
    for (int i = 0; i < count; i += kShadeRun) {
        sampled.texturing.sampled = rgb + 3 * i;
        const Vec3<Floats> bi{Floats::load(b[0] + i), Floats::load(b[1] + i),
                              Floats::load(b[2] + i)};
        const ScreenPoint<Floats> q{Floats::load(ndc_x + i), Floats(ndc_y)};
        write_lanes(Shader::template shade<Floats>(in, sampled, bi, q), in.encoding, out + 3 * i);
    }
}

// shade_lanes() of each group of eight pixels of a run of `count` (a multiple of kShadeRun),
// ndc_x[i] the centre of pixel i, its bytes at out + 3 i.
template <class Shader>
BARYON_INLINE void shade_groups(const ShadingInputs& in, const typename Shader::Triangle& tri,
                                const HomogeneousEdges& edges, const float* ndc_x, float ndc_y,
                                int count, std::uint8_t* out) {
    for (int i = 0; i < count; i += kShadeRun)
        shade_lanes<Shader>(in, tri, edges, ndc_x + i, ndc_y, out + 3 * i);
}

// shade_groups() of a textured triangle (tri.texturing.binding set), kSampledRun pixels at a
// time by shade_sampled_groups().
template <class Shader>
BARYON_INLINE void shade_textured_groups(const ShadingInputs& in,
                                         const typename Shader::Triangle& tri,
                                         const HomogeneousEdges& edges, const float* ndc_x,
                                         float ndc_y, int count, std::uint8_t* out) {
    for (int i = 0; i < count; i += kSampledRun)
        shade_sampled_groups<Shader>(in, tri, edges, ndc_x + i, ndc_y,
                                     std::min(count - i, kSampledRun), out + 3 * i);
}

#endif  // BARYON_SIMD

}  // namespace baryon::raster
