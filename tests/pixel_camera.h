// The tests' orthographic camera of one world unit per pixel: down -z onto the plane z = 0, so
// that pixel (x, y) of a w x h image spans world x in [x, x + 1] and y in [h - y - 1, h - y].
#pragma once

#include "raster/camera.h"

namespace baryon::test {

inline raster::Camera pixel_camera(int w, int h) {
    raster::Camera camera;
    camera.projection = raster::Projection::orthographic;
    camera.eye = {0.5f * float(w), 0.5f * float(h), 5.0f};
    camera.target = {0.5f * float(w), 0.5f * float(h), 0.0f};
    camera.ortho_height = float(h);
    camera.near = 1.0f;
    camera.far = 10.0f;
    return camera;
}

}  // namespace baryon::test
