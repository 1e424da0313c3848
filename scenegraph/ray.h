// A ray: the points origin + t * direction for t in [t_min, t_max]. The direction need not be
// unit length, and a transform carries it between spaces without renormalising, so that t names
// the same point in every space (Transform::apply_inverse).
#pragma once

#include <cmath>
#include <glm/vec3.hpp>

namespace baryon::scene {

struct Ray {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // need not be unit length
    float t_min = 0.0f;
    float t_max = INFINITY;
};

}  // namespace baryon::scene
