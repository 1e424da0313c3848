#include "raster/render_options.h"

#include <cmath>

#include "raster/error.h"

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
    }
    return "?";
}

std::optional<ShadingMode> parse_shading_mode(const std::string& name) {
    for (ShadingMode m : kShadingModes)
        if (name == to_string(m)) return m;
    return std::nullopt;
}

void check_options(const RenderOptions& o) {
    if (o.width < 1 || o.height < 1 || o.width > kMaxImageDimension ||
        o.height > kMaxImageDimension)
        throw Error("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                    " is outside 1x1 .. " + std::to_string(kMaxImageDimension) + "x" +
                    std::to_string(kMaxImageDimension));
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(o.background[i]) || !std::isfinite(o.wireframe_color[i]))
            throw Error("background and wireframe colours must be finite");
}

}  // namespace baryon::raster
