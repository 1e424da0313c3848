#include "raster/detail/shaders.h"

namespace baryon::raster {

// Flat: the face's colour, lit once at the centroid with the geometric normal.
void FlatShader::light_corners(const ShadingInputs& in, std::uint32_t t, bool back_facing,
                               glm::vec3 corners[3]) {
    const TriangleSoup& soup = *in.soup;
    const glm::uvec3 idx = soup.triangles[t];
    const Material& m = in.material(t);
    const float facing = back_facing ? -1.0f : 1.0f;
    const glm::vec3 centroid =
        (soup.positions[idx.x] + soup.positions[idx.y] + soup.positions[idx.z]) / 3.0f;
    const glm::vec3 albedo =
        m.base_color *
        ((in.vertex_color(idx.x) + in.vertex_color(idx.y) + in.vertex_color(idx.z)) / 3.0f);
    const Vec3<float> lit = blinn_phong_lanes(m, from_glm<float>(albedo),
                                              from_glm<float>(facing * in.geometric_normal(idx)),
                                              from_glm<float>(in.to_eye(centroid)), in.lighting);
    corners[0] = corners[1] = corners[2] = to_glm(lit);
}

// Gouraud: each corner lit with its own rendering normal (the geometric one where there is
// none), turned towards the viewer on a triangle seen from behind.
void GouraudShader::light_corners(const ShadingInputs& in, std::uint32_t t, bool back_facing,
                                  glm::vec3 corners[3]) {
    const TriangleSoup& soup = *in.soup;
    const glm::uvec3 idx = soup.triangles[t];
    const Material& m = in.material(t);
    const float facing = back_facing ? -1.0f : 1.0f;
    const glm::vec3 ng = in.geometric_normal(idx);
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = idx[k];
        const glm::vec3 n = facing * (soup.normals.empty() ? ng : soup.normals[v]);
        corners[k] = to_glm(blinn_phong_lanes(
            m, from_glm<float>(m.base_color * in.vertex_color(v)), from_glm<float>(n),
            from_glm<float>(in.to_eye(soup.positions[v])), in.lighting));
    }
}

}  // namespace baryon::raster
