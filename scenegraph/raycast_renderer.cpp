#include "scenegraph/raycast_renderer.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/thread_pool.h"
#include "raster/detail/resolve.h"
#include "raster/detail/shaders.h"
#include "raster/detail/shading.h"
#include "raster/samples.h"

namespace baryon::scene {

// The pixel's points on the near and far planes are unprojected through the same matrices the
// rasterizer uses, in double so that the ray is as exact as the projection.
PixelRays::PixelRays(const raster::Camera& camera, int width, int height)
    : viewport_(width, height),
      world_from_clip_(glm::inverse(glm::dmat4(camera.clip_from_world(viewport_.aspect())))),
      eye_(camera.eye),
      orthographic_(camera.projection == raster::Projection::orthographic) {}

Ray PixelRays::ray(float px, float py) const {
    const glm::dvec2 ndc = viewport_.ndc(double(px), double(py));
    const auto unproject = [&](double z) {
        const glm::dvec4 p = world_from_clip_ * glm::dvec4(ndc.x, ndc.y, z, 1.0);
        return glm::dvec3(p) / p.w;
    };
    const glm::dvec3 near_point = unproject(-1.0), far_point = unproject(1.0);
    Ray ray;
    if (orthographic_) {
        ray.origin = glm::vec3(near_point);
        ray.direction = glm::vec3(far_point - near_point);
        ray.t_min = 0.0f;
        ray.t_max = 1.0f;
        return ray;
    }
    const glm::dvec3 direction = glm::normalize(far_point - eye_);
    ray.origin = glm::vec3(eye_);
    ray.direction = glm::vec3(direction);
    ray.t_min = float(glm::dot(near_point - eye_, direction));
    ray.t_max = float(glm::dot(far_point - eye_, direction));
    return ray;
}

Ray pixel_ray(const raster::Camera& camera, int width, int height, float px, float py) {
    return PixelRays(camera, width, height).ray(px, py);
}

namespace {

constexpr int kRowsPerTask = 8;

struct PixelHit {
    std::uint32_t triangle = raster::kNoTriangle;  // soup index
    glm::vec3 barycentric{0.0f};                   // in the soup triangle's corner order
    glm::vec2 ndc{0.0f};                           // where it was seen, in NDC
    bool back_facing = false;
};

// The hit's colour by the rasterizer's shader objects: the same shader, with the corners lit as
// setup lights them, and an unlit material's triangle in a lit mode drawn unlit.
template <class Shader>
BARYON_INLINE glm::vec3 shade_hit(const raster::ShadingInputs& in, const PixelHit& h) {
    if (Shader::kLit && in.is_unlit(h.triangle))
        return raster::shade_point<raster::UnlitShader>(in, h.triangle, h.barycentric, h.ndc,
                                                        h.back_facing, nullptr);
    glm::vec3 corners[3];
    if constexpr (Shader::kCorners) Shader::light_corners(in, h.triangle, h.back_facing, corners);
    return raster::shade_point<Shader>(in, h.triangle, h.barycentric, h.ndc, h.back_facing,
                                       corners);
}

// The soup triangle's geometric normal (p2 - p1) x (p3 - p1), not normalised: only its sign
// against a ray's direction matters (facing).
BARYON_INLINE glm::vec3 facing_normal(const raster::TriangleSoup& soup, std::uint32_t t) {
    const glm::uvec3 idx = soup.triangles[t];
    const glm::vec3 p0 = soup.positions[idx.x];
    return glm::cross(soup.positions[idx.y] - p0, soup.positions[idx.z] - p0);
}

// What the ray through the point (px, py) of the image hits, and the window depth there (left as
// it is where nothing is hit).
BARYON_INLINE PixelHit cast_point(const RaycastScene& rays, const Flattened& flat,
                                  const PixelRays& pixel_rays, const glm::mat4& clip_from_world,
                                  float px, float py, float& depth) {
    PixelHit h;
    const Ray ray = pixel_rays.ray(px, py);
    const auto hit = rays.intersect(ray);
    if (!hit) return h;
    const Instance& instance = flat.instances[hit->object];
    h.triangle = instance.first_triangle + hit->triangle;
    // flatten() writes a mirrored instance's triangles as (0, 2, 1).
    h.barycentric = instance.world_from_model.flips_handedness()
                        ? glm::vec3(hit->barycentric.x, hit->barycentric.z, hit->barycentric.y)
                        : hit->barycentric;
    h.back_facing = glm::dot(facing_normal(flat.soup, h.triangle), ray.direction) > 0.0f;
    const glm::vec4 clip = clip_from_world * glm::vec4(ray.origin + hit->t * ray.direction, 1.0f);
    depth = raster::Viewport::window_depth(clip);
    return h;
}

// The triangle's edges in 2-D homogeneous form, from its corners projected as the rasterizer's
// vertex stage projects them.
raster::HomogeneousEdges triangle_edges(const raster::TriangleSoup& soup, std::uint32_t t,
                                        const glm::mat4& clip_from_world) {
    const glm::uvec3 idx = soup.triangles[t];
    return raster::homogeneous_edges(clip_from_world * glm::vec4(soup.positions[idx.x], 1.0f),
                                     clip_from_world * glm::vec4(soup.positions[idx.y], 1.0f),
                                     clip_from_world * glm::vec4(soup.positions[idx.z], 1.0f));
}

// Pass 1 for one pixel: each sample's ray, into the sample planes of the visibility buffer; and
// `centre`, what such a pixel is shaded with when every sample shows one triangle: the hit of the
// ray through the pixel centre if it hits that triangle too (with one sample, the sample's own
// hit), else no triangle.
struct CastPass {
    const RaycastScene& rays;
    const Flattened& flat;
    const PixelRays& pixel_rays;
    const glm::mat4& clip_from_world;
    const glm::vec2* points;  // sample_point() of each sample
    // The visibility buffer's planes, as values the stores into them cannot change.
    std::size_t samples, plane;  // plane: the pixel count, the step from one sample to the next
    float* depth;
    std::uint32_t* triangle;

    BARYON_INLINE void pixel(int x, int y, std::size_t i, PixelHit& centre) const {
        if (samples == 1) {
            centre = cast_point(rays, flat, pixel_rays, clip_from_world,
                                raster::Viewport::centre(x), raster::Viewport::centre(y), depth[i]);
            triangle[i] = centre.triangle;
            return;
        }
        bool one_triangle = true;
        for (std::size_t s = 0; s < samples; ++s) {
            const std::size_t k = s * plane + i;
            const PixelHit h = cast_point(rays, flat, pixel_rays, clip_from_world,
                                          float(x) + points[s].x, float(y) + points[s].y, depth[k]);
            triangle[k] = h.triangle;
            if (s == 0) centre = h;
            one_triangle = one_triangle && h.triangle == centre.triangle;
        }
        if (centre.triangle == raster::kNoTriangle) return;
        const std::uint32_t t = centre.triangle;
        centre = PixelHit{};
        if (!one_triangle) return;
        float centre_depth = 0.0f;
        const PixelHit h =
            cast_point(rays, flat, pixel_rays, clip_from_world, raster::Viewport::centre(x),
                       raster::Viewport::centre(y), centre_depth);
        if (h.triangle == t) centre = h;
    }
};

// Shades pixel (x, y) from its samples' triangles with Shader, as the rasterizer does: a pixel
// of one triangle at its centre, any other by resolve_samples().
template <class Shader>
struct ShadePass {
    const raster::ShadingInputs& in;
    const raster::RenderOptions& options;
    const PixelRays& pixel_rays;
    const raster::Viewport& viewport;
    const glm::mat4& clip_from_world;
    const glm::vec2* points;  // sample_point() of each sample
    int n;                    // samples per pixel
    std::size_t plane;        // the pixel count, the step from one sample to the next
    const std::uint32_t* triangle;

    BARYON_INLINE glm::vec3 pixel(int x, int y, std::size_t i, const PixelHit& centre) const {
        const std::uint32_t* ids = triangle + i;
        const std::size_t stride = plane;
        const std::uint32_t t = ids[0];
        bool one_triangle = true;
        for (int s = 1; s < n && one_triangle; ++s) one_triangle = ids[s * stride] == t;
        const auto shade = [&](std::uint32_t u, const glm::vec2& point, std::uint32_t mask) {
            return shade_on_plane(u, x, y, point, n, mask);
        };
        if (!one_triangle)
            return raster::resolve_samples(ids, stride, n, options.background, shade);
        if (t == raster::kNoTriangle) return options.background;
        const std::uint32_t all = (std::uint32_t(1) << n) - 1u;
        if (centre.triangle != t) return shade(t, glm::vec2(0.5f), all);
        PixelHit hit = centre;
        const glm::vec3 q =
            viewport.ndc_point(raster::Viewport::centre(x), raster::Viewport::centre(y));
        hit.ndc = {q.x, q.y};
        const glm::vec3 color = shade_hit<Shader>(in, hit);
        return options.wireframe ? with_wireframe(color, t, x, y, n, all) : color;
    }

    // Triangle t in pixel (x, y) at `point` of the pixel, for its samples in `mask`: the point of
    // its plane seen through there, with the barycentrics the rasterizer interpolates.
    glm::vec3 shade_on_plane(std::uint32_t t, int x, int y, const glm::vec2& point, int n,
                             std::uint32_t mask) const {
        const float px = float(x) + point.x, py = float(y) + point.y;
        PixelHit h;
        h.triangle = t;
        const glm::vec3 q = viewport.ndc_point(px, py);
        h.barycentric =
            raster::perspective_barycentric(triangle_edges(*in.soup, t, clip_from_world), q);
        h.ndc = {q.x, q.y};
        h.back_facing =
            glm::dot(facing_normal(*in.soup, t), pixel_rays.ray(px, py).direction) > 0.0f;
        const glm::vec3 color = shade_hit<Shader>(in, h);
        return options.wireframe ? with_wireframe(color, t, x, y, n, mask) : color;
    }

    // The wireframe over `color` at the samples in `mask` of pixel (x, y), as the rasterizer
    // draws it: at one sample the blend at the pixel centre; at several, the wire's strength at
    // each sample averaged and the colour blended once by that, so that a wire covers the share
    // of the samples it reaches.
    glm::vec3 with_wireframe(const glm::vec3& color, std::uint32_t t, int x, int y, int n,
                             std::uint32_t mask) const {
        const raster::HomogeneousEdges edges = triangle_edges(*in.soup, t, clip_from_world);
        const float half_w = viewport.half_width(), half_h = viewport.half_height();
        const auto sample_ndc = [&](int s) {
            return viewport.ndc_point(float(x) + points[s].x, float(y) + points[s].y);
        };
        if (n == 1)
            return raster::overlay_wireframe(color, edges, sample_ndc(0), half_w, half_h,
                                             options.wireframe_color);
        glm::vec3 q[raster::kMaxSamples];
        int count = 0;
        for (int s = 0; s < n; ++s)
            if (mask & (std::uint32_t(1) << s)) q[count++] = sample_ndc(s);
        return raster::overlay_wireframe_samples(color, edges, q, count, half_w, half_h,
                                                 options.wireframe_color);
    }
};

}  // namespace

void render_raycast(const RaycastScene& rays, const Flattened& flat, const raster::Camera& camera,
                    const raster::Lighting& lighting, const raster::RenderOptions& options,
                    raster::Image& out, raster::VisibilityBuffer& vis) {
    raster::check_options(options);
    raster::check_camera(camera);
    const int width = options.width, height = options.height, n = options.samples;
    const std::size_t pixels = std::size_t(width) * height;
    if (out.width != width || out.height != height) out = raster::Image(width, height);
    out.encoding = raster::output_color_space(options);
    vis.width = width;
    vis.height = height;
    vis.samples = n;
    vis.depth.assign(pixels * std::size_t(n), INFINITY);
    vis.triangle.assign(pixels * std::size_t(n), raster::kNoTriangle);
    std::vector<PixelHit> centres(pixels);

    const raster::Viewport viewport(width, height);
    const glm::mat4 clip_from_world = camera.clip_from_world(viewport.aspect());
    const PixelRays pixel_rays(camera, width, height);
    glm::vec2 points[raster::kMaxSamples];
    for (int s = 0; s < n; ++s) points[s] = raster::sample_point(n, s);
    baryon::ThreadPool pool(options.threads);
    const std::size_t tasks = (std::size_t(height) + kRowsPerTask - 1) / kRowsPerTask;
    const auto for_each_pixel = [&](auto&& f) {
        pool.parallel_for(tasks, [&](std::size_t task) {
            const int y1 = std::min(height, int(task + 1) * kRowsPerTask);
            for (int y = int(task) * kRowsPerTask; y < y1; ++y)
                for (int x = 0; x < width; ++x) f(x, y, std::size_t(y) * width + x);
        });
    };

    // Pass 1: what each sample's ray hits, as a visibility buffer.
    const CastPass cast{rays,           flat,   pixel_rays,       clip_from_world,    points,
                        std::size_t(n), pixels, vis.depth.data(), vis.triangle.data()};
    for_each_pixel([&](int x, int y, std::size_t i) { cast.pixel(x, y, i, centres[i]); });

    // Pass 2: shade each pixel with the rasterizer's shading code and resolve.
    raster::ShadingInputs in(flat.soup, camera, lighting);
    in.set_options(options);
    // Each vertex in clip space, as the rasterizer's vertex stage has it (textures read it).
    std::vector<glm::vec4> clip(flat.soup.positions.size());
    for (std::size_t v = 0; v < clip.size(); ++v)
        clip[v] = clip_from_world * glm::vec4(flat.soup.positions[v], 1.0f);
    in.clip = clip.data();
    if (!options.depth_range && options.shading == raster::ShadingMode::depth)
        raster::visible_depth_range(vis, camera, in.depth_near, in.depth_far);
    raster::dispatch(options.shading, [&](auto shader) {
        using Shader = typename decltype(shader)::type;
        const ShadePass<Shader> shade{in,       options,         pixel_rays,
                                      viewport, clip_from_world, points,
                                      n,        pixels,          vis.triangle.data()};
        for_each_pixel([&](int x, int y, std::size_t i) {
            raster::write_color(out.at(x, y), shade.pixel(x, y, i, centres[i]), out.encoding);
        });
    });
}

}  // namespace baryon::scene
