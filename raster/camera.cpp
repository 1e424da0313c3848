#include "raster/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"

namespace baryon::raster {

glm::mat4 Camera::view_from_world() const {
    return glm::lookAt(eye, target, up);
}

glm::mat4 Camera::clip_from_view(float aspect) const {
    if (projection == Projection::orthographic) {
        const float h = 0.5f * ortho_height;
        const float w = h * aspect;
        return glm::ortho(-w, w, -h, h, near, far);
    }
    return glm::perspective(glm::radians(fov_y_degrees), aspect, near, far);
}

float view_depth(const Camera& camera, float window_depth) {
    const double n = camera.near, f = camera.far;
    const double z_ndc = 2.0 * double(window_depth) - 1.0;
    if (camera.projection == Projection::orthographic)
        return float((z_ndc * (f - n) + f + n) / 2.0);
    return float(2.0 * f * n / ((f + n) - z_ndc * (f - n)));
}

namespace {
bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
}  // namespace

void check_camera(const Camera& c) {
    if (!finite(c.eye) || !finite(c.target) || !finite(c.up))
        throw Error("camera: eye, target and up must be finite");
    const glm::vec3 forward = c.target - c.eye;
    if (glm::length(forward) <= 0.0f) throw Error("camera: eye and target are the same point");
    if (glm::length(glm::cross(glm::normalize(forward), c.up)) <= 1e-6f)
        throw Error("camera: up is parallel to the viewing direction");
    if (!std::isfinite(c.near) || !std::isfinite(c.far))
        throw Error("camera: near and far must be finite");
    if (c.projection == Projection::perspective) {
        if (c.near <= 0.0f) throw Error("camera: near must be > 0 for a perspective camera");
        if (!(c.fov_y_degrees > 0.0f && c.fov_y_degrees < 180.0f))
            throw Error("camera: field of view must be between 0 and 180 degrees");
    } else if (!(c.ortho_height > 0.0f) || !std::isfinite(c.ortho_height)) {
        throw Error("camera: orthographic height must be > 0");
    }
    if (!(c.far > c.near)) throw Error("camera: far must be greater than near");
}

void fit_near_far(Camera& camera, const glm::vec3& lo, const glm::vec3& hi) {
    const glm::vec3 centre = 0.5f * (lo + hi);
    const float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
    const glm::vec3 forward = glm::normalize(camera.target - camera.eye);
    // Depth of the sphere's centre along the view axis, then a margin around its radius.
    const float depth = glm::dot(centre - camera.eye, forward);
    camera.far = std::max(depth + radius * 1.1f, radius * 0.1f);
    camera.near = std::max(depth - radius * 1.1f, camera.far * 1e-4f);
    if (camera.projection == Projection::orthographic) camera.near = depth - radius * 1.1f;
}

Camera frame_bounds(const glm::vec3& lo, const glm::vec3& hi, float aspect, float fov_y_degrees) {
    Camera camera;
    camera.fov_y_degrees = fov_y_degrees;
    const glm::vec3 centre = 0.5f * (lo + hi);
    const glm::vec3 direction = glm::normalize(glm::vec3(0.55f, 0.45f, 1.0f));
    const glm::vec3 forward = -direction;
    const glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
    const glm::vec3 up = glm::cross(right, forward);
    const float tan_y = std::tan(glm::radians(fov_y_degrees) * 0.5f);
    const float tan_x = tan_y * aspect;
    // The smallest distance from the centre at which all eight corners of the box project
    // inside the field of view: corner c at depth D + c.forward must satisfy
    // |c.right| <= tan_x * depth and |c.up| <= tan_y * depth.
    float distance = 1e-3f;
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        const glm::vec3 c = corner - centre;
        const float along = glm::dot(c, forward);
        distance = std::max(distance, std::abs(glm::dot(c, right)) / tan_x - along);
        distance = std::max(distance, std::abs(glm::dot(c, up)) / tan_y - along);
    }
    distance *= 1.08f;  // a margin around the object
    camera.target = centre;
    camera.eye = centre + direction * distance;
    fit_near_far(camera, lo, hi);
    return camera;
}

Camera choose_camera(const std::optional<Camera>& scene_camera, const glm::vec3& lo,
                     const glm::vec3& hi, float aspect, const CameraOverrides& o) {
    const Camera base = scene_camera
                            ? *scene_camera
                            : frame_bounds(lo, hi, aspect, o.fov_y_degrees.value_or(45.0f));
    Camera camera = base;
    if (o.eye) camera.eye = *o.eye;
    if (o.target) camera.target = *o.target;
    if (o.up) camera.up = *o.up;
    if (o.fov_y_degrees) camera.fov_y_degrees = *o.fov_y_degrees;
    if (o.projection) camera.projection = *o.projection;
    if (camera.projection == Projection::perspective && base.projection != camera.projection) {
        // An orthographic camera's field of view shaped nothing it showed, so it is not kept:
        // the perspective view gets the one asked for, else the usual 45 degrees.
        camera.fov_y_degrees = o.fov_y_degrees.value_or(Camera{}.fov_y_degrees);
    }
    if (camera.projection == Projection::orthographic && base.projection != camera.projection) {
        // Show as much as the perspective view showed at the target's distance.
        const float distance = glm::length(camera.target - camera.eye);
        camera.ortho_height = 2.0f * distance * std::tan(glm::radians(camera.fov_y_degrees) / 2);
    }
    const bool moved = camera.eye != base.eye || camera.target != base.target ||
                       camera.projection != base.projection;
    if (moved && glm::length(camera.target - camera.eye) > 0.0f) fit_near_far(camera, lo, hi);
    if (o.near) camera.near = *o.near;
    if (o.far) camera.far = *o.far;
    return camera;
}

}  // namespace baryon::raster
