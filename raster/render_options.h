// What a render is asked to produce: image size, shading mode, background, culling, threads.
#pragma once

#include <glm/vec3.hpp>
#include <optional>
#include <string>

namespace baryon::raster {

// flat: the geometric normal, lit once per face. gouraud: lit at the vertices, colours
// interpolated. phong: rendering normals interpolated and renormalised, lit per pixel.
// unlit: base colour times interpolated vertex colours.
// Teaching views: barycentric shows (alpha, beta, gamma) as (R, G, B); normal shows the
// world-space rendering normal as n * 0.5 + 0.5; depth shows linear view depth as grey,
// white at the near plane and black at the far plane.
enum class ShadingMode { flat, gouraud, phong, unlit, barycentric, normal, depth };

// Every mode, in the order above.
inline constexpr ShadingMode kShadingModes[] = {
    ShadingMode::flat,        ShadingMode::gouraud, ShadingMode::phong, ShadingMode::unlit,
    ShadingMode::barycentric, ShadingMode::normal,  ShadingMode::depth};

const char* to_string(ShadingMode mode);
std::optional<ShadingMode> parse_shading_mode(const std::string& name);

constexpr int kMaxImageDimension = 16384;

struct RenderOptions {
    int width = 800;
    int height = 600;
    ShadingMode shading = ShadingMode::phong;
    glm::vec3 background{0.08f, 0.09f, 0.11f};
    bool cull_backfaces = false;
    // Triangle edges drawn over any mode, about one pixel wide: where a pixel centre is within
    // half a pixel of an edge of its own triangle, measured in screen space.
    bool wireframe = false;
    glm::vec3 wireframe_color{0.0f, 0.0f, 0.0f};
    int threads = 0;  // <= 0: one per hardware thread; the image is the same for any count
};

// Throws baryon::Error for sizes outside 1..kMaxImageDimension or a non-finite background.
void check_options(const RenderOptions& options);

}  // namespace baryon::raster
