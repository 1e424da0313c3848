// Textures as a model's images reach them: any bytes through TextureCache::load_bytes() (PNG and
// JPEG, truncated, hostile headers, any channel count and depth), then, for whatever decodes,
// the mip chain and samples at a few coordinates and levels of detail, among them NaN, the
// infinities and huge values, by the scalar sample() and by sample8(), which must agree bit for
// bit. The first two input bytes choose the sampler; the rest is the image file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "fuzz_targets.h"
#include "raster/texture.h"
#include "raster/texture_sampling.h"

int baryon::fuzz::texture_input(const std::uint8_t* data, std::size_t size) {
    using namespace baryon::raster;
    if (size < 2) return 0;
    Sampler sampler;
    sampler.wrap_s = Wrap(data[0] % 3);
    sampler.wrap_t = Wrap(data[0] / 3 % 3);
    sampler.mag = MagFilter(data[0] / 9 % 2);
    sampler.min = MinFilter(data[1] % 6);

    // A small limit keeps the fuzzer's memory and time per input small; the refusal is tested.
    TextureCache cache(64u << 20);
    TextureSource source{"input", "material 'fuzz'", {data + 2, data + size}};
    std::shared_ptr<const Texture> texture;
    try {
        texture = cache.load_bytes(source, "input");
    } catch (const baryon::Error&) {
        return 0;
    }
    if (!texture || texture->width() < 1 || texture->height() < 1 ||
        texture->width() > kMaxTextureSize || texture->height() > kMaxTextureSize ||
        cache.load_bytes(source, "input") != texture || cache.bytes_used() > cache.memory_limit())
        std::abort();
    // Decoded values lie in [0, 1]; filtering may round a hair above 1 (weights summing to
    // 1 + 1 ulp), never more.
    const auto in_range = [](float x) { return x >= 0.0f && x <= 1.0001f; };
    const std::vector<TextureLevel>& levels = texture->levels();
    if (int(levels.size()) != mip_level_count(texture->width(), texture->height()) ||
        levels.back().width != 1 || levels.back().height != 1)
        std::abort();
    for (const TextureLevel& level : levels)
        for (const glm::vec4& t : level.texels)
            for (int c = 0; c < 4; ++c)
                if (!in_range(t[c])) std::abort();

    constexpr float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float us[8] = {0.5f, -0.25f, 1.0e9f, nan, inf, 0.0f, -3.0e38f, 0.999f};
    const float vs[8] = {0.5f, 7.75f, -1.0e9f, 0.25f, -inf, nan, 1.0f, 1.0e-20f};
    const float lambdas[8] = {0.0f, 0.6f, 2.5f, 100.0f, nan, inf, -inf, 1.0f};
    glm::vec4 out[8];
    sample8(levels, sampler, us, vs, lambdas, out);
    for (int i = 0; i < 8; ++i) {
        const glm::vec4 one = sample(levels, sampler, {us[i], vs[i]}, lambdas[i]);
        if (std::memcmp(&one, &out[i], sizeof one) != 0) std::abort();
        for (int c = 0; c < 4; ++c)
            if (!in_range(one[c])) std::abort();
    }
    return 0;
}

#ifndef BARYON_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return baryon::fuzz::texture_input(data, size);
}
#endif
