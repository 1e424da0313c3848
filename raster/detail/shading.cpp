#include "raster/detail/shading.h"

#include <algorithm>

namespace baryon::raster {

namespace {
const Material kDefaultMaterial;
}

ShadingInputs::ShadingInputs(const TriangleSoup& s, const Camera& camera, const Lighting& l)
    : soup(&s),
      materials(s.materials.empty() ? &kDefaultMaterial : s.materials.data()),
      single_material(s.materials.empty()),
      any_unlit(std::any_of(s.materials.begin(), s.materials.end(),
                            [](const Material& m) { return m.unlit; })),
      any_textured(!s.uvs.empty() &&
                   std::any_of(s.materials.begin(), s.materials.end(),
                               [](const Material& m) { return bool(m.base_color_texture); })),
      lighting(normalized(l)),
      eye(camera.eye),
      forward(glm::normalize(camera.target - camera.eye)),
      orthographic(camera.projection == Projection::orthographic),
      depth_near(camera.near),
      depth_far(camera.far) {}

}  // namespace baryon::raster
