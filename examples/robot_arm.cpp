// The lecture's robot arm, built with the public API: base -> lower arm -> upper arm, each a
// child of the one before, so bending the shoulder carries the elbow and the hand along.
//
//   example_robot_arm [-o OUT.png] [YAW SHOULDER ELBOW]
//       renders one pose (angles in degrees; default 35 30 75)
//   example_robot_arm --sequence N [-o PREFIX]
//       renders N poses of a swing, to PREFIX0000.png, PREFIX0001.png, ... (default arm_)
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: example_robot_arm [-o OUT.png] [YAW SHOULDER ELBOW]\n"
                 "       example_robot_arm --sequence N [-o PREFIX]\n");
    return 2;
}

bool parse_number(const char* text, float& out) {
    char* end = nullptr;
    out = std::strtof(text, &end);
    return end != text && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
    using namespace baryon;
    std::string out;
    int sequence = 0;
    std::vector<float> angles;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "-o" && i + 1 < argc) {
            out = argv[++i];
        } else if (arg == "--sequence" && i + 1 < argc) {
            sequence = std::atoi(argv[++i]);
            if (sequence < 1 || sequence > 10000) return usage();
        } else {
            float v = 0.0f;
            if (!parse_number(argv[i], v)) return usage();
            angles.push_back(v);
        }
    }
    if (!(angles.empty() || angles.size() == 3) || (sequence && !angles.empty())) return usage();

    std::vector<scene::RobotArmPose> poses;
    if (sequence) {
        // A swing: the base turns a half circle while the arm reaches out and folds back.
        for (int i = 0; i < sequence; ++i) {
            const float t = sequence == 1 ? 0.0f : float(i) / float(sequence - 1);
            poses.push_back({-90.0f + 180.0f * t, 10.0f + 50.0f * t, 110.0f - 80.0f * t});
        }
    } else {
        poses.push_back(angles.empty() ? scene::RobotArmPose{}
                                       : scene::RobotArmPose{angles[0], angles[1], angles[2]});
    }
    // Interrupted during a sequence: the frames written so far stay, the one being written does
    // not appear at all.
    raster::remove_partial_outputs_on_signals();
    try {
        raster::Renderer renderer;
        raster::RenderOptions options;
        options.width = 640;
        options.height = 480;
        raster::Image image;
        for (std::size_t i = 0; i < poses.size(); ++i) {
            const scene::Scene s = scene::make_default_scene(poses[i]);
            renderer.render(scene::flatten(s).soup, *s.camera, *s.lighting, options, image);
            char number[32];
            std::snprintf(number, sizeof number, "%04zu", i);
            const std::string path = sequence ? (out.empty() ? "arm_" : out) + number + ".png"
                                              : (out.empty() ? "arm.png" : out);
            raster::write_png(image, path);
            std::printf("%s: yaw %g, shoulder %g, elbow %g\n", path.c_str(),
                        poses[i].base_yaw_degrees, poses[i].shoulder_degrees,
                        poses[i].elbow_degrees);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "example_robot_arm: %s\n", e.what());
        return 1;
    }
}
