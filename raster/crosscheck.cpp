#include "raster/crosscheck.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "raster/detail/shading.h"

namespace baryon::raster {

namespace {

// What the two renderers see at one sample, from agreement to the worst disagreement: a pixel
// of the disagreement image takes the colour of its largest.
enum class Verdict { background, same_triangle, same_object, one_only, other_object };

const glm::vec3 kVerdictColor[] = {{0.0f, 0.0f, 0.0f},
                                   {0.45f, 0.45f, 0.45f},
                                   {1.0f, 0.6f, 0.1f},
                                   {0.2f, 0.4f, 1.0f},
                                   {1.0f, 0.1f, 0.1f}};

Verdict judge(std::uint32_t ta, std::uint32_t tb, const TriangleSoup& soup) {
    if (ta == tb) return ta == kNoTriangle ? Verdict::background : Verdict::same_triangle;
    if (ta == kNoTriangle || tb == kNoTriangle) return Verdict::one_only;
    return soup.object_ids[ta] == soup.object_ids[tb] ? Verdict::same_object
                                                      : Verdict::other_object;
}

void check_same_layout(const VisibilityBuffer& a, const VisibilityBuffer& b) {
    if (a.width != b.width || a.height != b.height)
        throw Error("crosscheck: visibility buffers differ in size (" + std::to_string(a.width) +
                    "x" + std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                    std::to_string(b.height) + ")");
    if (a.samples != b.samples)
        throw Error("crosscheck: visibility buffers differ in samples per pixel (" +
                    std::to_string(a.samples) + " and " + std::to_string(b.samples) + ")");
    const std::size_t n = std::size_t(a.width) * std::size_t(a.height) * std::size_t(a.samples);
    if (a.triangle.size() != n || b.triangle.size() != n || a.depth.size() != n ||
        b.depth.size() != n)
        throw Error("crosscheck: a visibility buffer does not hold every sample of its pixels");
}

}  // namespace

Crosscheck crosscheck(const VisibilityBuffer& a, const VisibilityBuffer& b,
                      const TriangleSoup& soup, const Camera& camera) {
    check_same_layout(a, b);
    Crosscheck c;
    c.samples = a.samples;
    c.disagreement = Image(a.width, a.height);
    const std::size_t pixels = std::size_t(a.width) * std::size_t(a.height);
    for (std::size_t p = 0; p < pixels; ++p) {
        Verdict worst = Verdict::background;
        for (int s = 0; s < a.samples; ++s) {
            const std::size_t i = std::size_t(s) * pixels + p;
            const Verdict v = judge(a.triangle[i], b.triangle[i], soup);
            worst = std::max(worst, v);
            if (v == Verdict::background) continue;
            ++c.covered;
            if (v == Verdict::same_triangle) {
                ++c.same_triangle;
                const double da = view_depth(camera, a.depth[i]);
                const double db = view_depth(camera, b.depth[i]);
                c.max_depth_difference = std::max(c.max_depth_difference, std::abs(da - db));
            }
            if (v == Verdict::same_triangle || v == Verdict::same_object) ++c.same_object;
        }
        if (worst != Verdict::background)
            write_color(&c.disagreement.pixels[p * 3], kVerdictColor[int(worst)]);
    }
    if (c.covered) {
        c.agreement = double(c.same_triangle) / double(c.covered);
        c.object_agreement = double(c.same_object) / double(c.covered);
    }
    return c;
}

}  // namespace baryon::raster
