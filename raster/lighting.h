// Ambient plus directional lights, Lambert diffuse and Blinn-Phong specular, in world space:
//   colour = albedo * (ambient + sum_i c_i * max(0, N.L_i))
//          + specular * sum_i c_i * [N.L_i > 0] * max(0, N.H_i)^shininess,  H_i = |L_i + V|
// where albedo = base colour * vertex colour, N the unit normal, L_i the unit direction towards
// light i, V the unit direction towards the eye. The result is clamped to [0, 1] on output.
#pragma once

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "raster/material.h"

namespace baryon::raster {

struct DirectionalLight {
    glm::vec3 direction{0.0f, 1.0f, 0.0f};  // towards the light, world space; need not be unit
    glm::vec3 color{1.0f, 1.0f, 1.0f};
};

struct Lighting {
    glm::vec3 ambient{0.15f, 0.15f, 0.15f};
    std::vector<DirectionalLight> lights;

    // One white light from above, in front and to the right: direction (0.4, 0.8, 0.45).
    static Lighting default_lighting();
};

// Lighting with every light direction normalised, zero-length lights dropped: what the shading
// loops take, so that they never renormalise per pixel.
Lighting normalized(const Lighting& lighting);

// `lighting` must be normalized(); `n` and `v` unit vectors.
inline glm::vec3 blinn_phong(const Material& m, const glm::vec3& albedo, const glm::vec3& n,
                             const glm::vec3& v, const Lighting& lighting) {
    glm::vec3 diffuse = lighting.ambient;
    glm::vec3 highlight(0.0f);
    for (const DirectionalLight& light : lighting.lights) {
        const float n_dot_l = glm::dot(n, light.direction);
        if (n_dot_l <= 0.0f) continue;
        diffuse += light.color * n_dot_l;
        if (m.specular > 0.0f) {
            const glm::vec3 h = glm::normalize(light.direction + v);
            const float n_dot_h = glm::dot(n, h);
            if (n_dot_h > 0.0f) highlight += light.color * std::pow(n_dot_h, m.shininess);
        }
    }
    return albedo * diffuse + m.specular * highlight;
}

// blinn_phong() with normal n into `front` and with -n into `back`, bit for bit, sharing the
// half vectors: N.L and N.H only change sign, so each light's highlight is raised to the
// shininess for at most one of the two sides.
inline void blinn_phong_two_sided(const Material& m, const glm::vec3& albedo, const glm::vec3& n,
                                  const glm::vec3& v, const Lighting& lighting, glm::vec3& front,
                                  glm::vec3& back) {
    glm::vec3 diffuse[2] = {lighting.ambient, lighting.ambient};
    glm::vec3 highlight[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
    for (const DirectionalLight& light : lighting.lights) {
        const float n_dot_l = glm::dot(n, light.direction);
        if (n_dot_l == 0.0f) continue;  // lights neither side
        if (!(n_dot_l == n_dot_l)) {    // a NaN normal: NaN on both sides, as blinn_phong() gives
            diffuse[0] += light.color * n_dot_l;
            diffuse[1] += light.color * n_dot_l;
            continue;
        }
        const int side = n_dot_l > 0.0f ? 0 : 1;
        const float facing_dot_l = side == 0 ? n_dot_l : -n_dot_l;
        diffuse[side] += light.color * facing_dot_l;
        if (m.specular > 0.0f) {
            const glm::vec3 h = glm::normalize(light.direction + v);
            const float n_dot_h = side == 0 ? glm::dot(n, h) : -glm::dot(n, h);
            if (n_dot_h > 0.0f) highlight[side] += light.color * std::pow(n_dot_h, m.shininess);
        }
    }
    front = albedo * diffuse[0] + m.specular * highlight[0];
    back = albedo * diffuse[1] + m.specular * highlight[1];
}

}  // namespace baryon::raster
