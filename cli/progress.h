// How a frame sequence reports its progress on stderr: a bar redrawn in place when stderr is a
// terminal (frames done of total, frames per second, time left), one line per frame when it is
// not (a log, a pipe), one JSON object per frame for programs (--progress json), or nothing
// (--quiet).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace baryon::cli {

enum class ProgressStyle { automatic, bar, lines, json, none };

// "auto", "bar", "lines", "json" or "none"; a UsageError naming `flag` otherwise.
ProgressStyle parse_progress_style(const std::string& flag, const std::string& text);

class Progress {
  public:
    // `automatic` becomes `bar` when `out` is a terminal and `lines` otherwise.
    Progress(ProgressStyle style, std::int64_t total, std::FILE* out = stderr);
    // A frame is finished: written to `output` (rendered), or found whole there (skipped by
    // --resume, which does not count towards the frame rate).
    void frame_done(std::int64_t number, double seconds, const std::string& output, bool skipped);
    // The last word: the bar's line ended, a summary line for the line-per-frame style.
    void finish();

    ProgressStyle style() const { return style_; }

  private:
    double elapsed() const;
    // Frames rendered per second so far (0 before the first), and the seconds the rest will
    // take at that rate (nothing before the first rendered frame).
    double rate() const;
    std::optional<double> seconds_left() const;
    void draw_bar();
    void write_line(std::int64_t number, double seconds, const std::string& output, bool skipped);
    void write_json(std::int64_t number, double seconds, const std::string& output, bool skipped);

    ProgressStyle style_;
    std::int64_t total_;
    std::FILE* out_;
    std::int64_t done_ = 0, rendered_ = 0, skipped_ = 0;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// "1:05", "12:00:03": seconds as a clock shows them.
std::string format_duration(double seconds);

}  // namespace baryon::cli
