// Instancing: one sphere mesh stored once, drawn by a grid of nodes, each with its own
// transform, some of them stretched (their normals go through M_L^-T) and one mirrored.
//
//   example_instancing [OUT.png]       (default: instancing.png)
#include <cstdio>
#include <exception>
#include <string>

#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"

int main(int argc, char** argv) {
    using namespace baryon;
    const std::string out = argc > 1 ? argv[1] : "instancing.png";
    try {
        scene::Scene s;
        raster::Material red;
        red.base_color = {0.85f, 0.2f, 0.15f};
        scene::Mesh sphere = scene::make_uv_sphere(0.4f, 24, 12);
        sphere.material = s.add_material(red);
        const scene::MeshId mesh = s.add_mesh(std::move(sphere));
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                const glm::vec3 stretch(1.0f + 0.4f * i, 1.0f + 0.4f * j,
                                        (i + j == 3) ? -1.0f : 1.0f);
                const auto node = s.add_node(
                    "sphere_" + std::to_string(i) + "_" + std::to_string(j),
                    scene::LocalTransform::from_trs({i * 1.5f - 2.25f, j * 1.5f - 2.25f, 0.0f},
                                                    glm::quat(1, 0, 0, 0), stretch * 0.8f));
                s.add_instance(node, mesh);
            }
        const scene::Flattened flat = scene::flatten(s);
        std::printf("%zu meshes stored, %zu instances drawn, %zu triangles\n", s.meshes.size(),
                    flat.instances.size(), flat.soup.triangle_count());

        raster::RenderOptions options;
        options.width = 640;
        options.height = 640;
        const raster::Bounds box = raster::bounds(flat.soup);
        const raster::Camera camera = raster::frame_bounds(box.lo, box.hi, 1.0f);
        raster::write_png(
            raster::render(flat.soup, camera, raster::Lighting::default_lighting(), options), out);
        std::printf("%s\n", out.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "example_instancing: %s\n", e.what());
        return 1;
    }
}
