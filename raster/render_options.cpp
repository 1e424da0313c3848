#include "raster/render_options.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/memory.h"
#include "raster/samples.h"

namespace baryon::raster {

const char* to_string(ShadingMode mode) {
    switch (mode) {
        case ShadingMode::flat:
            return "flat";
        case ShadingMode::gouraud:
            return "gouraud";
        case ShadingMode::phong:
            return "phong";
        case ShadingMode::unlit:
            return "unlit";
        case ShadingMode::barycentric:
            return "barycentric";
        case ShadingMode::normal:
            return "normal";
        case ShadingMode::depth:
            return "depth";
        case ShadingMode::uv:
            return "uv";
        case ShadingMode::mip_level:
            return "mip-level";
    }
    return "?";
}

const char* to_string(TextureInterpolation mode) {
    return mode == TextureInterpolation::affine ? "affine" : "perspective";
}

std::optional<TextureInterpolation> parse_texture_interpolation(const std::string& name) {
    for (TextureInterpolation m : {TextureInterpolation::perspective, TextureInterpolation::affine})
        if (name == to_string(m)) return m;
    return std::nullopt;
}

std::optional<ShadingMode> parse_shading_mode(const std::string& name) {
    for (ShadingMode m : kShadingModes)
        if (name == to_string(m)) return m;
    return std::nullopt;
}

std::uint64_t image_memory(int width, int height, int samples) {
    return std::uint64_t(std::max(width, 0)) * std::uint64_t(std::max(height, 0)) *
           (kBytesPerPixel + kBytesPerExtraSample * std::uint64_t(std::max(samples - 1, 0)));
}

ColorSpace default_color_space(ShadingMode mode) {
    switch (mode) {
        case ShadingMode::barycentric:
        case ShadingMode::normal:
        case ShadingMode::depth:
        case ShadingMode::uv:
        case ShadingMode::mip_level:
            return ColorSpace::linear;
        default:
            return ColorSpace::srgb;
    }
}

ColorSpace output_color_space(const RenderOptions& options) {
    return options.color_space ? *options.color_space : default_color_space(options.shading);
}

void check_options(const RenderOptions& o) {
    if (o.width < 1 || o.height < 1 || o.width > kMaxImageDimension ||
        o.height > kMaxImageDimension)
        throw Error("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                    " is outside 1x1 .. " + std::to_string(kMaxImageDimension) + "x" +
                    std::to_string(kMaxImageDimension));
    if (!is_sample_count(o.samples))
        throw Error("sample count " + std::to_string(o.samples) + " is not 1, 2, 4, 8 or 16");
    const std::uint64_t need = image_memory(o.width, o.height, o.samples);
    const std::uint64_t limit = resolve_memory_limit(o.memory_limit);
    if (need > limit)
        throw Error("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                    " needs about " + format_bytes(need) + " of memory, more than the limit of " +
                    format_bytes(limit));
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(o.background[i]) || !std::isfinite(o.wireframe_color[i]))
            throw Error("background and wireframe colours must be finite");
    if (const std::optional<DepthRange>& r = o.depth_range;
        r &&
        !(std::isfinite(r->near) && std::isfinite(r->far) && r->near >= 0.0f && r->far > r->near))
        throw Error("depth range " + std::to_string(r->near) + ".." + std::to_string(r->far) +
                    " is not 0 <= near < far");
}

}  // namespace baryon::raster
