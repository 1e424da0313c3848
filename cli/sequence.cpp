#include "cli/sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "core/output_file.h"
#include "raster/animated_image.h"
#include "raster/caption.h"
#include "raster/limits.h"
#include "raster/panels.h"

namespace baryon::cli {

const char* const kSequenceFlagsHelp =
    R"(
Sequences and moving pictures: frame n shows the scene at time n / FPS seconds.
  --frames START:END[:STEP]  render frames START to END, both included (0:4 is five frames),
                          every STEP-th (default: 1)
  --time-range T0:T1      render the frames whose times lie in [T0, T1] seconds (default, when
                          -o asks for a sequence: the scene's whole animation)
  --fps F                 frames per second (default: 24): the times of the frames, and the
                          speed of a .gif, .webp or video
  -o out/frame_%04d.png   one PNG per frame, named by printf's %d (exactly one %d, with an
                          optional 0 flag and width; %% for a '%'), each written whole
  -o NAME.gif             an animated GIF, looping, one palette for all frames (libimagequant)
  -o NAME.webp            an animated WebP, looping, lossless
  -o NAME.mp4|.webm|.mkv  a video made by the ffmpeg command (Debian: apt-get install ffmpeg)
  --filmstrip N           N poses evenly spaced over the time range in one PNG (-o), each panel
                          captioned with its time (1..64; up to five panels a row)
  --resume                skip the frames whose PNGs are already there and decode
  --progress STYLE        auto (default: a bar on a terminal, else a line per frame), bar,
                          lines, json (one object per frame) or none
  --quiet                 no progress (--progress none)
)";

bool parse_sequence_flag(const std::string& flag, Args& args, SequenceFlags& f) {
    if (flag == "--frames") {
        f.frames = parse_frame_range(flag, args.value(flag));
    } else if (flag == "--time-range") {
        f.time_range = parse_time_range(flag, args.value(flag));
    } else if (flag == "--fps") {
        f.fps = parse_fps(flag, args.value(flag));
    } else if (flag == "--filmstrip") {
        const int n = parse_int(flag, args.value(flag));
        if (n < 1 || n > kMaxFilmstripPanels)
            throw UsageError("--filmstrip must be between 1 and " +
                             std::to_string(kMaxFilmstripPanels) + " panels");
        f.filmstrip = n;
    } else if (flag == "--resume") {
        args.no_value(flag);
        f.resume = true;
    } else if (flag == "--progress") {
        f.progress = parse_progress_style(flag, args.value(flag));
    } else if (flag == "--quiet") {
        args.no_value(flag);
        f.progress = ProgressStyle::none;
    } else {
        return false;
    }
    return true;
}

bool is_sequence(const SequenceFlags& f, const std::filesystem::path& output) {
    return f.frames || f.time_range || f.filmstrip || f.resume || raster::animated_format(output) ||
           is_frame_pattern(output.string());
}

namespace {

bool has_png_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".png";
}

}  // namespace

void check_sequence_flags(const SequenceFlags& f, const std::filesystem::path& output) {
    if (f.frames && f.time_range) throw UsageError("give --frames or --time-range, not both");
    const std::string name = output.string();
    const bool moving = raster::animated_format(output).has_value();
    if (f.filmstrip) {
        if (moving || is_frame_pattern(name) || !has_png_extension(output))
            throw UsageError("--filmstrip writes one PNG: -o NAME.png, got -o " + name);
        if (f.resume) throw UsageError("--resume applies to PNG sequences, not to --filmstrip");
        return;
    }
    if (moving) {
        if (f.resume)
            throw UsageError("--resume applies to PNG sequences (-o frame_%04d.png): a " +
                             output.extension().string() + " is written whole at the end");
        return;
    }
    if (!looks_like_pattern(name))
        throw UsageError("-o " + name +
                         ": a sequence writes a PNG per frame (-o frame_%04d.png), a moving "
                         "picture (.gif, .webp, .mp4, .webm, .mkv) or, with --filmstrip, one PNG");
    const FramePattern pattern("-o", name);  // throws for anything but one %d
    if (!has_png_extension(output))
        throw UsageError("-o " + name + ": frames are written as PNG: end the name in .png");
}

std::string resume_command(const std::vector<std::string>& argv) {
    const auto quote = [](const std::string& a) {
        if (!a.empty() && a.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                              "0123456789_./:=,@%+-") == std::string::npos)
            return a;
        std::string q = "'";
        for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    };
    std::string command = "baryon render";
    bool resumes = false;
    for (const std::string& a : argv) {
        command += ' ';
        command += quote(a);
        resumes |= a == "--resume";
    }
    return resumes ? command : command + " --resume";
}

namespace {

// The times a sequence covers: --time-range, the span of --frames, or the whole animation.
TimeRange time_span(const SequenceFlags& f, double fps, double duration) {
    if (f.time_range) return *f.time_range;
    if (f.frames) return {double(f.frames->start) / fps, double(f.frames->end) / fps};
    if (!(duration > 0.0))
        throw UsageError(
            "the scene has no animation to play: give --frames START:END or --time-range T0:T1");
    return {0.0, duration};
}

std::vector<Frame> frames_of(const SequenceFlags& f, double fps, double duration) {
    if (f.frames) return list_frames(*f.frames, fps);
    return list_frames(frames_in(time_span(f, fps, duration), fps,
                                 f.time_range ? "--time-range" : "the animation"),
                       fps);
}

// What each frame does before it renders: the scene posed at the frame's time, flattened
// again, and seen through the camera that frames the whole sequence alike.
class Poser {
  public:
    Poser(const SequenceRequest& r, const SequenceHooks& hooks, PreparedScene& p)
        : r_(r), hooks_(hooks), p_(p) {}

    void pose(double seconds) {
        if (p_.source) p_.scene = *p_.source;
        hooks_.pose(p_.scene, seconds);
        flatten_again(r_.scene, p_);
        if (framing_) set_view(r_.scene, r_.options, p_, &*framing_);
    }

    // The union of the bounds of the scene posed at up to five of `times`, evenly spaced: a
    // camera chosen from it keeps every pose in view and stays put, where one fitted to each
    // frame would jump as the scene moves.
    void choose_framing(const std::vector<double>& times) {
        constexpr std::size_t kSamples = 5;
        std::optional<raster::Bounds> box;
        const std::size_t n = std::min(kSamples, times.size());
        for (std::size_t i = 0; i < n; ++i) {
            pose(times[n == 1 ? 0 : i * (times.size() - 1) / (n - 1)]);
            if (p_.flat.soup.positions.empty()) continue;
            const raster::Bounds b = raster::bounds(p_.flat.soup);
            box = box ? raster::Bounds{glm::min(box->lo, b.lo), glm::max(box->hi, b.hi)} : b;
        }
        framing_ = box.value_or(raster::Bounds{});
    }

    void render(double seconds, raster::Image& into, const PanelDecorations* decorations) {
        pose(seconds);
        hooks_.render(p_, into);
        if (decorations) into = decorations->caption_image(std::move(into));
    }

  private:
    const SequenceRequest& r_;
    const SequenceHooks& hooks_;
    PreparedScene& p_;
    std::optional<raster::Bounds> framing_;
};

std::vector<double> times_of(const std::vector<Frame>& frames) {
    std::vector<double> times;
    for (const Frame& f : frames) times.push_back(f.seconds);
    return times;
}

// A PNG per frame. Each frame is encoded and written on a thread of its own while the next one
// renders (the renderer's threads and the encoder's then share the cores); the image it reads
// is one of two that take turns, so no frame waits for a buffer and none is allocated anew.
// It pays: 240 frames of the default scene at 1280x720 on two busy cores took 16.4 s with each
// PNG (26 ms to encode) written before the next render, 13.7 s overlapped; the files are the
// same bytes either way.
int run_png_sequence(const SequenceRequest& r, const std::vector<Frame>& frames, Poser& poser,
                     const PanelDecorations& decorations, Progress& progress) {
    const FramePattern pattern("-o", r.output.string());
    struct Pending {
        std::future<void> written;
        Frame frame;
        std::string path;
    };
    std::optional<Pending> pending;
    const auto finish_pending = [&] {
        if (!pending) return;
        pending->written.get();  // rethrows the write's error
        progress.frame_done(pending->frame.number, pending->frame.seconds, pending->path, false);
        pending.reset();
    };
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "..." + string&&.
    std::string note = progress.style() == ProgressStyle::bar ? "\n" : "";
    note += "baryon: interrupted; every frame written so far is whole. To go on:\n  ";
    note += resume_command(r.argv);
    note += '\n';
    set_interrupt_note(note);
    raster::Image images[2];
    int turn = 0;
    for (const Frame& frame : frames) {
        const std::filesystem::path path = pattern.path(frame.number);
        if (r.flags.resume && raster::is_whole_png(path)) {
            finish_pending();
            progress.frame_done(frame.number, frame.seconds, path.string(), true);
            continue;
        }
        // Made before the render, so that a missing folder stops the run before the work.
        auto output = std::make_unique<raster::PngOutput>(path, r.png_level, r.options.threads);
        raster::Image& image = images[turn];
        turn ^= 1;
        poser.render(frame.seconds, image, &decorations);
        finish_pending();
        pending = Pending{std::async(std::launch::async,
                                     [out = std::move(output), &image] { out->commit(image); }),
                          frame, path.string()};
    }
    finish_pending();
    set_interrupt_note("");
    return 0;
}

int run_animated(const SequenceRequest& r, const std::vector<Frame>& frames, double fps,
                 Poser& poser, const PanelDecorations& decorations, Progress& progress,
                 std::uint64_t memory_limit) {
    // Opened first: without ffmpeg, or without the folder, nothing is rendered.
    const std::unique_ptr<raster::AnimatedImageWriter> writer =
        raster::open_animated_output(r.output, raster::AnimationTiming{fps}, memory_limit);
    raster::Image image;
    for (const Frame& frame : frames) {
        poser.render(frame.seconds, image, &decorations);
        writer->add(image);
        progress.frame_done(frame.number, frame.seconds, r.output.string(), false);
    }
    writer->commit();
    return 0;
}

std::string time_caption(double seconds) {
    char text[64];
    std::snprintf(text, sizeof text, "t = %.2f s", seconds);
    return text;
}

int run_filmstrip(const SequenceRequest& r, const std::vector<double>& times, Poser& poser,
                  const PanelDecorations& decorations, const raster::RenderOptions& o,
                  Progress& progress) {
    const int count = int(times.size());
    const int rows = (count + 4) / 5;
    const int columns = (count + rows - 1) / rows;
    if (std::int64_t(o.width) * columns + 2 * (columns + 1) > raster::kMaxImageDimension)
        throw UsageError("--filmstrip: " + std::to_string(columns) + " panels of width " +
                         std::to_string(o.width) + " a row exceed the image limit of " +
                         std::to_string(raster::kMaxImageDimension) + " pixels; give --size");
    raster::PngOutput output(r.output, r.png_level, r.options.threads);
    std::vector<raster::Image> panels(times.size());
    std::vector<std::string> captions;
    for (std::size_t i = 0; i < times.size(); ++i) {
        poser.render(times[i], panels[i], nullptr);
        captions.push_back(time_caption(times[i]));
        progress.frame_done(std::int64_t(i), times[i], r.output.string(), false);
    }
    raster::CaptionStyle style;
    style.text.pixel_height = raster::default_text_height(panels[0].height);
    style.text.halo_radius = std::max(1.5f, style.text.pixel_height / 14.0f);
    panels = raster::add_captions(panels, captions, *decorations.font(), style);
    output.commit(decorations.caption_image(raster::compose_panels(panels, {}, columns)));
    return 0;
}

}  // namespace

int run_sequence(const SequenceRequest& r, const PanelDecorations& decorations,
                 const SequenceHooks& hooks) {
    const SequenceFlags& f = r.flags;
    const double fps = f.fps.value_or(kDefaultFps);
    PreparedScene p = load_and_flatten(r.scene, r.options, f.filmstrip.value_or(1));
    for (const std::string& w : p.warnings) std::cerr << "baryon: warning: " << w << '\n';
    set_view(r.scene, r.options, p);
    const double duration = hooks.duration(p.scene);
    Poser poser(r, hooks, p);
    if (f.filmstrip) {
        const std::vector<double> times = evenly_spaced(time_span(f, fps, duration), *f.filmstrip);
        poser.choose_framing(times);
        Progress progress(f.progress, std::int64_t(times.size()));
        const int status = run_filmstrip(r, times, poser, decorations, p.options, progress);
        progress.finish();
        return status;
    }
    const std::vector<Frame> frames = frames_of(f, fps, duration);
    poser.choose_framing(times_of(frames));
    Progress progress(f.progress, std::int64_t(frames.size()));
    const int status =
        raster::animated_format(r.output)
            ? run_animated(r, frames, fps, poser, decorations, progress, p.options.memory_limit)
            : run_png_sequence(r, frames, poser, decorations, progress);
    progress.finish();
    return status;
}

}  // namespace baryon::cli
