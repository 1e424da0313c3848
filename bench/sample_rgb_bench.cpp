// The cost of sample8_rgb() and sample_rgb_lanes() on the textured quad's case: a 256 x 256
// texture magnified over a 1920 x 1080 screen, bilinear, REPEAT, lambda 0 (the shaders leave it
// 0 where it does not matter); or (`trilinear`) the textured sphere's, a 1024 x 1024 texture
// minified about 2.5 times, LINEAR_MIPMAP_LINEAR. Best of the passes over the screen, in ns per
// call of eight.
//
//   baryon_sample_rgb_bench [passes] [trilinear]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "raster/texture.h"
#include "raster/texture_sampling.h"

using namespace baryon::raster;

int main(int argc, char** argv) {
    const int passes = argc > 1 ? std::atoi(argv[1]) : 5;
    const bool trilinear = argc > 2 && std::strcmp(argv[2], "trilinear") == 0;
    const int side = trilinear ? 1024 : 256;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    TextureLevel base;
    base.width = base.height = side;
    base.texels.resize(std::size_t(side) * side);
    for (glm::vec4& t : base.texels) t = {unit(rng), unit(rng), unit(rng), 1.0f};
    const Texture texture("bench", base);
    Sampler sampler;
    sampler.mag = MagFilter::linear;
    sampler.min = trilinear ? MinFilter::linear_mipmap_linear : MinFilter::linear;
    const std::span<const TextureLevel> levels =
        trilinear ? std::span<const TextureLevel>(texture.levels())
                  : std::span<const TextureLevel>(&texture.base(), 1);
    const float repeats = trilinear ? 4.5f : 1.0f;
    constexpr int kW = 1920, kH = 1080;
    std::vector<float> u(kW * kH), v(kW * kH), lambda(kW * kH, trilinear ? 1.3f : 0.0f);
    std::vector<float> rgb(3 * kW * kH);
    // Runs of 8 pixels in rows, as the tiles shade them.
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            u[y * kW + x] = (float(x) + 0.5f) / kW * repeats,
                       v[y * kW + x] = (float(y) + 0.5f) / kH * repeats;
    const int calls = kW * kH / 8;
    double best8 = 1e30, best64 = 1e30;
    float sum = 0.0f;
    for (int pass = 0; pass < passes; ++pass) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int c = 0; c < calls; ++c)
            sample8_rgb(levels, sampler, &u[8 * c], &v[8 * c], &lambda[8 * c], &rgb[24 * c]);
        const auto t1 = std::chrono::steady_clock::now();
        sum += rgb[12345];
        for (int c = 0; c < calls; c += 8)
            sample_rgb_lanes(levels, sampler, &u[8 * c], &v[8 * c], &lambda[8 * c], 64,
                             &rgb[24 * c]);
        const auto t2 = std::chrono::steady_clock::now();
        sum += rgb[12345];
        best8 = std::min(best8, std::chrono::duration<double, std::nano>(t1 - t0).count());
        best64 = std::min(best64, std::chrono::duration<double, std::nano>(t2 - t1).count());
    }
    std::printf("sample8_rgb %.2f ns per 8, sample_rgb_lanes(64) %.2f ns per 8 (checksum %g)\n",
                best8 / calls, best64 / calls, double(sum));
}
