#include "raster/crosscheck.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "raster/detail/shading.h"

namespace baryon::raster {

Crosscheck crosscheck(const VisibilityBuffer& a, const VisibilityBuffer& b,
                      const TriangleSoup& soup, const Camera& camera) {
    if (a.width != b.width || a.height != b.height)
        throw Error("crosscheck: visibility buffers differ in size");
    if (a.samples != b.samples || a.triangle.size() != b.triangle.size())
        throw Error("crosscheck: visibility buffers differ in samples per pixel (" +
                    std::to_string(a.samples) + " and " + std::to_string(b.samples) + ")");
    Crosscheck c;
    c.disagreement = Image(a.width, a.height);
    for (std::size_t i = 0; i < a.triangle.size(); ++i) {
        const std::uint32_t ta = a.triangle[i], tb = b.triangle[i];
        std::uint8_t* px = &c.disagreement.pixels[i * 3];
        if (ta == kNoTriangle && tb == kNoTriangle) continue;
        ++c.covered;
        glm::vec3 color;
        if (ta == tb) {
            ++c.same_triangle;
            ++c.same_object;
            const double da = view_depth(camera, a.depth[i]), db = view_depth(camera, b.depth[i]);
            c.max_depth_difference = std::max(c.max_depth_difference, std::abs(da - db));
            color = glm::vec3(0.45f);
        } else if (ta == kNoTriangle || tb == kNoTriangle) {
            color = glm::vec3(0.2f, 0.4f, 1.0f);
        } else if (soup.object_ids[ta] == soup.object_ids[tb]) {
            ++c.same_object;
            color = glm::vec3(1.0f, 0.6f, 0.1f);
        } else {
            color = glm::vec3(1.0f, 0.1f, 0.1f);
        }
        write_color(px, color);
    }
    if (c.covered) {
        c.agreement = double(c.same_triangle) / double(c.covered);
        c.object_agreement = double(c.same_object) / double(c.covered);
    }
    return c;
}

}  // namespace baryon::raster
