// Shading: the colour of a point of a triangle, given its barycentric coordinates. The rasterizer
// and the ray caster both call these, so every shading mode means the same in both.
//
// Facing: a triangle seen from behind its geometric normal is lit with its normals turned
// towards the viewer (the geometric normal decides facing; the rendering normal decides smooth
// shading). The `normal` teaching view shows the rendering normal unturned.
#pragma once

#include <algorithm>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <type_traits>
#include <vector>

#include "raster/barycentric.h"
#include "raster/camera.h"
#include "raster/image.h"
#include "raster/lighting.h"
#include "raster/render_options.h"
#include "raster/triangle_soup.h"

namespace baryon::raster {

// (p2 - p1) x (p3 - p1), normalised; +z for a triangle without area.
inline glm::vec3 unit_geometric_normal(const glm::vec3& p1, const glm::vec3& p2,
                                       const glm::vec3& p3) {
    const glm::vec3 n = glm::cross(p2 - p1, p3 - p1);
    const float length = glm::length(n);
    return length > 0.0f ? n / length : glm::vec3(0.0f, 0.0f, 1.0f);
}

// Everything shading reads, gathered once per frame.
struct ShadingInputs {
    const TriangleSoup* soup = nullptr;
    const Material* materials = nullptr;  // soup->materials, or one default material
    bool single_material = true;
    // Some material is unlit: only then do the lit modes look for triangles to leave unlit, once
    // per triangle (see is_unlit()).
    bool any_unlit = false;
    Lighting lighting;  // normalized()
    glm::vec3 eye{0.0f};
    glm::vec3 forward{0.0f, 0.0f, -1.0f};  // unit viewing direction
    bool orthographic = false;
    // The depth view's range along `forward`: white at depth_near, black at depth_far.
    float depth_near = 0.1f, depth_far = 100.0f;

    ShadingInputs() = default;
    // The depth range starts as the camera's near..far; renderers set it to the options'
    // depth_range, or narrow it to the depths that are actually visible, so that the grey ramp
    // spans the picture.
    ShadingInputs(const TriangleSoup& soup, const Camera& camera, const Lighting& lighting);
    void set_depth_range(const DepthRange& range) {
        depth_near = range.near;
        depth_far = range.far;
    }

    const Material& material(std::uint32_t t) const {
        return single_material ? materials[0] : materials[soup->material_ids[t]];
    }
    const Material& material_by_id(std::uint32_t id) const {
        return single_material ? materials[0] : materials[id];
    }
    // Triangle t's material is unlit: the lit modes draw it as the unlit mode does.
    bool is_unlit(std::uint32_t t) const { return any_unlit && material(t).unlit; }
    glm::vec3 to_eye(const glm::vec3& p) const {
        return orthographic ? -forward : glm::normalize(eye - p);
    }
    glm::vec3 vertex_color(std::uint32_t v) const {
        return soup->colors.empty() ? glm::vec3(1.0f) : soup->colors[v];
    }
    glm::vec3 geometric_normal(const glm::uvec3& idx) const {
        return unit_geometric_normal(soup->positions[idx.x], soup->positions[idx.y],
                                     soup->positions[idx.z]);
    }
    template <class T>
    T interpolate(const std::vector<T>& attribute, const glm::uvec3& idx,
                  const glm::vec3& b) const {
        return b.x * attribute[idx.x] + b.y * attribute[idx.y] + b.z * attribute[idx.z];
    }
    // The interpolated, renormalised rendering normal (the geometric one where there is none).
    glm::vec3 shading_normal(const glm::uvec3& idx, const glm::vec3& b) const {
        if (soup->normals.empty()) return geometric_normal(idx);
        const glm::vec3 n = interpolate(soup->normals, idx, b);
        const float length = glm::length(n);
        return length > 1e-12f ? n / length : geometric_normal(idx);
    }
};

// The per-triangle part of flat and Gouraud shading. Flat: corner[0] is the face's colour, lit
// once at the centroid with the geometric normal. Gouraud: each corner lit with its own
// rendering normal.
void light_triangle(const ShadingInputs& in, std::uint32_t t, ShadingMode mode, bool back_facing,
                    glm::vec3 corners[3]);

// Gouraud's light at one vertex, with material m, seen from the front (facing = 1) or from
// behind (facing = -1, the normal turned towards the viewer). light_triangle() uses it for
// each corner; the rasterizer calls it once per vertex when the soup says each vertex has one
// material.
inline glm::vec3 light_vertex(const ShadingInputs& in, std::uint32_t v, const Material& m,
                              float facing, const glm::vec3& geometric_normal) {
    const TriangleSoup& soup = *in.soup;
    const glm::vec3 n = facing * (soup.normals.empty() ? geometric_normal : soup.normals[v]);
    return blinn_phong(m, m.base_color * in.vertex_color(v), n, in.to_eye(soup.positions[v]),
                       in.lighting);
}

// light_vertex() from the front and from behind at once (no geometric normal needed: the soup
// has rendering normals).
inline void light_vertex_two_sided(const ShadingInputs& in, std::uint32_t v, const Material& m,
                                   glm::vec3& front, glm::vec3& back) {
    const TriangleSoup& soup = *in.soup;
    blinn_phong_two_sided(m, m.base_color * in.vertex_color(v), soup.normals[v],
                          in.to_eye(soup.positions[v]), in.lighting, front, back);
}

// The colour of triangle t at barycentric coordinates b. `corners` is light_triangle()'s result
// for flat and Gouraud, unused otherwise.
template <ShadingMode mode>
inline glm::vec3 shade(const ShadingInputs& in, std::uint32_t t, const glm::vec3& b,
                       bool back_facing, const glm::vec3* corners) {
    const TriangleSoup& soup = *in.soup;
    const glm::uvec3 idx = soup.triangles[t];
    if constexpr (mode == ShadingMode::flat) {
        return corners[0];
    } else if constexpr (mode == ShadingMode::gouraud) {
        return b.x * corners[0] + b.y * corners[1] + b.z * corners[2];
    } else if constexpr (mode == ShadingMode::barycentric) {
        return b;
    } else if constexpr (mode == ShadingMode::normal) {
        return in.shading_normal(idx, b) * 0.5f + 0.5f;
    } else if constexpr (mode == ShadingMode::depth) {
        const glm::vec3 p = in.interpolate(soup.positions, idx, b);
        const float depth = glm::dot(p - in.eye, in.forward);
        const float span = std::max(in.depth_far - in.depth_near, 1e-20f);
        return glm::vec3(std::clamp(1.0f - (depth - in.depth_near) / span, 0.0f, 1.0f));
    } else {
        const Material& m = in.material(t);
        glm::vec3 albedo = m.base_color;
        if (!soup.colors.empty()) albedo *= in.interpolate(soup.colors, idx, b);
        if constexpr (mode == ShadingMode::unlit) {
            return albedo;
        } else {
            static_assert(mode == ShadingMode::phong);
            const glm::vec3 p = in.interpolate(soup.positions, idx, b);
            glm::vec3 n = in.shading_normal(idx, b);
            if (back_facing) n = -n;
            return blinn_phong(m, albedo, n, in.to_eye(p), in.lighting);
        }
    }
}

// Calls f(std::integral_constant<ShadingMode, mode>) for the runtime `mode`: one switch per
// frame or tile, so the per-pixel code is compiled once per mode with no branch on it.
template <class F>
inline void dispatch(ShadingMode mode, F&& f) {
    switch (mode) {
        case ShadingMode::flat:
            f(std::integral_constant<ShadingMode, ShadingMode::flat>{});
            break;
        case ShadingMode::gouraud:
            f(std::integral_constant<ShadingMode, ShadingMode::gouraud>{});
            break;
        case ShadingMode::phong:
            f(std::integral_constant<ShadingMode, ShadingMode::phong>{});
            break;
        case ShadingMode::unlit:
            f(std::integral_constant<ShadingMode, ShadingMode::unlit>{});
            break;
        case ShadingMode::barycentric:
            f(std::integral_constant<ShadingMode, ShadingMode::barycentric>{});
            break;
        case ShadingMode::normal:
            f(std::integral_constant<ShadingMode, ShadingMode::normal>{});
            break;
        case ShadingMode::depth:
            f(std::integral_constant<ShadingMode, ShadingMode::depth>{});
            break;
    }
}

// The wireframe overlay: `color` blended towards `wire` where the pixel centre `q` (normalised
// device coordinates) lies near one of the triangle's edges, measured in screen pixels. Each of
// the two triangles at an edge draws its own half: full strength up to a quarter pixel from the
// edge, fading out by three quarters, so an edge is about one pixel wide.
inline glm::vec3 overlay_wireframe(const glm::vec3& color, const HomogeneousEdges& edges,
                                   const glm::vec3& q, float half_width, float half_height,
                                   const glm::vec3& wire) {
    float d = edge_distance_pixels(edges.e[0], q, half_width, half_height);
    d = std::min(d, edge_distance_pixels(edges.e[1], q, half_width, half_height));
    d = std::min(d, edge_distance_pixels(edges.e[2], q, half_width, half_height));
    const float alpha = std::clamp(1.5f - 2.0f * d, 0.0f, 1.0f);
    return color + (wire - color) * alpha;
}

inline void write_color(std::uint8_t* out, const glm::vec3& c) {
    out[0] = to_byte(c.x);
    out[1] = to_byte(c.y);
    out[2] = to_byte(c.z);
}

inline bool needs_triangle_lighting(ShadingMode mode) {
    return mode == ShadingMode::flat || mode == ShadingMode::gouraud;
}

// The modes that light (flat, Gouraud, Phong): in these an unlit material's triangles are drawn
// with shade<ShadingMode::unlit>(), base colour x vertex colour; the teaching views and the
// unlit mode itself show every triangle alike.
constexpr bool is_lit_mode(ShadingMode mode) {
    return mode == ShadingMode::flat || mode == ShadingMode::gouraud || mode == ShadingMode::phong;
}

}  // namespace baryon::raster
