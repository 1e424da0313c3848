#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/overlay_flags.h"
#include "cli/scene_flags.h"
#include "raster/compare.h"
#include "raster/crosscheck.h"
#include "raster/error.h"
#include "raster/panels.h"
#include "raster/rasterizer.h"
#include "scenegraph/builtin_scenes.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"

namespace baryon::cli {

const char* const kRenderHelp = R"(usage: baryon render [SCENE] [options]

Renders SCENE (.obj, .gltf, .glb, or a Baryon .json scene) to a PNG. Without SCENE, renders the
built-in robot arm scene. Colours are linear components in 0..1.

  -o, --output FILE       PNG to write (default: render.png); written whole or not at all
  --shading MODE          flat | gouraud | phong | unlit (default: phong, or the scene file's),
                          or a teaching view: barycentric (alpha, beta, gamma as R, G, B),
                          normal (world-space rendering normal as RGB), depth (linear depth as
                          grey, near = white)
  --background R,G,B      background colour (default: 0.08,0.09,0.11, or the scene file's)
  --wireframe             draw triangle edges over any mode, about one pixel wide
  --wireframe-color R,G,B colour of the wireframe (default: 0,0,0)
  --compare-shading M,M.. render the same view in each listed mode, side by side in one
                          labelled image (each panel --size)
  --reference GOLDEN.png  compare the render with GOLDEN.png; when they differ, write the
                          difference image beside the output (OUT.diff.png) and exit 1
  --reference-threshold T largest channel difference (0..1) a pixel may have and still match
                          (default: 2/255)
  --renderer NAME         raster (default) or raycast: one ray per pixel centre through the
                          same camera, shaded by the same code
  --crosscheck            render with both renderers and report, per pixel, whether they see
                          the same triangle; -o writes the disagreement image (grey: agree,
                          orange: other triangle of the same object, red: other object, blue:
                          only one sees something); exit 1 below the threshold
  --crosscheck-threshold F  the fraction of covered pixels that must agree (default: 0.999)
  --cull-backfaces        skip triangles seen from behind (off by default)
  --threads N             worker threads (default: all cores); the image is the same for any N
  --stats                 print triangle counts and the time of each stage to stderr
)"
                                "%SCENE_FLAGS%"
                                "%OVERLAY_FLAGS%"
                                R"(
Exit status: 0 on success, 1 on bad input (unreadable or invalid scene, unwritable output,
an image that differs from --reference, no font for text), 2 on bad usage.
)";

namespace {

struct RenderRequest {
    SceneFlags scene;
    std::filesystem::path output = "render.png";
    raster::RenderOptions options;  // threads, culling, wireframe; the rest comes from `scene`
    OverlayFlags decorations;       // overlays, labels, captions
    std::vector<raster::ShadingMode> compare_shading;
    std::optional<std::filesystem::path> reference;
    float reference_threshold = 2.0f / 255.0f;
    bool raycast = false;
    bool crosscheck = false;
    double crosscheck_threshold = 0.999;
    bool help = false;
    bool stats = false;
};

RenderRequest parse_render_args(const std::vector<std::string>& argv) {
    RenderRequest r;
    Args args(argv);
    while (!args.done()) {
        const std::string flag = args.next();
        if (parse_scene_flag(flag, args, r.scene)) continue;
        if (parse_overlay_flag(flag, args, r.decorations)) continue;
        if (flag == "-h" || flag == "--help") {
            r.help = true;
        } else if (flag == "-o" || flag == "--output") {
            r.output = args.value(flag);
            if (r.output.empty()) throw UsageError(flag + " needs a file name");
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
        } else if (flag == "--renderer") {
            const std::string name = args.value(flag);
            if (name != "raster" && name != "raycast")
                throw UsageError("--renderer: unknown renderer '" + name + "' (raster, raycast)");
            r.raycast = name == "raycast";
        } else if (flag == "--crosscheck") {
            args.no_value(flag);
            r.crosscheck = true;
        } else if (flag == "--crosscheck-threshold") {
            r.crosscheck_threshold = parse_float(flag, args.value(flag));
            if (r.crosscheck_threshold < 0.0 || r.crosscheck_threshold > 1.0)
                throw UsageError(flag + " must be between 0 and 1");
        } else if (flag == "--cull-backfaces") {
            args.no_value(flag);
            r.options.cull_backfaces = true;
        } else if (flag == "--threads") {
            r.options.threads = parse_int(flag, args.value(flag));
            if (r.options.threads < 1 || r.options.threads > 256)
                throw UsageError("--threads must be between 1 and 256");
        } else if (flag == "--stats") {
            args.no_value(flag);
            r.stats = true;
        } else if (!flag.empty() && flag[0] == '-') {
            throw UsageError("render: unknown option '" + flag + "' (see baryon render --help)");
        } else {
            set_scene_path(flag, r.scene);
        }
    }
    check_scene_flags(r.scene);
    if (r.crosscheck && (!r.compare_shading.empty() || r.reference))
        throw UsageError(
            "--crosscheck writes its own image: not with --compare-shading or --reference");
    if (r.crosscheck && (r.decorations.draws_overlay() || r.decorations.needs_font()))
        throw UsageError(
            "--crosscheck writes its own image: not with overlays, labels or captions");
    check_overlay_flags(r.decorations, std::max<std::size_t>(1, r.compare_shading.size()),
                        !r.compare_shading.empty());
    if (r.options.cull_backfaces && (r.raycast || r.crosscheck))
        throw UsageError("--cull-backfaces applies to the rasterizer only");
    return r;
}

// Where --reference writes the difference image: OUT.diff.png beside OUT.png.
std::filesystem::path reference_diff_path(const std::filesystem::path& output) {
    std::filesystem::path diff = output;
    diff.replace_extension(".diff.png");
    return diff;
}

// Throws when `output` names one of `inputs` (the same file by any path, or the same path).
void refuse_overwrite(const std::filesystem::path& output,
                      const std::vector<std::filesystem::path>& inputs, const std::string& what) {
    for (const std::filesystem::path& input : inputs) {
        std::error_code ec;
        if (output.lexically_normal() == input.lexically_normal() ||
            (std::filesystem::exists(output, ec) && std::filesystem::equivalent(input, output, ec)))
            throw Error(output.string() + ": refusing to write " + what + " over the input " +
                        input.string());
    }
}

// The golden check of `--reference`: 0 when the render matches, 1 (with the difference image
// written beside the output) when it does not.
int check_reference(const raster::Image& image, const std::filesystem::path& golden,
                    float threshold, const std::filesystem::path& output) {
    const raster::Image expected = raster::read_png(golden);
    const raster::ImageDifference d = raster::compare(expected, image, threshold);
    if (raster::within(d, raster::Tolerance{threshold, {}, {}})) return 0;
    const std::filesystem::path diff = reference_diff_path(output);
    raster::write_png(raster::difference_image(expected, image, threshold), diff);
    std::fprintf(stderr,
                 "baryon: %s differs from %s: %zu pixels (%.3f%%) over %.4f, largest difference "
                 "%.4f, PSNR %.2f dB; difference image: %s\n",
                 output.c_str(), golden.c_str(), d.bad_pixels, 100.0 * d.bad_fraction, threshold,
                 d.max_difference, d.psnr_db, diff.c_str());
    return 1;
}

// --crosscheck: both renderers, then the per-pixel comparison; the disagreement image is the
// output.
int run_crosscheck(const PreparedScene& p, raster::Renderer& renderer, const RenderRequest& r,
                   raster::PngOutput& output) {
    raster::Image raster_image, ray_image;
    renderer.render(p.flat.soup, p.camera, p.lighting, p.options, raster_image);
    const scene::RaycastScene rays(p.scene);
    for (const scene::SkippedInstance& s : rays.skipped())
        std::cerr << "baryon: warning: ray caster skips " << path_string(p.scene, s.path) << ": "
                  << s.reason << '\n';
    raster::VisibilityBuffer ray_visibility;
    scene::render_raycast(rays, p.flat, p.camera, p.lighting, p.options, ray_image, ray_visibility);
    const raster::Crosscheck c =
        raster::crosscheck(renderer.visibility(), ray_visibility, p.flat.soup, p.camera);
    output.commit(c.disagreement);
    const bool pass = c.agreement >= r.crosscheck_threshold;
    std::printf(
        "crosscheck: %zu covered pixels; same triangle %.4f%% (%zu), same object %.4f%% (%zu); "
        "largest depth difference %.6g; %s (threshold %.4f%%); disagreement image: %s\n",
        c.covered, 100.0 * c.agreement, c.same_triangle, 100.0 * c.object_agreement, c.same_object,
        c.max_depth_difference, pass ? "agree" : "DISAGREE", 100.0 * r.crosscheck_threshold,
        r.output.c_str());
    return pass ? 0 : 1;
}

}  // namespace

int render_command(const std::vector<std::string>& argv) {
    const RenderRequest r = parse_render_args(argv);
    if (r.help) {
        std::string help = kRenderHelp;
        help.replace(help.find("%SCENE_FLAGS%"), 13, kSceneFlagsHelp);
        help.replace(help.find("%OVERLAY_FLAGS%"), 15, kOverlayFlagsHelp);
        std::cout << help;
        return 0;
    }
    // Never over an input: the scene, the golden, or (for the difference image) either of them.
    std::vector<std::filesystem::path> inputs;
    if (r.scene.scene_path && !scene::is_builtin_scene(r.scene.scene_path->string()))
        inputs.push_back(*r.scene.scene_path);
    if (r.reference) inputs.push_back(*r.reference);
    refuse_overwrite(r.output, inputs, "the output");
    // The font first: without one, text cannot be drawn and nothing is written.
    PanelDecorations decorations(r.decorations, std::max<std::size_t>(1, r.compare_shading.size()));
    if (r.reference)
        refuse_overwrite(reference_diff_path(r.output), inputs, "the difference image");
    // The output's temporary file is made now, so that an unwritable or missing folder is
    // reported before the render, and a render that is interrupted leaves nothing behind.
    raster::PngOutput output(r.output);
    PreparedScene p = prepare(r.scene, r.options, std::max<int>(1, int(r.compare_shading.size())));
    for (const std::string& w : p.warnings) std::cerr << "baryon: warning: " << w << '\n';
    const raster::RenderOptions& options = p.options;
    if (!r.compare_shading.empty() &&
        std::int64_t(options.width) * std::int64_t(r.compare_shading.size()) >
            raster::kMaxImageDimension)
        throw UsageError("--compare-shading: " + std::to_string(r.compare_shading.size()) +
                         " panels of width " + std::to_string(options.width) +
                         " exceed the image limit of " +
                         std::to_string(raster::kMaxImageDimension) + " pixels");

    decorations.resolve(p.scene);

    raster::Renderer renderer(options.threads);
    // The frame's visibility buffer is only read by the cross-check and by depth-tested overlays.
    renderer.set_keep_visibility(r.crosscheck || decorations.needs_visibility());
    raster::Image image;
    std::optional<scene::RaycastScene> rays;
    raster::VisibilityBuffer ray_visibility;
    // Every panel goes through here: rendered by the chosen renderer, then its overlays drawn
    // with that render's visibility buffer. `panel` may differ per panel (a comparison of
    // flattenings); the ray caster is rebuilt when its scene changes.
    const auto render_panel = [&](const PreparedScene& panel, const raster::RenderOptions& o,
                                  raster::Image& into) {
        const bool need_caster = r.raycast || !r.decorations.request.rays.empty();
        if (need_caster && (!rays || &rays->scene() != &panel.scene)) rays.emplace(panel.scene);
        if (r.raycast) {
            scene::render_raycast(*rays, panel.flat, panel.camera, panel.lighting, o, into,
                                  ray_visibility);
        } else {
            renderer.render(panel.flat.soup, panel.camera, panel.lighting, o, into);
        }
        decorations.draw(into, r.raycast ? ray_visibility : renderer.visibility(), panel.scene,
                         panel.flat, panel.camera, rays ? &*rays : nullptr);
    };
    if (r.crosscheck) return run_crosscheck(p, renderer, r, output);
    if (r.compare_shading.empty()) {
        render_panel(p, options, image);
        image = decorations.caption_image(std::move(image));
    } else {
        std::vector<raster::Image> panels(r.compare_shading.size());
        std::vector<std::string> labels;
        raster::RenderOptions panel = options;
        for (std::size_t i = 0; i < panels.size(); ++i) {
            panel.shading = r.compare_shading[i];
            render_panel(p, panel, panels[i]);
            labels.push_back(raster::to_string(panel.shading));
        }
        panels = decorations.caption_panels(std::move(panels));
        image =
            decorations.caption_image(raster::compose_panels(panels, labels, int(panels.size())));
    }
    using Clock = std::chrono::steady_clock;
    const auto png_start = Clock::now();
    output.commit(image);
    if (r.stats) {
        const raster::FrameStats& f = renderer.stats();
        std::fprintf(stderr,
                     "baryon: %zu triangles (%zu set up), %dx%d %s, %d threads: load %.1f ms, "
                     "flatten %.1f ms, render %.1f ms (vertex %.1f, setup %.1f, raster+shade "
                     "%.1f), png %.1f ms\n",
                     f.input_triangles, f.raster_triangles, options.width, options.height,
                     raster::to_string(options.shading), renderer.threads(), p.load_ms,
                     p.flatten_ms, f.total_ms, f.vertex_ms, f.setup_ms, f.raster_shade_ms,
                     std::chrono::duration<double, std::milli>(Clock::now() - png_start).count());
    }
    if (r.reference) return check_reference(image, *r.reference, r.reference_threshold, r.output);
    return 0;
}

}  // namespace baryon::cli
