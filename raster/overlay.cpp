#include "raster/overlay.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "core/error.h"
#include "raster/detail/blend.h"
#include "raster/detail/stroke.h"
#include "raster/samples.h"
#include "raster/viewport.h"

namespace baryon::raster {

void Overlay::append(const Overlay& other) {
    lines.insert(lines.end(), other.lines.begin(), other.lines.end());
    points.insert(points.end(), other.points.begin(), other.points.end());
    labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

namespace {

bool finite(const glm::vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// The image, the scene's depth and the blend of one mark's pixel.
class Canvas {
  public:
    Canvas(Image& image, const VisibilityBuffer& vis, const Camera& camera,
           const OverlayStyle& style)
        : image_(image), vis_(vis), camera_(camera), style_(style), blend_(image.encoding) {}

    int width() const { return image_.width; }
    int height() const { return image_.height; }

    // The fraction of pixel (x, y)'s samples at which a mark at window depth z shows: in front
    // of the surface there, or behind it by less than the tolerance (view depths compared, so
    // the slack is the same fraction of the distance at every depth). A sample where only
    // background shows never hides a mark. With one sample this is 0 or 1.
    float visible(int x, int y, float z) const {
        if (style_.on_top) return 1.0f;
        const std::size_t first = vis_.index(x, y, 0);
        const std::size_t plane = std::size_t(vis_.width) * std::size_t(vis_.height);
        float mark = 0.0f;
        bool mark_known = false;  // its view depth is needed only over a surface
        int shown = 0;
        for (int s = 0; s < vis_.samples; ++s) {
            const std::size_t i = first + std::size_t(s) * plane;
            if (vis_.triangle[i] == kNoTriangle) {
                ++shown;
                continue;
            }
            if (!mark_known) {
                mark = view_depth(camera_, z);
                mark_known = true;
            }
            const float surface = view_depth(camera_, vis_.depth[i]);
            const float slack = camera_.projection == Projection::perspective
                                    ? style_.depth_tolerance * surface
                                    : style_.depth_tolerance * (camera_.far - camera_.near);
            shown += mark <= surface + slack;
        }
        return shown == vis_.samples ? 1.0f : float(shown) / float(vis_.samples);
    }

    void blend(int x, int y, const glm::vec3& color, float alpha) {
        blend_(image_.at(x, y), color, alpha);
    }

    // One pixel of a mark: its coverage of the pixel times the fraction of samples where it is
    // not behind the surface, blended.
    void mark(int x, int y, float z, float coverage, const glm::vec3& color, float opacity) {
        if (coverage <= 0.0f) return;
        const float shown = visible(x, y, z);
        if (shown <= 0.0f) return;
        blend(x, y, color, std::min(coverage, 1.0f) * opacity * shown);
    }

  private:
    Image& image_;
    const VisibilityBuffer& vis_;
    const Camera& camera_;
    const OverlayStyle& style_;
    MarkBlend blend_;
};

// The window depth along the screen segment a -> b nearest to pixel centre q, and the distance.
struct Nearest {
    float distance;
    float z;
};
Nearest nearest_on(const ScreenPoint& a, const ScreenPoint& b, const glm::vec2& q) {
    const glm::vec2 d = b.p - a.p;
    const float len2 = glm::dot(d, d);
    const float s = len2 > 0.0f ? std::clamp(glm::dot(q - a.p, d) / len2, 0.0f, 1.0f) : 0.0f;
    // Window depth is affine in screen position along a projected line: linear interpolation
    // is exact.
    return {glm::length(q - (a.p + s * d)), a.z + s * (b.z - a.z)};
}

// An arrow head: the triangle tip, left, right, grown by `grow` pixels (the halo), with the
// depth of the shaft a -> tip under each pixel.
struct ArrowHead {
    glm::vec2 corners[3];
    ScreenPoint shaft_from, tip;
};

void fill_head(Canvas& canvas, const ArrowHead& head, float grow, const glm::vec3& color,
               float opacity) {
    glm::vec2 normals[3];
    float offsets[3];
    const glm::vec2* c = head.corners;
    const float orientation =
        (c[1].x - c[0].x) * (c[2].y - c[0].y) - (c[1].y - c[0].y) * (c[2].x - c[0].x);
    for (int i = 0; i < 3; ++i) {
        const glm::vec2 e = c[(i + 1) % 3] - c[i];
        glm::vec2 n =
            glm::normalize(orientation > 0.0f ? glm::vec2(e.y, -e.x) : glm::vec2(-e.y, e.x));
        normals[i] = n;
        offsets[i] = glm::dot(n, c[i]);
    }
    const float reach = grow + 0.5f;
    const glm::vec2 lo = glm::min(glm::min(c[0], c[1]), c[2]) - reach;
    const glm::vec2 hi = glm::max(glm::max(c[0], c[1]), c[2]) + reach;
    const int x0 = std::max(0, int(std::floor(lo.x))),
              x1 = std::min(canvas.width(), int(std::ceil(hi.x)) + 1);
    const int y0 = std::max(0, int(std::floor(lo.y))),
              y1 = std::min(canvas.height(), int(std::ceil(hi.y)) + 1);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const glm::vec2 q(float(x) + 0.5f, float(y) + 0.5f);
            // Signed distance to the triangle's boundary (negative inside), the largest of the
            // three edges' distances: exact inside and along the edges, which is what the
            // anti-aliasing needs.
            float sd = -INFINITY;
            for (int i = 0; i < 3; ++i) sd = std::max(sd, glm::dot(normals[i], q) - offsets[i]);
            const Nearest n = nearest_on(head.shaft_from, head.tip, q);
            canvas.mark(x, y, n.z, reach - sd, color, opacity);
        }
}

// A segment after clipping: on screen, with its arrow head if it keeps its end.
struct Segment {
    ScreenPoint a, b;
    glm::vec3 color;
    bool has_head = false;
    ArrowHead head;
};

class Projector {
  public:
    Projector(const Camera& camera, int width, int height)
        : viewport_(width, height), clip_from_world_(camera.clip_from_world(viewport_.aspect())) {}

    glm::vec4 clip(const glm::vec3& p) const { return clip_from_world_ * glm::vec4(p, 1.0f); }
    ScreenPoint screen(const glm::vec4& c) const {
        const glm::vec3 w = viewport_.to_window(c);
        return {{w.x, w.y}, w.z};
    }
    // Inside the near and far planes (NaN outside).
    static bool in_depth(const glm::vec4& c) { return c.z + c.w >= 0.0f && c.w - c.z >= 0.0f; }

  private:
    Viewport viewport_;
    glm::mat4 clip_from_world_;
};

// Cuts the clip-space segment a -> b to the part with z + w >= 0 (near) and w - z >= 0 (far):
// t0 <= t1 in [0, 1], or false when nothing is left. Done before the divide, so a segment that
// passes behind the eye never reaches it.
bool clip_depth(const glm::vec4& a, const glm::vec4& b, float& t0, float& t1) {
    t0 = 0.0f;
    t1 = 1.0f;
    const float planes[2][2] = {{a.z + a.w, b.z + b.w}, {a.w - a.z, b.w - b.z}};
    for (const auto& d : planes) {
        if (d[0] < 0.0f && d[1] < 0.0f) return false;
        const float t = d[0] / (d[0] - d[1]);
        if (d[0] < 0.0f) t0 = std::max(t0, t);
        if (d[1] < 0.0f) t1 = std::min(t1, t);
    }
    return t0 <= t1;
}

// Lines [first, last) clipped and projected into `out` (cleared first).
void project_lines(const std::vector<OverlayLine>& lines, std::size_t first, std::size_t last,
                   const Projector& proj, const OverlayStyle& style, int width, int height,
                   std::vector<Segment>& out) {
    const float margin = 4.0f * (style.line_width + style.halo_width + 1.0f);
    const glm::vec2 lo(-margin), hi(float(width) + margin, float(height) + margin);
    out.clear();
    for (std::size_t i = first; i < last; ++i) {
        const OverlayLine& line = lines[i];
        const glm::vec4 ca = proj.clip(line.from), cb = proj.clip(line.to);
        if (!finite(ca) || !finite(cb)) continue;
        float t0, t1;
        if (!clip_depth(ca, cb, t0, t1)) continue;
        Segment s;
        s.color = line.color;
        s.a = proj.screen(ca + t0 * (cb - ca));
        s.b = proj.screen(ca + t1 * (cb - ca));
        bool end_cut = false;
        if (!std::isfinite(s.a.p.x + s.a.p.y + s.a.z + s.b.p.x + s.b.p.y + s.b.z) ||
            !clip_rect(s.a, s.b, lo, hi, end_cut))
            continue;
        const glm::vec2 d = s.b.p - s.a.p;
        const float length = glm::length(d);
        const float h = std::min(style.arrow_length, length / 3.0f);
        if (line.arrow && t1 == 1.0f && !end_cut && h >= 2.0f) {
            const glm::vec2 u = d / length, n(-u.y, u.x);
            const glm::vec2 base = s.b.p - h * u;
            s.has_head = true;
            s.head.corners[0] = s.b.p;
            s.head.corners[1] = base + 0.45f * h * n;
            s.head.corners[2] = base - 0.45f * h * n;
            s.head.shaft_from = s.a;
            s.head.tip = s.b;
            // The shaft stops inside the head, so its round cap does not poke past the tip.
            const float keep = (length - 0.5f * h) / length;
            s.b = {s.a.p + keep * d, s.a.z + keep * (s.b.z - s.a.z)};
        }
        out.push_back(s);
    }
}

struct Dot {
    ScreenPoint c;
    glm::vec3 color;
    float radius;
    float shown;  // the fraction of its pixel's samples where its point is not hidden
};

// A point inside the near and far planes and the image, on screen.
bool project_point(const glm::vec3& p, const Projector& proj, int width, int height,
                   ScreenPoint& out) {
    const glm::vec4 c = proj.clip(p);
    if (!finite(c) || !Projector::in_depth(c) || !(c.w > 0.0f)) return false;
    out = proj.screen(c);
    return out.p.x >= 0.0f && out.p.y >= 0.0f && out.p.x < float(width) && out.p.y < float(height);
}

}  // namespace

namespace {

float clamped(float v, float lo, float hi, float fallback) {
    return std::isfinite(v) ? std::clamp(v, lo, hi) : fallback;
}

// The style with every size in a range the loops can walk (a NaN or huge width from a caller
// must not turn into an endless or undefined loop bound).
OverlayStyle sane(const OverlayStyle& s) {
    OverlayStyle out = s;
    out.line_width = clamped(s.line_width, 0.0f, 64.0f, 1.5f);
    out.point_radius = clamped(s.point_radius, 0.0f, 64.0f, 3.0f);
    out.arrow_length = clamped(s.arrow_length, 0.0f, 256.0f, 9.0f);
    out.halo_width = clamped(s.halo_width, 0.0f, 16.0f, 1.0f);
    out.halo_opacity = clamped(s.halo_opacity, 0.0f, 1.0f, 0.8f);
    out.depth_tolerance = clamped(s.depth_tolerance, 0.0f, 1.0f, 2e-3f);
    return out;
}

}  // namespace

void draw_overlay(Image& image, const VisibilityBuffer& visibility, const Camera& camera,
                  const Overlay& overlay, const OverlayStyle& given_style, const Font* font) {
    if (overlay.empty()) return;
    const OverlayStyle style = sane(given_style);
    if (!style.on_top &&
        (visibility.width != image.width || visibility.height != image.height ||
         !is_sample_count(visibility.samples) ||
         visibility.depth.size() != std::size_t(image.width) * std::size_t(image.height) *
                                        std::size_t(visibility.samples) ||
         visibility.triangle.size() != visibility.depth.size()))
        throw Error("draw_overlay: the visibility buffer (" + std::to_string(visibility.width) +
                    "x" + std::to_string(visibility.height) + ", " +
                    std::to_string(visibility.samples) + " samples) does not match the image (" +
                    std::to_string(image.width) + "x" + std::to_string(image.height) +
                    "); keep it (Renderer::set_keep_visibility) or draw on top");
    if (!overlay.labels.empty() && !font) throw Error("draw_overlay: labels need a font");
    if (image.width <= 0 || image.height <= 0) return;

    const Projector proj(camera, image.width, image.height);
    Canvas canvas(image, visibility, camera, style);
    std::vector<Dot> dots;
    for (const OverlayPoint& p : overlay.points) {
        ScreenPoint s;
        if (!project_point(p.position, proj, image.width, image.height, s)) continue;
        const float shown = canvas.visible(int(s.p.x), int(s.p.y), s.z);
        if (shown > 0.0f) dots.push_back({s, p.color, style.point_radius, shown});
    }
    // A dot shows whole, weighted by the fraction of its pixel's samples where the surface does
    // not cover its point (at one sample: whole or not at all). A label, which cannot be drawn in
    // part, shows when at least half of them leave its point free.
    struct PlacedLabel {
        const OverlayLabel* label;
        ScreenPoint at;
    };
    std::vector<PlacedLabel> placed;
    for (const OverlayLabel& l : overlay.labels) {
        ScreenPoint s;
        if (!project_point(l.position, proj, image.width, image.height, s)) continue;
        const float shown = canvas.visible(int(s.p.x), int(s.p.y), s.z);
        if (shown < 0.5f) continue;
        placed.push_back({&l, s});
        dots.push_back({s, l.color, 0.8f * style.point_radius, shown});
    }

    // Halos of every mark first, then the colours, so that crossing marks do not cut each other.
    const float radius = 0.5f * style.line_width;
    constexpr std::size_t kLineBlock = 4096;
    std::vector<Segment> segments;
    segments.reserve(std::min(overlay.lines.size(), kLineBlock));
    for (int layer = 0; layer < 2; ++layer) {
        const bool halo = layer == 0;
        const float grow = halo ? style.halo_width : 0.0f;
        const float opacity = halo ? style.halo_opacity : 1.0f;
        // Projected anew in each layer, a block at a time, so that a million normals need no
        // second list of a million segments.
        for (std::size_t first = 0; first < overlay.lines.size(); first += kLineBlock) {
            project_lines(overlay.lines, first, std::min(overlay.lines.size(), first + kLineBlock),
                          proj, style, image.width, image.height, segments);
            for (const Segment& s : segments) {
                const glm::vec3& color = halo ? style.halo_color : s.color;
                stroke(canvas, s.a, s.b, radius + grow, color, opacity);
                if (s.has_head) fill_head(canvas, s.head, grow, color, opacity);
            }
        }
        for (const Dot& d : dots)
            fill_dot(canvas, d.c, d.radius + grow, halo ? style.halo_color : d.color,
                     opacity * d.shown);
    }

    for (const PlacedLabel& p : placed) {
        TextStyle text = style.text;
        text.color = p.label->color;
        const float px = text.pixel_height, gap = style.point_radius + 2.0f;
        const float width = font->line_width(p.label->text, px);
        float x = p.at.p.x + gap, baseline = p.at.p.y - gap;
        // Up and to the right of the point, unless that leaves the image.
        if (x + width > float(image.width)) x = p.at.p.x - gap - width;
        if (baseline - font->ascent(px) < 0.0f) baseline = p.at.p.y + gap + font->ascent(px);
        font->draw(image, std::round(x), std::round(baseline), p.label->text, text);
    }
}

}  // namespace baryon::raster
