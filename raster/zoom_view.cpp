#include "raster/zoom_view.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "raster/barycentric.h"
#include "raster/detail/blend.h"
#include "raster/detail/clip.h"
#include "raster/detail/setup.h"
#include "raster/detail/stroke.h"
#include "raster/samples.h"
#include "raster/viewport.h"

namespace baryon::raster {

namespace {

// The view's display colours: white marks with a dark halo read over any pixel.
const glm::vec3 kMargin(0.9f);
const glm::vec3 kInk(0.02f);
const glm::vec3 kMark(1.0f);
const glm::vec3 kHalo(0.0f);
const glm::vec3 kGrid(0.2f);
const glm::vec3 kOutline(1.0f, 0.75f, 0.05f);

std::string legend_text(int samples) {
    if (samples == 1)
        return "1 sample per pixel, at its centre; a dot takes its triangle's colour, hollow: not "
               "covered";
    return std::to_string(samples) +
           " samples per pixel; a dot takes its triangle's colour, hollow: not covered";
}

// Where the parts of the view go: margins for the coordinates above and left of the grid, the
// legend below it.
struct Layout {
    int scale;
    float text_height, ascent;
    int pad, left, top, width, height;
    int column_step, row_step;  // label every this many pixels
};

// The smallest of 1, 2, 5, 10, 20, 50, ... whose multiple of `scale` is at least `room`.
int label_step(int scale, float room) {
    for (int decade = 1;; decade *= 10)
        for (int m : {1, 2, 5})
            if (float(m * decade * scale) >= room || m * decade >= kMaxImageDimension)
                return m * decade;
}

Layout layout(const ZoomRequest& request, const Font& font) {
    const ZoomRect& r = request.rect;
    Layout l;
    l.scale = request.scale > 0 ? request.scale : default_zoom_scale(r);
    const int grid_w = r.width * l.scale, grid_h = r.height * l.scale;
    // Readable on a slide: a fortieth of the picture, within 16 and 28 pixels.
    l.text_height = std::clamp(std::round(float(std::max(grid_w, grid_h)) / 40.0f), 16.0f, 28.0f);
    l.ascent = font.ascent(l.text_height);
    l.pad = int(std::ceil(0.5f * l.text_height));
    const float widest =
        font.line_width(std::to_string(std::max(r.x + r.width, r.y + r.height)), l.text_height);
    l.column_step = label_step(l.scale, widest + l.text_height);
    l.row_step = label_step(l.scale, 1.4f * l.text_height);
    l.left = int(std::ceil(widest)) + 2 * l.pad;
    l.top = int(std::ceil(l.ascent)) + 2 * l.pad;
    const float legend = std::max(font.line_width(legend_text(1), l.text_height),
                                  font.line_width(legend_text(kMaxSamples), l.text_height));
    l.width = l.left + std::max(grid_w + 1, int(std::ceil(legend))) + l.pad;
    l.height = l.top + grid_h + 1 + 2 * l.pad + int(std::ceil(font.line_spacing(l.text_height)));
    return l;
}

// The view's pixels: its colours are display colours, blended in linear light by the image's
// encoding (raster/detail/blend.h), never depth-tested.
class ViewCanvas {
  public:
    explicit ViewCanvas(Image& image) : image_(image), blend_(image.encoding) {}
    int width() const { return image_.width; }
    int height() const { return image_.height; }
    void blend(int x, int y, const glm::vec3& color, float alpha) {
        blend_(image_.at(x, y), color, alpha);
    }
    void mark(int x, int y, float, float coverage, const glm::vec3& color, float opacity) {
        if (coverage > 0.0f) blend(x, y, color, std::min(coverage, 1.0f) * opacity);
    }

  private:
    Image& image_;
    MarkBlend blend_;
};

// A line `width` pixels wide with a dark halo a pixel wide on each side, cut to the rectangle
// [lo, hi].
void halo_line(ViewCanvas& canvas, glm::vec2 a, glm::vec2 b, const glm::vec2& lo,
               const glm::vec2& hi, const glm::vec3& color, float width = 1.5f) {
    ScreenPoint pa{a, 0.0f}, pb{b, 0.0f};
    bool end_cut = false;
    if (!clip_rect(pa, pb, lo, hi, end_cut)) return;
    stroke(canvas, pa, pb, 0.5f * width + 1.0f, kHalo, 0.6f);
    stroke(canvas, pa, pb, 0.5f * width, color, 1.0f);
}

// The ring of a disc between radii `inner` and `outer` (inner < 0: the whole disc),
// anti-aliased on both sides.
void band(ViewCanvas& canvas, const glm::vec2& c, float inner, float outer,
          const glm::vec3& color) {
    const int x0 = std::max(0, int(std::floor(c.x - outer - 1.0f)));
    const int x1 = std::min(canvas.width(), int(std::ceil(c.x + outer + 1.0f)));
    const int y0 = std::max(0, int(std::floor(c.y - outer - 1.0f)));
    const int y1 = std::min(canvas.height(), int(std::ceil(c.y + outer + 1.0f)));
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const float d = glm::length(glm::vec2(float(x) + 0.5f, float(y) + 0.5f) - c);
            float coverage = std::clamp(outer + 0.5f - d, 0.0f, 1.0f);
            if (inner >= 0.0f) coverage -= std::clamp(inner + 0.5f - d, 0.0f, 1.0f);
            if (coverage > 0.0f) canvas.blend(x, y, color, coverage);
        }
}

// Edges ordered by their ends, so that an edge two triangles share sorts next to itself.
auto edge_key(const ZoomEdge& e) {
    return std::make_tuple(e.a.x, e.a.y, e.b.x, e.b.y);
}

// The soup triangles visible at some sample of the crop, in index order.
std::vector<std::uint32_t> visible_triangles(const VisibilityBuffer& vis, const ZoomRect& r,
                                             std::size_t soup_triangles) {
    std::vector<std::uint32_t> ids;
    for (int s = 0; s < vis.samples; ++s)
        for (int y = r.y; y < r.y + r.height; ++y)
            for (int x = r.x; x < r.x + r.width; ++x) {
                const std::uint32_t t = vis.triangle_at(x, y, s);
                if (t == kNoTriangle) continue;
                if (t >= soup_triangles)
                    throw Error("zoom view: the visibility buffer names triangle " +
                                std::to_string(t) + " of a soup of " +
                                std::to_string(soup_triangles));
                ids.push_back(t);
            }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
}

void check_visibility(const VisibilityBuffer& vis, int width, int height) {
    if (vis.width != width || vis.height != height || !is_sample_count(vis.samples) ||
        vis.triangle.size() != std::size_t(width) * std::size_t(height) * std::size_t(vis.samples))
        throw Error("zoom view: the visibility buffer (" + std::to_string(vis.width) + "x" +
                    std::to_string(vis.height) + ", " + std::to_string(vis.samples) +
                    " samples) does not match the image (" + std::to_string(width) + "x" +
                    std::to_string(height) + ")");
}

// The smallest distance between two of the n sample positions, in pixels (1 for one sample).
float sample_spacing(int n) {
    float spacing = 1.0f;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            spacing = std::min(spacing, glm::length(sample_point(n, i) - sample_point(n, j)));
    return spacing;
}

// The crop, nearest neighbour, and the grid between its pixels.
void draw_pixels(Image& view, const Image& image, const ZoomRect& r, const Layout& l) {
    ViewCanvas canvas(view);
    for (int y = 0; y < r.height * l.scale; ++y) {
        const std::uint8_t* row = image.at(r.x, r.y + y / l.scale);
        std::uint8_t* out = view.at(l.left, l.top + y);
        for (int x = 0; x < r.width * l.scale; ++x)
            std::copy_n(row + std::size_t(x / l.scale) * 3, 3, out + std::size_t(x) * 3);
    }
    for (int i = 0; i <= r.width; ++i)
        for (int y = 0; y <= r.height * l.scale; ++y)
            canvas.blend(l.left + i * l.scale, l.top + y, kGrid, 0.6f);
    for (int j = 0; j <= r.height; ++j)
        for (int x = 0; x <= r.width * l.scale; ++x)
            if ((x % l.scale) != 0) canvas.blend(l.left + x, l.top + j * l.scale, kGrid, 0.6f);
}

// The colour of a covered sample's dot: the unlit colour of the triangle that owns it (material
// base colour x vertex colour, interpolated perspective-correct at the sample itself), as the
// bytes of the image's encoding. So two samples of a pixel show which triangle each belongs to,
// and in the unlit mode a dot matches the pixels its triangle covers wholly.
class SampleOwners {
  public:
    SampleOwners(const TriangleSoup& soup, const Camera& camera, int width, int height,
                 ColorSpace encoding)
        : soup_(soup),
          viewport_(width, height),
          clip_from_world_(camera.clip_from_world(viewport_.aspect())),
          encoding_(encoding) {}

    // The display colour of triangle t at the point (px, py) of the image, in pixels.
    glm::vec3 color(std::uint32_t t, float px, float py) const {
        const glm::uvec3 idx = soup_.triangles[t];
        glm::vec4 corner[3];
        for (int k = 0; k < 3; ++k)
            corner[k] = clip_from_world_ * glm::vec4(soup_.positions[idx[k]], 1.0f);
        glm::vec3 c = soup_.materials.empty() ? Material{}.base_color
                                              : soup_.materials[soup_.material_ids[t]].base_color;
        if (!soup_.colors.empty()) {
            // Homogeneous, so a triangle cut by the near plane interpolates from its corners.
            const glm::dvec2 ndc = viewport_.ndc(px, py);
            const glm::vec3 b = perspective_barycentric(corner[0], corner[1], corner[2],
                                                        float(ndc.x), float(ndc.y));
            c *= b.x * soup_.colors[idx[0]] + b.y * soup_.colors[idx[1]] +
                 b.z * soup_.colors[idx[2]];
        }
        // A mark's colour is a display colour: the encoded byte over 255 gives that byte back.
        glm::vec3 display;
        for (int k = 0; k < 3; ++k) display[k] = float(encode_byte(c[k], encoding_)) / 255.0f;
        return display;
    }

  private:
    const TriangleSoup& soup_;
    Viewport viewport_;
    glm::mat4 clip_from_world_;
    ColorSpace encoding_;
};

// Every pixel centre (a cross, unless the one sample is the centre) and every sample: a dot of
// its owner's colour inside a dark outline where the visibility buffer has a triangle (the
// outline lets it read on a pixel of the same colour), hollow where only background shows. The
// white rim outside reads on dark pixels.
void draw_samples(Image& view, const VisibilityBuffer& vis, const SampleOwners& owners,
                  const ZoomRect& r, const Layout& l) {
    ViewCanvas canvas(view);
    const int n = vis.samples;
    const float s = float(l.scale);
    // At least 3 pixels, so that a hollow dot's inside stays untouched.
    const float radius = n == 1 ? std::max(3.0f, 0.12f * s)
                                : std::max(3.0f, std::min(0.07f * s, 0.3f * sample_spacing(n) * s));
    const float arm = std::max(3.0f, 0.07f * s);
    for (int y = r.y; y < r.y + r.height; ++y)
        for (int x = r.x; x < r.x + r.width; ++x) {
            const glm::vec2 corner(float(l.left + (x - r.x) * l.scale),
                                   float(l.top + (y - r.y) * l.scale));
            if (n > 1) {
                const glm::vec2 c = corner + 0.5f * s;
                const glm::vec2 lo(0.0f), hi(float(view.width), float(view.height));
                halo_line(canvas, c - glm::vec2(arm, 0.0f), c + glm::vec2(arm, 0.0f), lo, hi,
                          kMark);
                halo_line(canvas, c - glm::vec2(0.0f, arm), c + glm::vec2(0.0f, arm), lo, hi,
                          kMark);
            }
            for (int k = 0; k < n; ++k) {
                const glm::vec2 at = sample_point(n, k);
                const glm::vec2 c = corner + at * s;
                band(canvas, c, radius, radius + 1.25f, kMark);
                const std::uint32_t t = vis.triangle_at(x, y, k);
                if (t == kNoTriangle) {
                    band(canvas, c, radius - 1.75f, radius, kHalo);
                    continue;
                }
                // The colour over a dark disc, so that no light leaks between the two.
                band(canvas, c, -1.0f, radius, kHalo);
                band(canvas, c, -1.0f, radius - 1.25f,
                     owners.color(t, float(x) + at.x, float(y) + at.y));
            }
        }
}

// Pixel coordinates above the columns and left of the rows, and the legend under the grid.
void draw_labels(Image& view, const ZoomRect& r, const Layout& l, int samples, const Font& font) {
    TextStyle text;
    text.pixel_height = l.text_height;
    text.color = kInk;
    text.halo_color = kMargin;
    text.halo_opacity = 0.0f;
    for (int x = r.x; x < r.x + r.width; ++x) {
        if (x % l.column_step != 0) continue;
        const std::string label = std::to_string(x);
        const float centre = float(l.left) + (float(x - r.x) + 0.5f) * float(l.scale);
        font.draw(view, std::round(centre - 0.5f * font.line_width(label, l.text_height)),
                  float(l.pad) + std::round(l.ascent), label, text);
    }
    for (int y = r.y; y < r.y + r.height; ++y) {
        if (y % l.row_step != 0) continue;
        const std::string label = std::to_string(y);
        const float centre = float(l.top) + (float(y - r.y) + 0.5f) * float(l.scale);
        font.draw(view, std::round(float(l.left - l.pad) - font.line_width(label, l.text_height)),
                  std::round(centre + 0.35f * l.ascent), label, text);
    }
    font.draw(view, float(l.left),
              float(l.top + r.height * l.scale + 1 + l.pad) + std::round(l.ascent),
              legend_text(samples), text);
}

// An image of one display colour (the same bytes in either encoding, as the marks' colours).
Image filled(int width, int height, ColorSpace encoding, const glm::vec3& color) {
    Image image(width, height);
    image.encoding = encoding;
    const std::uint8_t bytes[3] = {to_byte(color.x), to_byte(color.y), to_byte(color.z)};
    for (std::size_t i = 0; i < image.pixels.size(); i += 3)
        std::copy_n(bytes, 3, &image.pixels[i]);
    return image;
}

}  // namespace

int default_zoom_scale(const ZoomRect& rect) {
    const int side = std::max({rect.width, rect.height, 1});
    return std::clamp(1024 / side, kMinZoomScale, kMaxZoomScale);
}

void check_zoom_request(const ZoomRequest& request, int width, int height) {
    const ZoomRect& r = request.rect;
    const std::string text = std::to_string(r.x) + "," + std::to_string(r.y) + "," +
                             std::to_string(r.width) + "," + std::to_string(r.height);
    if (r.width < 1 || r.height < 1) throw Error("zoom " + text + ": the rectangle is empty");
    if (r.x < 0 || r.y < 0 || std::int64_t(r.x) + r.width > width ||
        std::int64_t(r.y) + r.height > height)
        throw Error("zoom " + text + ": the rectangle is not inside the " + std::to_string(width) +
                    "x" + std::to_string(height) + " image");
    if (request.scale != 0 && (request.scale < kMinZoomScale || request.scale > kMaxZoomScale))
        throw Error("zoom: the scale " + std::to_string(request.scale) + " is not in " +
                    std::to_string(kMinZoomScale) + ".." + std::to_string(kMaxZoomScale));
    const std::int64_t scale = request.scale > 0 ? request.scale : default_zoom_scale(r);
    if (std::int64_t(r.width) * scale > kMaxImageDimension ||
        std::int64_t(r.height) * scale > kMaxImageDimension)
        throw Error("zoom " + text + ": magnified " + std::to_string(scale) +
                    " times it is larger than the image limit of " +
                    std::to_string(kMaxImageDimension) + " pixels a side");
}

ZoomLayout zoom_layout(const ZoomRequest& request, const Font& font) {
    const Layout l = layout(request, font);
    return {{l.width, l.height}, {l.left, l.top}, l.scale};
}

// Corners to clip space, clipped against the planes they cross (the near plane, and the guard
// band, which lies far outside any crop), to window coordinates and, when snapped, rounded to the
// sub-pixel grid exactly as the rasterizer's vertex stage and setup do.
std::vector<ZoomEdge> zoom_edges(const VisibilityBuffer& vis, const TriangleSoup& soup,
                                 const Camera& camera, const ZoomRequest& request) {
    check_zoom_request(request, vis.width, vis.height);
    check_visibility(vis, vis.width, vis.height);
    const Viewport viewport(vis.width, vis.height);
    const ClipVolume volume = guard_band_volume(viewport.width, viewport.height);
    const glm::mat4 clip_from_world = camera.clip_from_world(viewport.aspect());
    std::vector<ZoomEdge> edges;
    for (const std::uint32_t t : visible_triangles(vis, request.rect, soup.triangles.size())) {
        const glm::uvec3 idx = soup.triangles[t];
        glm::vec4 polygon[kMaxClippedVertices];
        unsigned all = kAllPlanes, any = 0;
        for (int k = 0; k < 3; ++k) {
            polygon[k] = clip_from_world * glm::vec4(soup.positions[idx[k]], 1.0f);
            const unsigned code = outcode(polygon[k], volume);
            all &= code;
            any |= code;
        }
        if (all != 0) continue;
        const glm::vec4 corners[3] = {polygon[0], polygon[1], polygon[2]};
        const int count = any == 0 ? 3 : clip_triangle(corners, any, volume, polygon);
        glm::vec2 screen[kMaxClippedVertices];
        bool placed = true;
        for (int k = 0; k < count && placed; ++k) {
            const glm::vec3 w = viewport.to_window(polygon[k]);
            std::int32_t sx = 0, sy = 0;
            placed = snap_vertex(w, sx, sy);
            screen[k] = request.snapped_edges
                            ? glm::vec2(float(sx), float(sy)) / float(kSubpixelScale)
                            : glm::vec2(w.x, w.y);
        }
        if (!placed) continue;  // beyond the fixed-point range: the rasterizer drops it too
        for (int k = 0; k < count; ++k) {
            ZoomEdge e{screen[k], screen[(k + 1) % count]};
            if (e.b.x < e.a.x || (e.b.x == e.a.x && e.b.y < e.a.y)) std::swap(e.a, e.b);
            edges.push_back(e);
        }
    }
    const auto less = [](const ZoomEdge& p, const ZoomEdge& q) {
        return edge_key(p) < edge_key(q);
    };
    const auto same = [](const ZoomEdge& p, const ZoomEdge& q) {
        return edge_key(p) == edge_key(q);
    };
    std::sort(edges.begin(), edges.end(), less);
    edges.erase(std::unique(edges.begin(), edges.end(), same), edges.end());
    return edges;
}

// The full image's magnification in the panel: a whole factor to about the view's height.
int panel_factor(int height, const glm::ivec2& view) {
    return std::clamp(view.y / std::max(height, 1), 1, 64);
}
constexpr int kPanelGap = 16;

glm::ivec2 zoom_panel_size(int width, int height, const glm::ivec2& view) {
    const int f = panel_factor(height, view);
    return {width * f + kPanelGap + view.x, std::max(height * f, view.y)};
}

Image zoom_view(const Image& image, const VisibilityBuffer& visibility, const TriangleSoup& soup,
                const Camera& camera, const ZoomRequest& request, const Font& font) {
    check_zoom_request(request, image.width, image.height);
    check_visibility(visibility, image.width, image.height);
    const Layout l = layout(request, font);
    const ZoomRect& r = request.rect;
    if (l.width > kMaxImageDimension || l.height > kMaxImageDimension)
        throw Error("zoom view: " + std::to_string(l.width) + "x" + std::to_string(l.height) +
                    " is larger than the image limit");
    Image view = filled(l.width, l.height, image.encoding, kMargin);
    draw_pixels(view, image, r, l);
    ViewCanvas canvas(view);
    const glm::vec2 origin(float(r.x), float(r.y)), at(float(l.left), float(l.top));
    const glm::vec2 lo = at,
                    hi = at + glm::vec2(float(r.width * l.scale), float(r.height * l.scale));
    for (const ZoomEdge& e : zoom_edges(visibility, soup, camera, request))
        halo_line(canvas, at + (e.a - origin) * float(l.scale),
                  at + (e.b - origin) * float(l.scale), lo, hi, kMark);
    draw_samples(view, visibility,
                 SampleOwners(soup, camera, image.width, image.height, image.encoding), r, l);
    draw_labels(view, r, l, visibility.samples, font);
    return view;
}

Image zoom_panel(const Image& image, const ZoomRect& rect, const Image& view) {
    const glm::ivec2 view_size(view.width, view.height);
    const int f = panel_factor(image.height, view_size);
    const glm::ivec2 size = zoom_panel_size(image.width, image.height, view_size);
    if (size.x > kMaxImageDimension || size.y > kMaxImageDimension)
        throw Error("zoom panel: " + std::to_string(size.x) + "x" + std::to_string(size.y) +
                    " is larger than the image limit");
    Image panel = filled(size.x, size.y, image.encoding, kMargin);
    const Image full = f > 1 ? magnify(image, f) : image;
    for (int y = 0; y < full.height; ++y)
        std::copy_n(full.at(0, y), std::size_t(full.width) * 3, panel.at(0, y));
    for (int y = 0; y < view.height; ++y)
        std::copy_n(view.at(0, y), std::size_t(view.width) * 3,
                    panel.at(full.width + kPanelGap, y));
    // The rectangle's outline, on its border so that it stays inside the image at the edges.
    ViewCanvas canvas(panel);
    const glm::vec2 a(float(rect.x * f), float(rect.y * f));
    const glm::vec2 b(float((rect.x + rect.width) * f), float((rect.y + rect.height) * f));
    const glm::vec2 lo(0.0f), hi(float(full.width), float(full.height));
    const glm::vec2 corners[4] = {a, {b.x, a.y}, b, {a.x, b.y}};
    for (int k = 0; k < 4; ++k)
        halo_line(canvas, corners[k], corners[(k + 1) % 4], lo, hi, kOutline, 4.0f);
    return panel;
}

}  // namespace baryon::raster
