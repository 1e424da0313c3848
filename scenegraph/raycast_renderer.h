// The second renderer: one ray per sample position through the same camera (the pixel centre at
// one sample), shaded by the rasterizer's own shader objects and resolved as the rasterizer
// resolves. It exists to check the rasterizer (see raster/crosscheck.h) and to answer "what is
// under this pixel" (picking).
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
// sample (options.samples, at raster::sample_point()), and fills `visibility` (window depth, soup
// triangle index per sample) as the rasterizer would, so that the two can be compared sample by
// sample. Shading is the rasterizer's: once per pixel and visible triangle. A pixel whose samples
// all show one triangle is shaded where the ray through its centre hits that triangle, as with
// one sample; in a pixel of several triangles (or background) each is shaded at
// raster::shading_point() of its samples, on its plane seen through that point (the
// perspective-correct barycentrics the rasterizer interpolates), and the samples are averaged in
// linear light (raster::resolve_samples) before the image is encoded in
// output_color_space(options). The same image for any thread count. Throws baryon::Error on
// invalid options/camera.
void render_raycast(const RaycastScene& rays, const Flattened& flat, const raster::Camera& camera,
                    const raster::Lighting& lighting, const raster::RenderOptions& options,
                    raster::Image& out, raster::VisibilityBuffer& visibility);

}  // namespace baryon::scene
