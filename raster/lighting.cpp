#include "raster/lighting.h"

#include <cmath>
#include <glm/geometric.hpp>

#include "raster/detail/blinn_phong.h"

namespace baryon::raster {

Lighting Lighting::default_lighting() {
    Lighting lighting;
    lighting.lights.push_back({glm::vec3(0.4f, 0.8f, 0.45f), glm::vec3(1.0f)});
    return lighting;
}

Lighting normalized(const Lighting& lighting) {
    Lighting out;
    out.ambient = lighting.ambient;
    for (const DirectionalLight& light : lighting.lights) {
        const float length = glm::length(light.direction);
        if (!(length > 0.0f) || !std::isfinite(length)) continue;
        out.lights.push_back({light.direction / length, light.color});
    }
    return out;
}

glm::vec3 blinn_phong(const Material& m, const glm::vec3& albedo, const glm::vec3& n,
                      const glm::vec3& v, const Lighting& lighting) {
    return to_glm(blinn_phong_lanes(m, from_glm<float>(albedo), from_glm<float>(n),
                                    from_glm<float>(v), lighting));
}

void blinn_phong_two_sided(const Material& m, const glm::vec3& albedo, const glm::vec3& n,
                           const glm::vec3& v, const Lighting& lighting, glm::vec3& front,
                           glm::vec3& back) {
    Vec3<float> f, b;
    blinn_phong_two_sided_lanes(m, from_glm<float>(albedo), from_glm<float>(n), from_glm<float>(v),
                                lighting, f, b);
    front = to_glm(f);
    back = to_glm(b);
}

}  // namespace baryon::raster
