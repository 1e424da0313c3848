// A look-at camera with OpenGL's conventions: right-handed world, the camera looks down -Z in
// view space, glm::perspective / glm::ortho projection into clip space.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <optional>

namespace baryon::raster {

enum class Projection { perspective, orthographic };

struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 5.0f};
    glm::vec3 target{0.0f, 0.0f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    Projection projection = Projection::perspective;
    float fov_y_degrees = 45.0f;  // perspective: vertical field of view
    float ortho_height = 2.0f;    // orthographic: world units visible from bottom to top
    float near = 0.1f;
    float far = 100.0f;

    glm::mat4 view_from_world() const;
    glm::mat4 clip_from_view(float aspect) const;
    glm::mat4 clip_from_world(float aspect) const {
        return clip_from_view(aspect) * view_from_world();
    }
};

// The view depth (distance along the viewing axis) of a window depth in [0, 1] of this camera's
// projection: the inverse of the depth mapping of glm::perspective / glm::ortho.
float view_depth(const Camera& camera, float window_depth);

// Throws baryon::Error when the camera cannot form an image: eye == target, up parallel to the
// view direction, near <= 0 (perspective), far <= near, fov outside (0, 180), non-finite values.
void check_camera(const Camera& camera);

// Sets near and far so that the box [lo, hi] lies between them as seen from camera.eye (near is
// kept > 0 and above a small fraction of far, so depth precision stays usable).
void fit_near_far(Camera& camera, const glm::vec3& lo, const glm::vec3& hi);

// A camera that looks at the centre of the box [lo, hi] from the front-right-above, just far
// enough back that all eight corners of the box are in view, with near/far fitted around it.
Camera frame_bounds(const glm::vec3& lo, const glm::vec3& hi, float aspect,
                    float fov_y_degrees = 45.0f);

// What a user asked to change about the camera; unset fields keep the chosen camera's value.
struct CameraOverrides {
    std::optional<glm::vec3> eye, target, up;
    std::optional<float> fov_y_degrees, near, far;
    std::optional<Projection> projection;
};

// The camera a render uses: the scene's own camera if it has one, otherwise one that frames the
// box [lo, hi]; then the overrides. When the eye, target or projection changed and near/far
// were not given, near/far are refitted around the box from the eye. A camera made
// orthographic shows what the perspective view showed at the target's distance; a camera made
// perspective keeps its eye and target and gets fov_y_degrees, else 45 degrees.
Camera choose_camera(const std::optional<Camera>& scene_camera, const glm::vec3& lo,
                     const glm::vec3& hi, float aspect, const CameraOverrides& overrides);

}  // namespace baryon::raster
