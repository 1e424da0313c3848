#include "raster/samples.h"

#include <array>
#include <bit>

namespace baryon::raster {

namespace {

// The standard patterns (Vulkan's "standard sample locations", Direct3D 11's in 1/16 pixel)
// as (x, y) from the top-left; GL reports these numbers measured from the bottom-left.
constexpr glm::vec2 kOne[] = {{0.5f, 0.5f}};
constexpr glm::vec2 kTwo[] = {{0.75f, 0.75f}, {0.25f, 0.25f}};
constexpr glm::vec2 kFour[] = {
    {0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}};
constexpr glm::vec2 kEight[] = {{0.5625f, 0.3125f}, {0.4375f, 0.6875f}, {0.8125f, 0.5625f},
                                {0.3125f, 0.1875f}, {0.1875f, 0.8125f}, {0.0625f, 0.4375f},
                                {0.6875f, 0.9375f}, {0.9375f, 0.0625f}};
constexpr glm::vec2 kSixteen[] = {
    {0.5625f, 0.5625f}, {0.4375f, 0.3125f}, {0.3125f, 0.625f},  {0.75f, 0.4375f},
    {0.1875f, 0.375f},  {0.625f, 0.8125f},  {0.8125f, 0.6875f}, {0.6875f, 0.1875f},
    {0.375f, 0.875f},   {0.5f, 0.0625f},    {0.25f, 0.125f},    {0.125f, 0.75f},
    {0.0f, 0.5f},       {0.9375f, 0.25f},   {0.875f, 0.9375f},  {0.0625f, 0.0f}};

}  // namespace

std::span<const glm::vec2> standard_sample_positions(int n) {
    switch (n) {
        case 1:
            return kOne;
        case 2:
            return kTwo;
        case 4:
            return kFour;
        case 8:
            return kEight;
        case 16:
            return kSixteen;
        default:
            return {};
    }
}

glm::vec2 sample_point(int n, int s) {
    const glm::vec2 gl = standard_sample_positions(n)[std::size_t(s)];
    return {gl.x, 1.0f - gl.y};
}

SampleOffset sample_offset(int n, int s) {
    const glm::vec2 p = sample_point(n, s);
    // Multiples of 1/16 pixel: exact in float and in sub-pixel units.
    return {std::int32_t((p.x - 0.5f) * float(kSubpixelScale)),
            std::int32_t((p.y - 0.5f) * float(kSubpixelScale))};
}

namespace {

// shading_point() of every mask of 2, 4 and 8 samples, computed by the compiler with the same
// float operations in the same order as the loop below, so looking one up changes no bit.
struct Point {
    float x, y;
};
template <int n>
constexpr std::array<Point, (1u << n)> shading_points(const glm::vec2 (&gl)[n]) {
    std::array<Point, (1u << n)> table{};
    for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
        if (mask == 0 || mask == (1u << n) - 1u) {
            table[mask] = {0.5f, 0.5f};
            continue;
        }
        float x = 0.0f, y = 0.0f;
        for (int s = 0; s < n; ++s)
            if (mask & (1u << s)) {
                x += gl[s].x;
                y += 1.0f - gl[s].y;
            }
        const float count = float(std::popcount(mask));
        table[mask] = {x / count, y / count};
    }
    return table;
}
constinit const auto kTwoPoints = shading_points<2>(kTwo);
constinit const auto kFourPoints = shading_points<4>(kFour);
constinit const auto kEightPoints = shading_points<8>(kEight);

}  // namespace

glm::vec2 shading_point(int n, std::uint32_t mask) {
    const std::uint32_t all = n >= 32 ? ~0u : (1u << n) - 1u;
    mask &= all;
    const auto from = [](const Point& p) { return glm::vec2(p.x, p.y); };
    if (n == 4) return from(kFourPoints[mask]);
    if (n == 2) return from(kTwoPoints[mask]);
    if (n == 8) return from(kEightPoints[mask]);
    if (mask == all || mask == 0) return {0.5f, 0.5f};
    glm::vec2 sum(0.0f);
    for (int s = 0; s < n; ++s)
        if (mask & (1u << s)) sum += sample_point(n, s);
    return sum / float(std::popcount(mask));
}

}  // namespace baryon::raster
