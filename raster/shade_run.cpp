#include "raster/shade_run.h"

#include <cmath>
#include <cstring>

namespace baryon::raster {

namespace {

using Floats = float __attribute__((vector_size(kShadeRun * sizeof(float))));
using Lanes = std::int32_t __attribute__((vector_size(kShadeRun * sizeof(std::int32_t))));

}  // namespace

__attribute__((target_clones("avx2", "default"))) void shade_gouraud_run(
    const HomogeneousEdges& edges, const glm::vec3 corners[3], const float* ndc_x, float ndc_y,
    std::uint8_t* out) {
    Floats qx;
    std::memcpy(&qx, ndc_x, sizeof qx);
    // dot(e, q) with q = (x, y, 1), summed as glm sums: (e.x*x + e.y*y) + e.z*1.
    Floats b[3];
    for (int i = 0; i < 3; ++i) {
        const glm::vec3& e = edges.e[i];
        b[i] = (e.x * qx + e.y * ndc_y) + e.z * 1.0f;
    }
    const Floats sum = (b[0] + b[1]) + b[2];
    const Lanes degenerate = sum == 0.0f;
    for (Floats& v : b) {
        v = v / sum;
        v = v < 0.0f ? Floats{} : v;  // glm::max(v, 0): (v < 0) ? 0 : v
    }
    const Floats clamped_sum = (b[0] + b[1]) + b[2];
    for (Floats& v : b) {
        v = v / clamped_sum;
        v = degenerate ? Floats{} + 1.0f / 3.0f : v;
    }
    Lanes bytes[3];
    for (int c = 0; c < 3; ++c) {
        const Floats v = (b[0] * corners[0][c] + b[1] * corners[1][c]) + b[2] * corners[2][c];
        // to_byte(): NaN and v <= 0 give 0, v >= 1 gives 255, else v * 255 + 0.5 truncated.
        const Floats scaled = v * 255.0f + 0.5f;
        const Lanes truncated =
            __builtin_convertvector(v > 0.0f ? (v >= 1.0f ? Floats{} : scaled) : Floats{}, Lanes);
        bytes[c] = v > 0.0f ? (v >= 1.0f ? Lanes{} + 255 : truncated) : Lanes{};
    }
    for (int i = 0; i < kShadeRun; ++i) {
        out[3 * i + 0] = std::uint8_t(bytes[0][i]);
        out[3 * i + 1] = std::uint8_t(bytes[1][i]);
        out[3 * i + 2] = std::uint8_t(bytes[2][i]);
    }
}

namespace {

struct Vec3s {
    Floats x, y, z;
};

}  // namespace

__attribute__((target_clones("avx2", "default"))) void light_vertices_two_sided(
    const Material& m, const Lighting& lighting, const glm::vec3* p, const glm::vec3* n,
    const glm::vec3* colors, const glm::vec3& eye, const glm::vec3* to_eye, glm::vec3* out) {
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
        for (int i = 0; i < kShadeRun; ++i) length[i] = std::sqrt(length[i]);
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
        for (int i = 0; i < kShadeRun; ++i) length[i] = std::sqrt(length[i]);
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
