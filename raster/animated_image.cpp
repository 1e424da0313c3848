#include "raster/animated_image.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "raster/detail/animated_writers.h"

namespace baryon::raster {

std::optional<AnimatedFormat> animated_format(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".gif") return AnimatedFormat::gif;
    if (ext == ".webp") return AnimatedFormat::webp;
    if (ext == ".mp4" || ext == ".webm" || ext == ".mkv") return AnimatedFormat::video;
    return std::nullopt;
}

int gif_delay_centiseconds(double fps) {
    // Browsers play 0 and 1 as 10 hundredths: 2 is the shortest delay that is kept.
    const double delay = std::round(100.0 / fps);
    return int(std::clamp(delay, 2.0, 65535.0));
}

std::optional<std::filesystem::path> find_ffmpeg() {
    const char* path = std::getenv("PATH");
    if (!path) return std::nullopt;
    const std::string folders = path;
    for (std::size_t start = 0; start <= folders.size();) {
        std::size_t colon = folders.find(':', start);
        if (colon == std::string::npos) colon = folders.size();
        // An empty entry means the working folder, as the shell takes it; an empty PATH has
        // no entry at all.
        const std::string folder = folders.substr(start, colon - start);
        if (!folders.empty()) {
            const std::filesystem::path candidate =
                std::filesystem::path(folder.empty() ? "." : folder) / "ffmpeg";
            std::error_code ec;
            if (std::filesystem::is_regular_file(candidate, ec) &&
                ::access(candidate.c_str(), X_OK) == 0)
                return candidate;
        }
        start = colon + 1;
    }
    return std::nullopt;
}

std::unique_ptr<AnimatedImageWriter> open_animated_output(const std::filesystem::path& path,
                                                          const AnimationTiming& timing,
                                                          std::uint64_t memory_limit) {
    if (!(timing.fps > 0.0) || !std::isfinite(timing.fps))
        throw Error(path.string() + ": frames per second must be a positive number");
    const std::optional<AnimatedFormat> format = animated_format(path);
    if (!format)
        throw Error(path.string() + ": not a moving format (.gif, .webp, .mp4, .webm, .mkv)");
    switch (*format) {
        case AnimatedFormat::gif:
            return detail::make_gif_writer(path, timing, memory_limit);
        case AnimatedFormat::webp:
            return detail::make_webp_writer(path, timing);
        case AnimatedFormat::video:
            break;
    }
    const std::optional<std::filesystem::path> ffmpeg = find_ffmpeg();
    if (!ffmpeg)
        throw Error(path.string() +
                    ": writing video needs the ffmpeg command, and none is on PATH (Debian and "
                    "Ubuntu: apt-get install ffmpeg); .gif and .webp need no other program");
    return detail::make_video_writer(path, timing, *ffmpeg);
}

namespace detail {

void check_frame_size(const std::filesystem::path& path, const Image& frame, int& first_width,
                      int& first_height) {
    if (frame.width <= 0 || frame.height <= 0 ||
        frame.pixels.size() != std::size_t(frame.width) * std::size_t(frame.height) * 3)
        throw Error(path.string() + ": an empty or malformed frame");
    if (first_width == 0) {
        first_width = frame.width;
        first_height = frame.height;
    } else if (frame.width != first_width || frame.height != first_height) {
        throw Error(path.string() + ": a frame of " + std::to_string(frame.width) + "x" +
                    std::to_string(frame.height) + " in an animation of " +
                    std::to_string(first_width) + "x" + std::to_string(first_height));
    }
}

}  // namespace detail

}  // namespace baryon::raster
