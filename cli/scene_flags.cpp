#include "cli/scene_flags.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "raster/texture.h"
#include "raster/texture_sampling.h"
#include "raster/triangle_soup.h"
#include "scenegraph/builtin_scenes.h"
#include "scenegraph/deform.h"
#include "scenegraph/io/load.h"

namespace baryon::cli {

const char* const kSceneFlagsHelp =
    R"(  --scene N               glTF: render the file's scene N (default: the file's own choice)
  --camera N|NAME         render through the scene's camera N (0-based) or the camera called NAME
  --size WxH              image size in pixels (default: the scene file's, else 800x600)
  --eye X,Y,Z             camera position (default: the scene's camera, or one that frames it)
  --target X,Y,Z          point the camera looks at
  --up X,Y,Z              camera up direction (default: 0,1,0)
  --fov DEG               vertical field of view in degrees (default: 45)
  --near N, --far F       clipping distances (default: fitted around the scene)
  --texture-interpolation perspective|affine
                          how texture coordinates are interpolated: perspective-correct
                          (default), or affine, linearly in screen space, as the early consoles
                          did (a teaching view: textures on receding surfaces bend)
  --orthographic          orthographic instead of perspective projection
  --perspective           perspective projection even when the scene's camera is orthographic:
                          its eye and target stay, the field of view is --fov (default: 45),
                          near/far are refitted unless given
  --light X,Y,Z           a white directional light, given as the direction towards it in
                          world space; repeat for more lights (default: the scene's lights, or
                          one light towards 0.4,0.8,0.45)
  --ambient A             ambient light intensity (default: 0.15, or the scene's)
  --color R,G,B           base colour for every material, or #rrggbb
  --specular S            specular strength for every material
  --shininess N           Blinn-Phong exponent for every material
  --arm YAW,SHOULDER,ELBOW  joint angles in degrees for the built-in robot arm (default
                          35,30,75): a positive YAW turns the base counter-clockwise seen from
                          above (about +y), a positive SHOULDER tilts the lower arm from
                          vertical towards the base's +x, a positive ELBOW bends the upper arm
                          further the same way (both clockwise about the joint's +z, seen
                          from +z)
  --set PATH.translate=X,Y,Z, --set PATH.rotate=AX,AY,AZ,DEG, --set PATH.scale=X,Y,Z,
  --set PATH.matrix=m00,m01,m02,m03,m10,...,m33
                          replace one property of a node's local transform, as glTF does
                          (translation, rotation about the axis AX,AY,AZ by DEG degrees, and
                          scale are separate; matrix, row-major (row by row, translation in
                          m03,m13,m23, last row 0,0,0,1), replaces the whole transform; on a
                          matrix node translate/rotate/scale need it to be T*R*S); repeatable,
                          applied in order after --arm, for every scene format (OBJ: its root).
                          PATH: a node name, or names joined by '/' as pick prints them
                          (robot/base/lower_arm; a leading '/' starts at a root; #ID an unnamed
                          node); the property is after the last '.', so names may hold dots
  --animation N|NAME      play only the scene's animation N (0-based) or the one(s) called
                          NAME (default: all of them, together)
  --time SECONDS          pose the scene as its animations have it at this time (default: 0;
                          before an animation's first key its first pose holds, after its last
                          key the last), before --arm and --set apply
  --normal-transform HOW  how rendering normals reach world space: inverse-transpose (default,
                          right: M_L^-T, as sign(det) cof(M_L)), direction (moved by M_L like
                          directions: the classic mistake, no longer perpendicular to a
                          non-uniformly scaled surface), none (model-space normals untouched);
                          the geometric normal (flat shading, facing) is never changed
  --memory-limit SIZE     memory the image and the flattened scene may need, e.g. 2G or 512M
                          (default: 3/4 of the physical memory); larger ones are refused
)";

namespace {
float non_negative(const std::string& flag, float v) {
    if (v < 0.0f) throw UsageError(flag + " must not be negative");
    return v;
}
}  // namespace

raster::ShadingMode parse_mode(const std::string& flag, const std::string& name) {
    const auto parsed = raster::parse_shading_mode(name);
    if (!parsed) {
        std::string modes;
        for (raster::ShadingMode m : raster::kShadingModes)
            modes += (modes.empty() ? "" : ", ") + std::string(raster::to_string(m));
        throw UsageError(flag + ": unknown mode '" + name + "' (" + modes + ")");
    }
    return *parsed;
}

bool parse_scene_flag(const std::string& flag, Args& args, SceneFlags& f) {
    if (flag == "--scene") {
        f.gltf_scene = parse_int(flag, args.value(flag));
        if (*f.gltf_scene < 0) throw UsageError("--scene must not be negative");
    } else if (flag == "--camera") {
        f.camera_node = args.value(flag);
        if (f.camera_node->empty()) throw UsageError("--camera needs a number or a name");
    } else if (flag == "--size") {
        int w = 0, h = 0;
        parse_size(flag, args.value(flag), raster::kMaxImageDimension, w, h);
        f.width = w;
        f.height = h;
    } else if (flag == "--shading") {
        f.shading = parse_mode(flag, args.value(flag));
    } else if (flag == "--texture-interpolation") {
        const std::string name = args.value(flag);
        f.texture_interpolation = raster::parse_texture_interpolation(name);
        if (!f.texture_interpolation)
            throw UsageError(flag + ": unknown interpolation '" + name + "' (perspective, affine)");
    } else if (flag == "--background") {
        f.background = parse_color(flag, args.value(flag));
    } else if (flag == "--eye") {
        f.camera.eye = parse_vec3(flag, args.value(flag));
    } else if (flag == "--target") {
        f.camera.target = parse_vec3(flag, args.value(flag));
    } else if (flag == "--up") {
        f.camera.up = parse_vec3(flag, args.value(flag));
    } else if (flag == "--fov") {
        const float fov = parse_float(flag, args.value(flag));
        if (!(fov > 0.0f && fov < 180.0f))
            throw UsageError("--fov must be between 0 and 180 degrees");
        f.camera.fov_y_degrees = fov;
    } else if (flag == "--near") {
        f.camera.near = parse_float(flag, args.value(flag));
    } else if (flag == "--far") {
        f.camera.far = parse_float(flag, args.value(flag));
    } else if (flag == "--orthographic" || flag == "--perspective") {
        args.no_value(flag);
        const raster::Projection projection = flag == "--orthographic"
                                                  ? raster::Projection::orthographic
                                                  : raster::Projection::perspective;
        if (f.camera.projection && *f.camera.projection != projection)
            throw UsageError("--orthographic and --perspective exclude each other");
        f.camera.projection = projection;
    } else if (flag == "--light") {
        const glm::vec3 d = parse_vec3(flag, args.value(flag));
        if (d == glm::vec3(0.0f)) throw UsageError("--light: direction must not be 0,0,0");
        f.lights.push_back({d, glm::vec3(1.0f)});
    } else if (flag == "--ambient") {
        f.ambient = non_negative(flag, parse_float(flag, args.value(flag)));
    } else if (flag == "--color") {
        f.materials.base_color = parse_color(flag, args.value(flag));
    } else if (flag == "--specular") {
        f.materials.specular = non_negative(flag, parse_float(flag, args.value(flag)));
    } else if (flag == "--shininess") {
        f.materials.shininess = non_negative(flag, parse_float(flag, args.value(flag)));
    } else if (flag == "--memory-limit") {
        f.memory_limit = parse_bytes(flag, args.value(flag));
    } else if (flag == "--normal-transform") {
        const std::string name = args.value(flag);
        const auto how = scene::parse_normal_transform(name);
        if (!how)
            throw UsageError(flag + ": unknown normal transform '" + name +
                             "' (inverse-transpose, direction, none)");
        f.normal_transform = *how;
    } else if (flag == "--arm") {
        const std::string text = args.value(flag);
        if (std::count(text.begin(), text.end(), ',') != 2)
            throw UsageError("--arm: expected YAW,SHOULDER,ELBOW (degrees), got '" + text + "'");
        const glm::vec3 a = parse_vec3("--arm YAW,SHOULDER,ELBOW", text);
        f.pose = scene::RobotArmPose{a.x, a.y, a.z};
    } else if (flag == "--animation") {
        const std::string text = args.value(flag);
        if (text.empty()) throw UsageError("--animation needs a number or a name");
        f.animation = {};
        if (text.find_first_not_of("0123456789") == std::string::npos)
            // Beyond nine digits no scene has that many: the index is refused as out of range.
            f.animation.index = std::stoul(text.size() > 9 ? std::string("999999999") : text);
        else
            f.animation.name = text;
    } else if (flag == "--time") {
        const float seconds = parse_float(flag, args.value(flag));
        if (seconds < 0.0f)
            throw UsageError("--time must not be negative (seconds from the start)");
        f.time = seconds;
    } else if (flag == "--set") {
        const std::string text = args.value(flag);
        f.sets.push_back(parse_set(flag, text));
        f.set_texts.push_back(text);
    } else {
        return false;
    }
    return true;
}

scene::PoseOverride parse_set(const std::string& flag, const std::string& text) {
    const std::string usage =
        " (expected PATH.translate=X,Y,Z, PATH.rotate=AX,AY,AZ,DEG, PATH.scale=X,Y,Z or "
        "PATH.matrix=m00,...,m33)";
    const std::size_t equals = text.rfind('=');
    const std::size_t dot = equals == std::string::npos ? equals : text.rfind('.', equals);
    if (dot == std::string::npos || dot == 0)
        throw UsageError(flag + ": '" + text + "' names no node and property" + usage);
    scene::PoseOverride pose;
    pose.path = text.substr(0, dot);
    const std::string property = text.substr(dot + 1, equals - dot - 1);
    const std::string values = text.substr(equals + 1);
    const std::string where = flag + " " + text.substr(0, equals);
    // Numbers separated by commas, exactly `n` of them.
    const auto numbers = [&](std::size_t n, const char* form) {
        std::vector<float> out;
        std::size_t start = 0;
        for (;;) {
            const std::size_t comma = values.find(',', start);
            out.push_back(parse_float(where, values.substr(start, comma - start)));
            if (comma == std::string::npos) break;
            start = comma + 1;
            if (out.size() > n) break;
        }
        if (out.size() != n)
            throw UsageError(where + ": expected " + form + ", got '" + values + "'");
        return out;
    };
    if (property == "translate" || property == "scale") {
        const std::vector<float> v = numbers(3, "X,Y,Z");
        pose.property =
            property == "translate" ? scene::PoseProperty::translate : scene::PoseProperty::scale;
        pose.vector = glm::vec3(v[0], v[1], v[2]);
    } else if (property == "rotate") {
        const std::vector<float> v = numbers(4, "AX,AY,AZ,DEG (an axis and an angle in degrees)");
        if (v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f)
            throw UsageError(where + ": the rotation axis must not be 0,0,0");
        pose.property = scene::PoseProperty::rotate;
        pose.axis_angle = glm::vec4(v[0], v[1], v[2], v[3]);
    } else if (property == "matrix") {
        const std::vector<float> v = numbers(16, "16 numbers, row-major (m00,m01,...,m33)");
        if (v[12] != 0.0f || v[13] != 0.0f || v[14] != 0.0f || v[15] != 1.0f)
            throw UsageError(where + ": the last row (m30,m31,m32,m33) must be 0,0,0,1");
        pose.property = scene::PoseProperty::matrix;
        for (int row = 0; row < 4; ++row)
            for (int column = 0; column < 4; ++column)
                pose.matrix[column][row] = v[std::size_t(row * 4 + column)];
    } else {
        throw UsageError(flag + ": unknown property '" + property + "' in '" + text +
                         "' (translate, rotate, scale or matrix)");
    }
    return pose;
}

void set_scene_path(const std::string& arg, SceneFlags& f) {
    if (f.scene_path)
        throw UsageError("more than one scene given ('" + f.scene_path->string() + "' and '" + arg +
                         "')");
    f.scene_path = arg;
}

void check_scene_flags(const SceneFlags& f) {
    if (f.pose && f.scene_path)
        throw UsageError("--arm applies to the built-in scene only, not to a scene file");
    if (f.gltf_scene && !f.scene_path)
        throw UsageError("--scene applies to glTF files, not to the built-in scene");
}

namespace {

// --camera N or NAME: an index into the scene's cameras, or the name of a camera or its node.
const scene::CameraNode& find_camera(const scene::Scene& s, const std::string& which,
                                     const std::string& file) {
    if (s.cameras.empty())
        throw Error(file + ": the scene has no cameras (--camera " + which + ")");
    if (!which.empty() && which.find_first_not_of("0123456789") == std::string::npos) {
        const std::size_t i = std::stoul(which.size() > 9 ? std::string("999999999") : which);
        if (i >= s.cameras.size())
            throw Error(file + ": --camera " + which + ": the scene has " +
                        std::to_string(s.cameras.size()) + " cameras");
        return s.cameras[i];
    }
    for (const scene::CameraNode& c : s.cameras)
        if (c.name == which || s.nodes[c.node].name == which) return c;
    throw Error(file + ": no camera named '" + which + "'");
}

}  // namespace

namespace {
std::uint64_t image_memory_for(int width, int height, int samples, int panels) {
    // Panels side by side: each panel's own image, then the composed one and its PNG.
    if (panels <= 0) return 0;  // no image is made (info)
    const std::uint64_t one = raster::image_memory(width, height, samples);
    if (panels == 1) return one;
    return one * std::uint64_t(panels) +
           std::uint64_t(width) * std::uint64_t(height) * 3u * std::uint64_t(panels);
}

}  // namespace

namespace {

// Size, shading and background: the flags, else the scene file's, else `base`; a camera that
// asks for an aspect ratio gets it when no size was given.
raster::RenderOptions image_options(const SceneFlags& f, const raster::RenderOptions& base,
                                    const scene::Scene& s, const scene::CameraNode* camera_node) {
    raster::RenderOptions o = base;
    const scene::RenderDefaults& d = s.defaults;
    o.width = f.width.value_or(d.width.value_or(base.width));
    o.height = f.height.value_or(d.height.value_or(base.height));
    o.shading = f.shading.value_or(d.shading.value_or(base.shading));
    o.background = f.background.value_or(d.background.value_or(base.background));
    o.texture_interpolation = f.texture_interpolation.value_or(base.texture_interpolation);
    if (camera_node && camera_node->aspect && !f.height && !d.height && *camera_node->aspect > 0.0f)
        o.height = std::clamp(int(std::lround(float(o.width) / *camera_node->aspect)), 1,
                              raster::kMaxImageDimension);
    return o;
}

std::string scene_name(const SceneFlags& f) {
    return f.scene_path ? f.scene_path->string() : "built-in scene";
}

}  // namespace

void pose_scene(scene::Scene& s, const SceneFlags& f, double seconds) {
    const std::string file = scene_name(f);
    try {
        scene::animate(s, f.animation, seconds);
    } catch (const scene::PoseError& e) {
        const std::string flag = f.animation.index
                                     ? "--animation " + std::to_string(*f.animation.index)
                                 : f.animation.name ? "--animation " + *f.animation.name
                                                    : "--time " + std::to_string(seconds);
        throw UsageError(flag + ": " + compose(in_file(e.place(), file), e.problem()));
    } catch (const Error& e) {
        throw Error(in_file(e.place(), file), e.problem());
    }
    if (f.pose && !f.scene_path) scene::pose_robot_arm(s, *f.pose);
    for (std::size_t i = 0; i < f.sets.size(); ++i) {
        try {
            scene::apply_pose(s, f.sets[i]);
        } catch (const scene::PoseError& e) {
            throw UsageError("--set " + f.set_texts[i] + ": " +
                             compose(in_file(e.place(), file), e.problem()));
        }
    }
}

void flatten_again(const SceneFlags& f, PreparedScene& p) {
    using Clock = std::chrono::steady_clock;
    const std::string file = scene_name(f);
    const auto flatten_start = Clock::now();
    try {
        scene::apply_skins_and_morphs(p.scene, p.flatten_memory);
        p.flat =
            scene::flatten(p.scene, scene::FlattenOptions{p.flatten_memory, f.normal_transform});
    } catch (const Error& e) {
        // flatten() names the scene "scene"; the user knows it by its file.
        Place place = e.place();
        std::string problem = e.problem();
        // The form that carries its place in the text: "scene: what".
        if (place.empty() && problem.starts_with("scene: ")) {
            place.file = "scene";
            problem.erase(0, 7);
        }
        if (place.file == "scene") place.file.clear();
        throw Error(in_file(place, file), problem);
    }
    p.flatten_ms = std::chrono::duration<double, std::milli>(Clock::now() - flatten_start).count();
    p.normal_transform = f.normal_transform;
    p.flattened_materials = p.flat.soup.materials;
}

PreparedScene load_and_flatten(const SceneFlags& f, const raster::RenderOptions& base, int panels) {
    using Clock = std::chrono::steady_clock;
    const auto ms_since = [](Clock::time_point t) {
        return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    };
    PreparedScene p;
    const auto load_start = Clock::now();
    const std::string file = scene_name(f);
    if (f.scene_path && scene::is_builtin_scene(f.scene_path->string())) {
        p.scene = scene::make_builtin_scene(f.scene_path->string());
    } else if (f.scene_path) {
        // The scene's textures count against --memory-limit as they are decoded.
        raster::TextureCache textures(f.memory_limit.value_or(0));
        p.scene = scene::load_scene(*f.scene_path, scene::LoadOptions{f.gltf_scene}, &p.warnings,
                                    &textures);
        // Mip chains are built here, once, so that a frame only samples them (and the load time
        // reports them, apart from the frames).
        for (const raster::Material& m : p.scene.materials)
            if (m.base_color_texture && raster::uses_mipmaps(m.base_color_texture.sampler.min))
                m.base_color_texture.texture->levels();
    } else {
        p.scene = scene::make_default_scene(f.pose.value_or(scene::RobotArmPose{}));
    }
    // Deformation replaces the meshes it moves: what a sequence poses again is the scene as
    // loaded.
    if (!p.scene.animations.empty() && scene::has_skins_or_morphs(p.scene)) p.source = p.scene;
    pose_scene(p.scene, f, f.time.value_or(0.0));
    p.load_ms = ms_since(load_start);

    const scene::CameraNode* camera_node =
        f.camera_node ? &find_camera(p.scene, *f.camera_node, file) : nullptr;
    p.options = image_options(f, base, p.scene, camera_node);

    // The image first, before anything is allocated for the scene: all of it must fit.
    const std::uint64_t limit = baryon::resolve_memory_limit(f.memory_limit.value_or(0));
    p.options.memory_limit = limit;
    const std::uint64_t image_bytes =
        image_memory_for(p.options.width, p.options.height, p.options.samples, panels);
    if (image_bytes > limit) {
        const std::string size = std::to_string(p.options.width) + "x" +
                                 std::to_string(p.options.height) +
                                 (panels > 1 ? " (" + std::to_string(panels) + " panels)" : "");
        const std::string need = " needs about " + baryon::format_bytes(image_bytes) +
                                 " of memory, more than the limit of " +
                                 baryon::format_bytes(limit) + " (--memory-limit)";
        if (f.width) throw UsageError("--size " + size + need);
        throw Error(file + ": the image size " + size + " it asks for" + need);
    }
    p.flatten_memory = limit - image_bytes;
    flatten_again(f, p);
    return p;
}

void set_view(const SceneFlags& f, const raster::RenderOptions& base, PreparedScene& p,
              const raster::Bounds* framing) {
    const std::string file = scene_name(f);
    const scene::CameraNode* camera_node =
        f.camera_node ? &find_camera(p.scene, *f.camera_node, file) : nullptr;
    const std::uint64_t limit = p.options.memory_limit;
    p.options = image_options(f, base, p.scene, camera_node);
    p.options.memory_limit = limit;
    p.flat.soup.materials = p.flattened_materials;
    f.materials.apply(p.flat.soup.materials);

    p.lighting = p.scene.lighting.value_or(raster::Lighting::default_lighting());
    if (!f.lights.empty()) p.lighting.lights = f.lights;
    if (f.ambient) p.lighting.ambient = glm::vec3(*f.ambient);

    const raster::Bounds box = framing ? *framing : raster::bounds(p.flat.soup);
    std::optional<raster::Camera> scene_camera = p.scene.camera;
    if (camera_node) scene_camera = scene::camera_from_node(p.scene, *camera_node, box.lo, box.hi);
    const float aspect = float(p.options.width) / float(p.options.height);
    p.camera = raster::choose_camera(scene_camera, box.lo, box.hi, aspect, f.camera);
}

PreparedScene prepare(const SceneFlags& f, const raster::RenderOptions& base, int panels) {
    PreparedScene p = load_and_flatten(f, base, panels);
    set_view(f, base, p);
    return p;
}

}  // namespace baryon::cli
