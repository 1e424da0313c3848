// Flat versus interpolated shading, on a coarse and a fine sphere, in one labelled grid.
//
// Flat shading lights each triangle once with its geometric normal (p2-p1)x(p3-p1): the facets
// show however fine the mesh. Gouraud lights the vertices with their rendering normals and
// interpolates the colours: the coarse sphere's highlight smears across triangles. Phong
// interpolates the rendering normals themselves and lights every pixel: the coarse sphere's
// outline is still polygonal, but its surface looks round.
//
//   example_shading [OUT.png]          (default: shading.png)
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "raster/panels.h"
#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"

int main(int argc, char** argv) {
    using namespace baryon;
    const std::string out = argc > 1 ? argv[1] : "shading.png";
    // Interrupted while writing: no partial PNG is left behind.
    raster::remove_partial_outputs_on_signals();
    try {
        raster::Material clay;
        clay.base_color = {0.85f, 0.35f, 0.2f};
        clay.specular = 0.7f;
        clay.shininess = 30.0f;
        raster::Camera camera;
        camera.eye = {0.0f, 0.6f, 3.2f};
        camera.near = 1.0f;
        camera.far = 6.0f;
        raster::RenderOptions options;
        options.width = options.height = 240;

        raster::Renderer renderer;
        std::vector<raster::Image> panels;
        std::vector<std::string> labels;
        const struct {
            const char* name;
            int segments, rings;
        } spheres[] = {{"coarse", 12, 6}, {"fine", 64, 32}};
        for (const auto& sphere : spheres) {
            scene::Scene s;
            scene::Mesh mesh = scene::make_uv_sphere(1.0f, sphere.segments, sphere.rings);
            mesh.material = s.add_material(clay);
            s.add_instance(s.add_node(sphere.name), s.add_mesh(std::move(mesh)));
            const raster::TriangleSoup soup = scene::flatten(s).soup;
            for (raster::ShadingMode mode :
                 {raster::ShadingMode::flat, raster::ShadingMode::gouraud,
                  raster::ShadingMode::phong}) {
                options.shading = mode;
                panels.emplace_back();
                renderer.render(soup, camera, raster::Lighting::default_lighting(), options,
                                panels.back());
                labels.push_back(std::string(sphere.name) + " " + raster::to_string(mode));
            }
        }
        raster::write_png(raster::compose_panels(panels, labels, 3), out);
        std::printf("%s\n", out.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "example_shading: %s\n", e.what());
        return 1;
    }
}
