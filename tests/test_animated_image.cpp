// The moving outputs decode back to what was written: GIF frames, size, delay and looping
// (giflib's DGifSlurp), WebP frames pixel for pixel (libwebp's WebPAnimDecoder: lossless), a
// video's frame count through ffmpeg when it is there, and the missing-ffmpeg error when not.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cli_support.h"
#include "core/error.h"
#include "decoded_animation.h"
#include "raster/animated_image.h"

namespace fs = std::filesystem;
using baryon::raster::AnimationTiming;
using baryon::raster::Image;
using baryon::raster::open_animated_output;
using baryon::test::decode_webp;
using baryon::test::GifFile;
using baryon::test::WebpFrames;

namespace {

constexpr std::uint64_t kLimit = 1u << 30;

Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    Image image(w, h);
    for (std::size_t i = 0; i < image.pixels.size(); i += 3) {
        image.pixels[i] = r;
        image.pixels[i + 1] = g;
        image.pixels[i + 2] = b;
    }
    return image;
}

Image noise(int w, int h, std::mt19937& random) {
    Image image(w, h);
    for (std::uint8_t& v : image.pixels) v = std::uint8_t(random() & 0xff);
    return image;
}

void write_animation(const fs::path& path, const std::vector<Image>& frames, double fps) {
    auto writer = open_animated_output(path, AnimationTiming{fps}, kLimit);
    for (const Image& frame : frames) writer->add(frame);
    writer->commit();
}

// Files in `dir` (temporary ones included).
std::size_t file_count(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

// Sets PATH for the life of the object.
struct PathVariable {
    std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
    explicit PathVariable(const char* value) { ::setenv("PATH", value, 1); }
    ~PathVariable() { ::setenv("PATH", saved.c_str(), 1); }
};

}  // namespace

TEST_CASE("the moving format is chosen by the extension, in any case") {
    using baryon::raster::animated_format;
    using baryon::raster::AnimatedFormat;
    CHECK(animated_format("a/arm.gif") == AnimatedFormat::gif);
    CHECK(animated_format("ARM.GIF") == AnimatedFormat::gif);
    CHECK(animated_format("arm.webp") == AnimatedFormat::webp);
    CHECK(animated_format("arm.mp4") == AnimatedFormat::video);
    CHECK(animated_format("arm.webm") == AnimatedFormat::video);
    CHECK(animated_format("arm.mkv") == AnimatedFormat::video);
    CHECK_FALSE(animated_format("arm.png"));
    CHECK_FALSE(animated_format("gif"));
}

TEST_CASE("the GIF delay is 100 / fps hundredths, rounded, and never below 2") {
    using baryon::raster::gif_delay_centiseconds;
    CHECK(gif_delay_centiseconds(25.0) == 4);
    CHECK(gif_delay_centiseconds(24.0) == 4);  // 4.17
    CHECK(gif_delay_centiseconds(30.0) == 3);  // 3.33
    CHECK(gif_delay_centiseconds(0.5) == 200);
    CHECK(gif_delay_centiseconds(100.0) == 2);  // 1 plays as 10 in browsers
    CHECK(gif_delay_centiseconds(1000.0) == 2);
}

// Whether the GIF shows `frames` exactly after each of its frames.
bool shows_exactly(const GifFile& g, const std::vector<Image>& frames) {
    bool same = true;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const std::vector<GifColorType> screen = g.composite(int(i));
        for (std::size_t p = 0; p < screen.size(); ++p)
            same &= screen[p].Red == frames[i].pixels[p * 3] &&
                    screen[p].Green == frames[i].pixels[p * 3 + 1] &&
                    screen[p].Blue == frames[i].pixels[p * 3 + 2];
    }
    return same;
}

TEST_CASE("a GIF decodes back to its frames: count, size, delays, looping and colours") {
    const fs::path path = baryon::test::scratch("solid.gif");
    const std::vector<Image> frames = {solid(8, 6, 255, 0, 0), solid(8, 6, 0, 255, 0),
                                       solid(8, 6, 0, 0, 255)};
    write_animation(path, frames, 25.0);
    const GifFile g(path);
    CHECK(g.gif->ImageCount == 3);
    CHECK(g.gif->SWidth == 8);
    CHECK(g.gif->SHeight == 6);
    CHECK(g.loop_count() == 0);  // forever
    for (int i = 0; i < 3; ++i) CHECK(g.delay(i) == 4);
    // Three colours fit any palette exactly.
    CHECK(shows_exactly(g, frames));
}

TEST_CASE("a GIF frame holds only the rectangle that changed, the rest left transparent") {
    Image a = solid(8, 6, 200, 30, 30);
    std::copy_n(std::array<std::uint8_t, 3>{30, 200, 30}.data(), 3, a.at(2, 3));
    Image b = a;  // one pixel more, in a new colour, at (5, 1); and (6, 4) in a's colour
    std::copy_n(std::array<std::uint8_t, 3>{30, 30, 200}.data(), 3, b.at(5, 1));
    std::copy_n(std::array<std::uint8_t, 3>{30, 200, 30}.data(), 3, b.at(6, 4));
    const std::vector<Image> frames = {a, a, b};
    const fs::path path = baryon::test::scratch("changes.gif");
    write_animation(path, frames, 10.0);
    const GifFile g(path);
    REQUIRE(g.gif->ImageCount == 3);
    CHECK(g.desc(0).Width == 8);  // the first frame whole
    CHECK(g.desc(0).Height == 6);
    // Nothing changed: one transparent pixel keeps the frame's time.
    CHECK(g.desc(1).Width == 1);
    CHECK(g.desc(1).Height == 1);
    CHECK(g.delay(1) == 10);
    // (5, 1) to (6, 4).
    CHECK(g.desc(2).Left == 5);
    CHECK(g.desc(2).Top == 1);
    CHECK(g.desc(2).Width == 2);
    CHECK(g.desc(2).Height == 4);
    CHECK(shows_exactly(g, frames));
}

TEST_CASE("an animated WebP decodes back pixel for pixel (lossless) with its timing") {
    std::mt19937 random(15);
    const std::vector<Image> frames = {noise(9, 7, random), noise(9, 7, random),
                                       noise(9, 7, random), noise(9, 7, random)};
    const fs::path path = baryon::test::scratch("noise.webp");
    write_animation(path, frames, 8.0);
    const WebpFrames w = decode_webp(path);
    CHECK(w.width == 9);
    CHECK(w.height == 7);
    CHECK(w.loop_count == 0);
    REQUIRE(w.rgba.size() == frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) {
        // The decoder gives each frame's end time: frame i lasts [i, i + 1) / fps.
        CHECK(w.timestamps[i] == int(125 * (i + 1)));
        bool same = true;
        for (std::size_t p = 0; p < std::size_t(9 * 7); ++p)
            for (int c = 0; c < 3; ++c) same &= w.rgba[i][p * 4 + c] == frames[i].pixels[p * 3 + c];
        CHECK(same);
    }
}

TEST_CASE("a frame of another size is refused, and the animation is not written") {
    const fs::path dir = baryon::test::scratch("mixed-sizes");
    fs::create_directories(dir);
    for (const char* name : {"mixed.gif", "mixed.webp"}) {
        auto writer = open_animated_output(dir / name, AnimationTiming{10.0}, kLimit);
        writer->add(solid(4, 4, 1, 2, 3));
        CHECK_THROWS_AS(writer->add(solid(5, 4, 1, 2, 3)), baryon::Error);
    }
    CHECK(file_count(dir) == 0);
}

TEST_CASE("a GIF that would keep more frames than the memory limit is refused") {
    const fs::path path = baryon::test::scratch("big.gif");
    auto writer = open_animated_output(path, AnimationTiming{10.0}, 100);
    writer->add(solid(4, 4, 1, 2, 3));  // 48 bytes
    writer->add(solid(4, 4, 1, 2, 3));  // 96
    CHECK_THROWS_WITH_AS(writer->add(solid(4, 4, 1, 2, 3)), doctest::Contains("memory limit"),
                         baryon::Error);
}

TEST_CASE("without ffmpeg on PATH a video is refused naming the package, and nothing is written") {
    const fs::path dir = baryon::test::scratch("no-ffmpeg");
    fs::create_directories(dir);
    const PathVariable empty("");
    CHECK_FALSE(baryon::raster::find_ffmpeg());
    CHECK_THROWS_WITH_AS(open_animated_output(dir / "arm.mp4", AnimationTiming{24.0}, kLimit),
                         doctest::Contains("apt-get install ffmpeg"), baryon::Error);
    CHECK(file_count(dir) == 0);
}

TEST_CASE("a video holds every frame piped to ffmpeg (when ffmpeg is there)") {
    const std::optional<fs::path> ffmpeg = baryon::raster::find_ffmpeg();
    if (!ffmpeg) {
        MESSAGE("ffmpeg is not on PATH: the video is not decoded");
        return;
    }
    std::mt19937 random(4);
    // An odd width: padded to an even one for 4:2:0.
    std::vector<Image> frames;
    for (int i = 0; i < 5; ++i) frames.push_back(noise(15, 12, random));
    for (const char* name : {"v.mp4", "v.webm"}) {
        const fs::path path = baryon::test::scratch(name);
        write_animation(path, frames, 10.0);
        const baryon::test::Run decoded = baryon::test::run_program(
            ffmpeg->string(), "-v error -i " + path.string() + " -f rawvideo -pix_fmt rgb24 -");
        CHECK(decoded.code == 0);
        CHECK(decoded.out.size() == std::size_t(5 * 16 * 12 * 3));
    }
}
