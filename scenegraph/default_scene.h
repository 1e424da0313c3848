// The built-in scene, rendered when no scene file is given: the lecture's articulated robot arm
// (base -> lower arm -> upper arm, each a child of the one before, so moving a joint moves
// everything after it) on a ground plane, beside a row of instances of one torus mesh, with a
// key and a fill light and a camera that shows it all.
#pragma once

#include "scenegraph/scene.h"

namespace baryon::scene {

struct RobotArmPose {
    float base_yaw_degrees = 35.0f;  // the base turns about the vertical axis
    float shoulder_degrees = 30.0f;  // the lower arm tilts from vertical
    float elbow_degrees = 75.0f;     // the upper arm bends relative to the lower arm
};

// Node names: "robot", "base", "lower_arm", "upper_arm", "hand" (the joints), with the shapes
// they carry as children named "<joint>_shape"; "ground"; "torus_0".."torus_4".
Scene make_default_scene(const RobotArmPose& pose = {});

// Turns the joints of a scene that make_default_scene() built ("base", "lower_arm",
// "upper_arm") to `pose`, exactly as make_default_scene(pose) would have built them, so that the
// arm can be posed again after something else (an animation) has moved it. Throws baryon::Error
// when a joint is missing.
void pose_robot_arm(Scene& scene, const RobotArmPose& pose);

}  // namespace baryon::scene
