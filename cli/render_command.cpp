#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/compare_flag.h"
#include "cli/overlay_flags.h"
#include "cli/scene_flags.h"
#include "cli/sequence.h"
#include "core/error.h"
#include "core/memory.h"
#include "raster/compare.h"
#include "raster/crosscheck.h"
#include "raster/panels.h"
#include "raster/rasterizer.h"
#include "raster/samples.h"
#include "raster/zoom_view.h"
#include "scenegraph/builtin_scenes.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"

namespace baryon::cli {

const char* const kRenderHelp = R"(usage: baryon render [SCENE] [options]

Renders SCENE (.obj, .gltf, .glb, or a Baryon .json scene) to a PNG. Without SCENE, renders the
built-in robot arm scene. A colour is R,G,B, linear components in 0..1, or #rrggbb (or #rgb),
sRGB as a colour picker gives it (quote it in a shell, '#ff8000', or write --color=#ff8000).

  -o, --output FILE       PNG to write (default: render.png); written whole or not at all
  --png-level N           PNG compression, 0 (none) to 9 (smallest, slowest); default 2, the
                          fastest on rendered images
  --shading MODE          flat | gouraud | phong | unlit (default: phong, or the scene file's),
                          or a teaching view: barycentric (alpha, beta, gamma as R, G, B),
                          normal (world-space rendering normal as RGB), depth (linear depth as
                          grey, near = white), uv (texture coordinates' fractional parts as
                          R, G), mip-level (the texture level sampled: blue 0, cyan 1, green 2,
                          yellow 3, red 4, magenta 5+)
  --depth-range NEAR,FAR  the depth view's grey ramp, linear in view depth (distance from the
                          eye along the viewing axis): white at NEAR, black at FAR, clamped
                          outside; 0 <= NEAR < FAR (default: the nearest and farthest visible
                          depth)
  --background R,G,B      background colour, or #rrggbb (default: 0.08,0.09,0.11, or the scene
                          file's)
  --samples N             samples per pixel: 1, 2, 4, 8 or 16 (default: 1), at the standard
                          positions; each visible triangle is shaded once per pixel and the
                          samples averaged in linear light (multisample anti-aliasing)
  --color-space S         how colour is written: srgb or linear (default: srgb for the lit
                          modes and unlit, linear for the teaching views)
  --wireframe             draw triangle edges over any mode, about one pixel wide
  --wireframe-color R,G,B colour of the wireframe, or #rrggbb (default: 0,0,0)
  --compare FLAG=V1,V2,.. render the same view once per value of one render flag and put the
                          panels side by side in one image, each labelled FLAG=VALUE (each
                          panel --size), e.g. normal-transform=direction,inverse-transpose,
                          shading=flat,gouraud,phong, renderer=raster,raycast, fov=30,60,
                          background=0,0,0,1,1,1 (a value of X,Y,Z takes three numbers);
                          a switch as wireframe=off,on. Every flag of this help but -o,
                          --size, the --compare, --reference, --crosscheck, --threads,
                          --stats and --memory-limit flags can be compared; each panel is
                          the command line with --FLAG VALUE in place of the flag's own uses
  --compare-shading M,M.. short for --compare shading=M,M,..; panels labelled with the mode only
  --zoom N                magnify the rendered image N times (1..64), each pixel an N x N
                          block, so single pixels and the edge rules show on a slide
                          (overlays are magnified with it; captions and panel labels are set
                          afterwards, at the magnified size)
  --zoom X,Y,W,H[@SCALE]  the coverage test magnified: pixels [X, X+W) x [Y, Y+H) of the render,
                          each SCALE x SCALE screen pixels (4..256; default: about 1024 across
                          the larger side), with the pixel grid, the pixel centres, every sample
                          as a dot (filled: covered, hollow: not) and the triangle edges where
                          the rasterizer snapped them; -o writes this view (a comma tells the
                          two forms of --zoom apart)
  --zoom-panel            with --zoom X,Y,W,H: the whole render with the rectangle outlined, and
                          the zoom view beside it
  --reference GOLDEN.png  compare the render with GOLDEN.png; when they differ, write the
                          difference image beside the output (OUT.diff.png) and exit 1
  --reference-threshold T largest channel difference (0..1) a pixel may have and still match
                          (default: 2/255)
  --renderer NAME         raster (default) or raycast: one ray per sample position (the
                          pixel centre at --samples 1) through the same camera, shaded and
                          resolved by the same code
  --crosscheck            render with both renderers (at --samples) and report, per sample,
                          whether they see the same triangle; -o writes the disagreement
                          image, each pixel its worst sample (black: background, grey: agree,
                          orange: other triangle of the same object, blue: only one sees
                          something, red: other object); exit 1 below the threshold
  --crosscheck-threshold F  the fraction of covered samples that must agree (default: 0.999)
  --cull-backfaces        skip triangles seen from behind (off by default)
  --threads N             threads rendering and encoding PNG (default: all cores); the
                          image and the file are the same for any N
  --stats                 print triangle counts and the time of each stage to stderr
)"
                                "%SCENE_FLAGS%"
                                "%OVERLAY_FLAGS%"
                                "%SEQUENCE_FLAGS%"
                                R"(
Exit status: 0 on success, 1 on bad input (unreadable or invalid scene, unwritable output,
an image that differs from --reference, no font for text), 2 on bad usage.
)";

namespace {

struct RenderRequest {
    SceneFlags scene;
    std::filesystem::path output = "render.png";
    int png_level = raster::kDefaultPngLevel;  // --png-level
    raster::RenderOptions options;       // threads, culling, wireframe; the rest comes from `scene`
    std::optional<std::string> compare;  // "FLAG=V1,V2,..." of --compare (or --compare-shading)
    bool compare_labels_values = false;  // --compare-shading: a panel is labelled "flat", not
                                         // "shading=flat"
    std::vector<ArgSpan> spans;          // what each argument was taken as, for --compare
    // The arguments that decide what is loaded and flattened (the scene, and the scene flags
    // that are not view flags): command lines with the same key share one prepared scene.
    std::vector<std::string> scene_key;
    OverlayFlags decorations;  // overlays, labels, captions
    SequenceFlags sequence;    // frames over time, moving pictures, the filmstrip
    std::optional<std::filesystem::path> reference;
    float reference_threshold = 2.0f / 255.0f;
    bool raycast = false;
    bool crosscheck = false;
    double crosscheck_threshold = 0.999;
    bool help = false;
    bool stats = false;
    int zoom = 1;
    std::optional<raster::ZoomRequest> zoom_view;  // --zoom X,Y,W,H[@SCALE]
    bool zoom_panel = false;
};

// --zoom X,Y,W,H[@SCALE]: four integers and an optional scale (checked against the image once
// its size is known).
raster::ZoomRequest parse_zoom_view(const std::string& flag, const std::string& text) {
    const std::size_t at = text.find('@');
    const std::string rect = text.substr(0, at);
    std::vector<int> numbers;
    for (std::size_t start = 0;;) {
        const std::size_t comma = rect.find(',', start);
        numbers.push_back(parse_int(flag, rect.substr(start, comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (numbers.size() != 4)
        throw UsageError(flag + ": expected N or X,Y,W,H[@SCALE], got '" + text + "'");
    raster::ZoomRequest request;
    request.rect = {numbers[0], numbers[1], numbers[2], numbers[3]};
    if (at != std::string::npos) {
        request.scale = parse_int(flag, text.substr(at + 1));
        if (request.scale < raster::kMinZoomScale || request.scale > raster::kMaxZoomScale)
            throw UsageError(flag + ": SCALE must be between " +
                             std::to_string(raster::kMinZoomScale) + " and " +
                             std::to_string(raster::kMaxZoomScale) + ", got '" + text + "'");
    }
    if (request.rect.width < 1 || request.rect.height < 1)
        throw UsageError(flag + ": the rectangle " + rect + " is empty (W and H must be >= 1)");
    if (request.rect.x < 0 || request.rect.y < 0)
        throw UsageError(flag + ": the rectangle " + rect + " starts outside the image");
    return request;
}

// --depth-range NEAR,FAR: two finite view depths, 0 <= NEAR < FAR.
raster::DepthRange parse_depth_range(const std::string& flag, const std::string& text) {
    const std::size_t comma = text.find(',');
    if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
        throw UsageError(flag + ": expected NEAR,FAR, got '" + text + "'");
    const raster::DepthRange range{parse_float(flag, text.substr(0, comma)),
                                   parse_float(flag, text.substr(comma + 1))};
    if (range.near < 0.0f || !(range.far > range.near))
        throw UsageError(flag + ": " + text + " is not 0 <= NEAR < FAR");
    return range;
}

// Takes `flag` (and its value) from `args` into `r`; true when it is a scene flag (or the scene).
bool parse_render_flag(const std::string& flag, Args& args, RenderRequest& r);

// The scene flags that only choose how the loaded, flattened scene is seen: panels that differ
// in nothing else share one load and flatten.
const char* const kViewFlags[] = {"--camera",     "--size",        "--eye",
                                  "--target",     "--up",          "--fov",
                                  "--near",       "--far",         "--orthographic",
                                  "--light",      "--ambient",     "--color",
                                  "--specular",   "--shininess",   "--shading",
                                  "--background", "--perspective", "--texture-interpolation"};

bool is_view_flag(const std::string& flag) {
    for (const char* view : kViewFlags)
        if (flag == view) return true;
    return false;
}

RenderRequest parse_render_args(const std::vector<std::string>& argv) {
    RenderRequest r;
    Args args(argv);
    while (!args.done()) {
        const std::size_t first = args.position();
        const std::string flag = args.next();
        const bool scene_flag = parse_render_flag(flag, args, r);
        const bool positional = flag.empty() || flag[0] != '-';
        r.spans.push_back(
            ArgSpan{positional ? std::string() : flag, first, args.position() - first});
        if (scene_flag && !is_view_flag(flag))
            r.scene_key.insert(r.scene_key.end(), argv.begin() + std::ptrdiff_t(first),
                               argv.begin() + std::ptrdiff_t(args.position()));
    }
    check_scene_flags(r.scene);
    if (r.crosscheck && (r.compare || r.reference))
        throw UsageError("--crosscheck writes its own image: not with --compare or --reference");
    if (r.crosscheck && (r.decorations.draws_overlay() || r.decorations.needs_font()))
        throw UsageError(
            "--crosscheck writes its own image: not with overlays, labels or captions");
    if (r.options.cull_backfaces && (r.raycast || r.crosscheck))
        throw UsageError("--cull-backfaces applies to the rasterizer only");
    if (r.zoom_panel && !r.zoom_view) throw UsageError("--zoom-panel needs --zoom X,Y,W,H");
    if (r.zoom_view && (r.compare || r.crosscheck))
        throw UsageError("--zoom X,Y,W,H writes its own image: not with --compare or --crosscheck");
    if (is_sequence(r.sequence, r.output)) {
        if (r.compare || r.crosscheck || r.reference)
            throw UsageError(
                "a sequence (--frames, --time-range, --filmstrip, a %d or moving -o) is not "
                "rendered with --compare, --crosscheck or --reference");
        if (r.scene.time)
            throw UsageError(
                "--time renders one moment: a sequence takes --frames or --time-range");
        check_sequence_flags(r.sequence, r.output);
    }
    return r;
}

bool parse_render_flag(const std::string& flag, Args& args, RenderRequest& r) {
    if (parse_scene_flag(flag, args, r.scene)) return true;
    if (parse_overlay_flag(flag, args, r.decorations)) return false;
    if (parse_sequence_flag(flag, args, r.sequence)) return false;
    if (flag == "-h" || flag == "--help") {
        r.help = true;
    } else if (flag == "-o" || flag == "--output") {
        r.output = args.value(flag);
        if (r.output.empty()) throw UsageError(flag + " needs a file name");
    } else if (flag == "--png-level") {
        r.png_level = parse_int(flag, args.value(flag));
        if (r.png_level < 0 || r.png_level > raster::kMaxPngLevel)
            throw UsageError("--png-level must be a whole number from 0 to " +
                             std::to_string(raster::kMaxPngLevel));
    } else if (flag == "--samples") {
        r.options.samples = parse_int(flag, args.value(flag));
        if (!raster::is_sample_count(r.options.samples))
            throw UsageError("--samples must be 1, 2, 4, 8 or 16");
    } else if (flag == "--color-space") {
        const std::string name = args.value(flag);
        r.options.color_space = raster::parse_color_space(name);
        if (!r.options.color_space)
            throw UsageError("--color-space: unknown colour space '" + name + "' (srgb, linear)");
    } else if (flag == "--wireframe") {
        args.no_value(flag);
        r.options.wireframe = true;
    } else if (flag == "--wireframe-color") {
        r.options.wireframe_color = parse_color(flag, args.value(flag));
    } else if (flag == "--zoom") {
        const std::string value = args.value(flag);
        if (value.find(',') != std::string::npos) {
            r.zoom_view = parse_zoom_view(flag, value);
            r.zoom = 1;
        } else {
            r.zoom = parse_int(flag, value);
            if (r.zoom < 1 || r.zoom > 64) throw UsageError("--zoom must be between 1 and 64");
            r.zoom_view.reset();
        }
    } else if (flag == "--zoom-panel") {
        args.no_value(flag);
        r.zoom_panel = true;
    } else if (flag == "--depth-range") {
        r.options.depth_range = parse_depth_range(flag, args.value(flag));
    } else if (flag == "--compare" || flag == "--compare-shading") {
        const std::string value = args.value(flag);
        if (r.compare) throw UsageError(flag + ": give one --compare or --compare-shading");
        r.compare_labels_values = flag == "--compare-shading";
        r.compare = r.compare_labels_values ? "shading=" + value : value;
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
        return true;
    }
    return false;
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

// The image as written: magnified by --zoom, which must keep it within the image limit and,
// beside the image it magnifies, within the memory limit.
raster::Image zoomed(raster::Image image, int zoom, std::uint64_t memory_limit) {
    if (zoom <= 1) return image;
    const std::int64_t w = std::int64_t(image.width) * zoom, h = std::int64_t(image.height) * zoom;
    if (w > raster::kMaxImageDimension || h > raster::kMaxImageDimension ||
        raster::image_memory(image.width, image.height) * std::uint64_t(1 + zoom * zoom) >
            baryon::resolve_memory_limit(memory_limit))
        throw UsageError("--zoom " + std::to_string(zoom) + ": the magnified image (" +
                         std::to_string(w) + "x" + std::to_string(h) +
                         ") is larger than the image limit of " +
                         std::to_string(raster::kMaxImageDimension) +
                         " pixels a side or than the memory limit (--memory-limit)");
    return raster::magnify(image, zoom);
}

// The zoom view's rectangle inside the render, and the view (and panel) within the image limit
// and, with the render they are made from, within the memory limit: exit 2 before rendering.
void check_zoom_view(const RenderRequest& r, const raster::RenderOptions& o,
                     const raster::Font& font) {
    const raster::ZoomRequest& zoom = *r.zoom_view;
    try {
        raster::check_zoom_request(zoom, o.width, o.height);
    } catch (const Error& e) {
        throw UsageError(std::string("--") + e.what());
    }
    const glm::ivec2 view = raster::zoom_layout(zoom, font).size;
    const glm::ivec2 out = r.zoom_panel ? raster::zoom_panel_size(o.width, o.height, view) : view;
    const std::string what = std::string(r.zoom_panel ? "panel" : "zoom view") + " (" +
                             std::to_string(out.x) + "x" + std::to_string(out.y) + ")";
    if (out.x > raster::kMaxImageDimension || out.y > raster::kMaxImageDimension)
        throw UsageError("--zoom: the " + what + " is larger than the image limit of " +
                         std::to_string(raster::kMaxImageDimension) +
                         " pixels a side; zoom into a smaller rectangle or give a smaller @SCALE");
    // The views are plain RGB images, beside the render's own buffers.
    const auto rgb = [](const glm::ivec2& size) { return std::uint64_t(size.x) * size.y * 3; };
    const std::uint64_t memory = raster::image_memory(o.width, o.height, o.samples) + rgb(view) +
                                 (r.zoom_panel ? rgb(out) : 0);
    const std::uint64_t limit = baryon::resolve_memory_limit(o.memory_limit);
    if (memory > limit)
        throw UsageError("--zoom: the " + what + " and the render need about " +
                         baryon::format_bytes(memory) + ", more than the memory limit of " +
                         baryon::format_bytes(limit) + " (--memory-limit)");
}

// --crosscheck: both renderers at the options' samples per pixel, then the per-sample
// comparison; the disagreement image is the output.
int run_crosscheck(const PreparedScene& p, raster::Renderer& renderer, const RenderRequest& r,
                   raster::PngOutput& output) {
    raster::Image raster_image, ray_image;
    renderer.render(p.flat.soup, p.camera, p.lighting, p.options, raster_image);
    const scene::RaycastScene rays(p.scene, p.normal_transform);
    for (const scene::SkippedInstance& s : rays.skipped())
        std::cerr << "baryon: warning: ray caster skips " << path_string(p.scene, s.path) << ": "
                  << s.reason << '\n';
    raster::VisibilityBuffer ray_visibility;
    scene::render_raycast(rays, p.flat, p.camera, p.lighting, p.options, ray_image, ray_visibility);
    const raster::Crosscheck c =
        raster::crosscheck(renderer.visibility(), ray_visibility, p.flat.soup, p.camera);
    output.commit(zoomed(c.disagreement, r.zoom, p.options.memory_limit));
    const bool pass = c.agreement >= r.crosscheck_threshold;
    // Counts are of samples; at one sample per pixel they are pixels, and say so.
    const std::string counted =
        c.samples == 1 ? "pixels" : "samples (" + std::to_string(c.samples) + " per pixel)";
    std::printf(
        "crosscheck: %zu covered %s; same triangle %.4f%% (%zu), same object %.4f%% (%zu); "
        "largest depth difference %.6g; %s (threshold %.4f%%); disagreement image: %s\n",
        c.covered, counted.c_str(), 100.0 * c.agreement, c.same_triangle,
        100.0 * c.object_agreement, c.same_object, c.max_depth_difference,
        pass ? "agree" : "DISAGREE", 100.0 * r.crosscheck_threshold, r.output.c_str());
    return pass ? 0 : 1;
}

// What renders a prepared scene: the rasterizer, and the ray caster, built on first use for the
// scene it was built from.
struct Renderers {
    explicit Renderers(int threads) : raster(threads) {}
    raster::Renderer raster;
    std::optional<scene::RaycastScene> rays;
    raster::VisibilityBuffer ray_visibility;
};

// One image of one command line's view of a prepared scene: what `render` writes, and what each
// `--compare` panel is, overlays included (drawn with this render's visibility buffer, which
// the rasterizer keeps only for them).
void render_view(const RenderRequest& r, const PreparedScene& p, Renderers& renderers,
                 const PanelDecorations& decorations, raster::Image& into) {
    const scene::OverlayRequest overlay = resolve_overlay(r.decorations, p.scene);
    if ((r.raycast || !overlay.rays.empty()) && !renderers.rays)
        renderers.rays.emplace(p.scene, p.normal_transform);
    if (r.raycast) {
        scene::render_raycast(*renderers.rays, p.flat, p.camera, p.lighting, p.options, into,
                              renderers.ray_visibility);
    } else {
        renderers.raster.set_keep_visibility(needs_visibility(r.decorations) ||
                                             r.zoom_view.has_value());
        renderers.raster.render(p.flat.soup, p.camera, p.lighting, p.options, into);
    }
    const raster::VisibilityBuffer& visibility =
        r.raycast ? renderers.ray_visibility : renderers.raster.visibility();
    decorations.draw(into, r.decorations, overlay, visibility, p.scene, p.flat, p.camera,
                     renderers.rays ? &*renderers.rays : nullptr);
    if (r.zoom_view) {
        raster::ZoomRequest zoom = *r.zoom_view;
        zoom.snapped_edges = !r.raycast;  // the ray caster tests the unsnapped triangle
        const raster::Image view =
            raster::zoom_view(into, visibility, p.flat.soup, p.camera, zoom, *decorations.font());
        into = r.zoom_panel ? raster::zoom_panel(into, zoom.rect, view) : view;
        return;
    }
    // Magnified before any caption or panel label is set, so that text stays sharp.
    into = zoomed(std::move(into), r.zoom, p.options.memory_limit);
}

// One --compare panel: its own parsed command line and its label.
struct Panel {
    RenderRequest request;
    std::string label;
};

// The render flags a panel may vary: every flag of the help text but the ones that name files,
// choose what is compared or only change how the run reports.
std::vector<std::string> comparable_flags() {
    static const char* const kNot[] = {
        "-h", "--help", "-o", "--output", "--compare", "--compare-shading", "--reference",
        "--reference-threshold", "--crosscheck", "--crosscheck-threshold", "--threads", "--stats",
        "--memory-limit", "--size", "--zoom", "--zoom-panel", "--png-level",
        // Text under the image is the whole command's.
        "--caption", "--compare-captions", "--font", "--font-size",
        // A comparison is one image, never a sequence.
        "--frames", "--time-range", "--fps", "--filmstrip", "--resume", "--progress", "--quiet"};
    std::vector<std::string> flags;
    for (const std::string& flag : flags_in_help(render_help()))
        if (flag.rfind("--", 0) == 0 &&
            std::find(std::begin(kNot), std::end(kNot), flag) == std::end(kNot))
            flags.push_back(flag);
    return flags;
}

// --compare: one panel per value, each the command line with that value, parsed as any
// command line is. Empty without --compare.
std::vector<Panel> plan_panels(const std::vector<std::string>& argv, const RenderRequest& r) {
    if (!r.compare) return {};
    const SpanParser spans = [](const std::vector<std::string>& a) {
        return parse_render_args(a).spans;
    };
    std::vector<Panel> panels;
    for (PanelArgs& args : expand_compare(argv, *r.compare, comparable_flags(),
                                          {"--compare", "--compare-shading"}, spans)) {
        RenderRequest panel = parse_render_args(args.argv);
        // --compare-shading labels a panel with its mode alone, as it always has.
        std::string label = r.compare_labels_values && panel.scene.shading
                                ? raster::to_string(*panel.scene.shading)
                                : args.flag.substr(2) + "=" + args.value;
        panels.push_back(Panel{std::move(panel), std::move(label)});
    }
    return panels;
}

// Renders every panel, loading and flattening the scene again only where a panel's scene flags
// differ from the one before, and puts them side by side.
raster::Image render_panels(const std::vector<Panel>& panels, std::optional<PreparedScene>& p,
                            std::optional<Renderers>& renderers,
                            const PanelDecorations& decorations) {
    const int count = int(panels.size());
    std::vector<raster::Image> images(panels.size());
    std::vector<std::string> labels;
    const std::vector<std::string>* loaded_key = nullptr;
    std::vector<std::string> warned;  // each warning once, however often the scene is loaded
    for (std::size_t i = 0; i < panels.size(); ++i) {
        const RenderRequest& panel = panels[i].request;
        if (!loaded_key || *loaded_key != panel.scene_key) {
            if (renderers) renderers->rays.reset();  // it refers to the scene about to go
            p.reset();
            p = load_and_flatten(panel.scene, panel.options, count);
            for (const std::string& w : p->warnings)
                if (std::find(warned.begin(), warned.end(), w) == warned.end()) {
                    std::cerr << "baryon: warning: " << w << '\n';
                    warned.push_back(w);
                }
            loaded_key = &panel.scene_key;
            if (!renderers) {
                renderers.emplace(p->options.threads);
                renderers->raster.set_keep_visibility(false);
            }
        }
        set_view(panel.scene, panel.options, *p);
        const raster::RenderOptions& o = p->options;
        if (std::int64_t(o.width) * panel.zoom * count + 2 * (count + 1) >
            raster::kMaxImageDimension)
            throw UsageError("--compare: " + std::to_string(count) + " panels of width " +
                             std::to_string(o.width) + " exceed the image limit of " +
                             std::to_string(raster::kMaxImageDimension) + " pixels");
        if (i > 0 &&
            (o.width * panel.zoom != images[0].width || o.height * panel.zoom != images[0].height))
            throw UsageError("--compare: the panels differ in size (" +
                             std::to_string(images[0].width) + "x" +
                             std::to_string(images[0].height) + " and " + std::to_string(o.width) +
                             "x" + std::to_string(o.height) + "); give --size");
        render_view(panel, *p, *renderers, decorations, images[i]);
        labels.push_back(panels[i].label);
    }
    images = decorations.caption_panels(std::move(images));
    return raster::compose_panels(images, labels, count);
}

// A sequence of frames (cli/sequence.h): the render command's renderers and view, lent to the
// sequence driver, which poses the scene at each frame's time.
int render_sequence(const RenderRequest& r, const std::vector<std::string>& argv,
                    const PanelDecorations& decorations) {
    std::optional<Renderers> renderers;
    SequenceHooks hooks;
    hooks.pose = [&](scene::Scene& s, double seconds) { pose_scene(s, r.scene, seconds); };
    hooks.duration = [&](const scene::Scene& s) {
        return scene::animation_duration(s, r.scene.animation);
    };
    hooks.render = [&](const PreparedScene& p, raster::Image& image) {
        if (!renderers) renderers.emplace(p.options.threads);
        // The ray caster holds the world transforms of the pose it was built for.
        renderers->rays.reset();
        if (r.zoom_view) check_zoom_view(r, p.options, *decorations.font());
        render_view(r, p, *renderers, decorations, image);
    };
    return run_sequence(
        SequenceRequest{r.sequence, r.output, r.scene, r.options, argv, r.png_level}, decorations,
        hooks);
}

}  // namespace

std::string render_help() {
    std::string help = kRenderHelp;
    help.replace(help.find("%SCENE_FLAGS%"), 13, kSceneFlagsHelp);
    help.replace(help.find("%OVERLAY_FLAGS%"), 15, kOverlayFlagsHelp);
    help.replace(help.find("%SEQUENCE_FLAGS%"), 16, kSequenceFlagsHelp);
    return help;
}

int render_command(const std::vector<std::string>& argv) {
    const RenderRequest r = parse_render_args(argv);
    if (r.help) {
        std::cout << render_help();
        return 0;
    }
    const std::vector<Panel> panels = plan_panels(argv, r);
    // Never over an input: the scene, the golden, or (for the difference image) either of them.
    std::vector<std::filesystem::path> inputs;
    if (r.scene.scene_path && !scene::is_builtin_scene(r.scene.scene_path->string()))
        inputs.push_back(*r.scene.scene_path);
    if (r.reference) inputs.push_back(*r.reference);
    refuse_overwrite(r.output, inputs, "the output");
    if (r.reference)
        refuse_overwrite(reference_diff_path(r.output), inputs, "the difference image");
    check_overlay_flags(r.decorations, std::max<std::size_t>(1, panels.size()), !panels.empty());
    // The font before anything is written: without one, text cannot be drawn (exit 1).
    bool needs_font = r.decorations.needs_font() || r.zoom_view.has_value() ||
                      r.sequence.filmstrip.has_value();  // the panels' times
    for (const Panel& panel : panels) needs_font |= panel.request.decorations.needs_font();
    const PanelDecorations decorations(r.decorations, std::max<std::size_t>(1, panels.size()),
                                       needs_font);
    if (is_sequence(r.sequence, r.output)) return render_sequence(r, argv, decorations);
    // The output's temporary file is made now, so that an unwritable or missing folder is
    // reported before the render, and a render that is interrupted leaves nothing behind.
    raster::PngOutput output(r.output, r.png_level, r.options.threads);
    std::optional<PreparedScene> p;
    std::optional<Renderers> renderers;
    raster::Image image;
    if (panels.empty()) {
        p = prepare(r.scene, r.options);
        for (const std::string& w : p->warnings) std::cerr << "baryon: warning: " << w << '\n';
        if (r.zoom_view) check_zoom_view(r, p->options, *decorations.font());
        renderers.emplace(p->options.threads);
        // The frame's visibility buffer is only read by the cross-check.
        renderers->raster.set_keep_visibility(r.crosscheck);
        if (r.crosscheck) return run_crosscheck(*p, renderers->raster, r, output);
        render_view(r, *p, *renderers, decorations, image);
    } else {
        image = render_panels(panels, p, renderers, decorations);
    }
    image = decorations.caption_image(std::move(image));
    using Clock = std::chrono::steady_clock;
    const auto png_start = Clock::now();
    output.commit(image);
    if (r.stats) {
        const raster::FrameStats& f = renderers->raster.stats();
        const raster::RenderOptions& options = p->options;
        std::fprintf(stderr,
                     "baryon: %zu triangles (%zu set up), %dx%d %s, %d threads: load %.1f ms, "
                     "flatten %.1f ms, render %.1f ms (vertex %.1f, setup %.1f, raster+shade "
                     "%.1f), png %.1f ms\n",
                     f.input_triangles, f.raster_triangles, options.width, options.height,
                     raster::to_string(options.shading), renderers->raster.threads(), p->load_ms,
                     p->flatten_ms, f.total_ms, f.vertex_ms, f.setup_ms, f.raster_shade_ms,
                     std::chrono::duration<double, std::milli>(Clock::now() - png_start).count());
    }
    if (r.reference) return check_reference(image, *r.reference, r.reference_threshold, r.output);
    return 0;
}

}  // namespace baryon::cli
