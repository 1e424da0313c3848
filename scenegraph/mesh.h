// A mesh in its own model space, stored once and shared by every node that instances it.
#pragma once

#include <cstdint>
#include <glm/gtc/type_precision.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <string>
#include <vector>

namespace baryon::scene {

// One glTF JOINTS_n / WEIGHTS_n pair: per vertex, four indices into the skin's joints and their
// four weights. A vertex's weights are summed over all of a mesh's sets.
struct JointSet {
    std::vector<glm::u16vec4> joints;  // one per position
    std::vector<glm::vec4> weights;    // one per position: finite, not negative
};

// One morph target: displacements added, scaled by the target's weight, to the base mesh.
struct MorphTarget {
    std::vector<glm::vec3> positions;  // empty, or one per position
    std::vector<glm::vec3> normals;    // empty, or one per position
};

struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // rendering normals: empty, or one unit vector per position
    std::vector<glm::vec3> colors;   // empty, or one per position; multiplies the base colour
    // Texture coordinate sets TEXCOORD_0 and TEXCOORD_1: each empty or one per position, in
    // glTF's convention (raster/texture.h: (0, 0) the image's top-left corner, v down).
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec2> uvs1;
    std::vector<glm::uvec3> triangles;  // counter-clockwise seen from outside
    std::uint32_t material = 0;         // index into Scene::materials
    // Deformation (deform.h); all empty for a rigid mesh, so it costs three empty vectors.
    std::vector<JointSet> joint_sets;    // skinning influences, used when a node gives a skin
    std::vector<MorphTarget> targets;    // morph targets
    std::vector<float> default_weights;  // empty, or one per target (glTF mesh.weights)

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return triangles.size(); }
};

// A rendering normal made unit length: n / |n|, or n itself when it already is unit to float
// precision (|n|^2 within 8 float epsilons of 1). Dividing a unit float vector by its computed
// length moves about a third of them by a last bit, so renormalising twice would not give what
// renormalising once gave; this is idempotent, so a normal written out by `baryon flatten` and
// read back stays the same float. Empty for a zero or non-finite n.
std::optional<glm::vec3> unit_normal(const glm::vec3& n);

// Area-weighted vertex normals: each triangle adds its unnormalised geometric normal
// (p2-p1)x(p3-p1), whose length is twice its area, to its three vertices. A vertex that only
// touches degenerate triangles gets +Z rather than a NaN.
std::vector<glm::vec3> area_weighted_normals(const Mesh& mesh);

// The same surface with no shared vertices: every triangle gets its own three corners, each
// carrying the triangle's geometric normal (and its corners' colours and texture coordinates), so
// smooth shading shows the facets.
Mesh faceted(const Mesh& mesh);

// Throws baryon::Error naming `where` (a file, a mesh) when indices, attribute sizes, positions,
// texture coordinates, morph targets (not finite) or skin weights (not finite, or negative) are
// invalid, or, given the skin's joint count, when a vertex names a joint the skin lacks.
void check_mesh(const Mesh& mesh, const std::string& where);
void check_mesh_joints(const Mesh& mesh, std::size_t joint_count, const std::string& where);

}  // namespace baryon::scene
