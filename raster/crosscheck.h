// Comparing two renderers sample by sample: do they see the same triangle (and so the same
// object) at every sample of every pixel, and at the same depth? Used to check the rasterizer
// against the ray caster, which decides visibility by an entirely different route.
#pragma once

#include <cstddef>

#include "raster/camera.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "raster/triangle_soup.h"

namespace baryon::raster {

// Counts are of samples (of pixels at one sample per pixel).
struct Crosscheck {
    int samples = 1;                  // per pixel, of both buffers
    std::size_t covered = 0;          // samples where either renderer sees a triangle
    std::size_t same_triangle = 0;    // of those, where both see the same triangle
    std::size_t same_object = 0;      // ... the same object (instance), maybe another triangle
    double agreement = 1.0;           // same_triangle / covered (1 when nothing is covered)
    double object_agreement = 1.0;    // same_object / covered
    double max_depth_difference = 0;  // largest |view depth a - view depth b| where they agree
    Image disagreement;               // see crosscheck()
};

// `a` and `b` are visibility buffers of the same size and sample count rendered with `camera`
// from `soup` (throws baryon::Error when they differ). Each sample is one of, from agreement to
// the worst disagreement: background in both; the same triangle; different triangles of the
// same object; a triangle in only one of them; different objects. The disagreement image shows,
// per pixel, its worst sample in that order: black, grey, orange, blue and red. So a pixel is
// grey only when the two agree at every sample it has.
Crosscheck crosscheck(const VisibilityBuffer& a, const VisibilityBuffer& b,
                      const TriangleSoup& soup, const Camera& camera);

}  // namespace baryon::raster
