// Gouraud shading of eight neighbouring pixels of one row that show the same triangle, in SIMD:
// the same operations in the same order as perspective_barycentric(), shade<gouraud>() and
// write_color() on each pixel, so the bytes are identical to the one-pixel path. Compiled for
// AVX2 and for baseline x86-64, picked when the program loads.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "raster/barycentric.h"

namespace baryon::raster {

constexpr int kShadeRun = 8;

// `ndc_x`: the eight pixel centres' x in normalised device coordinates; `ndc_y` their row's y.
// `corners`: the triangle's three lit corners. Writes 8 RGB pixels to `out`.
void shade_gouraud_run(const HomogeneousEdges& edges, const glm::vec3 corners[3],
                       const float* ndc_x, float ndc_y, std::uint8_t* out);

}  // namespace baryon::raster
