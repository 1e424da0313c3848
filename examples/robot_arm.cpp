// The lecture's robot arm, built with the public API: three joints, each a child of the one
// before, so bending the shoulder carries the elbow and the hand along. Renders one PNG per pose.
//
//   example_robot_arm [OUT_PREFIX]     writes OUT_PREFIX0.png .. OUT_PREFIX2.png (default: arm_)
#include <cstdio>
#include <exception>
#include <string>

#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"

int main(int argc, char** argv) {
    using namespace baryon;
    const std::string prefix = argc > 1 ? argv[1] : "arm_";
    const scene::RobotArmPose poses[] = {{0, 0, 0}, {35, 30, 75}, {-40, 55, 40}};
    try {
        raster::Renderer renderer;
        raster::RenderOptions options;
        options.width = 640;
        options.height = 480;
        for (int i = 0; i < 3; ++i) {
            const scene::Scene s = scene::make_default_scene(poses[i]);
            const scene::Flattened flat = scene::flatten(s);
            raster::Image image;
            renderer.render(flat.soup, *s.camera, *s.lighting, options, image);
            const std::string path = prefix + std::to_string(i) + ".png";
            raster::write_png(image, path);
            std::printf("%s: pose (%g, %g, %g)\n", path.c_str(), poses[i].base_yaw_degrees,
                        poses[i].shoulder_degrees, poses[i].elbow_degrees);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "example_robot_arm: %s\n", e.what());
        return 1;
    }
}
