// The coverage test, magnified: a crop of a rendered image, each pixel a SCALE x SCALE block, with
// the pixel grid, every pixel centre, every sample position as a dot (filled with the unlit
// colour of the triangle the visibility buffer has at that sample, hollow where it has none), the
// edges of the triangles seen in the crop drawn where the rasterizer snapped them, pixel
// coordinates along the sides and a one-line legend. What decides coverage is all in one picture:
// why a centre on a shared edge belongs to one triangle, and how a pixel with 2 of 4 samples
// covered gets half a colour.
#pragma once

#include <glm/vec2.hpp>
#include <vector>

#include "raster/camera.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "raster/text.h"
#include "raster/triangle_soup.h"

namespace baryon::raster {

// Pixels [x, x + width) x [y, y + height) of an image.
struct ZoomRect {
    int x = 0, y = 0, width = 0, height = 0;
};

// Screen pixels per image pixel: below the minimum the sample dots of 16 samples run together.
constexpr int kMinZoomScale = 4;
constexpr int kMaxZoomScale = 256;

// About 1024 screen pixels across the larger side of the crop (a slide), within the limits.
int default_zoom_scale(const ZoomRect& rect);

struct ZoomRequest {
    ZoomRect rect;
    int scale = 0;  // 0: default_zoom_scale(rect)
    // The triangle edges where the rasterizer snapped them (1/256 pixel); off for an image of
    // the ray caster, which tests the unsnapped triangle.
    bool snapped_edges = true;
};

// Throws baryon::Error when `rect` is empty or not inside a width x height image, or the scale
// is outside [kMinZoomScale, kMaxZoomScale].
void check_zoom_request(const ZoomRequest& request, int width, int height);

// Where zoom_view() puts things for `request` with its text set in `font`: the size of the
// whole view, the top-left corner of the magnified crop in it, and the scale. Known before
// anything is rendered, so that a caller can check the size against its limits.
struct ZoomLayout {
    glm::ivec2 size{0}, grid_origin{0};
    int scale = 0;
};
ZoomLayout zoom_layout(const ZoomRequest& request, const Font& font);
// The size of zoom_panel()'s image for a width x height render beside a view of `view` size.
glm::ivec2 zoom_panel_size(int width, int height, const glm::ivec2& view);

// A triangle edge on screen, in the image's pixels (x right, y down).
struct ZoomEdge {
    glm::vec2 a, b;
};
// The edges the view draws: those of every triangle of `soup` that `visibility` shows at some
// sample of request.rect, as the rasterizer sets them up (corners to clip space, clipped in
// homogeneous space against the planes they cross, to window coordinates, and with
// request.snapped_edges rounded to 1/256 pixel as the vertex stage rounds them); an edge two
// triangles share is listed once. Throws baryon::Error for a triangle id beyond the soup.
std::vector<ZoomEdge> zoom_edges(const VisibilityBuffer& visibility, const TriangleSoup& soup,
                                 const Camera& camera, const ZoomRequest& request);

// The zoom view of request.rect of `image`, rendered from `soup` through `camera` with the
// visibility buffer `visibility` (either renderer's, of the image's size; its sample count is
// what the dots show, and a covered dot's colour is its triangle's base colour x vertex colour at
// the sample). The marks are blended in linear light by the image's encoding, which the view
// keeps. Throws baryon::Error for a bad request or a visibility buffer that does not match.
Image zoom_view(const Image& image, const VisibilityBuffer& visibility, const TriangleSoup& soup,
                const Camera& camera, const ZoomRequest& request, const Font& font);

// The whole image with `rect` outlined, magnified by a whole factor to about the height of
// `view` (at least 1), and `view` beside it on the right.
Image zoom_panel(const Image& image, const ZoomRect& rect, const Image& view);

}  // namespace baryon::raster
