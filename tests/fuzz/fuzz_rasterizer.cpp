// The rasterizer through its public API, fed any triangles: NaN, infinite, huge (1e30),
// degenerate, behind the eye, crossing the near plane; any camera, lighting, shading mode and
// options; any normals, colours and materials. Invalid input must be refused with a
// baryon::Error by validate(), check_camera() or check_options(); everything else must render,
// and an overlay of any lines and dots must draw over it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "fuzz_targets.h"
#include "fuzz_values.h"
#include "raster/overlay.h"
#include "raster/rasterizer.h"
#include "raster/triangle_soup.h"

namespace baryon::fuzz {
namespace {

using raster::TriangleSoup;

TriangleSoup any_soup(Bytes& in) {
    TriangleSoup soup;
    const std::size_t vertices = in.in_range<std::size_t>(0, 24);
    const std::size_t triangles = in.in_range<std::size_t>(0, 24);
    for (std::size_t i = 0; i < vertices; ++i) soup.positions.push_back(any_vec3(in));
    if (in.boolean())
        for (std::size_t i = 0; i < vertices; ++i) soup.normals.push_back(any_vec3(in));
    if (in.boolean())
        for (std::size_t i = 0; i < vertices; ++i) soup.colors.push_back(any_vec3(in));
    const std::size_t materials = in.in_range<std::size_t>(0, 3);
    for (std::size_t m = 0; m < materials; ++m) {
        raster::Material material;
        material.base_color = any_vec3(in);
        material.specular = any_float(in);
        material.shininess = any_float(in);
        soup.materials.push_back(material);
    }
    // Indices mostly in range, so that the fuzzer gets past validate().
    const bool wild = in.probability() < 0.05f;
    for (std::size_t t = 0; t < triangles; ++t) {
        glm::uvec3 tri;
        for (int k = 0; k < 3; ++k) {
            const auto index = in.integral<std::uint32_t>();
            tri[k] = wild || vertices == 0 ? index : index % vertices;
        }
        soup.triangles.push_back(tri);
        soup.object_ids.push_back(in.integral<std::uint8_t>());
        const auto material = in.integral<std::uint32_t>();
        soup.material_ids.push_back(wild || materials == 0 ? material % 4 : material % materials);
    }
    // vertex_materials when the soup allows them (no vertex shared across materials).
    if (in.boolean() && !soup.triangles.empty()) {
        soup.vertex_materials.assign(vertices, 0);
        for (std::size_t t = 0; t < soup.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k)
                if (soup.triangles[t][k] < vertices)
                    soup.vertex_materials[soup.triangles[t][k]] = soup.material_ids[t];
    }
    return soup;
}

}  // namespace
}  // namespace baryon::fuzz

int baryon::fuzz::rasterizer_input(const std::uint8_t* data, std::size_t size) {
    Bytes in(data, size);
    // One renderer per thread count for the whole run, as an application keeps one: frames
    // must not leak into each other through the buffers it reuses.
    static baryon::raster::Renderer one(1), two(2);
    baryon::raster::Renderer& renderer = in.boolean() ? one : two;
    const baryon::raster::Camera camera = baryon::fuzz::any_camera(in);
    const baryon::raster::Lighting lighting = baryon::fuzz::any_lighting(in);
    const baryon::raster::RenderOptions options = baryon::fuzz::any_options(in);
    const raster::TriangleSoup soup = any_soup(in);
    baryon::raster::Image image;
    try {
        renderer.render(soup, camera, lighting, options, image);
    } catch (const baryon::Error&) {
        return 0;
    }
    const auto& vis = renderer.visibility();
    if (image.width != options.width || image.height != options.height ||
        image.pixels.size() != std::size_t(options.width) * options.height * 3 ||
        vis.triangle.size() != std::size_t(options.width) * options.height)
        std::abort();
    for (const std::uint32_t t : vis.triangle)
        if (t != baryon::raster::kNoTriangle && t >= soup.triangle_count()) std::abort();
    float near_depth = 0.0f, far_depth = 0.0f;
    baryon::raster::visible_depth_range(vis, camera, near_depth, far_depth);
    // Then a chosen depth range (read last, so that earlier inputs keep their meaning): any two
    // floats, refused by check_options() unless 0 <= near < far.
    if (in.boolean()) {
        baryon::raster::RenderOptions ranged = options;
        ranged.depth_range = baryon::raster::DepthRange{any_float(in), any_float(in)};
        try {
            renderer.render(soup, camera, lighting, ranged, image);
        } catch (const baryon::Error&) {
            return 0;
        }
    }
    // Then an overlay over the frame (read after everything else, for the same reason): lines
    // and dots anywhere (NaN, huge, behind the eye), any style, depth-tested or on top.
    if (in.boolean()) {
        baryon::raster::Overlay overlay;
        const std::size_t lines = in.in_range<std::size_t>(0, 12);
        for (std::size_t i = 0; i < lines; ++i) {
            const glm::vec3 from = any_vec3(in), to = any_vec3(in);
            overlay.lines.push_back({from, to, any_vec3(in), in.boolean()});
        }
        const std::size_t points = in.in_range<std::size_t>(0, 4);
        for (std::size_t i = 0; i < points; ++i) {
            const glm::vec3 p = any_vec3(in);
            overlay.points.push_back({p, any_vec3(in)});
        }
        baryon::raster::OverlayStyle style;
        style.on_top = in.boolean();
        if (in.boolean()) {
            style.line_width = any_float(in);
            style.point_radius = any_float(in);
            style.arrow_length = any_float(in);
            style.halo_width = any_float(in);
            style.halo_opacity = any_float(in);
            style.depth_tolerance = any_float(in);
        }
        baryon::raster::draw_overlay(image, renderer.visibility(), camera, overlay, style, nullptr);
        if (image.width != options.width || image.height != options.height) std::abort();
    }
    return 0;
}

#ifndef BARYON_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return baryon::fuzz::rasterizer_input(data, size);
}
#endif
