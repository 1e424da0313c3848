// The flags every scene-reading command shares (render, info, and later pick and bench): which
// scene, which camera and lights, and the image the scene is seen in. Parsing maps them onto the
// library's option structs; prepare() loads, flattens and chooses the camera with library calls.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/args.h"
#include "raster/camera.h"
#include "raster/lighting.h"
#include "raster/material.h"
#include "raster/render_options.h"
#include "scenegraph/animation.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/pose.h"
#include "scenegraph/scene.h"

namespace baryon::cli {

struct SceneFlags {
    std::optional<std::filesystem::path> scene_path;  // empty: the built-in scene
    std::optional<int> gltf_scene;                    // --scene N
    std::optional<std::string> camera_node;           // --camera N or NAME
    raster::CameraOverrides camera;
    raster::MaterialOverrides materials;
    std::vector<raster::DirectionalLight> lights;
    std::optional<float> ambient;
    std::optional<scene::RobotArmPose> pose;
    // --animation N|NAME (all of the scene's animations when not given) and --time SECONDS (0
    // when not given): the pose the scene's animations give it before --arm and --set.
    scene::AnimationSelection animation;
    std::optional<double> time;
    // --set PATH.PROPERTY=VALUES, in the order given (a later one wins), with each flag's text
    // for messages.
    std::vector<scene::PoseOverride> sets;
    std::vector<std::string> set_texts;
    // Image flags given on the command line; where not given, the scene file's defaults apply.
    std::optional<int> width, height;
    std::optional<raster::ShadingMode> shading;
    std::optional<raster::TextureInterpolation> texture_interpolation;
    std::optional<glm::vec3> background;
    std::optional<std::uint64_t> memory_limit;  // --memory-limit, bytes
    // --normal-transform: how flatten() and the ray caster move rendering normals.
    scene::NormalTransform normal_transform = scene::NormalTransform::inverse_transpose;
};

// The option lines for --help, shared by the commands that take these flags.
extern const char* const kSceneFlagsHelp;

raster::ShadingMode parse_mode(const std::string& flag, const std::string& name);

// If `flag` is one of the scene flags, consumes its value and returns true.
bool parse_scene_flag(const std::string& flag, Args& args, SceneFlags& flags);
// A positional argument: the scene file (only one).
void set_scene_path(const std::string& arg, SceneFlags& flags);
// Checks that hold across flags (--arm only with the built-in scene).
void check_scene_flags(const SceneFlags& flags);

struct PreparedScene {
    scene::Scene scene;
    scene::Flattened flat;
    raster::Camera camera;
    raster::Lighting lighting;
    raster::RenderOptions
        options;  // size, shading, background: flags, else the scene's, else defaults
    std::vector<std::string> warnings;
    double load_ms = 0, flatten_ms = 0;
    // What `flat` was made with; a RaycastScene of `scene` takes the same.
    scene::NormalTransform normal_transform = scene::NormalTransform::inverse_transpose;
    // The soup's materials before the --color/--specular/--shininess overrides.
    std::vector<raster::Material> flattened_materials;
    // What flatten() may use: the memory limit less the image's share.
    std::uint64_t flatten_memory = 0;
    // The scene as loaded, before posing, skins and morph targets, where it is animated and
    // deformed: `scene` is then deformed, and a new pose starts again from this.
    std::optional<scene::Scene> source;
};

// --set's value, "PATH.PROPERTY=VALUES": the property after the last '.' before the last '=',
// so node names may hold '.' (and '/': see scene::find_nodes()).
scene::PoseOverride parse_set(const std::string& flag, const std::string& text);

// Poses a loaded scene for the time `seconds`: the selected animations at that time, then --arm
// (the built-in scene), then each --set in order. A bad --animation, --arm or --set is a
// UsageError naming the flag; animation data that does not fit the scene is a baryon::Error
// naming the file. Called once per frame by sequences, on the same scene: every step writes
// whole properties, so posing again for another time leaves nothing of the last pose behind
// except what the new one rewrites.
void pose_scene(scene::Scene& scene, const SceneFlags& flags, double seconds);

// Loads (or builds) the scene, poses it (pose_scene() at --time, or 0), flattens it, applies the
// material and light overrides, and chooses the camera: --camera's node, else the scene's camera,
// else one framing the scene; then the camera flags. `base` carries the command's other render
// options (threads, culling). Before flattening, the image (`panels` of them side by side) is
// checked against the memory limit: a UsageError when --size asked for it, a baryon::Error naming
// the file when the scene did; then flatten() gets what is left of the limit. `panels` 0: no image
// is made (info).
PreparedScene prepare(const SceneFlags& flags, const raster::RenderOptions& base, int panels = 1);

// prepare() in its two halves, for views that share one loaded scene (`render --compare`):
// load_and_flatten() loads, checks the image memory and flattens (what the scene flags that are
// not view flags decide); set_view() then sets the image options, the material and light
// overrides and the camera from `flags`, and may be called again with other view flags.
// `framing`, when given, is the box the camera frames (when the scene has none of its own) and
// fits its near and far planes to, in place of the flattened scene's bounds: a sequence frames
// every pose alike.
PreparedScene load_and_flatten(const SceneFlags& flags, const raster::RenderOptions& base,
                               int panels = 1);
void set_view(const SceneFlags& flags, const raster::RenderOptions& base, PreparedScene& p,
              const raster::Bounds* framing = nullptr);
// Applies p.scene's skins and morph targets and flattens it, after it was posed anew (a frame of a
// sequence, from p.source where there is one), within the memory load_and_flatten() left for it.
void flatten_again(const SceneFlags& flags, PreparedScene& p);

}  // namespace baryon::cli
