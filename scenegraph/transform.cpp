#include "scenegraph/transform.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "core/error.h"

namespace baryon::scene {

glm::mat3 cofactor(const glm::mat3& a) {
    return glm::mat3(glm::cross(a[1], a[2]), glm::cross(a[2], a[0]), glm::cross(a[0], a[1]));
}

const char* to_string(NormalTransform how) {
    switch (how) {
        case NormalTransform::direction:
            return "direction";
        case NormalTransform::none:
            return "none";
        case NormalTransform::inverse_transpose:
            break;
    }
    return "inverse-transpose";
}

std::optional<NormalTransform> parse_normal_transform(std::string_view name) {
    for (const NormalTransform how :
         {NormalTransform::inverse_transpose, NormalTransform::direction, NormalTransform::none})
        if (name == to_string(how)) return how;
    return std::nullopt;
}

Transform::Transform() : Transform(glm::mat4(1.0f)) {}

Transform::Transform(const glm::mat4& matrix) : m_(matrix) {
    set_linear_part();
    m_inv_ = singular_ ? glm::mat4(0.0f) : glm::inverse(m_);
}

Transform::Transform(const glm::mat4& matrix, const glm::mat4& inverse)
    : m_(matrix), m_inv_(inverse) {
    set_linear_part();
}

void Transform::set_linear_part() {
    const glm::mat3 l(m_);
    det_ = glm::determinant(l);
    // Singular relative to the matrix's own scale, so that a tiny but well-shaped scale
    // (0.001 on every axis) is not mistaken for a collapse.
    float largest = 0.0f;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) largest = std::max(largest, std::abs(l[c][r]));
    const float cube = largest * largest * largest;
    singular_ = !std::isfinite(det_) || cube == 0.0f || std::abs(det_) <= 1e-7f * cube;
    normal_ = cofactor(l);
    if (det_ < 0.0f) normal_ = -normal_;
}

Transform Transform::translate(const glm::vec3& t) {
    return Transform(glm::translate(glm::mat4(1.0f), t));
}

Transform Transform::scale(const glm::vec3& s) {
    return Transform(glm::scale(glm::mat4(1.0f), s));
}

Transform Transform::rotate(float radians, const glm::vec3& axis) {
    return Transform(glm::rotate(glm::mat4(1.0f), radians, axis));
}

Transform Transform::from_trs(const glm::vec3& t, const glm::quat& r, const glm::vec3& s) {
    return Transform(glm::translate(glm::mat4(1.0f), t) * glm::mat4_cast(r) *
                     glm::scale(glm::mat4(1.0f), s));
}

Transform Transform::inverse() const {
    if (singular_) throw Error("cannot invert a singular transform (determinant 0)");
    return Transform(m_inv_, m_);
}

}  // namespace baryon::scene
