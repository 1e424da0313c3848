#include "scenegraph/raycast_renderer.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/thread_pool.h"
#include "raster/detail/shaders.h"
#include "raster/detail/shading.h"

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
    bool back_facing = false;
};

// The hit's colour by the rasterizer's shader objects: the same shader, with the corners lit as
// setup lights them, and an unlit material's triangle in a lit mode drawn unlit.
template <class Shader>
glm::vec3 shade_hit(const raster::ShadingInputs& in, const PixelHit& h) {
    if (Shader::kLit && in.is_unlit(h.triangle))
        return raster::shade_point<raster::UnlitShader>(in, h.triangle, h.barycentric,
                                                        h.back_facing, nullptr);
    glm::vec3 corners[3];
    if constexpr (Shader::kCorners) Shader::light_corners(in, h.triangle, h.back_facing, corners);
    return raster::shade_point<Shader>(in, h.triangle, h.barycentric, h.back_facing, corners);
}

// What the ray through the centre of pixel (x, y) hits, and the window depth there (left as it
// is where nothing is hit).
PixelHit cast_pixel(const RaycastScene& rays, const Flattened& flat, const PixelRays& pixel_rays,
                    const glm::mat4& clip_from_world, int x, int y, float& depth) {
    PixelHit h;
    const Ray ray = pixel_rays.ray(raster::Viewport::centre(x), raster::Viewport::centre(y));
    const auto hit = rays.intersect(ray);
    if (!hit) return h;
    const raster::TriangleSoup& soup = flat.soup;
    const Instance& instance = flat.instances[hit->object];
    h.triangle = instance.first_triangle + hit->triangle;
    // flatten() writes a mirrored instance's triangles as (0, 2, 1).
    h.barycentric = instance.world_from_model.flips_handedness()
                        ? glm::vec3(hit->barycentric.x, hit->barycentric.z, hit->barycentric.y)
                        : hit->barycentric;
    const glm::uvec3 idx = soup.triangles[h.triangle];
    const glm::vec3 p0 = soup.positions[idx.x];
    const glm::vec3 ng = glm::cross(soup.positions[idx.y] - p0, soup.positions[idx.z] - p0);
    h.back_facing = glm::dot(ng, ray.direction) > 0.0f;
    const glm::vec4 clip = clip_from_world * glm::vec4(ray.origin + hit->t * ray.direction, 1.0f);
    depth = raster::Viewport::window_depth(clip);
    return h;
}

// The wireframe over `color` at pixel (x, y) of the triangle with corners `idx`, as the
// rasterizer draws it.
glm::vec3 with_wireframe(const glm::vec3& color, const glm::uvec3& idx,
                         const raster::TriangleSoup& soup, const glm::mat4& clip_from_world,
                         const raster::Viewport& viewport, int x, int y, const glm::vec3& wire) {
    const raster::HomogeneousEdges edges =
        raster::homogeneous_edges(clip_from_world * glm::vec4(soup.positions[idx.x], 1.0f),
                                  clip_from_world * glm::vec4(soup.positions[idx.y], 1.0f),
                                  clip_from_world * glm::vec4(soup.positions[idx.z], 1.0f));
    const glm::vec3 q(viewport.ndc_x(x), viewport.ndc_y(y), 1.0f);
    return raster::overlay_wireframe(color, edges, q, viewport.half_width(), viewport.half_height(),
                                     wire);
}

}  // namespace

void render_raycast(const RaycastScene& rays, const Flattened& flat, const raster::Camera& camera,
                    const raster::Lighting& lighting, const raster::RenderOptions& options,
                    raster::Image& out, raster::VisibilityBuffer& vis) {
    raster::check_options(options);
    raster::check_camera(camera);
    const int width = options.width, height = options.height;
    const std::size_t pixels = std::size_t(width) * height;
    if (out.width != width || out.height != height) out = raster::Image(width, height);
    vis.width = width;
    vis.height = height;
    vis.depth.assign(pixels, INFINITY);
    vis.triangle.assign(pixels, raster::kNoTriangle);
    std::vector<PixelHit> hits(pixels);

    const raster::TriangleSoup& soup = flat.soup;
    const raster::Viewport viewport(width, height);
    const glm::mat4 clip_from_world = camera.clip_from_world(viewport.aspect());
    const PixelRays pixel_rays(camera, width, height);
    baryon::ThreadPool pool(options.threads);
    const std::size_t tasks = (std::size_t(height) + kRowsPerTask - 1) / kRowsPerTask;

    // Pass 1: what each pixel centre's ray hits, as a visibility buffer.
    pool.parallel_for(tasks, [&](std::size_t task) {
        const int y1 = std::min(height, int(task + 1) * kRowsPerTask);
        for (int y = int(task) * kRowsPerTask; y < y1; ++y)
            for (int x = 0; x < width; ++x) {
                const std::size_t i = std::size_t(y) * width + x;
                hits[i] = cast_pixel(rays, flat, pixel_rays, clip_from_world, x, y, vis.depth[i]);
                vis.triangle[i] = hits[i].triangle;
            }
    });

    // Pass 2: shade each pixel with the rasterizer's shading code.
    raster::ShadingInputs in(soup, camera, lighting);
    if (options.depth_range)
        in.set_depth_range(*options.depth_range);
    else if (options.shading == raster::ShadingMode::depth)
        raster::visible_depth_range(vis, camera, in.depth_near, in.depth_far);
    raster::dispatch(options.shading, [&](auto shader) {
        using Shader = typename decltype(shader)::type;
        pool.parallel_for(tasks, [&](std::size_t task) {
            const int y1 = std::min(height, int(task + 1) * kRowsPerTask);
            for (int y = int(task) * kRowsPerTask; y < y1; ++y)
                for (int x = 0; x < width; ++x) {
                    const PixelHit& h = hits[std::size_t(y) * width + x];
                    std::uint8_t* px = out.at(x, y);
                    if (h.triangle == raster::kNoTriangle) {
                        raster::write_color(px, options.background);
                        continue;
                    }
                    glm::vec3 color = shade_hit<Shader>(in, h);
                    if (options.wireframe)
                        color =
                            with_wireframe(color, soup.triangles[h.triangle], soup, clip_from_world,
                                           viewport, x, y, options.wireframe_color);
                    raster::write_color(px, color);
                }
        });
    });
}

}  // namespace baryon::scene
