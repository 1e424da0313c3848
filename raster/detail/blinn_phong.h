// Blinn-Phong (raster/lighting.h has the formula), written once over T = float or Floats: the
// scalar instance is the reference that blinn_phong() and every per-pixel and per-vertex path
// call, the eight-wide instance is what the runs of pixels and vertices call. Where the scalar
// code would branch per light, the vector code selects per lane, and a light that no lane needs
// is skipped in both, so the bits are the same.
#pragma once

#include "raster/detail/lanes.h"
#include "raster/lighting.h"
#include "raster/material.h"

namespace baryon::raster {

// `lighting` normalized(), `n` and `v` unit vectors.
template <class T>
BARYON_INLINE Vec3<T> blinn_phong_lanes(const Material& m, const Vec3<T>& albedo, const Vec3<T>& n,
                                        const Vec3<T>& v, const Lighting& lighting) {
    Vec3<T> diffuse = splat<T>(lighting.ambient);
    Vec3<T> highlight = splat<T>(glm::vec3(0.0f));
    for (const DirectionalLight& light : lighting.lights) {
        const glm::vec3& l = light.direction;
        const T n_dot_l = dot(n, l);
        const MaskOf<T> lit = !(n_dot_l <= 0.0f);  // NaN too: it lets NaN through to the colour
        if (!any(lit)) continue;
        diffuse =
            select(lit,
                   Vec3<T>{diffuse.x + light.color.x * n_dot_l, diffuse.y + light.color.y * n_dot_l,
                           diffuse.z + light.color.z * n_dot_l},
                   diffuse);
        if (!(m.specular > 0.0f)) continue;
        // normalize(l + v) and its dot with n.
        const T hx = l.x + v.x, hy = l.y + v.y, hz = l.z + v.z;
        const T inverse = 1.0f / sqrt_of((hx * hx + hy * hy) + hz * hz);
        const T n_dot_h = (n.x * (hx * inverse) + n.y * (hy * inverse)) + n.z * (hz * inverse);
        add_power(lit & (n_dot_h > 0.0f), n_dot_h, m.shininess, light.color, highlight);
    }
    return {albedo.x * diffuse.x + m.specular * highlight.x,
            albedo.y * diffuse.y + m.specular * highlight.y,
            albedo.z * diffuse.z + m.specular * highlight.z};
}

// blinn_phong_lanes() with normal n into `front` and with -n into `back`, bit for bit, sharing
// the half vectors: N.L and N.H only change sign, so each light's highlight is raised to the
// shininess for at most one of the two sides.
template <class T>
BARYON_INLINE void blinn_phong_two_sided_lanes(const Material& m, const Vec3<T>& albedo,
                                               const Vec3<T>& n, const Vec3<T>& v,
                                               const Lighting& lighting, Vec3<T>& front,
                                               Vec3<T>& back) {
    Vec3<T> diffuse[2] = {splat<T>(lighting.ambient), splat<T>(lighting.ambient)};
    Vec3<T> highlight[2] = {splat<T>(glm::vec3(0.0f)), splat<T>(glm::vec3(0.0f))};
    for (const DirectionalLight& light : lighting.lights) {
        const glm::vec3& l = light.direction;
        const T n_dot_l = dot(n, l);
        const MaskOf<T> nan = n_dot_l != n_dot_l;
        const MaskOf<T> faces[2] = {n_dot_l > 0.0f, n_dot_l < 0.0f};
        // A NaN normal lights both sides with NaN, as blinn_phong_lanes() does; N.L = 0 neither.
        const MaskOf<T> lit[2] = {MaskOf<T>(faces[0] | nan), MaskOf<T>(faces[1] | nan)};
        if (!any(lit[0] | lit[1])) continue;
        const T facing_dot_l[2] = {n_dot_l, select(nan, n_dot_l, -n_dot_l)};
        for (int side = 0; side < 2; ++side) {
            const Vec3<T>& d = diffuse[side];
            diffuse[side] = select(lit[side],
                                   Vec3<T>{d.x + light.color.x * facing_dot_l[side],
                                           d.y + light.color.y * facing_dot_l[side],
                                           d.z + light.color.z * facing_dot_l[side]},
                                   d);
        }
        if (!(m.specular > 0.0f) || !any(faces[0] | faces[1])) continue;
        const T hx = l.x + v.x, hy = l.y + v.y, hz = l.z + v.z;
        const T inverse = 1.0f / sqrt_of((hx * hx + hy * hy) + hz * hz);
        const T n_dot_h = (n.x * (hx * inverse) + n.y * (hy * inverse)) + n.z * (hz * inverse);
        const T minus_n_dot_h = -n_dot_h;
        add_power(faces[0] & (n_dot_h > 0.0f), n_dot_h, m.shininess, light.color, highlight[0]);
        add_power(faces[1] & (minus_n_dot_h > 0.0f), minus_n_dot_h, m.shininess, light.color,
                  highlight[1]);
    }
    Vec3<T>* out[2] = {&front, &back};
    for (int side = 0; side < 2; ++side)
        *out[side] = {albedo.x * diffuse[side].x + m.specular * highlight[side].x,
                      albedo.y * diffuse[side].y + m.specular * highlight[side].y,
                      albedo.z * diffuse[side].z + m.specular * highlight[side].z};
}

}  // namespace baryon::raster
