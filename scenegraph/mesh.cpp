#include "scenegraph/mesh.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

#include "core/error.h"

namespace baryon::scene {

std::optional<glm::vec3> unit_normal(const glm::vec3& n) {
    const float squared = glm::dot(n, n);
    if (!(squared > 0.0f) || !std::isfinite(squared)) return std::nullopt;
    if (std::fabs(squared - 1.0f) <= 8.0f * std::numeric_limits<float>::epsilon()) return n;
    const glm::vec3 unit = n / std::sqrt(squared);
    if (!std::isfinite(unit.x) || !std::isfinite(unit.y) || !std::isfinite(unit.z))
        return std::nullopt;
    return unit;
}

std::vector<glm::vec3> area_weighted_normals(const Mesh& mesh) {
    std::vector<glm::vec3> normals(mesh.positions.size(), glm::vec3(0.0f));
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3& p1 = mesh.positions[t.x];
        const glm::vec3& p2 = mesh.positions[t.y];
        const glm::vec3& p3 = mesh.positions[t.z];
        const glm::vec3 n = glm::cross(p2 - p1, p3 - p1);  // |n| = 2 * area: the weight
        normals[t.x] += n;
        normals[t.y] += n;
        normals[t.z] += n;
    }
    for (glm::vec3& n : normals) {
        const float length = glm::length(n);
        n = (length > 0.0f && std::isfinite(length)) ? n / length : glm::vec3(0.0f, 0.0f, 1.0f);
    }
    return normals;
}

Mesh faceted(const Mesh& mesh) {
    Mesh out;
    out.name = mesh.name;
    out.material = mesh.material;
    out.default_weights = mesh.default_weights;
    out.joint_sets.resize(mesh.joint_sets.size());
    // Normal displacements are dropped: a faceted mesh's normals are its faces'.
    out.targets.resize(mesh.targets.size());
    const bool has_colors = !mesh.colors.empty();
    const bool has_uvs = !mesh.uvs.empty(), has_uvs1 = !mesh.uvs1.empty();
    out.positions.reserve(mesh.triangles.size() * 3);
    out.normals.reserve(mesh.triangles.size() * 3);
    out.triangles.reserve(mesh.triangles.size());
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3 p[3] = {mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]};
        glm::vec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const float length = glm::length(n);
        n = length > 0.0f ? n / length : glm::vec3(0.0f, 0.0f, 1.0f);
        const auto base = static_cast<std::uint32_t>(out.positions.size());
        for (int k = 0; k < 3; ++k) {
            out.positions.push_back(p[k]);
            out.normals.push_back(n);
            if (has_colors) out.colors.push_back(mesh.colors[t[k]]);
            if (has_uvs) out.uvs.push_back(mesh.uvs[t[k]]);
            if (has_uvs1) out.uvs1.push_back(mesh.uvs1[t[k]]);
            for (std::size_t j = 0; j < mesh.joint_sets.size(); ++j) {
                out.joint_sets[j].joints.push_back(mesh.joint_sets[j].joints[t[k]]);
                out.joint_sets[j].weights.push_back(mesh.joint_sets[j].weights[t[k]]);
            }
            for (std::size_t m = 0; m < mesh.targets.size(); ++m)
                if (!mesh.targets[m].positions.empty())
                    out.targets[m].positions.push_back(mesh.targets[m].positions[t[k]]);
        }
        out.triangles.emplace_back(base, base + 1, base + 2);
    }
    return out;
}

namespace {
bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void check_uvs(const Mesh& mesh, const std::vector<glm::vec2>& uvs, const char* set,
               const std::string& where) {
    if (uvs.empty()) return;
    if (uvs.size() != mesh.positions.size())
        throw Error(where + ": mesh '" + mesh.name + "' has " + std::to_string(uvs.size()) + " " +
                    set + " texture coordinates for " + std::to_string(mesh.positions.size()) +
                    " positions");
    for (std::size_t i = 0; i < uvs.size(); ++i)
        if (!std::isfinite(uvs[i].x) || !std::isfinite(uvs[i].y))
            throw Error(where + ": mesh '" + mesh.name + "': " + set + " texture coordinate " +
                        std::to_string(i) + " is not finite");
}
std::string mesh_label(const Mesh& mesh, const std::string& where) {
    return where + ": mesh '" + mesh.name + "'";
}

void check_count(const Mesh& mesh, std::size_t count, const std::string& what,
                 const std::string& where) {
    if (count != mesh.positions.size())
        throw Error(mesh_label(mesh, where) + " has " + std::to_string(count) + " " + what +
                    " for " + std::to_string(mesh.positions.size()) + " positions");
}

void check_finite(const Mesh& mesh, const std::vector<glm::vec3>& values, const std::string& what,
                  const std::string& where) {
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!finite(values[i]))
            throw Error(mesh_label(mesh, where) + ": " + what + " " + std::to_string(i) +
                        " is not finite");
}

void check_deformation(const Mesh& mesh, const std::string& where) {
    for (std::size_t s = 0; s < mesh.joint_sets.size(); ++s) {
        const JointSet& set = mesh.joint_sets[s];
        const std::string name = std::to_string(s);
        check_count(mesh, set.joints.size(), "JOINTS_" + name + " entries", where);
        check_count(mesh, set.weights.size(), "WEIGHTS_" + name + " entries", where);
        for (std::size_t i = 0; i < set.weights.size(); ++i)
            for (int k = 0; k < 4; ++k)
                if (!(set.weights[i][k] >= 0.0f) || !std::isfinite(set.weights[i][k]))
                    throw Error(mesh_label(mesh, where) + ": WEIGHTS_" + name + " of vertex " +
                                std::to_string(i) + " is not a finite, non-negative number");
    }
    for (std::size_t t = 0; t < mesh.targets.size(); ++t) {
        const MorphTarget& target = mesh.targets[t];
        const std::string name = "morph target " + std::to_string(t);
        if (!target.positions.empty()) {
            check_count(mesh, target.positions.size(), name + " positions", where);
            check_finite(mesh, target.positions, name + " position", where);
        }
        if (!target.normals.empty()) {
            check_count(mesh, target.normals.size(), name + " normals", where);
            check_finite(mesh, target.normals, name + " normal", where);
        }
    }
    if (!mesh.default_weights.empty() && mesh.default_weights.size() != mesh.targets.size())
        throw Error(mesh_label(mesh, where) + " has " +
                    std::to_string(mesh.default_weights.size()) + " default morph weights for " +
                    std::to_string(mesh.targets.size()) + " morph targets");
    for (const float w : mesh.default_weights)
        if (!std::isfinite(w))
            throw Error(mesh_label(mesh, where) + ": a morph weight is not finite");
}

}  // namespace

void check_mesh_joints(const Mesh& mesh, std::size_t joint_count, const std::string& where) {
    for (std::size_t s = 0; s < mesh.joint_sets.size(); ++s)
        for (std::size_t i = 0; i < mesh.joint_sets[s].joints.size(); ++i)
            for (int k = 0; k < 4; ++k)
                if (mesh.joint_sets[s].joints[i][k] >= joint_count)
                    throw Error(mesh_label(mesh, where) + ": JOINTS_" + std::to_string(s) +
                                " of vertex " + std::to_string(i) + " names joint " +
                                std::to_string(mesh.joint_sets[s].joints[i][k]) +
                                ", but the skin has " + std::to_string(joint_count) + " joints");
}

void check_mesh(const Mesh& mesh, const std::string& where) {
    const std::size_t n = mesh.positions.size();
    if (!mesh.normals.empty() && mesh.normals.size() != n)
        throw Error(where + ": mesh '" + mesh.name + "' has " +
                    std::to_string(mesh.normals.size()) + " normals for " + std::to_string(n) +
                    " positions");
    if (!mesh.colors.empty() && mesh.colors.size() != n)
        throw Error(where + ": mesh '" + mesh.name + "' has " + std::to_string(mesh.colors.size()) +
                    " colours for " + std::to_string(n) + " positions");
    check_uvs(mesh, mesh.uvs, "TEXCOORD_0", where);
    check_uvs(mesh, mesh.uvs1, "TEXCOORD_1", where);
    for (std::size_t i = 0; i < n; ++i)
        if (!finite(mesh.positions[i]))
            throw Error(where + ": mesh '" + mesh.name + "': position " + std::to_string(i) +
                        " is not finite");
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k)
            if (mesh.triangles[t][k] >= n)
                throw Error(where + ": mesh '" + mesh.name + "': triangle " + std::to_string(t) +
                            " uses vertex " + std::to_string(mesh.triangles[t][k]) + " of " +
                            std::to_string(n));
    check_deformation(mesh, where);
}

}  // namespace baryon::scene
