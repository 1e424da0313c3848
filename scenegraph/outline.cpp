#include "scenegraph/outline.h"

#include <cmath>
#include <cstdio>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vector_relational.hpp>
#include <optional>

#include "scenegraph/walk.h"

namespace baryon::scene {

namespace {

// Each node entered once; a node reached again, by another path or around a cycle, is listed
// where it is reached but not entered. Indices out of range are passed by.
struct Outliner {
    const Scene& scene;
    std::vector<OutlineEntry> out{};

    const std::vector<NodeId>& children(NodeId id) const { return scene.nodes[id].children; }
    bool follow(NodeId id) const { return id < scene.nodes.size(); }
    void enter(std::span<const NodeId> path) {
        out.push_back({path.back(), path.size() - 1, false, false});
    }
    void again(std::span<const NodeId> path) {
        out.push_back({path.back(), path.size() - 1, true, false});
    }
    void cycle(const WalkCycle<NodeId>& c) {
        out.push_back({c.path.back(), c.path.size() - 1, true, true});
    }
};

}  // namespace

std::vector<OutlineEntry> outline(const Scene& scene) {
    Outliner outliner{scene};
    walk(Shared::once, scene.roots, outliner);
    return std::move(outliner.out);
}

namespace {
// "-0" never reaches the text: x + 0 turns -0 into +0 and leaves every other value as it is.
std::string format(const char* pattern, float a, float b, float c) {
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, pattern, a + 0.0f, b + 0.0f, c + 0.0f);
    return buffer;
}
}  // namespace

namespace {

// A matrix that is exactly translation * rotation * scale (no shear, no projection), as TRS;
// empty otherwise.
std::optional<LocalTransform> as_trs(const glm::mat4& m) {
    if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f)
        return std::nullopt;
    glm::mat3 r(m);
    glm::vec3 s(glm::length(r[0]), glm::length(r[1]), glm::length(r[2]));
    if (s.x == 0.0f || s.y == 0.0f || s.z == 0.0f) return std::nullopt;
    if (glm::determinant(r) < 0.0f) s.x = -s.x;  // a mirror: carried by the scale
    for (int c = 0; c < 3; ++c) r[c] /= s[c];
    const glm::mat3 should_be_identity = glm::transpose(r) * r;
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k)
            if (std::abs(should_be_identity[c][k] - (c == k ? 1.0f : 0.0f)) > 1e-4f)
                return std::nullopt;
    return LocalTransform::from_trs(glm::vec3(m[3]), glm::quat_cast(r), s);
}

// "R(270 deg about 0, 1, 0)", or "" for no rotation. A rotation the file wrote as axis and angle
// is echoed as written (270 deg about +y stays that, not 90 deg about -y), as long as it is still
// the rotation applied (a pose may have replaced it since).
std::string rotation_text(const LocalTransform& local) {
    if (const auto written = authored_rotation(local)) {
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "R(%g deg about %g, %g, %g)", written->w + 0.0f,
                      written->x + 0.0f, written->y + 0.0f, written->z + 0.0f);
        return buffer;
    }
    const glm::quat q = glm::normalize(local.rotation);
    const float angle = 2.0f * std::acos(std::fmin(1.0f, std::fabs(q.w)));
    if (!(angle > 1e-6f)) return "";
    glm::vec3 axis(q.x, q.y, q.z);
    axis /= glm::length(axis);
    if (q.w < 0.0f) axis = -axis;
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "R(%g deg about %g, %g, %g)", glm::degrees(angle),
                  axis.x + 0.0f, axis.y + 0.0f, axis.z + 0.0f);
    return buffer;
}

}  // namespace

std::optional<glm::vec4> authored_rotation(const LocalTransform& local) {
    if (local.matrix || !local.authored_axis_angle) return std::nullopt;
    const glm::vec4& w = *local.authored_axis_angle;
    const glm::vec3 axis(w);
    const float length = glm::length(axis);
    if (!(length > 0.0f) || !std::isfinite(w.w)) return std::nullopt;
    const glm::quat written = glm::angleAxis(glm::radians(w.w), axis / length);
    // q and -q are one rotation.
    if (std::abs(glm::dot(written, glm::normalize(local.rotation))) < 1.0f - 1e-6f)
        return std::nullopt;
    return w;
}

std::string describe(const LocalTransform& local) {
    if (local.matrix) {
        if (const auto trs = as_trs(*local.matrix)) return "matrix = " + describe(*trs);
        const glm::mat4& m = *local.matrix;
        std::string out = "matrix [";
        for (int r = 0; r < 4; ++r) {
            char row[160];
            std::snprintf(row, sizeof row, "%s[%g, %g, %g, %g]", r ? ", " : "", m[0][r] + 0.0f,
                          m[1][r] + 0.0f, m[2][r] + 0.0f, m[3][r] + 0.0f);
            out += row;
        }
        return out + "]";
    }
    std::string out;
    const auto add = [&](const std::string& part) {
        if (!out.empty()) out += ' ';
        out += part;
    };
    if (local.translation != glm::vec3(0.0f))
        add(format("T(%g, %g, %g)", local.translation.x, local.translation.y, local.translation.z));
    if (const std::string r = rotation_text(local); !r.empty()) add(r);
    // Scales within float rounding of 1 (as decomposed matrices give) count as no scale.
    if (glm::any(glm::greaterThan(glm::abs(local.scale - 1.0f), glm::vec3(1e-5f))))
        add(format("S(%g, %g, %g)", local.scale.x, local.scale.y, local.scale.z));
    return out.empty() ? "identity" : out;
}

}  // namespace baryon::scene
