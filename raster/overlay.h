// Overlays: lines, dots and text labels in world space, drawn over a finished image, never lit.
// The rasterizer knows nothing of what they mean; the scene graph makes them (normals, frames,
// rays, boxes: scenegraph/overlays.h) and this draws what it is given.
//
// Every mark is drawn twice: first a dark halo a pixel wider on each side, then its colour, both
// weighted by how much of the pixel the mark covers (anti-aliased), so a line reads on any
// background. A mark is depth-tested per pixel against the scene's visibility buffer (either
// renderer's: window depth per pixel), or drawn over everything. Segments are clipped against
// the near and far planes in homogeneous coordinates before the divide, so one that passes
// behind the eye is cut where it leaves the view instead of wrapping across the image.
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "raster/camera.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "raster/text.h"

namespace baryon::raster {

struct OverlayLine {
    glm::vec3 from{0.0f}, to{0.0f};  // world space
    glm::vec3 color{1.0f};
    bool arrow = false;  // an arrow head at `to`
};

struct OverlayPoint {
    glm::vec3 position{0.0f};
    glm::vec3 color{1.0f};
};

// Text at a world point, with a dot marking the point itself.
struct OverlayLabel {
    glm::vec3 position{0.0f};
    std::string text;
    glm::vec3 color{1.0f};
};

struct Overlay {
    std::vector<OverlayLine> lines;
    std::vector<OverlayPoint> points;
    std::vector<OverlayLabel> labels;

    bool empty() const { return lines.empty() && points.empty() && labels.empty(); }
    void append(const Overlay& other);
};

struct OverlayStyle {
    float line_width = 1.5f;    // pixels
    float point_radius = 3.0f;  // pixels
    float arrow_length = 9.0f;  // pixels; at most a third of the segment as drawn
    glm::vec3 halo_color{0.0f};
    float halo_width = 1.0f;  // pixels on each side of a mark
    float halo_opacity = 0.8f;
    // Off: each pixel of a mark is drawn only where it is not behind the scene's surface. A mark
    // may lie behind the surface by this fraction of the view depth and still show, so that a
    // normal starting on a surface is not cut by the surface it starts on.
    bool on_top = false;
    float depth_tolerance = 2e-3f;
    TextStyle text;  // labels
};

// Draws `overlay` into `image` (the render of `camera` it was made for). `visibility` is the
// scene's visibility buffer of the same size; with style.on_top it is not read and may be
// empty. `font` is needed only when there are labels. Single-threaded and in list order, so the
// result does not depend on the renderer's thread count. Throws baryon::Error when the
// visibility buffer is needed but does not match the image, or labels come without a font.
void draw_overlay(Image& image, const VisibilityBuffer& visibility, const Camera& camera,
                  const Overlay& overlay, const OverlayStyle& style, const Font* font);

}  // namespace baryon::raster
