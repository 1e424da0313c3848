// The writers behind open_animated_output(), one per format, and what they share: the check that
// every frame has the first one's size.
#pragma once

#include <filesystem>
#include <memory>

#include "raster/animated_image.h"

namespace baryon::raster::detail {

std::unique_ptr<AnimatedImageWriter> make_gif_writer(const std::filesystem::path& path,
                                                     const AnimationTiming& timing,
                                                     std::uint64_t memory_limit);
std::unique_ptr<AnimatedImageWriter> make_webp_writer(const std::filesystem::path& path,
                                                      const AnimationTiming& timing);
std::unique_ptr<AnimatedImageWriter> make_video_writer(const std::filesystem::path& path,
                                                       const AnimationTiming& timing,
                                                       const std::filesystem::path& ffmpeg);

// Throws baryon::Error naming `path` when `frame` is empty or its size is not `first`'s (which
// the first frame sets: width 0 means none has come yet).
void check_frame_size(const std::filesystem::path& path, const Image& frame, int& first_width,
                      int& first_height);

}  // namespace baryon::raster::detail
