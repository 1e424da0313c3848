// What a render is asked to produce: image size, shading mode, background, culling, threads.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <string>

#include "core/memory.h"
#include "raster/color_space.h"
#include "raster/limits.h"

namespace baryon::raster {

// flat: the geometric normal, lit once per face. gouraud: lit at the vertices, colours
// interpolated. phong: rendering normals interpolated and renormalised, lit per pixel.
// unlit: base colour times interpolated vertex colours.
// Teaching views: barycentric shows (alpha, beta, gamma) as (R, G, B); normal shows the
// world-space rendering normal as n * 0.5 + 0.5; depth shows linear view depth as grey,
// white at the nearest and black at the farthest visible depth (or RenderOptions::depth_range);
// uv shows the texture coordinates (u, v) as (R, G), their fractional parts, so that seams and
// stretching show (black where the mesh has none); mip-level shows the level of detail a
// texture is sampled at as a colour ramp (blue 0, cyan 1, green 2, yellow 3, red 4, magenta 5+;
// grey where untextured).
// Each mode is drawn by one shader object (raster/detail/shaders.h, which says how to add one).
enum class ShadingMode { flat, gouraud, phong, unlit, barycentric, normal, depth, uv, mip_level };

// Every mode, in the order above.
inline constexpr ShadingMode kShadingModes[] = {
    ShadingMode::flat,        ShadingMode::gouraud, ShadingMode::phong, ShadingMode::unlit,
    ShadingMode::barycentric, ShadingMode::normal,  ShadingMode::depth, ShadingMode::uv,
    ShadingMode::mip_level};

const char* to_string(ShadingMode mode);
std::optional<ShadingMode> parse_shading_mode(const std::string& name);

// How texture coordinates are interpolated across a triangle. perspective: with the
// perspective-correct barycentric coordinates, as every GPU does. affine: linearly in screen
// space, as the early consoles did, so a texture on a receding plane bends and swims (a teaching
// view of why the correction matters); everything else stays perspective-correct.
enum class TextureInterpolation { perspective, affine };
const char* to_string(TextureInterpolation mode);
std::optional<TextureInterpolation> parse_texture_interpolation(const std::string& name);

// What a render keeps in memory, for the checks made before anything is allocated. Per pixel:
// 3 bytes of image, 8 of visibility buffer (depth and triangle id) per sample and up to 9 for
// encoding the PNG (stb's filtered copy and compressed stream); a render of 8192 x 8192 peaks at
// about 14 with one sample.
constexpr std::uint64_t kBytesPerPixel = 20;
constexpr std::uint64_t kBytesPerExtraSample = 8;
// Per vertex and per triangle of a flattened scene: the soup (position, normal, colour, uv,
// material; indices, object and material ids) and the renderer's working copies (clip and
// screen positions, lit corners, the triangle as set up and binned into one tile).
constexpr std::uint64_t kBytesPerVertex = 104;
constexpr std::uint64_t kBytesPerTriangle = 128;

// kBytesPerPixel per pixel and kBytesPerExtraSample per sample beyond the first, without
// overflow.
std::uint64_t image_memory(int width, int height, int samples = 1);

// A range of view depths (distance from the eye along the viewing axis), near < far.
struct DepthRange {
    float near = 0.0f;
    float far = 1.0f;
};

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
    // The depth view's grey ramp, linear in view depth: white at near, black at far, clamped
    // outside. Unset: the frame's nearest and farthest covered pixel, so the ramp spans what is
    // seen (a large ground plane then sets the far end and flattens the contrast of the rest).
    std::optional<DepthRange> depth_range;
    // Samples per pixel: 1, 2, 4, 8 or 16 (raster/samples.h). Coverage and depth are decided
    // per sample at the standard positions; each visible triangle is shaded once per pixel and
    // the samples are averaged in linear light.
    int samples = 1;
    // How the image's bytes encode linear colour. Unset: sRGB for the lit modes and unlit, linear
    // for the teaching views that show data (barycentric, normal, depth, uv, mip-level), whose
// numbers are the
    // point (see output_color_space()).
    std::optional<ColorSpace> color_space;
    TextureInterpolation texture_interpolation = TextureInterpolation::perspective;
    int threads = 0;  // <= 0: one per hardware thread; the image is the same for any count
    // Bytes the render may use; 0: default_memory_limit(). An image whose image_memory() is
    // larger is refused before anything is allocated.
    std::uint64_t memory_limit = 0;
};

// options.color_space, or the default for its shading mode.
ColorSpace output_color_space(const RenderOptions& options);
// The default colour space of a shading mode: sRGB where the picture is lit (or unlit) colour,
// linear where it shows numbers.
ColorSpace default_color_space(ShadingMode mode);

// Throws baryon::Error for sizes outside 1..kMaxImageDimension, a sample count that is not 1, 2,
// 4, 8 or 16, an image that needs more than the memory limit, a non-finite background, or a depth
// range that is not 0 <= near < far. Everything finite.
void check_options(const RenderOptions& options);

}  // namespace baryon::raster
