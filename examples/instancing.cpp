// Instancing: one torus mesh stored once, placed by 400 nodes on a spiral, each with its own
// rotation and non-uniform scale (the normals go through M_L^-T), every seventh one mirrored.
// Prints how many triangles are stored and how many are rendered.
//
//   example_instancing [OUT.png] [--size WxH] [camera flags]     (see --help)
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "examples/example_args.h"
#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"

namespace {
const char* const kUsage = R"(usage: example_instancing [OUT.png] [options]

One torus mesh stored once and drawn by 400 nodes on a spiral, each with its own rotation and
non-uniform scale, every seventh one mirrored. Writes OUT.png (default: instancing.png); the
camera frames the spiral unless moved.

%COMMON%)";
}  // namespace

int main(int argc, char** argv) {
    using namespace baryon;
    std::string out = "instancing.png";
    example::CommonFlags flags;
    flags.width = 800;
    flags.height = 600;
    if (const auto status = example::parse_example_args(argc, argv, kUsage, flags, out))
        return *status;
    // Interrupted while writing: no partial PNG is left behind.
    baryon::remove_partial_outputs_on_signals();
    try {
        scene::Scene s;
        raster::Material gold;
        gold.base_color = {0.9f, 0.65f, 0.2f};
        gold.specular = 0.6f;
        scene::Mesh torus = scene::make_torus(1.0f, 0.35f, 32, 16);
        torus.material = s.add_material(gold);
        const scene::MeshId mesh = s.add_mesh(std::move(torus));
        const scene::NodeId spiral = s.add_node("spiral");
        const int count = 400;
        for (int i = 0; i < count; ++i) {
            const float t = float(i) / float(count);
            const float angle = 40.0f * t, radius = 2.0f + 14.0f * t;
            const glm::vec3 at(radius * std::cos(angle), 6.0f * t, radius * std::sin(angle));
            const glm::quat turn =
                glm::angleAxis(3.0f * angle, glm::normalize(glm::vec3(1, 2, 0.5f)));
            const float size = 0.3f + 0.5f * t;
            const glm::vec3 scale(size, size * 0.7f, (i % 7 == 0) ? -size : size);
            s.add_instance(s.add_node("torus_" + std::to_string(i),
                                      scene::LocalTransform::from_trs(at, turn, scale), spiral),
                           mesh);
        }
        const scene::Flattened flat = scene::flatten(s);
        std::printf("meshes stored: %zu (%zu triangles); instances: %zu; triangles rendered: %zu\n",
                    s.meshes.size(), s.meshes[0].triangle_count(), flat.instances.size(),
                    flat.soup.triangle_count());

        raster::RenderOptions options;
        options.width = flags.width;
        options.height = flags.height;
        const raster::Bounds box = raster::bounds(flat.soup);
        // No camera of its own: one framing the spiral, then what the flags changed.
        const raster::Camera camera =
            raster::choose_camera(std::nullopt, box.lo, box.hi,
                                  float(options.width) / float(options.height), flags.camera);
        raster::write_png(
            raster::render(flat.soup, camera, raster::Lighting::default_lighting(), options), out);
        std::printf("%s\n", out.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "example_instancing: %s\n", e.what());
        return 1;
    }
}
