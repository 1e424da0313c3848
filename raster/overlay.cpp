#include "raster/overlay.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "core/error.h"
#include "raster/viewport.h"

namespace baryon::raster {

void Overlay::append(const Overlay& other) {
    lines.insert(lines.end(), other.lines.begin(), other.lines.end());
    points.insert(points.end(), other.points.begin(), other.points.end());
    labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

namespace {

// A point on screen: pixels (row 0 at the top, centres at +0.5) and window depth.
struct ScreenPoint {
    glm::vec2 p;
    float z;
};

bool finite(const glm::vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// The image, the scene's depth and the blend of one mark's pixel.
class Canvas {
  public:
    Canvas(Image& image, const VisibilityBuffer& vis, const Camera& camera,
           const OverlayStyle& style)
        : image_(image), vis_(vis), camera_(camera), style_(style) {}

    int width() const { return image_.width; }
    int height() const { return image_.height; }

    // Whether a mark at window depth z shows at pixel (x, y): in front of the surface there, or
    // behind it by less than the tolerance (view depths compared, so the slack is the same
    // fraction of the distance at every depth).
    bool visible(int x, int y, float z) const {
        if (style_.on_top) return true;
        const std::size_t i = std::size_t(y) * vis_.width + x;
        if (vis_.triangle[i] == kNoTriangle) return true;
        const float surface = view_depth(camera_, vis_.depth[i]);
        const float mark = view_depth(camera_, z);
        const float slack = camera_.projection == Projection::perspective
                                ? style_.depth_tolerance * surface
                                : style_.depth_tolerance * (camera_.far - camera_.near);
        return mark <= surface + slack;
    }

    void blend(int x, int y, const glm::vec3& color, float alpha) {
        std::uint8_t* p = image_.at(x, y);
        for (int c = 0; c < 3; ++c) {
            const float v = float(p[c]) / 255.0f;
            p[c] = to_byte(v + (color[c] - v) * alpha);
        }
    }

    // One pixel of a mark: depth-tested, then blended by its coverage.
    void mark(int x, int y, float z, float coverage, const glm::vec3& color, float opacity) {
        if (coverage <= 0.0f || !visible(x, y, z)) return;
        blend(x, y, color, std::min(coverage, 1.0f) * opacity);
    }

  private:
    Image& image_;
    const VisibilityBuffer& vis_;
    const Camera& camera_;
    const OverlayStyle& style_;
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

// A round-capped stroke of the given radius from a to b, walked along its major axis: per
// column (or row) only the few pixels within reach of the segment are visited.
void stroke(Canvas& canvas, const ScreenPoint& a, const ScreenPoint& b, float radius,
            const glm::vec3& color, float opacity) {
    const bool steep = std::abs(b.p.y - a.p.y) > std::abs(b.p.x - a.p.x);
    const int major_size = steep ? canvas.height() : canvas.width();
    const int minor_size = steep ? canvas.width() : canvas.height();
    const float ua = steep ? a.p.y : a.p.x, ub = steep ? b.p.y : b.p.x;
    const float va = steep ? a.p.x : a.p.y, vb = steep ? b.p.x : b.p.y;
    const float du = ub - ua, dv = vb - va;
    const float slope = du != 0.0f ? dv / du : 0.0f;
    const float reach = radius + 0.5f;  // coverage is clamp(reach - distance, 0, 1)
    // A pixel centre within `reach` of the segment lies within this of its line along the minor
    // axis (exactly so beside the segment, and beyond its ends within reach of the end).
    const float extent = reach * std::sqrt(1.0f + slope * slope);
    const glm::vec2 d = b.p - a.p;
    const float len2 = glm::dot(d, d);
    const float inv_len2 = len2 > 0.0f ? 1.0f / len2 : 0.0f;
    const int u0 = std::max(0, int(std::floor(std::min(ua, ub) - reach)));
    const int u1 = std::min(major_size, int(std::ceil(std::max(ua, ub) + reach)) + 1);
    for (int iu = u0; iu < u1; ++iu) {
        const float uc = float(iu) + 0.5f;
        const float t = du != 0.0f ? std::clamp((uc - ua) / du, 0.0f, 1.0f) : 0.0f;
        const float vc = va + t * dv;
        const int v0 = std::max(0, int(std::ceil(vc - extent - 0.5f)));
        const int v1 = std::min(minor_size, int(std::floor(vc + extent - 0.5f)) + 1);
        for (int iv = v0; iv < v1; ++iv) {
            const int x = steep ? iv : iu, y = steep ? iu : iv;
            // nearest_on(), with the segment's constants hoisted out of the loop.
            const glm::vec2 q(float(x) + 0.5f, float(y) + 0.5f);
            const float s = std::clamp(glm::dot(q - a.p, d) * inv_len2, 0.0f, 1.0f);
            const glm::vec2 off = q - (a.p + s * d);
            const float dist2 = glm::dot(off, off);
            if (dist2 >= reach * reach) continue;
            canvas.mark(x, y, a.z + s * (b.z - a.z), reach - std::sqrt(dist2), color, opacity);
        }
    }
}

// A dot of the given radius, drawn whole: whether it shows was decided at its centre, so a point
// on a silhouette is not half eaten by the surface curving towards the eye beside it.
void dot(Canvas& canvas, const ScreenPoint& c, float radius, const glm::vec3& color,
         float opacity) {
    const float reach = radius + 0.5f;
    const int x0 = std::max(0, int(std::floor(c.p.x - reach)));
    const int x1 = std::min(canvas.width(), int(std::ceil(c.p.x + reach)) + 1);
    const int y0 = std::max(0, int(std::floor(c.p.y - reach)));
    const int y1 = std::min(canvas.height(), int(std::ceil(c.p.y + reach)) + 1);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const float d = glm::length(glm::vec2(float(x) + 0.5f, float(y) + 0.5f) - c.p);
            const float coverage = std::min(reach - d, 1.0f);
            if (coverage > 0.0f) canvas.blend(x, y, color, coverage * opacity);
        }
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

// Liang-Barsky: cuts the screen segment to [lo, hi] (depth interpolated with it, which is exact
// in screen space). False when nothing is left; `end_cut` when b was moved.
bool clip_rect(ScreenPoint& a, ScreenPoint& b, const glm::vec2& lo, const glm::vec2& hi,
               bool& end_cut) {
    const glm::vec2 d = b.p - a.p;
    float t0 = 0.0f, t1 = 1.0f;
    const float p[4] = {-d.x, d.x, -d.y, d.y};
    const float q[4] = {a.p.x - lo.x, hi.x - a.p.x, a.p.y - lo.y, hi.y - a.p.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0f) {
            if (q[i] < 0.0f) return false;
            continue;
        }
        const float t = q[i] / p[i];
        if (p[i] < 0.0f)
            t0 = std::max(t0, t);
        else
            t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
    const ScreenPoint from = a;
    end_cut = t1 < 1.0f;
    a = {from.p + t0 * d, from.z + t0 * (b.z - from.z)};
    b = {from.p + t1 * d, from.z + t1 * (b.z - from.z)};
    return true;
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
    if (!style.on_top && (visibility.width != image.width || visibility.height != image.height ||
                          visibility.depth.size() != std::size_t(image.width) * image.height ||
                          visibility.triangle.size() != visibility.depth.size()))
        throw Error("draw_overlay: the visibility buffer (" + std::to_string(visibility.width) +
                    "x" + std::to_string(visibility.height) + ") does not match the image (" +
                    std::to_string(image.width) + "x" + std::to_string(image.height) +
                    "); keep it (Renderer::set_keep_visibility) or draw on top");
    if (!overlay.labels.empty() && !font) throw Error("draw_overlay: labels need a font");
    if (image.width <= 0 || image.height <= 0) return;

    const Projector proj(camera, image.width, image.height);
    Canvas canvas(image, visibility, camera, style);
    std::vector<Dot> dots;
    for (const OverlayPoint& p : overlay.points) {
        ScreenPoint s;
        if (project_point(p.position, proj, image.width, image.height, s) &&
            canvas.visible(int(s.p.x), int(s.p.y), s.z))
            dots.push_back({s, p.color, style.point_radius});
    }
    // A dot or a label shows whole or not at all: hidden when the surface covers its point.
    struct PlacedLabel {
        const OverlayLabel* label;
        ScreenPoint at;
    };
    std::vector<PlacedLabel> placed;
    for (const OverlayLabel& l : overlay.labels) {
        ScreenPoint s;
        if (!project_point(l.position, proj, image.width, image.height, s)) continue;
        if (!canvas.visible(int(s.p.x), int(s.p.y), s.z)) continue;
        placed.push_back({&l, s});
        dots.push_back({s, l.color, 0.8f * style.point_radius});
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
            dot(canvas, d.c, d.radius + grow, halo ? style.halo_color : d.color, opacity);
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
