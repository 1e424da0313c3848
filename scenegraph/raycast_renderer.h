// The second renderer: one ray per pixel centre through the same camera, shaded by the
// rasterizer's own shader objects. It exists to check the rasterizer (see
// raster/crosscheck.h) and to answer "what is under this pixel" (picking).
#pragma once

#include <glm/mat4x4.hpp>

#include "raster/camera.h"
#include "raster/image.h"
#include "raster/lighting.h"
#include "raster/rasterizer.h"
#include "raster/render_options.h"
#include "raster/viewport.h"
#include "scenegraph/flatten.h"
#include "scenegraph/raycast.h"

namespace baryon::scene {

// The world ray through the point (px, py) of a width x height image (pixel centres are at
// x + 0.5, y + 0.5; row 0 is the top: raster::Viewport), exactly as the rasterizer projects: for a
// perspective camera from the eye, with unit direction, t_min and t_max at the near and far planes
// (so t is the distance from the eye); for an orthographic camera from the near plane, along the
// view direction.
class PixelRays {
  public:
    PixelRays(const raster::Camera& camera, int width, int height);
    Ray ray(float px, float py) const;

  private:
    raster::Viewport viewport_;
    glm::dmat4 world_from_clip_;
    glm::dvec3 eye_;
    bool orthographic_;
};

// One ray, for picking; PixelRays when casting many.
Ray pixel_ray(const raster::Camera& camera, int width, int height, float px, float py);

// Renders `flat` (the flatten() of the scene `rays` was built from) into `out` with one ray per
// pixel, and fills `visibility` (window depth, soup triangle index) as the rasterizer would, so
// that the two can be compared pixel by pixel. Throws baryon::Error on invalid options/camera.
void render_raycast(const RaycastScene& rays, const Flattened& flat, const raster::Camera& camera,
                    const raster::Lighting& lighting, const raster::RenderOptions& options,
                    raster::Image& out, raster::VisibilityBuffer& visibility);

}  // namespace baryon::scene
