#include "scenegraph/pose.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <set>

#include "scenegraph/flatten.h"

namespace baryon::scene {

namespace {

// A node's name as paths spell it: #ID when it has none (as path_string() prints it).
std::string label(const Scene& scene, NodeId id) {
    const std::string& name = scene.nodes[id].name;
    return name.empty() ? "#" + std::to_string(id) : name;
}

// Which nodes the roots reach, and each reached node's parents among them: an iterative walk,
// each node and link once, so cycles and shared subtrees cost nothing extra.
struct Reach {
    std::vector<std::uint8_t> reached;
    std::vector<std::vector<NodeId>> parents;
    std::vector<std::uint8_t> is_root;
};

Reach reach(const Scene& scene) {
    const std::size_t n = scene.nodes.size();
    Reach r{std::vector<std::uint8_t>(n, 0), std::vector<std::vector<NodeId>>(n),
            std::vector<std::uint8_t>(n, 0)};
    std::vector<NodeId> stack;
    for (const NodeId root : scene.roots) {
        if (root >= n) continue;
        r.is_root[root] = 1;
        if (!r.reached[root]) {
            r.reached[root] = 1;
            stack.push_back(root);
        }
    }
    while (!stack.empty()) {
        const NodeId id = stack.back();
        stack.pop_back();
        for (const NodeId child : scene.nodes[id].children) {
            if (child >= n) continue;
            r.parents[child].push_back(id);
            if (!r.reached[child]) {
                r.reached[child] = 1;
                stack.push_back(child);
            }
        }
    }
    return r;
}

std::vector<std::string> split_path(const std::string& path) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
        const std::size_t slash = path.find('/', start);
        parts.push_back(path.substr(start, slash - start));
        if (slash == std::string::npos) return parts;
        start = slash + 1;
    }
}

// Levenshtein distance over the first 64 characters of each: enough to rank suggestions, and
// bounded per node however long a name is.
std::size_t edit_distance(const std::string& a_full, const std::string& b_full) {
    const std::string a = a_full.substr(0, 64), b = b_full.substr(0, 64);
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::string node_text(const Scene& scene, NodeId id) {
    const auto path = find_path(scene, id);
    return "'" + (path ? short_path_string(scene, path->path) : label(scene, id)) + "'";
}

std::string closest_nodes(const Scene& scene, const Reach& r, const std::string& path) {
    const std::vector<std::string> parts = split_path(path);
    const std::string& last = parts.back();
    // The three nearest names, nearest first, ties in node order.
    std::vector<std::pair<std::size_t, NodeId>> best;
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        if (!r.reached[id]) continue;
        const std::string name = label(scene, id);
        const std::size_t gap =
            name.size() > last.size() ? name.size() - last.size() : last.size() - name.size();
        if (best.size() == 3 && std::min<std::size_t>(gap, 64) >= best.back().first) continue;
        const std::size_t d = edit_distance(last, name);
        if (best.size() == 3 && d >= best.back().first) continue;
        best.emplace_back(d, id);
        std::stable_sort(best.begin(), best.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        if (best.size() > 3) best.pop_back();
    }
    if (best.empty()) return "the scene has no nodes";
    std::string out = "the closest: ";
    for (std::size_t i = 0; i < best.size(); ++i)
        out += (i ? ", " : "") + node_text(scene, best[i].second);
    return out;
}

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
    throw PoseError("node '" + path + "': " + what);
}

void check_finite(const std::string& path, const float* v, int n) {
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(v[i])) refuse(path, "a value is not finite");
}

}  // namespace

std::vector<NodeId> find_nodes(const Scene& scene, const std::string& path) {
    const Reach r = reach(scene);
    std::vector<NodeId> out;
    for (NodeId id = 0; id < scene.nodes.size(); ++id)
        if (r.reached[id] && !path.empty() && scene.nodes[id].name == path) out.push_back(id);
    if (!out.empty()) return out;

    const bool anchored = path.starts_with('/');
    const std::vector<std::string> parts = split_path(anchored ? path.substr(1) : path);
    if (std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); }))
        return out;
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        if (!r.reached[id] || label(scene, id) != parts.back()) continue;
        // Upwards, one part at a time: the nodes where a chain of the parts so far can start.
        std::set<NodeId> level{id};
        for (std::size_t k = parts.size() - 1; k-- > 0 && !level.empty();) {
            std::set<NodeId> up;
            for (const NodeId n : level)
                for (const NodeId p : r.parents[n])
                    if (label(scene, p) == parts[k]) up.insert(p);
            level = std::move(up);
        }
        if (anchored) std::erase_if(level, [&](NodeId n) { return !r.is_root[n]; });
        if (!level.empty()) out.push_back(id);
    }
    return out;
}

NodeId find_node(const Scene& scene, const std::string& path) {
    const std::vector<NodeId> found = find_nodes(scene, path);
    if (found.size() == 1) return found[0];
    if (found.empty())
        refuse(path, "no such node (a name, or names joined by '/'); " +
                         closest_nodes(scene, reach(scene), path));
    std::string names;
    constexpr std::size_t kShown = 5;
    for (std::size_t i = 0; i < found.size() && i < kShown; ++i)
        names += (i ? ", " : "") + node_text(scene, found[i]);
    if (found.size() > kShown) names += " and " + std::to_string(found.size() - kShown) + " more";
    refuse(path, "ambiguous: " + std::to_string(found.size()) + " nodes match (" + names +
                     "); give more of the path, as 'parent/child'");
}

bool decompose_trs(const glm::mat4& m, glm::vec3& translation, glm::quat& rotation,
                   glm::vec3& scale) {
    if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f) return false;
    glm::vec3 columns[3] = {glm::vec3(m[0]), glm::vec3(m[1]), glm::vec3(m[2])};
    for (int i = 0; i < 3; ++i) {
        scale[i] = glm::length(columns[i]);
        if (!(scale[i] > 0.0f) || !std::isfinite(scale[i])) return false;
    }
    // A mirror is a negative scale; glTF puts it on any axis, x is as good as another.
    if (glm::determinant(glm::mat3(m)) < 0.0f) scale.x = -scale.x;
    glm::mat3 r;
    for (int i = 0; i < 3; ++i) r[i] = columns[i] / scale[i];
    rotation = glm::normalize(glm::quat_cast(r));
    translation = glm::vec3(m[3]);
    const glm::mat4 back = glm::translate(glm::mat4(1.0f), translation) * glm::mat4_cast(rotation) *
                           glm::scale(glm::mat4(1.0f), scale);
    float largest = 1.0f;
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k) largest = std::max(largest, std::abs(m[c][k]));
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k)
            if (!(std::abs(back[c][k] - m[c][k]) <= 1e-5f * largest)) return false;
    return true;
}

void apply_pose(Scene& scene, const PoseOverride& pose) {
    const NodeId id = find_node(scene, pose.path);
    LocalTransform& local = scene.nodes[id].local;
    if (pose.property == PoseProperty::matrix) {
        check_finite(pose.path, &pose.matrix[0][0], 16);
        const glm::mat4& m = pose.matrix;
        if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f)
            refuse(pose.path,
                   "the matrix's last row must be 0, 0, 0, 1 (a node's transform is "
                   "affine)");
        local = LocalTransform::from_matrix(m);
        return;
    }
    if (local.matrix) {
        LocalTransform trs;
        if (!decompose_trs(*local.matrix, trs.translation, trs.rotation, trs.scale))
            refuse(pose.path,
                   "its transform is a matrix that is not translation * rotation * scale (it "
                   "shears, or collapses an axis), so one of them cannot be set alone; set the "
                   "whole matrix instead (" +
                       pose.path + ".matrix=...)");
        local = trs;
    }
    switch (pose.property) {
        case PoseProperty::translate:
            check_finite(pose.path, &pose.vector[0], 3);
            local.translation = pose.vector;
            break;
        case PoseProperty::scale:
            check_finite(pose.path, &pose.vector[0], 3);
            local.scale = pose.vector;
            break;
        case PoseProperty::rotate: {
            check_finite(pose.path, &pose.axis_angle[0], 4);
            const glm::dvec3 axis(pose.axis_angle);
            // In double, as the JSON loader does, so that a tiny axis normalises.
            const double length = std::sqrt(glm::dot(axis, axis));
            if (!(length > 0.0)) refuse(pose.path, "the rotation axis must not be 0, 0, 0");
            local.rotation =
                glm::angleAxis(glm::radians(pose.axis_angle.w), glm::vec3(axis / length));
            local.authored_axis_angle = pose.axis_angle;
            break;
        }
        case PoseProperty::matrix:
            break;
    }
}

}  // namespace baryon::scene
