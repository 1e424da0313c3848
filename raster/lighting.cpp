#include "raster/lighting.h"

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

}  // namespace baryon::raster
