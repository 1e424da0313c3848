// Numbers for the geometry targets, drawn from the input so that the fuzzer reaches the hard
// cases quickly: NaN, infinities, 1e30, the float limits, denormals, exact small integers (which
// make shared edges, coincident vertices and degenerate triangles likely) and plain values.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <glm/vec3.hpp>
#include <limits>
#include <type_traits>

#include "raster/camera.h"
#include "raster/lighting.h"
#include "raster/render_options.h"

namespace baryon::fuzz {

// The input as a stream of choices, read from the front; past its end every choice is 0. (Our
// own, not libFuzzer's FuzzedDataProvider, so that the regression tests, built with any
// compiler, decode an input exactly as the fuzzer did.)
class Bytes {
  public:
    Bytes(const std::uint8_t* data, std::size_t size) : data_(data), left_(size) {}

    template <typename T>
    T integral() {
        static_assert(std::is_integral_v<T>);
        std::make_unsigned_t<T> v = 0;
        const std::size_t n = left_ < sizeof v ? left_ : sizeof v;
        if (n > 0) std::memcpy(&v, data_, n);  // little-endian, as libFuzzer's machines are
        data_ += n;
        left_ -= n;
        return static_cast<T>(v);
    }

    // A value in [lo, hi], using only as many bytes as the range needs.
    template <typename T>
    T in_range(T lo, T hi) {
        const std::uint64_t span = std::uint64_t(hi) - std::uint64_t(lo);
        std::uint64_t v = 0;
        if (span <= 0xff)
            v = integral<std::uint8_t>();
        else if (span <= 0xffff)
            v = integral<std::uint16_t>();
        else if (span <= 0xffffffffu)
            v = integral<std::uint32_t>();
        else
            v = integral<std::uint64_t>();
        if (span != std::numeric_limits<std::uint64_t>::max()) v %= span + 1;
        return static_cast<T>(std::uint64_t(lo) + v);
    }

    bool boolean() { return (integral<std::uint8_t>() & 1) != 0; }
    // In [0, 1].
    float probability() { return float(integral<std::uint16_t>()) / 65535.0f; }
    // In [lo, hi], for small ranges.
    float real(float lo, float hi) { return lo + (hi - lo) * probability(); }

    template <typename T, std::size_t N>
    T pick(const T (&values)[N]) {
        return values[in_range<std::size_t>(0, N - 1)];
    }

  private:
    const std::uint8_t* data_;
    std::size_t left_;
};

inline float any_float(Bytes& in) {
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
    switch (in.in_range<int>(0, 3)) {
        case 0:
            return in.pick(kSpecial);
        case 1:
            return in.real(-8.0f, 8.0f);
        case 2:
            return std::bit_cast<float>(in.integral<std::uint32_t>());
        default:
            return float(in.in_range<int>(-4, 4));
    }
}

inline glm::vec3 any_vec3(Bytes& in) {
    const float x = any_float(in);
    const float y = any_float(in);
    return glm::vec3(x, y, any_float(in));
}

// Mostly plausible cameras (looking at the origin from a few units away), sometimes anything.
inline raster::Camera any_camera(Bytes& in) {
    raster::Camera camera;
    if (in.boolean()) {
        camera.eye = any_vec3(in);
        camera.target = any_vec3(in);
        camera.up = any_vec3(in);
        camera.fov_y_degrees = any_float(in);
        camera.ortho_height = any_float(in);
        camera.near = any_float(in);
        camera.far = any_float(in);
    } else {
        camera.eye = glm::vec3(in.real(-6.0f, 6.0f), in.real(-6.0f, 6.0f), in.real(2.0f, 8.0f));
        camera.fov_y_degrees = in.real(1.0f, 179.0f);
        camera.near = in.real(1e-4f, 2.0f);
        camera.far = camera.near + in.real(1e-3f, 1e4f);
    }
    camera.projection =
        in.boolean() ? raster::Projection::perspective : raster::Projection::orthographic;
    return camera;
}

inline raster::Lighting any_lighting(Bytes& in) {
    raster::Lighting lighting = raster::Lighting::default_lighting();
    if (in.boolean()) return lighting;
    lighting.ambient = any_vec3(in);
    lighting.lights.resize(in.in_range<std::size_t>(0, 3));
    for (raster::DirectionalLight& light : lighting.lights) {
        light.direction = any_vec3(in);
        light.color = any_vec3(in);
    }
    return lighting;
}

// Small images (the fuzzer should spend its time on geometry, not on filling pixels), every
// shading mode, culling and the wireframe overlay.
inline raster::RenderOptions any_options(Bytes& in) {
    raster::RenderOptions options;
    options.width = in.in_range<int>(in.boolean() ? -2 : 1, 48);
    options.height = in.in_range<int>(in.boolean() ? -2 : 1, 40);
    if (in.probability() < 0.02f) options.width = 130;  // more than one tile
    options.shading = in.pick(raster::kShadingModes);
    if (in.boolean()) options.background = any_vec3(in);
    options.cull_backfaces = in.boolean();
    options.wireframe = in.boolean();
    if (options.wireframe) options.wireframe_color = any_vec3(in);
    return options;
}

}  // namespace baryon::fuzz
