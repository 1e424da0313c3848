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
      lighting(normalized(l)),
      eye(camera.eye),
      forward(glm::normalize(camera.target - camera.eye)),
      orthographic(camera.projection == Projection::orthographic),
      depth_near(camera.near),
      depth_far(camera.far) {}

void light_triangle(const ShadingInputs& in, std::uint32_t t, ShadingMode mode, bool back_facing,
                    glm::vec3 corners[3]) {
    const TriangleSoup& soup = *in.soup;
    const glm::uvec3 idx = soup.triangles[t];
    const Material& m = in.material(t);
    const float facing = back_facing ? -1.0f : 1.0f;
    const glm::vec3 ng = in.geometric_normal(idx);
    if (mode == ShadingMode::flat) {
        const glm::vec3 centroid =
            (soup.positions[idx.x] + soup.positions[idx.y] + soup.positions[idx.z]) / 3.0f;
        const glm::vec3 albedo =
            m.base_color *
            ((in.vertex_color(idx.x) + in.vertex_color(idx.y) + in.vertex_color(idx.z)) / 3.0f);
        corners[0] = corners[1] = corners[2] =
            blinn_phong(m, albedo, facing * ng, in.to_eye(centroid), in.lighting);
        return;
    }
    for (int k = 0; k < 3; ++k) corners[k] = light_vertex(in, idx[k], m, facing, ng);
}

}  // namespace baryon::raster
