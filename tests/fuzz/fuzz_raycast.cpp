// The scene graph's geometry code on any small graph: meshes with any positions and normals,
// nodes with any matrix or translation / rotation / scale (singular, mirroring, non-affine,
// NaN, 1e30), shared subtrees and cycles. The graph is flattened and ray cast: single rays
// (picking), the ray-cast renderer, and the cross-check against the rasterizer that
// `baryon render --crosscheck` makes. Bad graphs must be refused with a baryon::Error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <glm/gtc/quaternion.hpp>
#include <optional>

#include "core/error.h"
#include "fuzz_targets.h"
#include "fuzz_values.h"
#include "raster/crosscheck.h"
#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"
#include "scenegraph/scene.h"

namespace baryon::fuzz {
namespace {

using scene::LocalTransform;
using scene::Mesh;
using scene::Node;
using scene::NodeId;
using scene::Scene;

Mesh any_mesh(Bytes& in) {
    Mesh mesh;
    const std::size_t vertices = in.in_range<std::size_t>(0, 16);
    const std::size_t triangles = in.in_range<std::size_t>(0, 16);
    for (std::size_t i = 0; i < vertices; ++i) mesh.positions.push_back(any_vec3(in));
    if (in.boolean())
        for (std::size_t i = 0; i < vertices; ++i) mesh.normals.push_back(any_vec3(in));
    const bool wild = in.probability() < 0.05f;
    for (std::size_t t = 0; t < triangles; ++t) {
        glm::uvec3 tri;
        for (int k = 0; k < 3; ++k) {
            const auto index = in.integral<std::uint32_t>();
            tri[k] = wild || vertices == 0 ? index : index % vertices;
        }
        mesh.triangles.push_back(tri);
    }
    mesh.material = in.in_range<std::uint32_t>(0, 2);
    return mesh;
}

LocalTransform any_transform(Bytes& in) {
    switch (in.in_range<int>(0, 2)) {
        case 0:
            return {};
        case 1: {
            glm::mat4 m(1.0f);
            const int entries = in.in_range<int>(0, 16);
            for (int e = 0; e < entries; ++e)
                m[in.in_range<int>(0, 3)][in.in_range<int>(0, 3)] = any_float(in);
            return LocalTransform::from_matrix(m);
        }
        default: {
            const glm::vec3 t = any_vec3(in);
            const float w = any_float(in);
            const glm::vec3 axis = any_vec3(in);
            return LocalTransform::from_trs(t, glm::quat(w, axis.x, axis.y, axis.z), any_vec3(in));
        }
    }
}

Scene any_scene(Bytes& in) {
    Scene scene;
    const std::size_t meshes = in.in_range<std::size_t>(1, 3);
    for (std::size_t m = 0; m < meshes; ++m) scene.meshes.push_back(any_mesh(in));
    scene.materials.resize(in.in_range<std::size_t>(0, 2));
    const std::size_t nodes = in.in_range<std::size_t>(1, 6);
    scene.nodes.resize(nodes);
    for (std::size_t n = 0; n < nodes; ++n) {
        Node& node = scene.nodes[n];
        node.name = "n";
        node.name += std::to_string(n);  // append: GCC 12 warns falsely on "n" + string
        node.local = any_transform(in);
        // Children mostly later nodes (a tree or a DAG), sometimes any node (maybe a cycle).
        const int children = in.in_range<int>(0, 3);
        for (int c = 0; c < children; ++c) {
            const auto child = in.in_range<std::uint32_t>(0, nodes);
            if (in.probability() < 0.05f || child > n) node.children.push_back(child);
        }
        const int instances = in.in_range<int>(0, 2);
        for (int i = 0; i < instances; ++i)
            node.meshes.push_back(in.in_range<std::uint32_t>(0, meshes));
    }
    scene.roots.push_back(0);
    if (nodes > 1 && in.boolean()) scene.roots.push_back(in.in_range<NodeId>(1, nodes));
    return scene;
}

}  // namespace
}  // namespace baryon::fuzz

int baryon::fuzz::raycast_input(const std::uint8_t* data, std::size_t size) {
    using namespace baryon::scene;
    Bytes in(data, size);
    const Scene scene = any_scene(in);
    const baryon::raster::Camera camera = baryon::fuzz::any_camera(in);
    const baryon::raster::Lighting lighting = baryon::fuzz::any_lighting(in);
    baryon::raster::RenderOptions options = baryon::fuzz::any_options(in);
    options.threads = 1;
    try {
        const Flattened flat = flatten(scene);
        const RaycastScene rays(scene);

        // Picking: a few rays, anywhere.
        for (int r = in.in_range<int>(0, 3); r > 0; --r) {
            Ray ray;
            ray.origin = any_vec3(in);
            ray.direction = any_vec3(in);
            ray.t_min = in.boolean() ? 0.0f : any_float(in);
            ray.t_max = in.boolean() ? INFINITY : any_float(in);
            const std::optional<Hit> hit = rays.raycast(ray);
            if (hit && hit->object >= rays.instance_count()) std::abort();
            (void)rays.raycast_all(ray);
        }
        if (in.boolean()) {
            const float px = any_float(in);
            (void)rays.raycast(pixel_ray(camera, options.width, options.height, px, any_float(in)));
        }

        // Read last, so that earlier inputs keep their meaning: the samples per pixel of both
        // renders.
        static constexpr int kSampleCounts[] = {1, 2, 4, 8, 16};
        options.samples = in.pick(kSampleCounts);
        baryon::raster::Image traced;
        baryon::raster::VisibilityBuffer traced_vis;
        render_raycast(rays, flat, camera, lighting, options, traced, traced_vis);
        const std::size_t samples =
            std::size_t(options.width) * std::size_t(options.height) * std::size_t(options.samples);
        if (traced_vis.samples != options.samples || traced_vis.triangle.size() != samples ||
            traced_vis.depth.size() != samples ||
            traced.pixels.size() != std::size_t(options.width) * options.height * 3)
            std::abort();
        for (const std::uint32_t t : traced_vis.triangle)
            if (t != baryon::raster::kNoTriangle && t >= flat.soup.triangle_count()) std::abort();
        static baryon::raster::Renderer renderer(1);
        baryon::raster::Image image;
        renderer.render(flat.soup, camera, lighting, options, image);
        const baryon::raster::Crosscheck c =
            baryon::raster::crosscheck(renderer.visibility(), traced_vis, flat.soup, camera);
        if (c.covered > samples || c.same_object > c.covered || c.same_triangle > c.same_object)
            std::abort();
    } catch (const baryon::Error&) {
    }
    return 0;
}

#ifndef BARYON_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return baryon::fuzz::raycast_input(data, size);
}
#endif
