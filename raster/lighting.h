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

// The colour above at one point. `lighting` must be normalized(); `n` and `v` unit vectors. The
// renderers shade with the same formula (one template for one pixel and for eight).
glm::vec3 blinn_phong(const Material& m, const glm::vec3& albedo, const glm::vec3& n,
                      const glm::vec3& v, const Lighting& lighting);

// blinn_phong() with normal n into `front` and with -n into `back`, bit for bit, sharing the
// half vectors: N.L and N.H only change sign, so each light's highlight is raised to the
// shininess for at most one of the two sides.
void blinn_phong_two_sided(const Material& m, const glm::vec3& albedo, const glm::vec3& n,
                           const glm::vec3& v, const Lighting& lighting, glm::vec3& front,
                           glm::vec3& back);

}  // namespace baryon::raster
