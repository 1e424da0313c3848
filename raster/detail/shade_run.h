// Gouraud shading of eight neighbouring pixels of one row that show the same triangle, in SIMD:
// the same operations in the same order as perspective_barycentric(), shade<gouraud>() and
// write_color() on each pixel, so the bytes are identical to the one-pixel path. Compiled for
// AVX2 and for baseline x86-64, picked when the program loads.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "raster/barycentric.h"
#include "raster/lighting.h"
#include "raster/material.h"

namespace baryon::raster {

constexpr int kShadeRun = 8;

// `ndc_x`: the eight pixel centres' x in normalised device coordinates; `ndc_y` their row's y.
// `corners`: the triangle's three lit corners. Writes 8 RGB pixels to `out`.
void shade_gouraud_run(const HomogeneousEdges& edges, const glm::vec3 corners[3],
                       const float* ndc_x, float ndc_y, std::uint8_t* out);

// What shade<phong>() reads of one triangle, gathered once for its runs of pixels.
struct PhongTriangle {
    glm::vec3 position[3];
    glm::vec3 normal[3];  // rendering normals, when has_normals
    glm::vec3 color[3];   // vertex colours, when has_colors
    bool has_normals = false, has_colors = false;
    bool back_facing = false;
    const Material* material = nullptr;
};

// Phong shading of eight pixels of one row that show the same triangle, byte-identical to
// shade<phong>() and write_color() on each. `to_eye` as for light_vertices_two_sided().
void shade_phong_run(const HomogeneousEdges& edges, const PhongTriangle& triangle,
                     const Lighting& lighting, const glm::vec3& eye, const glm::vec3* to_eye,
                     const float* ndc_x, float ndc_y, std::uint8_t* out);

// blinn_phong_two_sided() for eight vertices of one material at once, bit for bit: positions
// p, unit normals n and vertex colours (null: white) of vertices [0, 8), `to_eye` the constant
// direction towards the eye of an orthographic camera or null for a perspective one at `eye`.
// Writes front and back for vertex i to out[2 i] and out[2 i + 1].
void light_vertices_two_sided(const Material& m, const Lighting& lighting, const glm::vec3* p,
                              const glm::vec3* n, const glm::vec3* colors, const glm::vec3& eye,
                              const glm::vec3* to_eye, glm::vec3* out);

}  // namespace baryon::raster
