#include "scenegraph/deform.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <string>

#include "core/error.h"
#include "core/memory.h"
#include "scenegraph/outline.h"
#include "scenegraph/transform.h"
#include "scenegraph/world_matrices.h"

namespace baryon::scene {
namespace {

std::string node_label(const Scene& scene, NodeId id) {
    return "nodes[" + std::to_string(id) + "] '" + scene.nodes[id].name + "'";
}

std::string skin_label(const Scene& scene, std::uint32_t id) {
    return "skin " + std::to_string(id) + " '" + scene.skins[id].name + "'";
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The normal matrix of an affine matrix as flatten() applies it: sign(det) * cof(M_L), equal to
// M_L^-T up to a positive factor and defined even when M_L is singular.
glm::mat3 normal_matrix_of(const glm::mat4& m) {
    const glm::mat3 linear(m);
    const glm::mat3 cof = cofactor(linear);
    return glm::determinant(linear) < 0.0f ? -cof : cof;
}

bool any_nonzero(std::span<const float> weights) {
    for (const float w : weights)
        if (w != 0.0f) return true;
    return false;
}

// What one mesh instance of a node needs: the morph weights that apply, and whether it is
// skinned.
struct Deformation {
    std::span<const float> weights;  // empty: no morph
    bool skin = false;
};

Deformation deformation_of(const Scene& scene, NodeId node, const Mesh& mesh) {
    const Node& n = scene.nodes[node];
    Deformation d;
    if (!n.weights.empty() && n.weights.size() != mesh.targets.size())
        throw Error("scene: " + node_label(scene, node) + " has " +
                    std::to_string(n.weights.size()) + " morph weights, but its mesh '" +
                    mesh.name + "' has " + std::to_string(mesh.targets.size()) + " morph targets");
    for (const float w : n.weights)
        if (!std::isfinite(w))
            throw Error("scene: " + node_label(scene, node) + ": a morph weight is not finite");
    const std::span<const float> weights =
        n.weights.empty() ? std::span<const float>(mesh.default_weights) : n.weights;
    if (!mesh.targets.empty() && any_nonzero(weights)) d.weights = weights;
    d.skin = n.skin.has_value() && !mesh.joint_sets.empty();
    return d;
}

// The world matrix of every node reachable from the roots (its first path's), indexed by node,
// and whether it is reached by more than one path. Refuses cycles, which have no world matrix.
struct Worlds {
    std::vector<const NodeMatrices*> of;
    std::vector<NodeMatrices> matrices;
};

Worlds posed_worlds(const Scene& scene) {
    const std::vector<OutlineEntry> entries = outline(scene);
    for (const OutlineEntry& e : entries)
        if (e.cycle)
            throw Error("scene: " + node_label(scene, e.node) +
                        " is its own ancestor (a node cycle), so the joints of a skin have no "
                        "world matrices");
    Worlds w;
    w.matrices = world_matrices(scene, entries);
    w.of.assign(scene.nodes.size(), nullptr);
    for (const NodeMatrices& m : w.matrices) w.of[m.node] = &m;
    return w;
}

// Per joint, the matrix that carries a vertex bound to it alone into the skinned node's model
// space: node_from_world * world_from_joint * inverse_bind. glTF places a skinned mesh by its
// joints and ignores the node's own transform, but flatten() and the ray caster apply the
// node's world matrix M to every mesh instance; multiplying by M^-1 here makes M * (M^-1 * S) p
// land on S p, the glTF position, whatever M is, and keeps the instance's node path (pick and
// info name the skinned node as usual).
std::vector<glm::mat4> joint_matrices(const Scene& scene, NodeId node, const Worlds& worlds) {
    const std::uint32_t skin_id = *scene.nodes[node].skin;
    if (skin_id >= scene.skins.size())
        throw Error("scene: " + node_label(scene, node) + ": skin " + std::to_string(skin_id) +
                    " does not exist (" + std::to_string(scene.skins.size()) + " skins)");
    const Skin& skin = scene.skins[skin_id];
    if (!skin.inverse_bind_matrices.empty() &&
        skin.inverse_bind_matrices.size() != skin.joints.size())
        throw Error("scene: " + skin_label(scene, skin_id) + " has " +
                    std::to_string(skin.inverse_bind_matrices.size()) +
                    " inverse bind matrices for " + std::to_string(skin.joints.size()) + " joints");
    const NodeMatrices& self = *worlds.of[node];
    if (self.shared)
        throw Error("scene: " + node_label(scene, node) + " has a skin and is reached by several " +
                    "paths; a skinned mesh is placed by its joints, so it can be drawn only once");
    if (!self.world_inverse)
        throw Error("scene: " + node_label(scene, node) +
                    " has a skin and a singular world matrix, so its skinned mesh cannot be "
                    "placed");
    std::vector<glm::mat4> out(skin.joints.size());
    for (std::size_t k = 0; k < skin.joints.size(); ++k) {
        const NodeId joint = skin.joints[k];
        if (joint >= scene.nodes.size())
            throw Error("scene: " + skin_label(scene, skin_id) + ": joint " + std::to_string(k) +
                        " is node " + std::to_string(joint) + ", which does not exist");
        if (!worlds.of[joint])
            throw Error("scene: " + skin_label(scene, skin_id) + ": joint " + std::to_string(k) +
                        ", " + node_label(scene, joint) +
                        ", is not reachable from the scene's roots");
        const glm::mat4 inverse_bind =
            skin.inverse_bind_matrices.empty() ? glm::mat4(1.0f) : skin.inverse_bind_matrices[k];
        out[k] = *self.world_inverse * worlds.of[joint]->world * inverse_bind;
    }
    return out;
}

void check_finite_result(const Scene& scene, NodeId node, const Mesh& mesh) {
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (!finite(mesh.positions[i]))
            throw Error("scene: " + node_label(scene, node) + ": deforming mesh '" + mesh.name +
                        "' moves vertex " + std::to_string(i) + " to a non-finite position");
}

// The bytes a deformed copy takes: what Mesh stores per vertex and per triangle.
std::uint64_t copy_bytes(const Mesh& mesh) {
    const std::uint64_t per_vertex = 3 * sizeof(glm::vec3) + 2 * sizeof(glm::vec2);
    return per_vertex * mesh.positions.size() + sizeof(glm::uvec3) * mesh.triangles.size();
}

}  // namespace

Mesh morphed(const Mesh& mesh, std::span<const float> weights, const std::string& where) {
    check_mesh(mesh, where);
    Mesh out = mesh;
    for (std::size_t t = 0; t < mesh.targets.size() && t < weights.size(); ++t) {
        const float w = weights[t];
        if (w == 0.0f) continue;
        const MorphTarget& target = mesh.targets[t];
        for (std::size_t i = 0; i < target.positions.size(); ++i)
            out.positions[i] += w * target.positions[i];
        if (out.normals.empty()) continue;
        for (std::size_t i = 0; i < target.normals.size(); ++i)
            out.normals[i] += w * target.normals[i];
    }
    for (glm::vec3& n : out.normals) n = unit_normal(n).value_or(glm::vec3(0, 0, 1));
    return out;
}

Mesh skinned(const Mesh& mesh, std::span<const glm::mat4> joints, const std::string& where) {
    check_mesh(mesh, where);
    check_mesh_joints(mesh, joints.size(), where);
    Mesh out = mesh;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        glm::mat4 skin(0.0f);
        float total = 0.0f;
        for (const JointSet& set : mesh.joint_sets)
            for (int k = 0; k < 4; ++k) {
                const float w = set.weights[i][k];
                if (w == 0.0f) continue;
                skin += w * joints[set.joints[i][k]];
                total += w;
            }
        // The specification asks for weights that sum to 1; exporters write them to a few
        // digits, so they are normalised here. Weights that sum to 0 bind the vertex to nothing:
        // it stays where the mesh has it.
        if (!(total > 0.0f)) continue;
        skin /= total;
        out.positions[i] = glm::vec3(skin * glm::vec4(mesh.positions[i], 1.0f));
        if (!mesh.normals.empty())
            out.normals[i] =
                unit_normal(normal_matrix_of(skin) * mesh.normals[i]).value_or(glm::vec3(0, 0, 1));
    }
    return out;
}

bool has_skins_or_morphs(const Scene& scene) {
    for (const Node& node : scene.nodes)
        for (const MeshId id : node.meshes)
            if (id < scene.meshes.size() && (!scene.meshes[id].targets.empty() ||
                                             (node.skin && !scene.meshes[id].joint_sets.empty())))
                return true;
    return false;
}

void apply_skins_and_morphs(Scene& scene, std::uint64_t memory_limit) {
    // Most scenes have neither: they are left alone without computing a single world matrix.
    if (!has_skins_or_morphs(scene)) return;
    const Worlds worlds = posed_worlds(scene);

    // Counted before anything is copied, so that a small file naming one large mesh from many
    // nodes is refused instead of filling memory.
    std::uint64_t need = 0;
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        if (!worlds.of[id]) continue;  // never drawn
        for (const MeshId m : scene.nodes[id].meshes) {
            if (m >= scene.meshes.size()) continue;  // flatten() names it
            const Deformation d = deformation_of(scene, id, scene.meshes[m]);
            if (!d.weights.empty() || d.skin) need += copy_bytes(scene.meshes[m]);
        }
    }
    const std::uint64_t limit = baryon::resolve_memory_limit(memory_limit);
    if (need > limit)
        throw Error("scene: its skinned and morphed meshes need about " +
                    baryon::format_bytes(need) + " of memory; the limit is " +
                    baryon::format_bytes(limit));

    // A mesh only one instance uses is deformed in place, so the scene keeps its mesh count.
    std::vector<std::uint32_t> uses(scene.meshes.size(), 0);
    for (const Node& node : scene.nodes)
        for (const MeshId m : node.meshes)
            if (m < uses.size()) ++uses[m];

    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        if (!worlds.of[id] || scene.nodes[id].meshes.empty()) continue;
        std::vector<glm::mat4> joints;  // computed when a mesh of the node needs them
        for (std::size_t k = 0; k < scene.nodes[id].meshes.size(); ++k) {
            if (scene.nodes[id].meshes[k] >= scene.meshes.size()) continue;
            const Mesh& mesh = scene.meshes[scene.nodes[id].meshes[k]];
            const Deformation d = deformation_of(scene, id, mesh);
            if (d.weights.empty() && !d.skin) continue;
            const std::string where = "scene: " + node_label(scene, id);
            Mesh copy = d.weights.empty() ? mesh : morphed(mesh, d.weights, where);
            if (d.skin) {
                if (joints.empty()) joints = joint_matrices(scene, id, worlds);
                copy = skinned(copy, joints, where);
                // flatten() reverses the winding of a mirroring M; the skinned positions are
                // already where the joints put them, so the reversal is undone beforehand.
                if (worlds.of[id]->mirrors)
                    for (glm::uvec3& t : copy.triangles) t = glm::uvec3(t.x, t.z, t.y);
            }
            check_finite_result(scene, id, copy);
            copy.targets.clear();
            copy.joint_sets.clear();
            copy.default_weights.clear();
            const MeshId original = scene.nodes[id].meshes[k];
            if (uses[original] == 1)
                scene.meshes[original] = std::move(copy);
            else
                scene.nodes[id].meshes[k] = scene.add_mesh(std::move(copy));
        }
    }
}

}  // namespace baryon::scene
