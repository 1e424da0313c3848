// What shading reads, gathered once per frame, and the steps every shading mode shares: the
// wireframe overlay and the write of a colour. The modes themselves are the shader objects of
// shaders.h; the rasterizer and the ray caster both shade with them, so every shading mode means
// the same in both.
//
// Facing: a triangle seen from behind its geometric normal is lit with its normals turned
// towards the viewer (the geometric normal decides facing; the rendering normal decides smooth
// shading). The `normal` teaching view shows the rendering normal unturned.
#pragma once

#include <algorithm>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <type_traits>
#include <vector>

#include "raster/barycentric.h"
#include "raster/camera.h"
#include "raster/color_space.h"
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
    // Some material has a texture and the soup has texture coordinates.
    bool any_textured = false;
    Lighting lighting;  // normalized()
    glm::vec3 eye{0.0f};
    glm::vec3 forward{0.0f, 0.0f, -1.0f};  // unit viewing direction
    bool orthographic = false;
    // The depth view's range along `forward`: white at depth_near, black at depth_far.
    float depth_near = 0.1f, depth_far = 100.0f;
    // How the shaded colours are written as bytes (output_color_space()).
    ColorSpace encoding = ColorSpace::linear;
    // Texture coordinates interpolated in screen space (TextureInterpolation::affine).
    bool affine_textures = false;
    // Per soup vertex, its clip-space position (set by the renderer before shading): a texture's
    // level of detail and affine interpolation read the triangle's plane in clip space.
    const glm::vec4* clip = nullptr;
    // One pixel step in NDC, x and y (2 / width, -2 / height: NDC y grows up, rows down).
    glm::vec2 ndc_per_pixel{2.0f / 800.0f, -2.0f / 600.0f};

    ShadingInputs() = default;
    // The depth range starts as the camera's near..far; renderers set it to the options'
    // depth_range, or narrow it to the depths that are actually visible, so that the grey ramp
    // spans the picture.
    ShadingInputs(const TriangleSoup& soup, const Camera& camera, const Lighting& lighting);
    void set_depth_range(const DepthRange& range) {
        depth_near = range.near;
        depth_far = range.far;
    }
    // What the options say of shading: the encoding, the texture interpolation, the pixel size
    // in NDC and any depth range.
    void set_options(const RenderOptions& options) {
        encoding = output_color_space(options);
        affine_textures = options.texture_interpolation == TextureInterpolation::affine;
        ndc_per_pixel = {2.0f / float(options.width), -2.0f / float(options.height)};
        if (options.depth_range) set_depth_range(*options.depth_range);
    }

    const Material& material(std::uint32_t t) const {
        return single_material ? materials[0] : materials[soup->material_ids[t]];
    }
    const Material& material_by_id(std::uint32_t id) const {
        return single_material ? materials[0] : materials[id];
    }
    // Triangle t's material is unlit: the lit modes draw it as the unlit mode does.
    bool is_unlit(std::uint32_t t) const { return any_unlit && material(t).unlit; }
    // Triangle t is drawn with its material's texture (the soup has texture coordinates).
    bool is_textured(std::uint32_t t) const {
        return any_textured && bool(material(t).base_color_texture);
    }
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
};

// The wireframe overlay: `color` blended towards `wire` where the pixel centre `q` (normalised
// device coordinates) lies near one of the triangle's edges, measured in screen pixels. Each of
// the two triangles at an edge draws its own half: full strength up to a quarter pixel from the
// edge, fading out by three quarters, so an edge is about one pixel wide. wire_strength() is the
// blend factor at q.
inline float wire_strength(const HomogeneousEdges& edges, const glm::vec3& q, float half_width,
                           float half_height) {
    float d = edge_distance_pixels(edges.e[0], q, half_width, half_height);
    d = std::min(d, edge_distance_pixels(edges.e[1], q, half_width, half_height));
    d = std::min(d, edge_distance_pixels(edges.e[2], q, half_width, half_height));
    return std::clamp(1.5f - 2.0f * d, 0.0f, 1.0f);
}
inline glm::vec3 overlay_wireframe(const glm::vec3& color, const HomogeneousEdges& edges,
                                   const glm::vec3& q, float half_width, float half_height,
                                   const glm::vec3& wire) {
    return color + (wire - color) * wire_strength(edges, q, half_width, half_height);
}

// The wireframe at the sample rate: the wire's strength is taken at each of the `count` sample
// points q[] (NDC) where the triangle is visible and averaged, so that a wire crossing a pixel
// covers the share of its samples that it reaches, as the triangles' own edges do.
inline glm::vec3 overlay_wireframe_samples(const glm::vec3& color, const HomogeneousEdges& edges,
                                           const glm::vec3* q, int count, float half_width,
                                           float half_height, const glm::vec3& wire) {
    float strength = 0.0f;
    for (int i = 0; i < count; ++i) strength += wire_strength(edges, q[i], half_width, half_height);
    return color + (wire - color) * (strength / float(count));
}

inline void write_color(std::uint8_t* out, const glm::vec3& c) {
    out[0] = to_byte(c.x);
    out[1] = to_byte(c.y);
    out[2] = to_byte(c.z);
}
// A linear colour encoded in `space` (color_space.h).
inline void write_color(std::uint8_t* out, const glm::vec3& c, ColorSpace space) {
    if (space == ColorSpace::linear) return write_color(out, c);
    out[0] = srgb_byte(c.x);
    out[1] = srgb_byte(c.y);
    out[2] = srgb_byte(c.z);
}
// The same colour to `pixels` pixels from `out`: encoded once, then copied (from a local, which
// the compiler keeps in a register; copying from `out` itself would reload it every pixel).
inline void write_colors(std::uint8_t* out, int pixels, const glm::vec3& c, ColorSpace space) {
    std::uint8_t pixel[3];
    write_color(pixel, c, space);
    for (int i = 0; i < pixels; ++i) std::copy_n(pixel, 3, out + 3 * i);
}

}  // namespace baryon::raster
