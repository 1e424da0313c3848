#include "raster/detail/shade_run.h"

#include <cmath>
#include <cstring>

#include "core/simd.h"
#include "raster/detail/shading.h"

namespace baryon::raster {

namespace {

using Floats = float __attribute__((vector_size(kShadeRun * sizeof(float))));
using Lanes = std::int32_t __attribute__((vector_size(kShadeRun * sizeof(std::int32_t))));

struct Vec3s {
    Floats x, y, z;
};

// The helpers are inlined into each clone, so that each is compiled for that clone's target.
#define BARYON_INLINE inline __attribute__((always_inline))

// perspective_barycentric() in eight lanes, the same operations in the same order.
BARYON_INLINE void barycentric_lanes(const HomogeneousEdges& edges, const float* ndc_x, float ndc_y,
                                     Floats b[3]) {
    Floats qx;
    std::memcpy(&qx, ndc_x, sizeof qx);
    // dot(e, q) with q = (x, y, 1), summed as glm sums: (e.x*x + e.y*y) + e.z*1.
    for (int i = 0; i < 3; ++i) {
        const glm::vec3& e = edges.e[i];
        b[i] = (e.x * qx + e.y * ndc_y) + e.z * 1.0f;
    }
    const Floats sum = (b[0] + b[1]) + b[2];
    const Lanes degenerate = sum == 0.0f;
    for (int i = 0; i < 3; ++i) {
        b[i] = b[i] / sum;
        b[i] = b[i] < 0.0f ? Floats{} : b[i];  // glm::max(v, 0): (v < 0) ? 0 : v
    }
    const Floats clamped_sum = (b[0] + b[1]) + b[2];
    for (int i = 0; i < 3; ++i) {
        b[i] = b[i] / clamped_sum;
        b[i] = degenerate ? Floats{} + 1.0f / 3.0f : b[i];
    }
}

// interpolate(): (b0 * a0 + b1 * a1) + b2 * a2 per component.
// (Vectors go in and out by reference: by value their ABI would differ between the clones.)
BARYON_INLINE void interpolate_lanes(const Floats b[3], const glm::vec3 a[3], Vec3s& out) {
    out = {(b[0] * a[0].x + b[1] * a[1].x) + b[2] * a[2].x,
           (b[0] * a[0].y + b[1] * a[1].y) + b[2] * a[2].y,
           (b[0] * a[0].z + b[1] * a[1].z) + b[2] * a[2].z};
}

// to_byte() per lane: NaN and v <= 0 give 0, v >= 1 gives 255, else v * 255 + 0.5 truncated.
BARYON_INLINE void byte_lanes(const Floats& v, Lanes& out) {
    const Floats scaled = v * 255.0f + 0.5f;
    const Lanes truncated =
        __builtin_convertvector(v > 0.0f ? (v >= 1.0f ? Floats{} : scaled) : Floats{}, Lanes);
    out = v > 0.0f ? (v >= 1.0f ? Lanes{} + 255 : truncated) : Lanes{};
}

BARYON_INLINE void write_lanes(const Vec3s& color, std::uint8_t* out) {
    Lanes r, g, b;
    byte_lanes(color.x, r);
    byte_lanes(color.y, g);
    byte_lanes(color.z, b);
    for (int i = 0; i < kShadeRun; ++i) {
        out[3 * i + 0] = std::uint8_t(r[i]);
        out[3 * i + 1] = std::uint8_t(g[i]);
        out[3 * i + 2] = std::uint8_t(b[i]);
    }
}

// Each lane's square root, in place (the vector extensions have none).
BARYON_INLINE void sqrt_lanes(Floats& v) {
    for (int i = 0; i < kShadeRun; ++i) v[i] = std::sqrt(v[i]);
}

}  // namespace

BARYON_TARGET_CLONES void shade_gouraud_run(const HomogeneousEdges& edges,
                                            const glm::vec3 corners[3], const float* ndc_x,
                                            float ndc_y, std::uint8_t* out) {
    Floats b[3];
    barycentric_lanes(edges, ndc_x, ndc_y, b);
    Vec3s color;
    interpolate_lanes(b, corners, color);
    write_lanes(color, out);
}

BARYON_TARGET_CLONES void shade_phong_run(const HomogeneousEdges& edges, const PhongTriangle& t,
                                          const Lighting& lighting, const glm::vec3& eye,
                                          const glm::vec3* to_eye, const float* ndc_x, float ndc_y,
                                          std::uint8_t* out) {
    Floats b[3];
    barycentric_lanes(edges, ndc_x, ndc_y, b);
    const Material& m = *t.material;
    Vec3s albedo{Floats{} + m.base_color.x, Floats{} + m.base_color.y, Floats{} + m.base_color.z};
    if (t.has_colors) {
        Vec3s tint;
        interpolate_lanes(b, t.color, tint);
        albedo = {albedo.x * tint.x, albedo.y * tint.y, albedo.z * tint.z};
    }
    // shading_normal(): the interpolated normal renormalised, the geometric one where it
    // vanishes; turned towards the viewer for a triangle seen from behind.
    Vec3s n{Floats{}, Floats{}, Floats{}};
    Lanes usable{};
    if (t.has_normals) {
        interpolate_lanes(b, t.normal, n);
        Floats length = (n.x * n.x + n.y * n.y) + n.z * n.z;
        sqrt_lanes(length);
        usable = length > 1e-12f;
        n = {n.x / length, n.y / length, n.z / length};
    }
    bool all_usable = true;
    for (int i = 0; i < kShadeRun; ++i) all_usable &= usable[i] != 0;
    if (!all_usable) {
        const glm::vec3 g = unit_geometric_normal(t.position[0], t.position[1], t.position[2]);
        n = {usable ? n.x : Floats{} + g.x, usable ? n.y : Floats{} + g.y,
             usable ? n.z : Floats{} + g.z};
    }
    if (t.back_facing) n = {-n.x, -n.y, -n.z};
    Vec3s view;
    if (to_eye) {
        view = {Floats{} + to_eye->x, Floats{} + to_eye->y, Floats{} + to_eye->z};
    } else {
        Vec3s p;
        interpolate_lanes(b, t.position, p);
        const Floats dx = eye.x - p.x, dy = eye.y - p.y, dz = eye.z - p.z;
        Floats length = (dx * dx + dy * dy) + dz * dz;
        sqrt_lanes(length);
        const Floats inverse = 1.0f / length;
        view = {dx * inverse, dy * inverse, dz * inverse};
    }
    // blinn_phong(), lane by lane where its branches differ.
    Vec3s diffuse{Floats{} + lighting.ambient.x, Floats{} + lighting.ambient.y,
                  Floats{} + lighting.ambient.z};
    Vec3s highlight{Floats{}, Floats{}, Floats{}};
    for (const DirectionalLight& light : lighting.lights) {
        const glm::vec3 l = light.direction;
        const Floats n_dot_l = (n.x * l.x + n.y * l.y) + n.z * l.z;
        const Lanes lit = !(n_dot_l <= 0.0f);  // NaN too, as blinn_phong() lets it through
        diffuse = {lit ? diffuse.x + light.color.x * n_dot_l : diffuse.x,
                   lit ? diffuse.y + light.color.y * n_dot_l : diffuse.y,
                   lit ? diffuse.z + light.color.z * n_dot_l : diffuse.z};
        if (!(m.specular > 0.0f)) continue;
        const Floats hx = l.x + view.x, hy = l.y + view.y, hz = l.z + view.z;
        Floats length = (hx * hx + hy * hy) + hz * hz;
        sqrt_lanes(length);
        const Floats inverse = 1.0f / length;
        const Floats n_dot_h = (n.x * (hx * inverse) + n.y * (hy * inverse)) + n.z * (hz * inverse);
        for (int i = 0; i < kShadeRun; ++i) {
            if (!lit[i] || !(n_dot_h[i] > 0.0f)) continue;
            const float power = std::pow(n_dot_h[i], m.shininess);
            highlight.x[i] += light.color.x * power;
            highlight.y[i] += light.color.y * power;
            highlight.z[i] += light.color.z * power;
        }
    }
    write_lanes({albedo.x * diffuse.x + m.specular * highlight.x,
                 albedo.y * diffuse.y + m.specular * highlight.y,
                 albedo.z * diffuse.z + m.specular * highlight.z},
                out);
}

BARYON_TARGET_CLONES void light_vertices_two_sided(const Material& m, const Lighting& lighting,
                                                   const glm::vec3* p, const glm::vec3* n,
                                                   const glm::vec3* colors, const glm::vec3& eye,
                                                   const glm::vec3* to_eye, glm::vec3* out) {
    // The eight vertices' vectors, one component per vector register.
    float lanes[3][3][kShadeRun];
    for (int i = 0; i < kShadeRun; ++i)
        for (int c = 0; c < 3; ++c) {
            lanes[0][c][i] = n[i][c];
            lanes[1][c][i] = colors ? colors[i][c] : 1.0f;
            lanes[2][c][i] = p[i][c];
        }
    Vec3s normal, tint, position;
    std::memcpy(&normal.x, lanes[0][0], sizeof(Floats));
    std::memcpy(&normal.y, lanes[0][1], sizeof(Floats));
    std::memcpy(&normal.z, lanes[0][2], sizeof(Floats));
    std::memcpy(&tint.x, lanes[1][0], sizeof(Floats));
    std::memcpy(&tint.y, lanes[1][1], sizeof(Floats));
    std::memcpy(&tint.z, lanes[1][2], sizeof(Floats));
    std::memcpy(&position.x, lanes[2][0], sizeof(Floats));
    std::memcpy(&position.y, lanes[2][1], sizeof(Floats));
    std::memcpy(&position.z, lanes[2][2], sizeof(Floats));
    const Vec3s albedo{m.base_color.x * tint.x, m.base_color.y * tint.y, m.base_color.z * tint.z};
    // glm::normalize(x) is x * (1 / sqrt(dot(x, x))), the dot summed left to right.
    Vec3s view;
    if (to_eye) {
        view = {Floats{} + to_eye->x, Floats{} + to_eye->y, Floats{} + to_eye->z};
    } else {
        const Floats dx = eye.x - position.x, dy = eye.y - position.y, dz = eye.z - position.z;
        Floats length = (dx * dx + dy * dy) + dz * dz;
        sqrt_lanes(length);
        const Floats inverse = 1.0f / length;
        view = {dx * inverse, dy * inverse, dz * inverse};
    }
    Vec3s diffuse[2], highlight[2];
    for (int side = 0; side < 2; ++side) {
        diffuse[side] = {Floats{} + lighting.ambient.x, Floats{} + lighting.ambient.y,
                         Floats{} + lighting.ambient.z};
        highlight[side] = {Floats{}, Floats{}, Floats{}};
    }
    for (const DirectionalLight& light : lighting.lights) {
        const glm::vec3 l = light.direction;
        const Floats n_dot_l = (normal.x * l.x + normal.y * l.y) + normal.z * l.z;
        const Lanes nan = n_dot_l != n_dot_l;
        const Lanes front = n_dot_l > 0.0f, back = n_dot_l < 0.0f;
        // A NaN lights both sides with NaN, as blinn_phong() does.
        const Lanes lit[2] = {front | nan, back | nan};
        const Floats facing_dot_l[2] = {n_dot_l, nan ? n_dot_l : -n_dot_l};
        for (int side = 0; side < 2; ++side) {
            Vec3s& d = diffuse[side];
            d.x = lit[side] ? d.x + light.color.x * facing_dot_l[side] : d.x;
            d.y = lit[side] ? d.y + light.color.y * facing_dot_l[side] : d.y;
            d.z = lit[side] ? d.z + light.color.z * facing_dot_l[side] : d.z;
        }
        if (!(m.specular > 0.0f)) continue;
        const Floats hx = l.x + view.x, hy = l.y + view.y, hz = l.z + view.z;
        Floats length = (hx * hx + hy * hy) + hz * hz;
        sqrt_lanes(length);
        const Floats inverse = 1.0f / length;
        const Floats n_dot_h =
            (normal.x * (hx * inverse) + normal.y * (hy * inverse)) + normal.z * (hz * inverse);
        // The highlight's power is taken one lane at a time, only where it is used.
        for (int i = 0; i < kShadeRun; ++i) {
            for (int side = 0; side < 2; ++side) {
                if (!(side == 0 ? front[i] : back[i])) continue;
                const float facing_dot_h = side == 0 ? n_dot_h[i] : -n_dot_h[i];
                if (!(facing_dot_h > 0.0f)) continue;
                const float power = std::pow(facing_dot_h, m.shininess);
                Vec3s& h = highlight[side];
                h.x[i] += light.color.x * power;
                h.y[i] += light.color.y * power;
                h.z[i] += light.color.z * power;
            }
        }
    }
    for (int side = 0; side < 2; ++side) {
        const Floats r = albedo.x * diffuse[side].x + m.specular * highlight[side].x;
        const Floats g = albedo.y * diffuse[side].y + m.specular * highlight[side].y;
        const Floats b = albedo.z * diffuse[side].z + m.specular * highlight[side].z;
        for (int i = 0; i < kShadeRun; ++i) out[2 * i + side] = glm::vec3(r[i], g[i], b[i]);
    }
}

}  // namespace baryon::raster
