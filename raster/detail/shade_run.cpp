#include "raster/detail/shade_run.h"

#include <cstring>

#include "core/simd.h"
#include "raster/detail/blinn_phong.h"
#include "raster/detail/shading.h"

namespace baryon::raster {

#if BARYON_SIMD

namespace {

// A textured triangle's runs, apart from the untextured ones so that these stay as lean as
// they were: compiled for AVX2 and the baseline like the runs.
#define BARYON_TEXTURED_RUN(name, Shader)                                                          \
    BARYON_TARGET_CLONES void name(const ShadingInputs& in, const Shader::Triangle& tri,           \
                                   const HomogeneousEdges& edges, const float* ndc_x, float ndc_y, \
                                   int count, std::uint8_t* out) {                                 \
        shade_textured_groups<Shader>(in, tri, edges, ndc_x, ndc_y, count, out);                   \
    }
BARYON_TEXTURED_RUN(unlit_textured_run, UnlitShader)
BARYON_TEXTURED_RUN(gouraud_textured_run, GouraudShader)
BARYON_TEXTURED_RUN(phong_textured_run, PhongShader)
#undef BARYON_TEXTURED_RUN

}  // namespace

// The runs of the shaders with kRuns: each the shader's own shade<Floats>() on each group of
// eight, inlined into both clones.
BARYON_TARGET_CLONES void GouraudShader::shade_run(const ShadingInputs& in, const Triangle& tri,
                                                   const HomogeneousEdges& edges,
                                                   const float* ndc_x, float ndc_y, int count,
                                                   std::uint8_t* out) {
    if (tri.texturing.binding)
        return gouraud_textured_run(in, tri, edges, ndc_x, ndc_y, count, out);
    shade_groups<GouraudShader>(in, tri, edges, ndc_x, ndc_y, count, out);
}

BARYON_TARGET_CLONES void UnlitShader::shade_run(const ShadingInputs& in, const Triangle& tri,
                                                 const HomogeneousEdges& edges, const float* ndc_x,
                                                 float ndc_y, int count, std::uint8_t* out) {
    if (tri.texturing.binding) return unlit_textured_run(in, tri, edges, ndc_x, ndc_y, count, out);
    // Without vertex colours or a texture, shade() is the material's colour whatever b: its
    // bytes are encoded once and the barycentric coordinates are not computed.
    if (!tri.corners.has_colors) return write_colors(out, count, tri.base_color, in.encoding);
    shade_groups<UnlitShader>(in, tri, edges, ndc_x, ndc_y, count, out);
}

BARYON_TARGET_CLONES void PhongShader::shade_run(const ShadingInputs& in, const Triangle& tri,
                                                 const HomogeneousEdges& edges, const float* ndc_x,
                                                 float ndc_y, int count, std::uint8_t* out) {
    if (tri.texturing.binding) return phong_textured_run(in, tri, edges, ndc_x, ndc_y, count, out);
    shade_groups<PhongShader>(in, tri, edges, ndc_x, ndc_y, count, out);
}

BARYON_TARGET_CLONES void GouraudShader::shade_fragments(const ShadingInputs& in,
                                                         const TriangleLanes& tri,
                                                         const FragmentLanes& fragments,
                                                         Vec3<Floats>& out) {
    out = shade<Floats>(in, tri, barycentric_lanes(fragments), {fragments.x, fragments.y});
}

BARYON_TARGET_CLONES void PhongShader::shade_fragments(const ShadingInputs& in,
                                                       const TriangleLanes& tri,
                                                       const FragmentLanes& fragments,
                                                       Vec3<Floats>& out) {
    out = shade<Floats>(in, tri, barycentric_lanes(fragments), {fragments.x, fragments.y});
}

BARYON_TARGET_CLONES void write_planes(const float* rgb, ColorSpace space, std::uint8_t* out) {
    write_lanes(
        {Floats::load(rgb), Floats::load(rgb + kShadeRun), Floats::load(rgb + 2 * kShadeRun)},
        space, out);
}

namespace {

// Component c of the eight vectors v[0..8) in one lane each.
BARYON_INLINE Vec3<Floats> gather_lanes(const glm::vec3* v) {
    float lanes[3][kShadeRun];
    for (int i = 0; i < kShadeRun; ++i)
        for (int c = 0; c < 3; ++c) lanes[c][i] = v[i][c];
    return {Floats::load(lanes[0]), Floats::load(lanes[1]), Floats::load(lanes[2])};
}

}  // namespace

BARYON_TARGET_CLONES void light_vertices_two_sided(const Material& m, const Lighting& lighting,
                                                   const glm::vec3* p, const glm::vec3* n,
                                                   const glm::vec3* colors, const glm::vec3& eye,
                                                   const glm::vec3* to_eye, glm::vec3* out) {
    const Vec3<Floats> tint = colors ? gather_lanes(colors) : splat<Floats>(glm::vec3(1.0f));
    const Vec3<Floats> albedo{m.base_color.x * tint.x, m.base_color.y * tint.y,
                              m.base_color.z * tint.z};
    const Vec3<Floats> view = to_eye ? splat<Floats>(*to_eye) : unit_towards(eye, gather_lanes(p));
    Vec3<Floats> front, back;
    blinn_phong_two_sided_lanes(m, albedo, gather_lanes(n), view, lighting, front, back);
    for (int i = 0; i < kShadeRun; ++i) {
        out[2 * i] = glm::vec3(front.x.v[i], front.y.v[i], front.z.v[i]);
        out[2 * i + 1] = glm::vec3(back.x.v[i], back.y.v[i], back.z.v[i]);
    }
}

#endif  // BARYON_SIMD

}  // namespace baryon::raster
