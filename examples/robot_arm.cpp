// The lecture's robot arm, built with the public API: base -> lower arm -> upper arm, each a
// child of the one before, so bending the shoulder carries the elbow and the hand along.
//
//   example_robot_arm [-o OUT.png] [YAW SHOULDER ELBOW] [--size WxH] [camera flags]
//   example_robot_arm --sequence N [-o PREFIX] ...                        (see --help)
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "examples/example_args.h"
#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"

namespace {

const char* const kUsage = R"(usage: example_robot_arm [-o OUT.png] [YAW SHOULDER ELBOW] [options]
       example_robot_arm --sequence N [-o PREFIX] [options]

The lecture's robot arm: base -> lower arm -> upper arm. Renders one pose to OUT.png (default:
arm.png), or N poses of a swing to PREFIX0000.png, PREFIX0001.png, ... (default prefix: arm_).
Angles in degrees (default 35 30 75): a positive YAW turns the base about +y (counter-clockwise
seen from above); a positive SHOULDER or ELBOW turns that joint about -z, leaning the arm
towards the base's +x.

  -o, --output PATH  the picture, or the sequence's prefix
  --sequence N       render N poses (1..10000) of a swing instead of one pose
%COMMON%)";

}  // namespace

int main(int argc, char** argv) {
    using namespace baryon;
    std::string out;
    int sequence = 0;
    std::vector<float> angles;
    example::CommonFlags flags;
    flags.width = 640;
    flags.height = 480;
    const auto own = [&](const std::string& arg, example::ArgCursor& args) {
        if (arg == "-o" || arg == "--output") {
            out = args.value(arg);
            if (out.empty()) throw example::UsageError(arg + " needs a file name");
        } else if (arg == "--sequence") {
            sequence = example::parse_count(arg, args.value(arg), 1, 10000);
        } else if (arg.rfind("--", 0) == 0) {
            return false;
        } else {
            // An angle; a negative one starts with '-', so anything else is reported as such.
            angles.push_back(example::parse_number("YAW SHOULDER ELBOW", arg));
        }
        return true;
    };
    const auto check = [&] {
        if (!angles.empty() && angles.size() != 3)
            throw example::UsageError("give all three angles YAW SHOULDER ELBOW, or none");
        if (sequence && !angles.empty())
            throw example::UsageError("--sequence makes its own poses: no angles with it");
    };
    if (const auto status = example::parse_example_args(argc, argv, kUsage, flags, own, check))
        return *status;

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
    baryon::remove_partial_outputs_on_signals();
    try {
        raster::Renderer renderer;
        raster::RenderOptions options;
        options.width = flags.width;
        options.height = flags.height;
        raster::Image image;
        for (std::size_t i = 0; i < poses.size(); ++i) {
            const scene::Scene s = scene::make_default_scene(poses[i]);
            const scene::Flattened flat = scene::flatten(s);
            // The scene's camera, then what the flags changed.
            const raster::Bounds box = raster::bounds(flat.soup);
            const raster::Camera camera =
                raster::choose_camera(s.camera, box.lo, box.hi,
                                      float(options.width) / float(options.height), flags.camera);
            renderer.render(flat.soup, camera, *s.lighting, options, image);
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
