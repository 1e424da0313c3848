// Comparing two renderers pixel by pixel: do they see the same triangle (and so the same
// object) at every pixel, and at the same depth? Used to check the rasterizer against the ray
// caster, which decides visibility by an entirely different route.
#pragma once

#include <cstddef>

#include "raster/camera.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "raster/triangle_soup.h"

namespace baryon::raster {

struct Crosscheck {
    std::size_t covered = 0;          // pixels where either renderer sees a triangle
    std::size_t same_triangle = 0;    // of those, where both see the same triangle
    std::size_t same_object = 0;      // ... the same object (instance), maybe another triangle
    double agreement = 1.0;           // same_triangle / covered (1 when nothing is covered)
    double object_agreement = 1.0;    // same_object / covered
    double max_depth_difference = 0;  // largest |view depth a - view depth b| where they agree
    Image disagreement;               // see crosscheck()
};

// `a` and `b` are visibility buffers of the same size rendered with `camera` from `soup`.
// The disagreement image is black where both see background, grey where they agree, orange
// where they see different triangles of the same object, red where different objects, and
// blue where only one of them sees anything.
Crosscheck crosscheck(const VisibilityBuffer& a, const VisibilityBuffer& b,
                      const TriangleSoup& soup, const Camera& camera);

}  // namespace baryon::raster
