// The rasterizer's whole input: world-space triangles with no hierarchy left in them.
// Vertices are shared by index (so per-vertex work is done once); every triangle carries the id
// of the object instance it came from and the material it is drawn with.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "raster/material.h"

namespace baryon::raster {

struct TriangleSoup {
    // Per vertex, world space. `normals` are rendering normals (unit length) and `colors`
    // multiply the material's base colour; both are either empty or as long as `positions`.
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec3> colors;
    // Texture coordinates (glTF's convention, texture.h): empty, or one per position, the set
    // (TEXCOORD_0 or _1) that the vertex's material samples its texture with.
    std::vector<glm::vec2> uvs;

    // Per triangle: three indices into the vertex arrays, counter-clockwise when seen from the
    // side the geometric normal (p2-p1)x(p3-p1) points to.
    std::vector<glm::uvec3> triangles;
    std::vector<std::uint32_t> object_ids;
    std::vector<std::uint32_t> material_ids;

    // Indexed by material_ids; an empty list means every triangle uses a default Material.
    std::vector<Material> materials;

    // Optional, per vertex: the material of the triangles that use it, for soups in which no
    // vertex is shared by triangles of different materials (flatten() guarantees that). It lets
    // Gouraud shading light each vertex once instead of each triangle corner.
    std::vector<std::uint32_t> vertex_materials;

    std::size_t triangle_count() const { return triangles.size(); }
};

// The bytes the soup's per-vertex and per-triangle arrays hold (their capacity), without the
// materials: what a render's memory is measured against (`baryon bench`).
std::size_t array_bytes(const TriangleSoup& soup);

// Throws baryon::Error when the soup is not self-consistent (array sizes, indices out of range,
// material ids without a material, non-finite positions). The rasterizer trusts a checked soup.
void validate(const TriangleSoup& soup);
// validate() in parts, for callers that spread the work: the array sizes (first), then any
// ranges of vertices and of triangles (vertices before triangles, for validate()'s messages).
void validate_sizes(const TriangleSoup& soup);
void validate_vertices(const TriangleSoup& soup, std::size_t first, std::size_t last);
void validate_triangles(const TriangleSoup& soup, std::size_t first, std::size_t last);

// The axis-aligned box around every vertex; an empty soup gives the unit cube around the origin.
struct Bounds {
    glm::vec3 lo{-0.5f};
    glm::vec3 hi{0.5f};
};
Bounds bounds(const TriangleSoup& soup);

}  // namespace baryon::raster
