// An affine transform that knows what it is applied to (as pbrt's Transform does): positions by
// the whole matrix M, directions by its linear part M_L, normals by M_L^-T, and the inverse
// applied from the stored M^-1. M^-1 is computed once, when M is built; a singular M is recorded
// (and M^-1 left zero) instead of turning into NaNs downstream.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string_view>

#include "scenegraph/ray.h"

namespace baryon::scene {

// How flatten() and the ray caster carry rendering normals into world space. inverse_transpose
// is right (M_L^-T, as sign(det) * cof(M_L)); direction moves them by M_L like directions, the
// lecture's mistake (they stop being perpendicular under a non-uniform scale); none leaves the
// model-space normals as they are.
enum class NormalTransform { inverse_transpose, direction, none };

// "inverse-transpose", "direction", "none": the names the command line uses.
const char* to_string(NormalTransform how);
std::optional<NormalTransform> parse_normal_transform(std::string_view name);

class Transform {
  public:
    Transform();  // identity
    explicit Transform(const glm::mat4& matrix);

    static Transform translate(const glm::vec3& t);
    static Transform scale(const glm::vec3& s);
    static Transform rotate(float radians, const glm::vec3& axis);
    // M = T * R * S, the order glTF and every DCC tool use.
    static Transform from_trs(const glm::vec3& t, const glm::quat& r, const glm::vec3& s);

    const glm::mat4& matrix() const { return m_; }
    // M^-1; only meaningful when !is_singular().
    const glm::mat4& inverse_matrix() const { return m_inv_; }
    glm::mat3 linear() const { return glm::mat3(m_); }
    // M_L^-T as sign(det M_L) * cof(M_L): equal to the inverse transpose up to a positive
    // factor, and still defined when M_L is singular.
    const glm::mat3& normal_matrix() const { return normal_; }
    // M_L^-T itself, (M_L^-1)^T, as the lecture writes it (for printing; normal() uses the
    // cofactor form); only meaningful when !is_singular().
    glm::mat3 inverse_transpose() const { return glm::transpose(glm::mat3(m_inv_)); }

    glm::vec3 point(const glm::vec3& p) const { return glm::vec3(m_ * glm::vec4(p, 1.0f)); }
    glm::vec3 direction(const glm::vec3& v) const { return glm::mat3(m_) * v; }
    // Not renormalised: callers that need a unit normal normalise (the length carries no
    // meaning because of the cofactor scaling).
    glm::vec3 normal(const glm::vec3& n) const { return normal_ * n; }

    // The inverse applied without building it: M^-1 p, M_L^-1 v, and a ray with its origin by
    // M^-1 and its direction by M_L^-1, not renormalised, so that its t range and every t along
    // it name the same points as in this transform's target space. Only meaningful when
    // !is_singular() (M^-1 is zero then, so these give zeros, never NaNs).
    glm::vec3 apply_inverse_point(const glm::vec3& p) const {
        return glm::vec3(m_inv_ * glm::vec4(p, 1.0f));
    }
    glm::vec3 apply_inverse_direction(const glm::vec3& v) const { return glm::mat3(m_inv_) * v; }
    Ray apply_inverse(const Ray& ray) const {
        return Ray{apply_inverse_point(ray.origin), apply_inverse_direction(ray.direction),
                   ray.t_min, ray.t_max};
    }

    float determinant() const { return det_; }
    bool is_singular() const { return singular_; }
    // det(M_L) < 0: a mirror. Triangle winding must be flipped to keep faces outward.
    bool flips_handedness() const { return det_ < 0.0f; }

    // M^-1 as a transform: the two stored matrices swapped, nothing inverted again, so that
    // inverse().inverse() is M exactly. Throws baryon::Error when singular.
    Transform inverse() const;

    Transform operator*(const Transform& rhs) const { return Transform(m_ * rhs.m_); }

  private:
    // A transform whose inverse is already known.
    Transform(const glm::mat4& matrix, const glm::mat4& inverse);
    // det_, normal_ and singular_, from m_.
    void set_linear_part();

    glm::mat4 m_;
    glm::mat4 m_inv_;
    glm::mat3 normal_;
    float det_;
    bool singular_;
};

// The matrix that carries rendering normals into world space by `how`: normal_matrix()
// (M_L^-T up to a positive factor), linear() (M_L, the lecture's mistake), or the identity
// (model-space normals as they are). Not unit: callers renormalise what it gives.
inline glm::mat3 rendering_normal_matrix(const Transform& world_from_model, NormalTransform how) {
    switch (how) {
        case NormalTransform::direction:
            return world_from_model.linear();
        case NormalTransform::none:
            return glm::mat3(1.0f);
        case NormalTransform::inverse_transpose:
            break;
    }
    return world_from_model.normal_matrix();
}

// cof(A): the matrix whose columns are a1 x a2, a2 x a0, a0 x a1 for the columns a0, a1, a2 of
// A; equals det(A) * A^-T whenever A is invertible.
glm::mat3 cofactor(const glm::mat3& a);

}  // namespace baryon::scene
