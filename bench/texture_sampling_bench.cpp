// The cost of one texture sample, scalar sample() against eight-wide sample8(), on a random
// 1024 x 1024 texture with its mip chain: 2^21 samples, best of five runs, in ns per sample.
//
//   baryon_texture_sampling_bench [SIDE] [coherent|random]
//
// coherent: the coordinates of a 1920-wide image's pixels across 1.7 repeats of the texture at
// lambda 1.3 (neighbouring samples share texels, as in a shaded run); random: coordinates in
// [-2, 2] and lambda in [-1, 5]. Both trilinear (LINEAR_MIPMAP_LINEAR) and bilinear (LINEAR).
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
    const int side = argc > 1 ? std::atoi(argv[1]) : 1024;
    const bool random = argc > 2 && std::strcmp(argv[2], "random") == 0;
    if (side < 1 || side > kMaxTextureSize) {
        std::fprintf(stderr, "usage: baryon_texture_sampling_bench [SIDE] [coherent|random]\n");
        return 2;
    }
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    TextureLevel base;
    base.width = base.height = side;
    base.texels.resize(std::size_t(side) * std::size_t(side));
    for (glm::vec4& t : base.texels) t = {unit(rng), unit(rng), unit(rng), 1.0f};
    const Texture texture("bench", base);
    const std::vector<TextureLevel>& levels = texture.levels();

    constexpr int n = 1 << 21;
    std::vector<float> u(n), v(n), lambda(n);
    for (int i = 0; i < n; ++i) {
        if (random) {
            u[i] = unit(rng) * 4.0f - 2.0f, v[i] = unit(rng) * 4.0f - 2.0f;
            lambda[i] = unit(rng) * 6.0f - 1.0f;
        } else {
            u[i] = float(i % 1920) / 1920.0f * 1.7f, v[i] = float(i / 1920) / 1080.0f;
            lambda[i] = 1.3f;
        }
    }
    for (const MinFilter min : {MinFilter::linear_mipmap_linear, MinFilter::linear}) {
        Sampler sampler;
        sampler.min = min;
        double best[2] = {1e30, 1e30};
        glm::vec4 sum(0.0f);  // used, so that no sample is optimised away
        for (int run = 0; run < 5; ++run) {
            const auto t0 = std::chrono::steady_clock::now();
            for (int i = 0; i < n; ++i) sum += sample(levels, sampler, {u[i], v[i]}, lambda[i]);
            const auto t1 = std::chrono::steady_clock::now();
            glm::vec4 out[kSampleLanes];
            for (int i = 0; i < n; i += kSampleLanes) {
                sample8(levels, sampler, &u[i], &v[i], &lambda[i], out);
                for (const glm::vec4& o : out) sum += o;
            }
            const auto t2 = std::chrono::steady_clock::now();
            best[0] = std::min(best[0], std::chrono::duration<double, std::nano>(t1 - t0).count());
            best[1] = std::min(best[1], std::chrono::duration<double, std::nano>(t2 - t1).count());
        }
        std::printf("%s %s, %dx%d: sample %.1f ns, sample8 %.1f ns per sample (checksum %g)\n",
                    random ? "random" : "coherent",
                    min == MinFilter::linear ? "bilinear" : "trilinear", side, side, best[0] / n,
                    best[1] / n, double(sum.x));
    }
}
