// Flat versus interpolated shading, on a coarse and a fine sphere, in one labelled grid.
//
// Flat shading lights each triangle once with its geometric normal (p2-p1)x(p3-p1): the facets
// show however fine the mesh. Gouraud lights the vertices with their rendering normals and
// interpolates the colours: the coarse sphere's highlight smears across triangles. Phong
// interpolates the rendering normals themselves and lights every pixel: the coarse sphere's
// outline is still polygonal, but its surface looks round.
//
//   example_shading [OUT.png] [--size WxH] [camera flags]        (see --help)
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "examples/example_args.h"
#include "raster/panels.h"
#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"

namespace {
const char* const kUsage = R"(usage: example_shading [OUT.png] [options]

Flat, Gouraud and Phong shading of a coarse and a fine sphere, in one labelled grid of six
panels. Writes OUT.png (default: shading.png); --size is the size of each panel.

%COMMON%)";
}  // namespace

int main(int argc, char** argv) {
    using namespace baryon;
    std::string out = "shading.png";
    example::CommonFlags flags;
    flags.width = flags.height = 240;
    if (const auto status = example::parse_example_args(argc, argv, kUsage, flags, out))
        return *status;
    // Interrupted while writing: no partial PNG is left behind.
    baryon::remove_partial_outputs_on_signals();
    try {
        raster::Material clay;
        clay.base_color = {0.85f, 0.35f, 0.2f};
        clay.specular = 0.7f;
        clay.shininess = 30.0f;
        raster::Camera view;
        view.eye = {0.0f, 0.6f, 3.2f};
        view.near = 1.0f;
        view.far = 6.0f;
        raster::RenderOptions options;
        options.width = flags.width;
        options.height = flags.height;
        // The flags change the example's camera; near/far are refitted around the unit sphere
        // when the eye or target moves.
        const raster::Camera camera =
            raster::choose_camera(view, glm::vec3(-1.0f), glm::vec3(1.0f),
                                  float(options.width) / float(options.height), flags.camera);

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
