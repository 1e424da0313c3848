#include "raster/render_options.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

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

namespace {

// A control group's memory limit, from cgroup v2 or v1; 0 when there is none ("max") or none
// can be read.
std::uint64_t cgroup_memory_limit() {
    for (const char* file :
         {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
        std::ifstream in(file);
        unsigned long long value = 0;
        if (in >> value && value > 0) return value;
    }
    return 0;
}

std::uint64_t find_default_memory_limit() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGE_SIZE);
    std::uint64_t memory = pages > 0 && page_size > 0 ? std::uint64_t(pages) * page_size : 0;
    const std::uint64_t cgroup = cgroup_memory_limit();
    if (cgroup > 0 && (memory == 0 || cgroup < memory)) memory = cgroup;
    return memory > 0 ? memory / 2 : std::uint64_t{4} << 30;
}

}  // namespace

std::uint64_t default_memory_limit() {
    // The machine's memory does not change while the process runs: read once.
    static const std::uint64_t limit = find_default_memory_limit();
    return limit;
}

std::uint64_t resolve_memory_limit(std::uint64_t limit) {
    return limit > 0 ? limit : default_memory_limit();
}

std::uint64_t image_memory(int width, int height) {
    return std::uint64_t(std::max(width, 0)) * std::uint64_t(std::max(height, 0)) * kBytesPerPixel;
}

std::string format_bytes(std::uint64_t bytes) {
    const char* const units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    if (bytes < 1024) return std::to_string(bytes) + " bytes";
    double value = double(bytes);
    int unit = -1;
    while (value >= 1024.0 && unit < 5) {
        value /= 1024.0;
        ++unit;
    }
    char text[64];
    std::snprintf(text, sizeof text, "%.3g %s", value, units[unit]);
    return text;
}

void check_options(const RenderOptions& o) {
    if (o.width < 1 || o.height < 1 || o.width > kMaxImageDimension ||
        o.height > kMaxImageDimension)
        throw Error("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                    " is outside 1x1 .. " + std::to_string(kMaxImageDimension) + "x" +
                    std::to_string(kMaxImageDimension));
    const std::uint64_t need = image_memory(o.width, o.height);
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
