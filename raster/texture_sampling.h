// Sampling a texture as GL and glTF define it: the level of detail from screen-space
// derivatives, magnification or minification by its sign, the mipmap level(s) it selects, the wrap
// modes per axis and nearest or bilinear filtering within a level. sample() is the scalar
// reference; sample8() takes eight coordinates at once and gives the same bits lane by lane, and
// sample8_rgb() and sample_rgb_lanes() the colour channels of eight or of a run of them.
//
// Coordinates follow glTF (raster/texture.h): texel (i, j) of a W x H level has its centre at
// ((i + 0.5) / W, (j + 0.5) / H). Any finite coordinate, however large, wraps exactly. A NaN
// coordinate samples as 0; so does an infinite one (or one whose texel position u W overflows)
// under REPEAT and MIRRORED_REPEAT, while CLAMP_TO_EDGE takes it to the edge texel.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <span>

#include "raster/texture.h"

namespace baryon::raster {

// GL 4.6 section 8.14.1, equation 8.6: lambda = log2(rho) with
// rho = max(|(du/dx W, dv/dx H)|, |(du/dy W, dv/dy H)|), the derivatives of the texture
// coordinates per pixel and the texture's size. A zero footprint gives -inf (magnification), a
// NaN derivative NaN (also magnification: lambda > 0 is false).
float level_of_detail(glm::vec2 duv_dx, glm::vec2 duv_dy, int width, int height);
// What sample() needs of it: level_of_detail() where it is positive (minification), else 0.
// Magnification depends on nothing but its sign, so the logarithm of a magnified footprint, most
// of the cost of a magnified texel, is not taken; the texels are the same.
float sampling_level_of_detail(glm::vec2 duv_dx, glm::vec2 duv_dy, int width, int height);

// Whether a minification filter reads levels other than 0 (then the mip chain is needed).
inline bool uses_mipmaps(MinFilter f) {
    return f != MinFilter::nearest && f != MinFilter::linear;
}

// The texel colour at `uv` for level of detail `lambda`, in linear RGBA. `levels` is a mip chain
// (level 0 first, each the next by GL's floor(size / 2) rule, as Texture::levels() gives), or
// level 0 alone when the sampler does not mipmap. GL's rules, with c = 0:
// - lambda <= 0 (or NaN): magnification, level 0 with sampler.mag;
// - lambda > 0: minification with sampler.min; lambda is clamped to [0, q], q = levels - 1;
//   *_MIPMAP_NEAREST takes level 0 for lambda <= 1/2, else ceil(lambda + 1/2) - 1 (at most q);
//   *_MIPMAP_LINEAR blends floor(lambda) and floor(lambda) + 1 by frac(lambda) (q alone when
//   lambda >= q): (1 - f) t1 + f t2.
// Within a level, NEAREST takes texel floor(u W) and LINEAR blends the four around u W - 1/2 with
// GL's weights; REPEAT wraps with period W, MIRRORED_REPEAT with period 2W (mirrored in the
// second half), CLAMP_TO_EDGE clamps to the edge texels.
glm::vec4 sample(std::span<const TextureLevel> levels, const Sampler& sampler, glm::vec2 uv,
                 float lambda);
// The same for a texture: its levels() when the sampler mipmaps (built on first use), else
// its base() alone.
glm::vec4 sample(const Texture& texture, const Sampler& sampler, glm::vec2 uv, float lambda);

// Eight samples at once: out[i] = sample(levels, sampler, {u[i], v[i]}, lambda[i]), bit for bit.
inline constexpr int kSampleLanes = 8;
void sample8(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
             const float* v, const float* lambda, glm::vec4* out);
// The colour channels of sample8() as planes: rgb[8 c + i] is channel c (red, green, blue) of
// lane i's sample, bit for bit. The texels are read, filtered and blended in vector lanes, the
// shaders' path; alpha is not computed.
void sample8_rgb(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
                 const float* v, const float* lambda, float* rgb);
// sample8_rgb() for a run of `count` lanes, eight at a time (a shading run passes up to 64):
// group g takes u, v, lambda[8 g .. 8 g + 7] and writes its planes to rgb[24 g .. 24 g + 23],
// rgb[24 g + 8 c + i] channel c of lane i, the same bits as count / 8 calls of sample8_rgb().
// Where count is not a multiple of 8, the last group writes the entries of its lanes only. What
// depends on the sampler and the levels alone (the target, the wrap modes, the sides, which
// filters the lambdas can choose) is decided once for all the groups.
void sample_rgb_lanes(std::span<const TextureLevel> levels, const Sampler& sampler, const float* u,
                      const float* v, const float* lambda, int count, float* rgb);

// Whether `sampler`'s texels depend on the level of detail at all. Without mipmaps lambda only
// chooses between the mag and the min filter by its sign (both read level 0), so when the two
// filter alike (LINEAR and LINEAR, NEAREST and NEAREST) every lambda gives the same texels and
// the derivatives need not be taken.
inline bool level_of_detail_matters(const Sampler& sampler) {
    return uses_mipmaps(sampler.min) ||
           (sampler.mag == MagFilter::linear) != (sampler.min == MinFilter::linear);
}

}  // namespace baryon::raster
