// Numbers for the geometry targets, drawn from the input so that the fuzzer reaches the hard
// cases quickly: NaN, infinities, 1e30, the float limits, denormals, exact small integers (which
// make shared edges, coincident vertices and degenerate triangles likely) and plain values.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <bit>
#include <cstdint>
#include <glm/vec3.hpp>
#include <limits>

#include "raster/camera.h"
#include "raster/lighting.h"
#include "raster/render_options.h"

namespace baryon::fuzz {

inline float any_float(FuzzedDataProvider& in) {
    using limits = std::numeric_limits<float>;
    static constexpr float kSpecial[] = {0.0f,
                                         -0.0f,
                                         1.0f,
                                         -1.0f,
                                         0.5f,
                                         1e-30f,
                                         -1e-30f,
                                         1e30f,
                                         -1e30f,
                                         1e8f,
                                         -1e8f,
                                         65536.0f,
                                         8388608.0f,
                                         1e-7f,
                                         limits::max(),
                                         limits::lowest(),
                                         limits::min(),
                                         limits::denorm_min(),
                                         limits::infinity(),
                                         -limits::infinity(),
                                         limits::quiet_NaN()};
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
        case 0:
            return in.PickValueInArray(kSpecial);
        case 1:
            return in.ConsumeFloatingPointInRange<float>(-8.0f, 8.0f);
        case 2:
            return std::bit_cast<float>(in.ConsumeIntegral<std::uint32_t>());
        default:
            return float(in.ConsumeIntegralInRange<int>(-4, 4));
    }
}

inline glm::vec3 any_vec3(FuzzedDataProvider& in) {
    const float x = any_float(in);
    const float y = any_float(in);
    return glm::vec3(x, y, any_float(in));
}

// Mostly plausible cameras (looking at the origin from a few units away), sometimes anything.
inline raster::Camera any_camera(FuzzedDataProvider& in) {
    raster::Camera camera;
    if (in.ConsumeBool()) {
        camera.eye = any_vec3(in);
        camera.target = any_vec3(in);
        camera.up = any_vec3(in);
        camera.fov_y_degrees = any_float(in);
        camera.ortho_height = any_float(in);
        camera.near = any_float(in);
        camera.far = any_float(in);
    } else {
        camera.eye = glm::vec3(in.ConsumeFloatingPointInRange<float>(-6.0f, 6.0f),
                               in.ConsumeFloatingPointInRange<float>(-6.0f, 6.0f),
                               in.ConsumeFloatingPointInRange<float>(2.0f, 8.0f));
        camera.fov_y_degrees = in.ConsumeFloatingPointInRange<float>(1.0f, 179.0f);
        camera.near = in.ConsumeFloatingPointInRange<float>(1e-4f, 2.0f);
        camera.far = camera.near + in.ConsumeFloatingPointInRange<float>(1e-3f, 1e4f);
    }
    camera.projection =
        in.ConsumeBool() ? raster::Projection::perspective : raster::Projection::orthographic;
    return camera;
}

inline raster::Lighting any_lighting(FuzzedDataProvider& in) {
    raster::Lighting lighting = raster::Lighting::default_lighting();
    if (in.ConsumeBool()) return lighting;
    lighting.ambient = any_vec3(in);
    lighting.lights.resize(in.ConsumeIntegralInRange<std::size_t>(0, 3));
    for (raster::DirectionalLight& light : lighting.lights) {
        light.direction = any_vec3(in);
        light.color = any_vec3(in);
    }
    return lighting;
}

// Small images (the fuzzer should spend its time on geometry, not on filling pixels), every
// shading mode, culling and the wireframe overlay.
inline raster::RenderOptions any_options(FuzzedDataProvider& in) {
    raster::RenderOptions options;
    options.width = in.ConsumeIntegralInRange<int>(in.ConsumeBool() ? -2 : 1, 48);
    options.height = in.ConsumeIntegralInRange<int>(in.ConsumeBool() ? -2 : 1, 40);
    if (in.ConsumeProbability<float>() < 0.02f) options.width = 130;  // more than one tile
    options.shading = in.PickValueInArray(raster::kShadingModes);
    if (in.ConsumeBool()) options.background = any_vec3(in);
    options.cull_backfaces = in.ConsumeBool();
    options.wireframe = in.ConsumeBool();
    if (options.wireframe) options.wireframe_color = any_vec3(in);
    return options;
}

}  // namespace baryon::fuzz
