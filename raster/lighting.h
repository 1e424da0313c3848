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

}  // namespace baryon::raster
