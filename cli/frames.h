// Which frames a sequence renders, the time each shows, and the file each is written to:
// --frames START:END[:STEP] counts as render farms and Blender do (END included: 0:4 is five
// frames), --time-range T0:T1 takes the frames whose times n / fps lie in [T0, T1], and an
// output pattern such as out/frame_%04d.png names frame n by printf's rules for %d.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace baryon::cli {

// The most frames one sequence may have, and the largest frame number.
constexpr std::int64_t kMaxFrames = 1000000;
constexpr std::int64_t kMaxFrameNumber = 999999999;
// The frame rates accepted (frames per second).
constexpr double kMinFps = 0.001, kMaxFps = 1000.0;

struct FrameRange {
    std::int64_t start = 0, end = 0, step = 1;  // 0 <= start <= end, step >= 1

    std::int64_t count() const { return (end - start) / step + 1; }
};

struct TimeRange {
    double start = 0.0, end = 0.0;  // seconds, 0 <= start <= end
};

struct Frame {
    std::int64_t number = 0;
    double seconds = 0.0;  // number / fps
};

// "START:END" or "START:END:STEP", whole numbers, 0 <= START <= END <= kMaxFrameNumber,
// STEP >= 1, at most kMaxFrames frames. Anything else is a UsageError naming `flag`.
FrameRange parse_frame_range(const std::string& flag, const std::string& text);
// "T0:T1", finite seconds, 0 <= T0 <= T1; a UsageError naming `flag` otherwise.
TimeRange parse_time_range(const std::string& flag, const std::string& text);
// A frame rate in [kMinFps, kMaxFps].
double parse_fps(const std::string& flag, const std::string& text);

// The frames n with n / fps in [range.start, range.end] (a time within a millionth of a frame
// of a bound counts as on it); a UsageError naming `flag` when there is none or too many.
FrameRange frames_in(const TimeRange& range, double fps, const std::string& flag);
// Every frame of the range, each with its time.
std::vector<Frame> list_frames(const FrameRange& range, double fps);
// `count` times evenly spaced over the range, both ends included (one: the start).
std::vector<double> evenly_spaced(const TimeRange& range, int count);

// An output name with exactly one %d conversion (printf's flags '0' and '-', and a width, may
// stand between: %d, %4d, %04d), where "%%" stands for "%". Anything else is a UsageError
// naming `flag`: no conversion, two, or one of another kind (%s, %x, %5.2f...).
class FramePattern {
  public:
    FramePattern(const std::string& flag, std::string pattern);
    // The name of frame `number` (>= 0).
    std::filesystem::path path(std::int64_t number) const;
    const std::string& text() const { return pattern_; }

  private:
    std::string pattern_;
    std::string before_, after_;  // with "%%" already made "%"
    int width_ = 0;
    bool zero_pad_ = false, left_ = false;
};

// Whether `text` holds a '%' that is not part of "%%": a name meant as a pattern.
bool looks_like_pattern(const std::string& text);
// Whether `text` is a FramePattern (one %d): without a sequence flag, the name that asks for
// frames; any other name, "100%.png" too, is one file as it always was.
bool is_frame_pattern(const std::string& text);

}  // namespace baryon::cli
