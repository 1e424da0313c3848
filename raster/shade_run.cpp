#include "raster/shade_run.h"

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

}  // namespace baryon::raster
