// `render` over time: a numbered PNG per frame (-o out/frame_%04d.png), a moving picture
// (-o arm.gif, .webp, .mp4, .webm, .mkv) or a filmstrip of evenly spaced poses in one labelled
// PNG (--filmstrip N). The scene is loaded once; each frame poses it at its time, flattens it
// and renders it with the one Renderer the caller's render hook holds, so that the renderer
// allocates nothing after the first frame. Progress goes to stderr (cli/progress.h).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/frames.h"
#include "cli/overlay_flags.h"
#include "cli/progress.h"
#include "cli/scene_flags.h"
#include "raster/image.h"

namespace baryon::cli {

struct SequenceFlags {
    std::optional<FrameRange> frames;                   // --frames START:END[:STEP]
    std::optional<TimeRange> time_range;                // --time-range T0:T1
    std::optional<double> fps;                          // --fps F (default kDefaultFps)
    std::optional<int> filmstrip;                       // --filmstrip N
    bool resume = false;                                // --resume
    ProgressStyle progress = ProgressStyle::automatic;  // --progress STYLE, --quiet
};

constexpr double kDefaultFps = 24.0;
constexpr int kMaxFilmstripPanels = 64;

extern const char* const kSequenceFlagsHelp;

// If `flag` is one of the sequence flags, consumes its value and returns true.
bool parse_sequence_flag(const std::string& flag, Args& args, SequenceFlags& flags);

// Whether the command renders a sequence: a sequence flag, an output of a moving format, or an
// output name that is a frame pattern (one %d).
bool is_sequence(const SequenceFlags& flags, const std::filesystem::path& output);

// The checks that need the output's name (a UsageError, exit 2): a PNG sequence's name has
// exactly one %d and ends in .png; --filmstrip writes one .png; --resume is for PNG sequences.
void check_sequence_flags(const SequenceFlags& flags, const std::filesystem::path& output);

// What the render command lends the sequence: how to pose the loaded scene, how long its
// animation is, and how to render one posed, flattened frame (overlays and --zoom included,
// captions not: the sequence puts them under each frame, or under the filmstrip).
struct SequenceHooks {
    std::function<void(scene::Scene&, double seconds)> pose;
    std::function<double(const scene::Scene&)> duration;  // seconds; 0: no animation
    std::function<void(const PreparedScene&, raster::Image&)> render;
};

struct SequenceRequest {
    SequenceFlags flags;
    std::filesystem::path output;
    SceneFlags scene;
    raster::RenderOptions options;  // threads, culling, samples... as for one render
    std::vector<std::string> argv;  // the render command's arguments, for the resume hint
    int png_level = raster::kDefaultPngLevel;  // PNG frames and the filmstrip
};

// Renders the sequence; the exit status (0), or throws UsageError / baryon::Error. Every file is
// written whole: a PNG frame as it is finished, a moving picture or a filmstrip at the end.
int run_sequence(const SequenceRequest& request, const PanelDecorations& decorations,
                 const SequenceHooks& hooks);

// The render command line that resumes an interrupted sequence: `baryon render ARGS --resume`,
// each argument quoted for a POSIX shell where it needs to be.
std::string resume_command(const std::vector<std::string>& argv);

}  // namespace baryon::cli
