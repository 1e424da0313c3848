// The shader objects: one type per ShadingMode (tinyrenderer's IShader, with templates instead
// of virtual calls). Each says what it reads of a triangle, gathered once per triangle, and how
// it shades at barycentric coordinates b, written once over T so that one pixel (T = float) and
// eight (T = Floats) are the same source. The rasterizer's tile loop and the ray caster know no
// mode: they pick the type once per frame with dispatch() and ask it.
//
// A shader type has:
//   kMode         the ShadingMode it draws
//   kLit          it lights; an unlit material's triangles are drawn by UnlitShader instead
//   kCorners      it lights the triangle's corners before shading (light_corners(), at setup)
//   kBarycentric  shade() reads b (false: the colour is the triangle's alone)
//   kRuns         the tile loop shades a run of pixels of one triangle in a row, a multiple of
//                 eight long, with shade_run(); long_runs(tri) says whether runs longer than
//                 eight pay for that triangle
//   Triangle      what it reads of one triangle, made once per mesh as Triangle(in) (what every
//                 triangle shares, such as whether there are normals) and then filled in place
//                 by gather(in, t, back_facing, corners, tri) for each triangle it shades
//   shade<T>()    the colour at b
// Adding a mode: its value in ShadingMode (render_options.h, named in render_options.cpp), one
// type here, and that type in Shaders below. With kRuns it also declares shade_run() and
// long_runs() and defines shade_run() in shade_run.cpp (shade_run.h says how), so that the run
// is compiled for AVX2 as well.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <iterator>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>

#include "raster/barycentric.h"
#include "raster/detail/blinn_phong.h"
#include "raster/detail/lanes.h"
#include "raster/detail/shading.h"
#include "raster/render_options.h"
#include "raster/texture.h"
#include "raster/texture_sampling.h"

namespace baryon::raster {

namespace shader_parts {

// The triangle's corners in world space, rendering normals and vertex colours, for the shaders
// that interpolate them.
struct Corners {
    glm::vec3 position[3]{};
    glm::vec3 normal[3]{};  // when has_normals
    glm::vec3 color[3]{};   // when has_colors
    bool has_normals = false, has_colors = false;

    // The mesh's: set once, not per triangle.
    explicit Corners(const ShadingInputs& in)
        : has_normals(!in.soup->normals.empty()), has_colors(!in.soup->colors.empty()) {}
    // Triangle t's corners, in place: the tile loop gathers one per triangle it meets.
    void gather(const ShadingInputs& in, std::uint32_t t) {
        const TriangleSoup& soup = *in.soup;
        const glm::uvec3 idx = soup.triangles[t];
        for (int k = 0; k < 3; ++k) {
            position[k] = soup.positions[idx[k]];
            if (has_normals) normal[k] = soup.normals[idx[k]];
            if (has_colors) color[k] = soup.colors[idx[k]];
        }
    }
};

// The geometric normal of the triangle: computed where it is needed from scalar corners.
template <class T>
BARYON_INLINE Vec3<T> geometric_normal(const Corners& c) {
    return splat<T>(unit_geometric_normal(c.position[0], c.position[1], c.position[2]));
}

// n, or -n where the triangle is seen from behind: one flag per triangle, or one per lane.
template <class T>
BARYON_INLINE Vec3<T> turned(bool back_facing, const Vec3<T>& n) {
    return back_facing ? negate(n) : n;
}

#if BARYON_SIMD
// Corners, one triangle per lane: eight fragments of different triangles shaded together
// (FragmentQueue). Lane i of each value is what Corners holds for lane i's triangle, and the
// geometric normal is computed per triangle by unit_geometric_normal() when it is loaded.
struct CornerLanes {
    Vec3<Floats> position[3]{};
    Vec3<Floats> normal[3]{};  // when has_normals
    Vec3<Floats> color[3]{};   // when has_colors
    Vec3<Floats> geometric{};  // when !has_normals
    bool has_normals = false, has_colors = false;

    explicit CornerLanes(const ShadingInputs& in)
        : has_normals(!in.soup->normals.empty()), has_colors(!in.soup->colors.empty()) {}
    void load(int lane, const Corners& c) {
        for (int k = 0; k < 3; ++k) {
            set_lane(position[k], lane, c.position[k]);
            if (has_normals) set_lane(normal[k], lane, c.normal[k]);
            if (has_colors) set_lane(color[k], lane, c.color[k]);
        }
        if (!has_normals)
            set_lane(geometric, lane,
                     unit_geometric_normal(c.position[0], c.position[1], c.position[2]));
    }
};
template <class T>
BARYON_INLINE Vec3<T> geometric_normal(const CornerLanes& c) {
    return c.geometric;
}
BARYON_INLINE Vec3<Floats> turned(const FloatMask& back_facing, const Vec3<Floats>& n) {
    return select(back_facing, negate(n), n);
}
#endif

// Base colour times the interpolated vertex colour.
template <class T, class C>
BARYON_INLINE Vec3<T> albedo(const glm::vec3& base_color, const C& c, const Vec3<T>& b) {
    Vec3<T> a = splat<T>(base_color);
    if (c.has_colors) {
        const Vec3<T> tint = interpolate(b, c.color);
        a = {a.x * tint.x, a.y * tint.y, a.z * tint.z};
    }
    return a;
}

// The interpolated rendering normal renormalised, the geometric one where it vanishes or where
// there is none.
template <class T, class C>
BARYON_INLINE Vec3<T> shading_normal(const C& c, const Vec3<T>& b) {
    if (!c.has_normals) return geometric_normal<T>(c);
    const Vec3<T> n = interpolate(b, c.normal);
    const T length = sqrt_of(dot(n, n));
    const MaskOf<T> usable = length > 1e-12f;
    const Vec3<T> unit{n.x / length, n.y / length, n.z / length};
    if (all(usable)) return unit;
    return select(usable, unit, geometric_normal<T>(c));
}

// std::clamp(v, 0, 1), as min(max(v, 0), 1).
template <class T>
BARYON_INLINE T clamp01(const T& v) {
    const T low = select(v < 0.0f, T(0.0f), v);
    return select(1.0f < low, T(1.0f), low);
}

}  // namespace shader_parts

namespace shader_parts {

// A triangle's texture coordinates, interpolated as RenderOptions::texture_interpolation says:
// with the perspective-correct barycentric coordinates b, or (affine) with the screen-space ones,
// which are b_i w_i / sum_j b_j w_j for the corners' clip-space w (b_i is proportional to
// lambda_i / w_i for screen-space lambda). The material's KHR_texture_transform is applied at
// the corners: it is affine, so the interpolated values and their derivatives are the same.
struct Uvs {
    glm::vec2 uv[3]{};
    float w[3] = {1.0f, 1.0f, 1.0f};  // each corner's clip w
    HomogeneousEdges edges{};         // from the clip-space corners, for derivatives
    bool has_uvs = false, affine = false;
    bool affine_here = false;  // affine, and this triangle wholly in front of the eye

    explicit Uvs(const ShadingInputs& in)
        : has_uvs(!in.soup->uvs.empty()), affine(in.affine_textures) {}
    void gather(const ShadingInputs& in, std::uint32_t t, const UvTransform* transform = nullptr) {
        if (!has_uvs) return;
        const glm::uvec3 idx = in.soup->triangles[t];
        for (int k = 0; k < 3; ++k) {
            uv[k] = in.soup->uvs[idx[k]];
            if (transform) uv[k] = transform->apply(uv[k]);
            w[k] = in.clip[idx[k]].w;
        }
        edges = homogeneous_edges(in.clip[idx.x], in.clip[idx.y], in.clip[idx.z]);
        // A triangle with a corner at or behind the eye's plane (w <= 0) has no screen-space
        // triangle to be affine in (the near plane cuts it), so it stays perspective-correct.
        affine_here = affine && w[0] > 0.0f && w[1] > 0.0f && w[2] > 0.0f;
    }
    // The interpolation weights at b: b itself, or the affine ones.
    template <class T>
    BARYON_INLINE Vec3<T> weights(const Vec3<T>& b) const {
        if (!affine_here) return b;
        const T x = b.x * w[0], y = b.y * w[1], z = b.z * w[2];
        const T sum = (x + y) + z;
        return {x / sum, y / sum, z / sum};
    }
    template <class T>
    BARYON_INLINE void at(const Vec3<T>& b, T& u, T& v) const {
        const Vec3<T> weight = weights(b);
        u = (weight.x * uv[0].x + weight.y * uv[1].x) + weight.z * uv[2].x;
        v = (weight.x * uv[0].y + weight.y * uv[1].y) + weight.z * uv[2].y;
    }
    // d(u, v)/d(pixel x) and d(u, v)/d(pixel y) at the point q (NDC), analytically from the plane
    // equations: the weights are F_i(q) / sum_j F_j(q) with F_i(q) = f_i . (q.x, q.y, 1), f_i the
    // homogeneous edge e_i (times w_i for affine, whose weights are then screen-space linear), so
    // dW_i/dq.x = (f_i.x - W_i s.x) / S with s = sum_j f_j and S = s . q; a pixel step is 2 / width
    // in NDC x and -2 / height in NDC y. No neighbouring pixels (GL's 2 x 2 quads) are needed.
    template <class T>
    BARYON_INLINE void derivatives(const ShadingInputs& in, const ScreenPoint<T>& q, T duv_dx[2],
                                   T duv_dy[2]) const {
        glm::vec3 f[3];
        for (int k = 0; k < 3; ++k) f[k] = affine_here ? edges.e[k] * w[k] : edges.e[k];
        const glm::vec3 sum = (f[0] + f[1]) + f[2];
        T F[3];
        for (int k = 0; k < 3; ++k) F[k] = (f[k].x * q.x + f[k].y * q.y) + f[k].z;
        const T S = (F[0] + F[1]) + F[2];
        for (int c = 0; c < 2; ++c) duv_dx[c] = duv_dy[c] = T(0.0f);
        for (int k = 0; k < 3; ++k) {
            const T weight = F[k] / S;
            const T dx = (f[k].x - weight * sum.x) / S * in.ndc_per_pixel.x;
            const T dy = (f[k].y - weight * sum.y) / S * in.ndc_per_pixel.y;
            for (int c = 0; c < 2; ++c) {
                duv_dx[c] = duv_dx[c] + dx * uv[k][c];
                duv_dy[c] = duv_dy[c] + dy * uv[k][c];
            }
        }
    }
};

// Texel colour of the material's base-colour texture at b (point q), in linear RGB; the level of
// detail from Uvs::derivatives(), sampled by texture_sampling.h (eight lanes by sample8(), the
// same bits as sample()).
BARYON_INLINE Vec3<float> texel(const ShadingInputs& in, const TextureBinding& binding,
                                const Uvs& uvs, const Vec3<float>& b, const ScreenPoint<float>& q) {
    float u, v, dx[2], dy[2];
    uvs.at(b, u, v);
    uvs.derivatives(in, q, dx, dy);
    const Texture& texture = *binding.texture;
    const float lambda =
        sampling_level_of_detail({dx[0], dx[1]}, {dy[0], dy[1]}, texture.width(), texture.height());
    const glm::vec4 c = sample(texture, binding.sampler, {u, v}, lambda);
    return {c.x, c.y, c.z};
}
#if BARYON_SIMD
// sampling_level_of_detail() per lane: the footprint in vector lanes, the logarithm only in the
// lanes that minify (none, where a texture is magnified).
BARYON_INLINE Floats sampling_level_lanes(const Floats dx[2], const Floats dy[2], int width,
                                          int height) {
    const float w = float(width), h = float(height);
    const Floats ux = dx[0] * w, vx = dx[1] * h, uy = dy[0] * w, vy = dy[1] * h;
    const Floats rho_x = sqrt_of(ux * ux + vx * vx), rho_y = sqrt_of(uy * uy + vy * vy);
    // As footprint(): a NaN rho_x stays NaN.
    const Floats rho = select((rho_x != rho_x) | (rho_x > rho_y), rho_x, rho_y);
    const FloatMask minify = rho > 1.0f;
    Floats lambda(0.0f);
    if (any(minify))
        for (int i = 0; i < kShadeRun; ++i)
            if (minify.v[i]) lambda.v[i] = std::log2(rho.v[i]);
    return lambda;
}

// What sample8_rgb() is given for the eight lanes at b (points q): the texture coordinates and
// the level of detail, to u, v and lambda (eight floats each).
BARYON_INLINE void texel_coordinates(const ShadingInputs& in, const TextureBinding& binding,
                                     const Uvs& uvs, const Vec3<Floats>& b,
                                     const ScreenPoint<Floats>& q, float* u, float* v,
                                     float* lambda) {
    Floats lanes_u, lanes_v;
    uvs.at(b, lanes_u, lanes_v);
    const Texture& texture = *binding.texture;
    // Where the texels do not depend on it, lambda is left 0 (texture_sampling.h).
    Floats lanes_lambda(0.0f);
    if (level_of_detail_matters(binding.sampler)) {
        Floats dx[2], dy[2];
        uvs.derivatives(in, q, dx, dy);
        lanes_lambda = sampling_level_lanes(dx, dy, texture.width(), texture.height());
    }
    std::memcpy(u, &lanes_u.v, sizeof lanes_u.v);
    std::memcpy(v, &lanes_v.v, sizeof lanes_v.v);
    std::memcpy(lambda, &lanes_lambda.v, sizeof lanes_lambda.v);
}

// The levels a binding samples: the mip chain where its sampler mipmaps, else the base alone.
inline std::span<const TextureLevel> sampled_levels(const TextureBinding& binding) {
    const Texture& texture = *binding.texture;
    return uses_mipmaps(binding.sampler.min) ? std::span<const TextureLevel>(texture.levels())
                                             : std::span<const TextureLevel>(&texture.base(), 1);
}

// Three planes of eight floats (red, green, blue) as lanes.
BARYON_INLINE Vec3<Floats> load_planes(const float* rgb) {
    return {Floats::load(rgb), Floats::load(rgb + kShadeRun), Floats::load(rgb + 2 * kShadeRun)};
}

BARYON_INLINE Vec3<Floats> texel(const ShadingInputs& in, const TextureBinding& binding,
                                 const Uvs& uvs, const Vec3<Floats>& b,
                                 const ScreenPoint<Floats>& q) {
    float u[kShadeRun], v[kShadeRun], lambda[kShadeRun], rgb[3 * kShadeRun];
    texel_coordinates(in, binding, uvs, b, q, u, v, lambda);
    sample8_rgb(sampled_levels(binding), binding.sampler, u, v, lambda, rgb);
    return load_planes(rgb);
}
#endif

// The mip-level view's colour for level of detail lambda: level 0 (and magnification) blue,
// then cyan, green, yellow, red at levels 1 to 4 and magenta from 5 on, blended linearly between
// levels as trilinear filtering blends them; clamped to the texture's last level `last`, as
// sampling clamps it. NaN (no footprint) counts as magnification.
template <class T>
BARYON_INLINE Vec3<T> mip_ramp(const T& lambda, float last) {
    constexpr glm::vec3 kRamp[] = {{0.0f, 0.1f, 1.0f},   {0.0f, 0.8f, 0.9f},  {0.1f, 0.8f, 0.1f},
                                   {0.95f, 0.85f, 0.0f}, {0.95f, 0.1f, 0.0f}, {0.8f, 0.0f, 0.8f}};
    constexpr int kSteps = int(std::size(kRamp)) - 1;
    const T positive = select(lambda > 0.0f, lambda, T(0.0f));  // NaN too
    const T level = select(positive > last, T(last), positive);
    Vec3<T> color = splat<T>(kRamp[kSteps]);
    for (int k = kSteps - 1; k >= 0; --k) {
        const T f = level - float(k);
        const MaskOf<T> here = level < float(k + 1);
        const Vec3<T> blend{kRamp[k].x + (kRamp[k + 1].x - kRamp[k].x) * f,
                            kRamp[k].y + (kRamp[k + 1].y - kRamp[k].y) * f,
                            kRamp[k].z + (kRamp[k + 1].z - kRamp[k].z) * f};
        color = select(here, blend, color);
    }
    return color;
}

// What a lit or unlit shader reads of a textured material: the texture and the triangle's uvs.
// Untextured (binding null) where the material has no texture or the mesh no uvs.
struct Texturing {
    const TextureBinding* binding = nullptr;
    Uvs uvs;
    // In a run (shade_run.h): the texels of the eight lanes being shaded, sampled ahead for the
    // whole run, as three planes of eight (red, green, blue); null elsewhere.
    const float* sampled = nullptr;
    explicit Texturing(const ShadingInputs& in) : uvs(in) {}
    void gather(const ShadingInputs& in, std::uint32_t t, const Material& m) {
        binding = m.base_color_texture && uvs.has_uvs ? &m.base_color_texture : nullptr;
        if (binding)
            uvs.gather(in, t, binding->transform.is_identity() ? nullptr : &binding->transform);
    }
    // color x texel, or color untextured.
    template <class T>
    BARYON_INLINE Vec3<T> modulate(const ShadingInputs& in, const Vec3<T>& color, const Vec3<T>& b,
                                   const ScreenPoint<T>& q) const {
        if (!binding) return color;
        const Vec3<T> t = texel_at(in, b, q);
        return {color.x * t.x, color.y * t.y, color.z * t.z};
    }

  private:
    BARYON_INLINE Vec3<float> texel_at(const ShadingInputs& in, const Vec3<float>& b,
                                       const ScreenPoint<float>& q) const {
        return texel(in, *binding, uvs, b, q);
    }
#if BARYON_SIMD
    BARYON_INLINE Vec3<Floats> texel_at(const ShadingInputs& in, const Vec3<Floats>& b,
                                        const ScreenPoint<Floats>& q) const {
        return sampled ? load_planes(sampled) : texel(in, *binding, uvs, b, q);
    }
#endif
};

}  // namespace shader_parts

// base colour x interpolated vertex colours, unlit.
struct UnlitShader {
    static constexpr ShadingMode kMode = ShadingMode::unlit;
    // Runs: a texel is sampled eight at a time (sample8()).
    static constexpr bool kLit = false, kCorners = false, kBarycentric = true, kRuns = true;
    struct Triangle {
        shader_parts::Corners corners;
        shader_parts::Texturing texturing;
        glm::vec3 base_color{0.0f};
        explicit Triangle(const ShadingInputs& in) : corners(in), texturing(in) {}
    };
    static void gather(const ShadingInputs& in, std::uint32_t t, bool, const glm::vec3*,
                       Triangle& tri) {
        tri.corners.gather(in, t);
        const Material& m = in.material(t);
        tri.base_color = m.base_color;
        tri.texturing.gather(in, t, m);
    }
    template <class T>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs& in, const Triangle& tri,
                                       const Vec3<T>& b, const ScreenPoint<T>& q) {
        return tri.texturing.modulate(in, shader_parts::albedo(tri.base_color, tri.corners, b), b,
                                      q);
    }
#if BARYON_SIMD
    static void shade_run(const ShadingInputs& in, const Triangle& tri,
                          const HomogeneousEdges& edges, const float* ndc_x, float ndc_y, int count,
                          std::uint8_t* out);
#endif
    // Whether the tile loop hands shade_run() a triangle's whole run rather than eight pixels at
    // a time: where the run shares work (a texture's sampling, one encoded colour). Elsewhere
    // the longer run's branches cost more than they save.
    static bool long_runs(const Triangle& tri) {
        return tri.texturing.binding || !tri.corners.has_colors;
    }
};

// The face lit once, at its centroid with the geometric normal.
struct FlatShader {
    static constexpr ShadingMode kMode = ShadingMode::flat;
    // Barycentric only for a texture's coordinates: the light is the face's.
    static constexpr bool kLit = true, kCorners = true, kBarycentric = true, kRuns = false;
    struct Triangle {
        glm::vec3 color{0.0f};
        shader_parts::Texturing texturing;
        explicit Triangle(const ShadingInputs& in) : texturing(in) {}
    };
    static void light_corners(const ShadingInputs& in, std::uint32_t t, bool back_facing,
                              glm::vec3 corners[3]);
    static void gather(const ShadingInputs& in, std::uint32_t t, bool, const glm::vec3* corners,
                       Triangle& tri) {
        tri.color = corners[0];
        tri.texturing.gather(in, t, in.material(t));
    }
    template <class T>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs& in, const Triangle& tri,
                                       const Vec3<T>& b, const ScreenPoint<T>& q) {
        return tri.texturing.modulate(in, splat<T>(tri.color), b, q);
    }
};

// Lit at the corners (each with its own rendering normal), the colours interpolated. The
// rasterizer may light each vertex once instead, front and back (kVertexLighting), when every
// vertex has one material and a normal.
struct GouraudShader {
    static constexpr ShadingMode kMode = ShadingMode::gouraud;
    static constexpr bool kLit = true, kCorners = true, kBarycentric = true, kRuns = true;
    static constexpr bool kVertexLighting = true;
    // A texture multiplies the whole interpolated light (fixed-function GL's GL_MODULATE):
    // the corners hold base colour x light, not the two apart.
    struct Triangle {
        const glm::vec3* corner = nullptr;  // the three lit corners, read where they were lit
        shader_parts::Texturing texturing;
        explicit Triangle(const ShadingInputs& in) : texturing(in) {}
    };
    static void light_corners(const ShadingInputs& in, std::uint32_t t, bool back_facing,
                              glm::vec3 corners[3]);
    static void gather(const ShadingInputs& in, std::uint32_t t, bool, const glm::vec3* corners,
                       Triangle& tri) {
        tri.corner = corners;
        tri.texturing.gather(in, t, in.material(t));
    }
    template <class T, class Tri>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs& in, const Tri& tri, const Vec3<T>& b,
                                       const ScreenPoint<T>& q) {
        return tri.texturing.modulate(in, interpolate(b, tri.corner), b, q);
    }
#if BARYON_SIMD
    static void shade_run(const ShadingInputs& in, const Triangle& tri,
                          const HomogeneousEdges& edges, const float* ndc_x, float ndc_y, int count,
                          std::uint8_t* out);
    static bool long_runs(const Triangle& tri) {
        return tri.texturing.binding;
    }
    // A triangle per lane (FragmentQueue).
    // Untextured triangles only: FragmentQueue shades a textured one alone.
    struct TriangleLanes {
        Vec3<Floats> corner[3]{};
        shader_parts::Texturing texturing;  // none
        explicit TriangleLanes(const ShadingInputs& in) : texturing(in) {}
        void restart() {}
        bool accepts(const Triangle&) const { return true; }
        void load(int lane, const Triangle& tri) {
            for (int k = 0; k < 3; ++k) set_lane(corner[k], lane, tri.corner[k]);
        }
    };
    static void shade_fragments(const ShadingInputs& in, const TriangleLanes& tri,
                                const FragmentLanes& fragments, Vec3<Floats>& out);
#endif
};

// Rendering normals interpolated and renormalised, lit per pixel; turned towards the viewer on
// a triangle seen from behind.
struct PhongShader {
    static constexpr ShadingMode kMode = ShadingMode::phong;
    static constexpr bool kLit = true, kCorners = false, kBarycentric = true, kRuns = true;
    struct Triangle {
        shader_parts::Corners corners;
        shader_parts::Texturing texturing;
        const Material* material = nullptr;
        bool back_facing = false;
        explicit Triangle(const ShadingInputs& in) : corners(in), texturing(in) {}
    };
    static void gather(const ShadingInputs& in, std::uint32_t t, bool back_facing, const glm::vec3*,
                       Triangle& tri) {
        tri.corners.gather(in, t);
        tri.material = &in.material(t);
        tri.texturing.gather(in, t, *tri.material);
        tri.back_facing = back_facing;
    }
    template <class T, class Tri>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs& in, const Tri& tri, const Vec3<T>& b,
                                       const ScreenPoint<T>& q) {
        const Material& m = *tri.material;
        const Vec3<T> albedo =
            tri.texturing.modulate(in, shader_parts::albedo(m.base_color, tri.corners, b), b, q);
        const Vec3<T> n =
            shader_parts::turned(tri.back_facing, shader_parts::shading_normal(tri.corners, b));
        const Vec3<T> view = in.orthographic
                                 ? splat<T>(-in.forward)
                                 : unit_towards(in.eye, interpolate(b, tri.corners.position));
        return blinn_phong_lanes(m, albedo, n, view, in.lighting);
    }
#if BARYON_SIMD
    static void shade_run(const ShadingInputs& in, const Triangle& tri,
                          const HomogeneousEdges& edges, const float* ndc_x, float ndc_y, int count,
                          std::uint8_t* out);
    static bool long_runs(const Triangle& tri) {
        return tri.texturing.binding;
    }
    // A triangle per lane (FragmentQueue); the lanes share one material, which Blinn-Phong
    // reads as a whole.
    // Untextured triangles only: FragmentQueue shades a textured one alone.
    struct TriangleLanes {
        shader_parts::CornerLanes corners;
        shader_parts::Texturing texturing;  // none
        const Material* material = nullptr;
        FloatMask back_facing{};
        explicit TriangleLanes(const ShadingInputs& in) : corners(in), texturing(in) {}
        // A new batch: any material again.
        void restart() { material = nullptr; }
        bool accepts(const Triangle& tri) const {
            return material == nullptr || material == tri.material;
        }
        void load(int lane, const Triangle& tri) {
            corners.load(lane, tri.corners);
            material = tri.material;
            back_facing.v[lane] = tri.back_facing ? -1 : 0;
        }
    };
    static void shade_fragments(const ShadingInputs& in, const TriangleLanes& tri,
                                const FragmentLanes& fragments, Vec3<Floats>& out);
#endif
};

// Teaching view: (alpha, beta, gamma) as (R, G, B).
struct BarycentricShader {
    static constexpr ShadingMode kMode = ShadingMode::barycentric;
    static constexpr bool kLit = false, kCorners = false, kBarycentric = true, kRuns = false;
    struct Triangle {
        explicit Triangle(const ShadingInputs&) {}
    };
    static void gather(const ShadingInputs&, std::uint32_t, bool, const glm::vec3*, Triangle&) {}
    template <class T>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs&, const Triangle&, const Vec3<T>& b,
                                       const ScreenPoint<T>&) {
        return b;
    }
};

// Teaching view: the world-space rendering normal, unturned, as n * 0.5 + 0.5.
struct NormalShader {
    static constexpr ShadingMode kMode = ShadingMode::normal;
    static constexpr bool kLit = false, kCorners = false, kBarycentric = true, kRuns = false;
    using Triangle = shader_parts::Corners;
    static void gather(const ShadingInputs& in, std::uint32_t t, bool, const glm::vec3*,
                       Triangle& tri) {
        tri.gather(in, t);
    }
    template <class T>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs&, const Triangle& tri, const Vec3<T>& b,
                                       const ScreenPoint<T>&) {
        const Vec3<T> n = shader_parts::shading_normal(tri, b);
        return {n.x * 0.5f + 0.5f, n.y * 0.5f + 0.5f, n.z * 0.5f + 0.5f};
    }
};

// Teaching view: linear view depth as grey, white at in.depth_near, black at in.depth_far.
struct DepthShader {
    static constexpr ShadingMode kMode = ShadingMode::depth;
    static constexpr bool kLit = false, kCorners = false, kBarycentric = true, kRuns = false;
    struct Triangle {
        glm::vec3 position[3]{};
        explicit Triangle(const ShadingInputs&) {}
    };
    static void gather(const ShadingInputs& in, std::uint32_t t, bool, const glm::vec3*,
                       Triangle& tri) {
        const glm::uvec3 idx = in.soup->triangles[t];
        for (int k = 0; k < 3; ++k) tri.position[k] = in.soup->positions[idx[k]];
    }
    template <class T>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs& in, const Triangle& tri,
                                       const Vec3<T>& b, const ScreenPoint<T>&) {
        const Vec3<T> p = interpolate(b, tri.position);
        const Vec3<T> from_eye{p.x - in.eye.x, p.y - in.eye.y, p.z - in.eye.z};
        const T depth = dot(from_eye, in.forward);
        const float span = std::max(in.depth_far - in.depth_near, 1e-20f);
        const T grey = shader_parts::clamp01(T(1.0f) - (depth - in.depth_near) / span);
        return {grey, grey, grey};
    }
};

// Teaching view: the texture coordinates' fractional parts as (red, green), blue 0; black where
// the mesh has none.
struct UvShader {
    static constexpr ShadingMode kMode = ShadingMode::uv;
    static constexpr bool kLit = false, kCorners = false, kBarycentric = true, kRuns = false;
    using Triangle = shader_parts::Uvs;
    static void gather(const ShadingInputs& in, std::uint32_t t, bool, const glm::vec3*,
                       Triangle& tri) {
        tri.gather(in, t);
    }
    template <class T>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs&, const Triangle& tri, const Vec3<T>& b,
                                       const ScreenPoint<T>&) {
        if (!tri.has_uvs) return splat<T>(glm::vec3(0.0f));
        T u, v;
        tri.at(b, u, v);
        return {fractional_part(u), fractional_part(v), T(0.0f)};
    }
};

// Teaching view: the level of detail a texture is sampled at, as a ramp over the mip levels
// (shader_parts::mip_ramp()); grey where a triangle is untextured.
struct MipLevelShader {
    static constexpr ShadingMode kMode = ShadingMode::mip_level;
    static constexpr bool kLit = false, kCorners = false, kBarycentric = true, kRuns = false;
    using Triangle = shader_parts::Texturing;
    static void gather(const ShadingInputs& in, std::uint32_t t, bool, const glm::vec3*,
                       Triangle& tri) {
        tri.gather(in, t, in.material(t));
    }
    template <class T>
    BARYON_INLINE static Vec3<T> shade(const ShadingInputs& in, const Triangle& tri, const Vec3<T>&,
                                       const ScreenPoint<T>& q) {
        if (!tri.binding) return splat<T>(glm::vec3(0.25f));
        T dx[2], dy[2];
        tri.uvs.derivatives(in, q, dx, dy);
        const Texture& texture = *tri.binding->texture;
        return shader_parts::mip_ramp(
            level_lanes(dx, dy, texture.width(), texture.height()),
            float(mip_level_count(texture.width(), texture.height()) - 1));
    }

  private:
    BARYON_INLINE static float level_lanes(const float dx[2], const float dy[2], int w, int h) {
        return level_of_detail({dx[0], dx[1]}, {dy[0], dy[1]}, w, h);
    }
#if BARYON_SIMD
    BARYON_INLINE static Floats level_lanes(const Floats dx[2], const Floats dy[2], int w, int h) {
        Floats lambda;
        for (int i = 0; i < kShadeRun; ++i)
            lambda.v[i] = level_of_detail({dx[0].v[i], dx[1].v[i]}, {dy[0].v[i], dy[1].v[i]}, w, h);
        return lambda;
    }
#endif
};

// Every shader, in the order of kShadingModes.
using Shaders = std::tuple<FlatShader, GouraudShader, PhongShader, UnlitShader, BarycentricShader,
                           NormalShader, DepthShader, UvShader, MipLevelShader>;

namespace shader_parts {
template <std::size_t... i>
constexpr bool lists_every_mode(std::index_sequence<i...>) {
    return sizeof...(i) == std::size(kShadingModes) &&
           ((std::tuple_element_t<i, Shaders>::kMode == kShadingModes[i]) && ...);
}
}  // namespace shader_parts
static_assert(
    shader_parts::lists_every_mode(std::make_index_sequence<std::tuple_size_v<Shaders>>{}),
    "Shaders lists one shader per ShadingMode, in the order of kShadingModes");

// Shader's corners may be lit once per vertex, front and back, instead of per triangle
// (kVertexLighting, which only Gouraud declares).
template <class Shader>
constexpr bool lights_vertices() {
    if constexpr (requires { Shader::kVertexLighting; })
        return Shader::kVertexLighting;
    else
        return false;
}

// Calls f(std::type_identity<Shader>{}) for the shader of the runtime `mode`: one choice per
// frame, so that the per-pixel code is compiled once per shader with no branch on the mode.
template <class F>
inline void dispatch(ShadingMode mode, F&& f) {
    [&]<std::size_t... i>(std::index_sequence<i...>) {
        (void)((std::tuple_element_t<i, Shaders>::kMode == mode
                    ? (f(std::type_identity<std::tuple_element_t<i, Shaders>>{}), true)
                    : false) ||
               ...);
    }
    (std::make_index_sequence<std::tuple_size_v<Shaders>>{});
}

// What Shader reads of triangle t, seen from behind when back_facing; `corners` is what
// light_corners() gave, for the shaders with kCorners. For callers that meet a triangle once
// (the ray caster, tests); the tile loop gathers into one Triangle in place instead.
template <class Shader>
inline typename Shader::Triangle triangle_of(const ShadingInputs& in, std::uint32_t t,
                                             bool back_facing, const glm::vec3* corners) {
    typename Shader::Triangle tri(in);
    Shader::gather(in, t, back_facing, corners, tri);
    return tri;
}

// The colour that Shader gives triangle t at barycentric coordinates b, seen at q (NDC: where a
// texture's level of detail is taken) (see triangle_of()). For
// callers that shade one point of a triangle at a time (the ray caster).
template <class Shader>
inline glm::vec3 shade_point(const ShadingInputs& in, std::uint32_t t, const glm::vec3& b,
                             glm::vec2 q, bool back_facing, const glm::vec3* corners) {
    const typename Shader::Triangle tri = triangle_of<Shader>(in, t, back_facing, corners);
    return to_glm(Shader::template shade<float>(in, tri, from_glm<float>(b), {q.x, q.y}));
}

// Gouraud's light at vertex v with material m, front and back (the soup has rendering normals).
inline void light_vertex_two_sided(const ShadingInputs& in, std::uint32_t v, const Material& m,
                                   glm::vec3& front, glm::vec3& back) {
    const TriangleSoup& soup = *in.soup;
    Vec3<float> f, k;
    blinn_phong_two_sided_lanes(m, from_glm<float>(m.base_color * in.vertex_color(v)),
                                from_glm<float>(soup.normals[v]),
                                from_glm<float>(in.to_eye(soup.positions[v])), in.lighting, f, k);
    front = to_glm(f);
    back = to_glm(k);
}

#if BARYON_SIMD
// light_vertex_two_sided() for eight vertices of one material at once, bit for bit: positions
// p, unit normals n and vertex colours (null: white) of vertices [0, 8), `to_eye` the constant
// direction towards the eye of an orthographic camera or null for a perspective one at `eye`.
// Writes front and back for vertex i to out[2 i] and out[2 i + 1].
void light_vertices_two_sided(const Material& m, const Lighting& lighting, const glm::vec3* p,
                              const glm::vec3* n, const glm::vec3* colors, const glm::vec3& eye,
                              const glm::vec3* to_eye, glm::vec3* out);
#endif

}  // namespace baryon::raster
