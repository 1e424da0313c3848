#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "raster/compare.h"
#include "raster/error.h"
#include "raster/panels.h"
#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/load.h"

namespace baryon::cli {

const char* const kRenderHelp = R"(usage: baryon render [SCENE] [options]

Renders SCENE (a Wavefront .obj file) to a PNG. Without SCENE, renders the built-in robot arm
scene. Colours are linear components in 0..1.

  -o, --output FILE       PNG to write (default: render.png); written whole or not at all
  --size WxH              image size in pixels (default: 800x600)
  --shading MODE          flat | gouraud | phong | unlit (default: phong), or a teaching view:
                          barycentric (alpha, beta, gamma as R, G, B), normal (world-space
                          rendering normal as RGB), depth (linear depth as grey, near = white)
  --wireframe             draw triangle edges over any mode, about one pixel wide
  --wireframe-color R,G,B colour of the wireframe (default: 0,0,0)
  --compare-shading M,M.. render the same view in each listed mode, side by side in one
                          labelled image (each panel --size)
  --reference GOLDEN.png  compare the render with GOLDEN.png; when they differ, write the
                          difference image beside the output (OUT.diff.png) and exit 1
  --reference-threshold T largest channel difference (0..1) a pixel may have and still match
                          (default: 2/255)
  --eye X,Y,Z             camera position (default: the scene's camera, or one that frames it)
  --target X,Y,Z          point the camera looks at
  --up X,Y,Z              camera up direction (default: 0,1,0)
  --fov DEG               vertical field of view in degrees (default: 45)
  --near N, --far F       clipping distances (default: fitted around the scene)
  --orthographic          orthographic instead of perspective projection
  --light X,Y,Z           a white directional light, given as the direction towards it in
                          world space; repeat for more lights (default: the scene's lights, or
                          one light towards 0.4,0.8,0.45)
  --ambient A             ambient light intensity (default: 0.15, or the scene's)
  --color R,G,B           base colour for every material
  --specular S            specular strength for every material
  --shininess N           Blinn-Phong exponent for every material
  --background R,G,B      background colour (default: 0.08,0.09,0.11)
  --cull-backfaces        skip triangles seen from behind (off by default)
  --arm YAW,SHOULDER,ELBOW  joint angles in degrees for the built-in robot arm
  --threads N             worker threads (default: all cores); the image is the same for any N
  --stats                 print triangle counts and the time of each stage to stderr

Exit status: 0 on success, 1 on bad input (unreadable or invalid scene, unwritable output),
2 on bad usage.
)";

namespace {

struct RenderRequest {
    std::optional<std::filesystem::path> scene_path;
    std::filesystem::path output = "render.png";
    raster::RenderOptions options;
    raster::CameraOverrides camera;
    raster::MaterialOverrides materials;
    std::vector<raster::DirectionalLight> lights;
    std::optional<float> ambient;
    std::optional<scene::RobotArmPose> pose;
    std::vector<raster::ShadingMode> compare_shading;
    std::optional<std::filesystem::path> reference;
    float reference_threshold = 2.0f / 255.0f;
    bool help = false;
    bool stats = false;
};

raster::ShadingMode parse_mode(const std::string& flag, const std::string& name) {
    const auto parsed = raster::parse_shading_mode(name);
    if (!parsed)
        throw UsageError(flag + ": unknown mode '" + name +
                         "' (flat, gouraud, phong, unlit, barycentric, normal, depth)");
    return *parsed;
}

float non_negative(const std::string& flag, float v) {
    if (v < 0.0f) throw UsageError(flag + " must not be negative");
    return v;
}

RenderRequest parse_render_args(const std::vector<std::string>& argv) {
    RenderRequest r;
    Args args(argv);
    while (!args.done()) {
        const std::string flag = args.next();
        if (flag == "-h" || flag == "--help") {
            r.help = true;
        } else if (flag == "-o" || flag == "--output") {
            r.output = args.value(flag);
            if (r.output.empty()) throw UsageError(flag + " needs a file name");
        } else if (flag == "--size") {
            parse_size(flag, args.value(flag), raster::kMaxImageDimension, r.options.width,
                       r.options.height);
        } else if (flag == "--shading") {
            r.options.shading = parse_mode(flag, args.value(flag));
        } else if (flag == "--wireframe") {
            args.no_value(flag);
            r.options.wireframe = true;
        } else if (flag == "--wireframe-color") {
            r.options.wireframe_color = parse_vec3(flag, args.value(flag));
        } else if (flag == "--compare-shading") {
            std::string list = args.value(flag);
            r.compare_shading.clear();
            for (std::size_t start = 0;;) {
                const std::size_t comma = list.find(',', start);
                r.compare_shading.push_back(parse_mode(flag, list.substr(start, comma - start)));
                if (comma == std::string::npos) break;
                start = comma + 1;
            }
            if (r.compare_shading.size() > 16) throw UsageError(flag + ": at most 16 modes");
        } else if (flag == "--reference") {
            r.reference = args.value(flag);
        } else if (flag == "--reference-threshold") {
            r.reference_threshold = parse_float(flag, args.value(flag));
            if (r.reference_threshold < 0.0f || r.reference_threshold > 1.0f)
                throw UsageError(flag + " must be between 0 and 1");
        } else if (flag == "--eye") {
            r.camera.eye = parse_vec3(flag, args.value(flag));
        } else if (flag == "--target") {
            r.camera.target = parse_vec3(flag, args.value(flag));
        } else if (flag == "--up") {
            r.camera.up = parse_vec3(flag, args.value(flag));
        } else if (flag == "--fov") {
            const float fov = parse_float(flag, args.value(flag));
            if (!(fov > 0.0f && fov < 180.0f))
                throw UsageError("--fov must be between 0 and 180 degrees");
            r.camera.fov_y_degrees = fov;
        } else if (flag == "--near") {
            r.camera.near = parse_float(flag, args.value(flag));
        } else if (flag == "--far") {
            r.camera.far = parse_float(flag, args.value(flag));
        } else if (flag == "--orthographic") {
            args.no_value(flag);
            r.camera.projection = raster::Projection::orthographic;
        } else if (flag == "--light") {
            const glm::vec3 d = parse_vec3(flag, args.value(flag));
            if (d == glm::vec3(0.0f)) throw UsageError("--light: direction must not be 0,0,0");
            r.lights.push_back({d, glm::vec3(1.0f)});
        } else if (flag == "--ambient") {
            r.ambient = non_negative(flag, parse_float(flag, args.value(flag)));
        } else if (flag == "--color") {
            r.materials.base_color = parse_vec3(flag, args.value(flag));
        } else if (flag == "--specular") {
            r.materials.specular = non_negative(flag, parse_float(flag, args.value(flag)));
        } else if (flag == "--shininess") {
            r.materials.shininess = non_negative(flag, parse_float(flag, args.value(flag)));
        } else if (flag == "--background") {
            r.options.background = parse_vec3(flag, args.value(flag));
        } else if (flag == "--cull-backfaces") {
            args.no_value(flag);
            r.options.cull_backfaces = true;
        } else if (flag == "--arm") {
            const glm::vec3 a = parse_vec3(flag, args.value(flag));
            r.pose = scene::RobotArmPose{a.x, a.y, a.z};
        } else if (flag == "--threads") {
            r.options.threads = parse_int(flag, args.value(flag));
            if (r.options.threads < 1 || r.options.threads > 256)
                throw UsageError("--threads must be between 1 and 256");
        } else if (flag == "--stats") {
            args.no_value(flag);
            r.stats = true;
        } else if (!flag.empty() && flag[0] == '-') {
            throw UsageError("render: unknown option '" + flag + "' (see baryon render --help)");
        } else if (r.scene_path) {
            throw UsageError("render: more than one scene given ('" + r.scene_path->string() +
                             "' and '" + flag + "')");
        } else {
            r.scene_path = flag;
        }
    }
    if (r.pose && r.scene_path)
        throw UsageError("--arm applies to the built-in scene only, not to a scene file");
    if (!r.compare_shading.empty()) {
        const std::int64_t width =
            std::int64_t(r.options.width) * std::int64_t(r.compare_shading.size());
        if (width > raster::kMaxImageDimension)
            throw UsageError("--compare-shading: " + std::to_string(r.compare_shading.size()) +
                             " panels of width " + std::to_string(r.options.width) +
                             " exceed the image limit of " +
                             std::to_string(raster::kMaxImageDimension) + " pixels");
    }
    return r;
}

// The golden check of `--reference`: 0 when the render matches, 1 (with the difference image
// written beside the output) when it does not.
int check_reference(const raster::Image& image, const std::filesystem::path& golden,
                    float threshold, const std::filesystem::path& output) {
    const raster::Image expected = raster::read_png(golden);
    const raster::ImageDifference d = raster::compare(expected, image, threshold);
    if (raster::within(d, raster::Tolerance{threshold, {}, {}})) return 0;
    std::filesystem::path diff = output;
    diff.replace_extension(".diff.png");
    raster::write_png(raster::difference_image(expected, image, threshold), diff);
    std::fprintf(stderr,
                 "baryon: %s differs from %s: %zu pixels (%.3f%%) over %.4f, largest difference "
                 "%.4f, PSNR %.2f dB; difference image: %s\n",
                 output.c_str(), golden.c_str(), d.bad_pixels, 100.0 * d.bad_fraction, threshold,
                 d.max_difference, d.psnr_db, diff.c_str());
    return 1;
}

}  // namespace

int render_command(const std::vector<std::string>& argv) {
    const RenderRequest r = parse_render_args(argv);
    if (r.help) {
        std::cout << kRenderHelp;
        return 0;
    }

    using Clock = std::chrono::steady_clock;
    const auto since = [](Clock::time_point t) {
        return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    };
    const auto load_start = Clock::now();
    std::vector<std::string> warnings;
    scene::Scene scene;
    if (r.scene_path) {
        std::error_code ec;
        if (std::filesystem::exists(r.output, ec) &&
            std::filesystem::equivalent(*r.scene_path, r.output, ec))
            throw Error(r.output.string() + ": refusing to write the output over the input");
        scene = scene::load_scene(*r.scene_path, &warnings);
    } else {
        scene = scene::make_default_scene(r.pose.value_or(scene::RobotArmPose{}));
    }
    for (const std::string& w : warnings) std::cerr << "baryon: warning: " << w << '\n';

    const double load_ms = since(load_start);
    const auto flatten_start = Clock::now();
    scene::Flattened flat = scene::flatten(scene);
    const double flatten_ms = since(flatten_start);
    r.materials.apply(flat.soup.materials);

    raster::Lighting lighting = scene.lighting.value_or(raster::Lighting::default_lighting());
    if (!r.lights.empty()) lighting.lights = r.lights;
    if (r.ambient) lighting.ambient = glm::vec3(*r.ambient);

    const raster::Bounds box = raster::bounds(flat.soup);
    const float aspect = float(r.options.width) / float(r.options.height);
    const raster::Camera camera =
        raster::choose_camera(scene.camera, box.lo, box.hi, aspect, r.camera);

    raster::Renderer renderer(r.options.threads);
    raster::Image image;
    if (r.compare_shading.empty()) {
        renderer.render(flat.soup, camera, lighting, r.options, image);
    } else {
        std::vector<raster::Image> panels(r.compare_shading.size());
        std::vector<std::string> labels;
        raster::RenderOptions options = r.options;
        for (std::size_t i = 0; i < panels.size(); ++i) {
            options.shading = r.compare_shading[i];
            renderer.render(flat.soup, camera, lighting, options, panels[i]);
            labels.push_back(raster::to_string(options.shading));
        }
        image = raster::compose_panels(panels, labels, int(panels.size()));
    }
    const auto png_start = Clock::now();
    raster::write_png(image, r.output);
    if (r.stats) {
        const raster::FrameStats& f = renderer.stats();
        std::fprintf(stderr,
                     "baryon: %zu triangles (%zu set up), %dx%d %s, %d threads: load %.1f ms, "
                     "flatten %.1f ms, render %.1f ms (vertex %.1f, setup %.1f, raster+shade "
                     "%.1f), png %.1f ms\n",
                     f.input_triangles, f.raster_triangles, r.options.width, r.options.height,
                     raster::to_string(r.options.shading), renderer.threads(), load_ms, flatten_ms,
                     f.total_ms, f.vertex_ms, f.setup_ms, f.raster_shade_ms, since(png_start));
    }
    if (r.reference) return check_reference(image, *r.reference, r.reference_threshold, r.output);
    return 0;
}

}  // namespace baryon::cli
