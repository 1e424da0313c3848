#include "raster/triangle_soup.h"

#include <cmath>
#include <glm/common.hpp>
#include <string>

#include "core/error.h"

namespace baryon::raster {

void validate_sizes(const TriangleSoup& soup) {
    const std::size_t n = soup.positions.size();
    const std::size_t t = soup.triangles.size();
    if (!soup.normals.empty() && soup.normals.size() != n)
        throw Error("triangle soup: " + std::to_string(soup.normals.size()) + " normals for " +
                    std::to_string(n) + " positions");
    if (!soup.colors.empty() && soup.colors.size() != n)
        throw Error("triangle soup: " + std::to_string(soup.colors.size()) + " colours for " +
                    std::to_string(n) + " positions");
    if (!soup.uvs.empty() && soup.uvs.size() != n)
        throw Error("triangle soup: " + std::to_string(soup.uvs.size()) +
                    " texture coordinates for " + std::to_string(n) + " positions");
    if (soup.object_ids.size() != t || soup.material_ids.size() != t)
        throw Error("triangle soup: object and material ids must be given for every triangle");
    if (!soup.vertex_materials.empty() && soup.vertex_materials.size() != n)
        throw Error("triangle soup: " + std::to_string(soup.vertex_materials.size()) +
                    " vertex materials for " + std::to_string(n) + " positions");
}

void validate_vertices(const TriangleSoup& soup, std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
        const glm::vec3& p = soup.positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error("triangle soup: position " + std::to_string(i) + " is not finite");
        if (!soup.uvs.empty() && (!std::isfinite(soup.uvs[i].x) || !std::isfinite(soup.uvs[i].y)))
            throw Error("triangle soup: texture coordinate " + std::to_string(i) +
                        " is not finite");
        if (!soup.vertex_materials.empty() && !soup.materials.empty() &&
            soup.vertex_materials[i] >= soup.materials.size())
            throw Error("triangle soup: vertex " + std::to_string(i) + " has material " +
                        std::to_string(soup.vertex_materials[i]) + " of " +
                        std::to_string(soup.materials.size()));
    }
}

void validate_triangles(const TriangleSoup& soup, std::size_t first, std::size_t last) {
    const std::size_t n = soup.positions.size();
    for (std::size_t i = first; i < last; ++i) {
        for (int k = 0; k < 3; ++k)
            if (soup.triangles[i][k] >= n)
                throw Error("triangle soup: triangle " + std::to_string(i) + " uses vertex " +
                            std::to_string(soup.triangles[i][k]) + " of " + std::to_string(n));
        if (!soup.vertex_materials.empty())
            for (int k = 0; k < 3; ++k)
                if (soup.vertex_materials[soup.triangles[i][k]] != soup.material_ids[i])
                    throw Error("triangle soup: triangle " + std::to_string(i) + " has material " +
                                std::to_string(soup.material_ids[i]) + " but its vertex " +
                                std::to_string(soup.triangles[i][k]) + " says " +
                                std::to_string(soup.vertex_materials[soup.triangles[i][k]]));
        if (!soup.materials.empty() && soup.material_ids[i] >= soup.materials.size())
            throw Error("triangle soup: triangle " + std::to_string(i) + " uses material " +
                        std::to_string(soup.material_ids[i]) + " of " +
                        std::to_string(soup.materials.size()));
    }
}

void validate(const TriangleSoup& soup) {
    validate_sizes(soup);
    validate_vertices(soup, 0, soup.positions.size());
    validate_triangles(soup, 0, soup.triangles.size());
}

std::size_t array_bytes(const TriangleSoup& soup) {
    const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(soup.positions) + bytes(soup.normals) + bytes(soup.colors) + bytes(soup.uvs) +
           bytes(soup.triangles) + bytes(soup.object_ids) + bytes(soup.material_ids) +
           bytes(soup.vertex_materials);
}

Bounds bounds(const TriangleSoup& soup) {
    if (soup.positions.empty()) return {};
    Bounds b{soup.positions[0], soup.positions[0]};
    for (const glm::vec3& p : soup.positions) {
        b.lo = glm::min(b.lo, p);
        b.hi = glm::max(b.hi, p);
    }
    return b;
}

}  // namespace baryon::raster
