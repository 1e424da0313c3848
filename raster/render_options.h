// What a render is asked to produce: image size, shading mode, background, culling, threads.
#pragma once

#include <glm/vec3.hpp>
#include <optional>
#include <string>

namespace baryon::raster {

// flat: the geometric normal, lit once per face. gouraud: lit at the vertices, colours
// interpolated. phong: rendering normals interpolated and renormalised, lit per pixel.
// unlit: base colour times interpolated vertex colours.
enum class ShadingMode { flat, gouraud, phong, unlit };

const char* to_string(ShadingMode mode);
std::optional<ShadingMode> parse_shading_mode(const std::string& name);

constexpr int kMaxImageDimension = 16384;

struct RenderOptions {
    int width = 800;
    int height = 600;
    ShadingMode shading = ShadingMode::phong;
    glm::vec3 background{0.08f, 0.09f, 0.11f};
    bool cull_backfaces = false;
    int threads = 0;  // <= 0: one per hardware thread; the image is the same for any count
};

// Throws baryon::Error for sizes outside 1..kMaxImageDimension or a non-finite background.
void check_options(const RenderOptions& options);

}  // namespace baryon::raster
