#include "cli/frames.h"

#include <cmath>

#include "cli/args.h"

namespace baryon::cli {

namespace {

// A whole number of digits only (no sign, no spaces), at most kMaxFrameNumber.
std::int64_t parse_count(const std::string& flag, const std::string& what, const std::string& text,
                         const std::string& whole) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
        throw UsageError(flag + ": " + what + " must be a whole number >= 0, got '" + text +
                         "' in '" + whole + "'");
    if (text.size() > 9 || std::stoll(text) > kMaxFrameNumber)
        throw UsageError(flag + ": " + what + " " + text + " is past the last frame number " +
                         std::to_string(kMaxFrameNumber));
    return std::stoll(text);
}

void check_count(const std::string& flag, const FrameRange& range) {
    if (range.count() > kMaxFrames)
        throw UsageError(flag + ": " + std::to_string(range.count()) + " frames, more than " +
                         std::to_string(kMaxFrames));
}

}  // namespace

FrameRange parse_frame_range(const std::string& flag, const std::string& text) {
    const std::vector<std::string> parts = split(text, ':');
    if (parts.size() < 2 || parts.size() > 3)
        throw UsageError(flag + ": expected START:END or START:END:STEP, got '" + text + "'");
    FrameRange range;
    range.start = parse_count(flag, "START", parts[0], text);
    range.end = parse_count(flag, "END", parts[1], text);
    if (parts.size() == 3) range.step = parse_count(flag, "STEP", parts[2], text);
    if (range.end < range.start)
        throw UsageError(flag + ": END must not be before START, got '" + text + "'");
    if (range.step < 1) throw UsageError(flag + ": STEP must be at least 1, got '" + text + "'");
    check_count(flag, range);
    return range;
}

TimeRange parse_time_range(const std::string& flag, const std::string& text) {
    const std::vector<std::string> parts = split(text, ':');
    if (parts.size() != 2)
        throw UsageError(flag + ": expected T0:T1 (seconds), got '" + text + "'");
    const TimeRange range{parse_float(flag, parts[0]), parse_float(flag, parts[1])};
    if (range.start < 0.0 || range.end < range.start)
        throw UsageError(flag + ": " + text + " is not 0 <= T0 <= T1");
    return range;
}

double parse_fps(const std::string& flag, const std::string& text) {
    const double fps = parse_float(flag, text);
    if (!(fps >= kMinFps && fps <= kMaxFps))
        throw UsageError(flag + " must be between 0.001 and 1000 frames per second, got '" + text +
                         "'");
    return fps;
}

FrameRange frames_in(const TimeRange& range, double fps, const std::string& flag) {
    // A millionth of a frame of slack, so that 0.5 s at 30 fps is frame 15 although
    // 0.5 * 30 may come out a hair off.
    constexpr double kSlack = 1e-6;
    const double first = std::ceil(range.start * fps - kSlack);
    const double last = std::floor(range.end * fps + kSlack);
    if (last > double(kMaxFrameNumber))
        throw UsageError(flag + ": frame " + std::to_string(last) +
                         " is past the last frame number " + std::to_string(kMaxFrameNumber));
    if (first > last)
        throw UsageError(flag + ": no frame of " + std::to_string(fps) +
                         " per second falls between " + std::to_string(range.start) + " and " +
                         std::to_string(range.end) + " seconds");
    const FrameRange frames{std::int64_t(first), std::int64_t(last), 1};
    check_count(flag, frames);
    return frames;
}

std::vector<Frame> list_frames(const FrameRange& range, double fps) {
    std::vector<Frame> frames;
    frames.reserve(std::size_t(range.count()));
    for (std::int64_t n = range.start; n <= range.end; n += range.step)
        frames.push_back(Frame{n, double(n) / fps});
    return frames;
}

std::vector<double> evenly_spaced(const TimeRange& range, int count) {
    std::vector<double> times;
    for (int i = 0; i < count; ++i)
        times.push_back(count == 1 ? range.start
                                   : range.start + (range.end - range.start) * i / (count - 1));
    return times;
}

FramePattern::FramePattern(const std::string& flag, std::string pattern)
    : pattern_(std::move(pattern)) {
    const auto fail = [&](const std::string& why) {
        throw UsageError(flag + " " + pattern_ + ": " + why +
                         "; a frame sequence's name needs exactly one %d (as frame_%04d.png), "
                         "and %% for a '%' in the name");
    };
    int conversions = 0;
    std::string* text = &before_;
    for (std::size_t i = 0; i < pattern_.size(); ++i) {
        if (pattern_[i] != '%') {
            *text += pattern_[i];
            continue;
        }
        if (i + 1 < pattern_.size() && pattern_[i + 1] == '%') {
            *text += '%';
            ++i;
            continue;
        }
        const std::size_t start = i++;
        for (; i < pattern_.size() && (pattern_[i] == '0' || pattern_[i] == '-'); ++i)
            (pattern_[i] == '0' ? zero_pad_ : left_) = true;
        std::size_t digits = i;
        while (i < pattern_.size() && std::isdigit(static_cast<unsigned char>(pattern_[i]))) ++i;
        if (i - digits > 2)
            fail("the width in " + pattern_.substr(start, i - start) + " is too large");
        if (i > digits) width_ = std::stoi(pattern_.substr(digits, i - digits));
        if (i >= pattern_.size() || pattern_[i] != 'd') {
            std::string conversion =
                "'";  // appended: GCC 12 warns falsely (-Wrestrict) about "'" + s
            conversion += pattern_.substr(start, i + 1 - start);
            fail(conversion + "' is not a %d conversion");
        }
        if (++conversions > 1) fail("more than one %d");
        text = &after_;
    }
    if (conversions == 0) fail("no %d");
}

std::filesystem::path FramePattern::path(std::int64_t number) const {
    std::string digits = std::to_string(number);
    if (int(digits.size()) < width_) {
        const std::size_t pad = std::size_t(width_) - digits.size();
        // printf: '-' wins over '0', and pads on the right with spaces.
        if (left_)
            digits.append(pad, ' ');
        else
            digits.insert(0, pad, zero_pad_ ? '0' : ' ');
    }
    return before_ + digits + after_;
}

bool looks_like_pattern(const std::string& text) {
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '%') continue;
        if (i + 1 < text.size() && text[i + 1] == '%') {
            ++i;
            continue;
        }
        return true;
    }
    return false;
}

bool is_frame_pattern(const std::string& text) {
    try {
        FramePattern("-o", text);
        return true;
    } catch (const UsageError&) {
        return false;
    }
}

}  // namespace baryon::cli
