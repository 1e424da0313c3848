// baryon bench: load and flatten once, then render N frames as the renderer really runs (clear,
// every stage, into the image) and report the times. Timing lives here, never in a test.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "cli/scene_flags.h"
#include "raster/rasterizer.h"
#include "raster/samples.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"

namespace baryon::cli {

namespace {

const char* const kBenchHelp =
    R"help(usage: baryon bench SCENE [--size WxH] [--shading MODE] [--frames N] [--threads N]
                    [--samples N] [--color-space srgb|linear] [camera flags as render] [--json]

Loads and flattens SCENE once, renders --frames frames (default 20) at --size (default
1920x1080) with every stage of the renderer, and prints the median, fastest and slowest frame,
million triangles per second, the median time of each stage and its cost per triangle or pixel
(setup_ns_per_triangle, raster_ns_per_triangle, shade_ns_per_pixel), the load and flatten
times, and the peak resident memory, also per triangle over the soup's own arrays
(README.md, "Benchmark", defines each). SCENE is a scene file, or builtin:default,
builtin:sphere:N (a sphere of about N triangles) or builtin:grid:N (N tiny triangles filling
the view).

  --frames N              frames to render (1..10000)
  --renderer NAME         raster (default) or raycast (one ray per pixel centre; the report
                          then adds million rays per second, mrays_per_s, and the BVH build time)
  --threads N             worker threads (default: all cores)
  --samples N             samples per pixel, as render: 1, 2, 4, 8 or 16 (default: 1)
  --color-space NAME      srgb or linear, as render (default: the shading mode's)
  --cull-backfaces        as render
  --json                  print one JSON object
)help"
    "%SCENE_FLAGS%";

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Each frame's stage times, and the per-stage costs derived from them (README, "baryon bench").
struct StageSeries {
    std::vector<double> vertex, setup, raster_shade, raster_cpu, shade_cpu;
    std::vector<double> setup_ns_per_triangle, raster_ns_per_triangle, shade_ns_per_pixel;
    std::size_t raster_triangles = 0;

    void add(const raster::FrameStats& s, int threads, const raster::RenderOptions& o) {
        vertex.push_back(s.vertex_ms);
        setup.push_back(s.setup_ms);
        raster_shade.push_back(s.raster_shade_ms);
        raster_cpu.push_back(s.raster_cpu_ms);
        shade_cpu.push_back(s.shade_cpu_ms);
        raster_triangles = s.raster_triangles;
        const auto per = [](double ms, double count) { return count > 0 ? ms * 1e6 / count : 0.0; };
        setup_ns_per_triangle.push_back(
            per((s.setup_ms - s.vertex_lighting_ms) * threads, double(s.input_triangles)));
        raster_ns_per_triangle.push_back(per(s.raster_cpu_ms, double(s.raster_triangles)));
        shade_ns_per_pixel.push_back(per(s.shade_cpu_ms, double(o.width) * double(o.height)));
    }
    void report(nlohmann::json& out) const {
        out["vertex_ms_median"] = median(vertex);
        out["setup_ms_median"] = median(setup);
        out["raster_shade_ms_median"] = median(raster_shade);
        out["raster_cpu_ms_median"] = median(raster_cpu);
        out["shade_cpu_ms_median"] = median(shade_cpu);
        out["raster_triangles"] = raster_triangles;
        out["setup_ns_per_triangle"] = median(setup_ns_per_triangle);
        out["raster_ns_per_triangle"] = median(raster_ns_per_triangle);
        out["shade_ns_per_pixel"] = median(shade_ns_per_pixel);
    }
};

}  // namespace

int bench_command(const std::vector<std::string>& argv) {
    SceneFlags flags;
    flags.width = 1920;
    flags.height = 1080;
    raster::RenderOptions base;
    int frames = 20;
    bool json = false;
    bool raycast = false;
    Args args(argv);
    while (!args.done()) {
        const std::string flag = args.next();
        if (parse_scene_flag(flag, args, flags)) continue;
        if (flag == "-h" || flag == "--help") {
            std::string help = kBenchHelp;
            help.replace(help.find("%SCENE_FLAGS%"), 13, kSceneFlagsHelp);
            std::cout << help;
            return 0;
        } else if (flag == "--frames") {
            frames = parse_int(flag, args.value(flag));
            if (frames < 1 || frames > 10000) throw UsageError("--frames must be 1..10000");
        } else if (flag == "--threads") {
            base.threads = parse_int(flag, args.value(flag));
            if (base.threads < 1 || base.threads > 256)
                throw UsageError("--threads must be between 1 and 256");
        } else if (flag == "--samples") {
            base.samples = parse_int(flag, args.value(flag));
            if (!raster::is_sample_count(base.samples))
                throw UsageError("--samples must be 1, 2, 4, 8 or 16");
        } else if (flag == "--color-space") {
            const std::string name = args.value(flag);
            base.color_space = raster::parse_color_space(name);
            if (!base.color_space)
                throw UsageError("--color-space: unknown colour space '" + name +
                                 "' (srgb, linear)");
        } else if (flag == "--renderer") {
            const std::string name = args.value(flag);
            if (name != "raster" && name != "raycast")
                throw UsageError("--renderer: unknown renderer '" + name + "' (raster, raycast)");
            raycast = name == "raycast";
        } else if (flag == "--cull-backfaces") {
            args.no_value(flag);
            base.cull_backfaces = true;
        } else if (flag == "--json") {
            args.no_value(flag);
            json = true;
        } else if (!flag.empty() && flag[0] == '-') {
            throw UsageError("bench: unknown option '" + flag + "' (see baryon bench --help)");
        } else {
            set_scene_path(flag, flags);
        }
    }
    check_scene_flags(flags);
    if (!flags.scene_path) throw UsageError("bench: give a SCENE (a file, or builtin:...)");

    const PreparedScene p = prepare(flags, base);
    raster::Renderer renderer(p.options.threads);
    renderer.set_keep_visibility(false);  // as `baryon render` draws: the image only
    raster::Image image;
    std::optional<scene::RaycastScene> rays;
    raster::VisibilityBuffer ray_visibility;
    double bvh_ms = 0.0;
    if (raycast) {
        const auto start = std::chrono::steady_clock::now();
        rays.emplace(p.scene, p.normal_transform);
        bvh_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count();
    }
    std::vector<double> total;
    StageSeries stages;
    for (int i = 0; i < frames; ++i) {
        const auto start = std::chrono::steady_clock::now();
        if (raycast)
            scene::render_raycast(*rays, p.flat, p.camera, p.lighting, p.options, image,
                                  ray_visibility);
        else
            renderer.render(p.flat.soup, p.camera, p.lighting, p.options, image);
        total.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
        if (!raycast) stages.add(renderer.stats(), renderer.threads(), p.options);
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double ms = median(total);
    const std::size_t triangles = p.flat.soup.triangle_count();

    nlohmann::json out;
    out["scene"] = flags.scene_path->string();
    out["triangles"] = triangles;
    out["width"] = p.options.width;
    out["height"] = p.options.height;
    out["shading"] = raster::to_string(p.options.shading);
    out["samples"] = p.options.samples;
    out["color_space"] = raster::to_string(raster::output_color_space(p.options));
    out["renderer"] = raycast ? "raycast" : "raster";
    out["threads"] = renderer.threads();
    out["frames"] = frames;
    out["ms_median"] = ms;
    out["ms_min"] = *std::min_element(total.begin(), total.end());
    out["ms_max"] = *std::max_element(total.begin(), total.end());
    out["mtris_per_s"] = ms > 0 ? double(triangles) / (ms * 1000.0) : 0.0;
    out["load_ms"] = p.load_ms;
    out["flatten_ms"] = p.flatten_ms;
    if (raycast) {
        out["bvh_build_ms"] = bvh_ms;
        out["mrays_per_s"] = double(p.options.width) * p.options.height / (ms * 1000.0);
    } else {
        stages.report(out);
    }
    // ru_maxrss is in KiB. Over the soup's own arrays: the scene as loaded, the renderer's
    // working arrays and bins, the image, and the program itself.
    const double peak_rss = double(usage.ru_maxrss) * 1024.0;
    const double soup_bytes = double(raster::array_bytes(p.flat.soup));
    out["peak_rss_mb"] = peak_rss / double(1 << 20);
    out["soup_mb"] = soup_bytes / double(1 << 20);
    out["peak_bytes_per_triangle"] =
        triangles > 0 ? (peak_rss - soup_bytes) / double(triangles) : 0.0;
    if (json) {
        std::cout << json_text(out, -1) << '\n';
    } else {
        for (const auto& [key, value] : out.items()) std::cout << key << ": " << value << '\n';
    }
    return 0;
}

}  // namespace baryon::cli
