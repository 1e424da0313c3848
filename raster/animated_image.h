// Moving pictures from rendered frames: an animated GIF (giflib, one palette for the whole
// animation from libimagequant, each frame after the first only where it changed), an animated
// WebP (libwebp's WebPAnimEncoder, lossless), or a video (.mp4, .webm, .mkv) made by the
// `ffmpeg` command from raw RGB frames piped to it.
// Each writer takes raster::Image frames of one size in order and writes its file whole or not
// at all: to a temporary file beside the target, renamed over it by commit().
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "raster/image.h"

namespace baryon::raster {

enum class AnimatedFormat { gif, webp, video };

// The moving format a file name asks for by its extension (case-insensitive: .gif, .webp, .mp4,
// .webm, .mkv), or nothing for any other name (a PNG, a frame pattern).
std::optional<AnimatedFormat> animated_format(const std::filesystem::path& path);

struct AnimationTiming {
    double fps = 24.0;  // frames per second, > 0
};

class AnimatedImageWriter {
  public:
    virtual ~AnimatedImageWriter() = default;
    // Takes the next frame. Every frame must have the first one's size (baryon::Error if not).
    virtual void add(const Image& frame) = 0;
    // Encodes what is left and renames the file into place. At least one frame must have been
    // added. At most once; a writer destroyed before commit() leaves the target as it was.
    virtual void commit() = 0;
};

// A writer for `path` in its format (animated_format(path) must be one). The temporary file is
// made at once, so a missing folder is reported before any frame is rendered. Throws
// baryon::Error naming the path; for a video, when no `ffmpeg` command is on PATH (nothing is
// written then). `memory_limit` bounds what a writer keeps (the GIF keeps every frame until
// commit(), to choose one palette for all of them): resolve_memory_limit()'s bytes.
std::unique_ptr<AnimatedImageWriter> open_animated_output(const std::filesystem::path& path,
                                                          const AnimationTiming& timing,
                                                          std::uint64_t memory_limit);

// The GIF frame delay for `fps`, in the hundredths of a second GIF counts in: 100 / fps rounded,
// at least 2 (browsers play a delay of 0 or 1 as 10).
int gif_delay_centiseconds(double fps);

// The `ffmpeg` program on PATH (as `PATH` lists folders; none or empty: no program), or
// nothing.
std::optional<std::filesystem::path> find_ffmpeg();

}  // namespace baryon::raster
