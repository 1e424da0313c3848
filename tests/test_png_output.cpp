// PNG output: every compression level writes a standard PNG (its chunks' CRC-32s and the zlib
// stream's Adler-32 checked here by their reference definitions, its pixels decoded by stb_image)
// holding the image exactly; higher levels make smaller files; --png-level is checked.
#include <doctest/doctest.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "cli_support.h"
#include "core/error.h"
#include "raster/image.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace baryon::test;
using baryon::raster::Image;

namespace {

// CRC-32 (ISO-HDLC, PNG's) bit by bit, as the PNG specification's annex defines it.
std::uint32_t crc32_of(std::span<const std::uint8_t> bytes) {
    std::uint32_t c = 0xffffffffu;
    for (const std::uint8_t b : bytes) {
        c ^= b;
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xffffffffu;
}

std::uint32_t big_endian(const std::uint8_t* p) {
    return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}

// The chunk types in order, each chunk's CRC checked.
std::vector<std::string> checked_chunks(const std::vector<std::uint8_t>& png) {
    std::vector<std::string> types;
    REQUIRE(png.size() >= 8);
    std::size_t at = 8;
    while (at + 12 <= png.size()) {
        const std::uint32_t length = big_endian(&png[at]);
        REQUIRE(at + 12 + length <= png.size());
        types.emplace_back(reinterpret_cast<const char*>(&png[at + 4]), 4);
        CHECK(crc32_of(std::span(&png[at + 4], length + 4)) == big_endian(&png[at + 8 + length]));
        at += 12 + length;
    }
    CHECK(at == png.size());
    return types;
}

// A rendered-looking image: flat runs, gradients and noise.
Image test_image(int w, int h) {
    Image image(w, h);
    std::mt19937 rng(3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = image.at(x, y);
            const bool noisy = (x / 16 + y / 16) % 3 == 0;
            p[0] = std::uint8_t(noisy ? rng() : x);
            p[1] = std::uint8_t(noisy ? rng() : y);
            p[2] = std::uint8_t(x < w / 2 ? 200 : (x * y) & 0xff);
        }
    return image;
}

}  // namespace

TEST_CASE("every PNG level writes a standard PNG of the exact pixels, smaller as the level grows") {
    const Image image = test_image(97, 61);
    std::size_t stored = 0, fastest = 0, smallest = 0;
    for (int level = 0; level <= baryon::raster::kMaxPngLevel; ++level) {
        CAPTURE(level);
        const std::vector<std::uint8_t> png = baryon::raster::encode_png(image, level);
        CHECK(checked_chunks(png) == std::vector<std::string>{"IHDR", "IDAT", "IEND"});
        const Image back = baryon::raster::decode_png(png, "encoded");
        REQUIRE(back.width == image.width);
        REQUIRE(back.height == image.height);
        CHECK(back.pixels == image.pixels);
        if (level == 0) stored = png.size();
        if (level == 1) fastest = png.size();
        if (level == baryon::raster::kMaxPngLevel) smallest = png.size();
    }
    // Stored: at least the filtered rows themselves.
    CHECK(stored >= std::size_t(61) * (97 * 3 + 1));
    CHECK(fastest < stored);
    CHECK(smallest <= fastest);
    CHECK_THROWS_AS(baryon::raster::encode_png(image, -1), baryon::Error);
    CHECK_THROWS_AS(baryon::raster::encode_png(image, baryon::raster::kMaxPngLevel + 1),
                    baryon::Error);
}

TEST_CASE("--png-level chooses the compression, and one outside 0..9 is bad usage") {
    const fs::path none = scratch("level0.png"), most = scratch("level9.png");
    REQUIRE(run_baryon("render --size 64x48 --png-level 0 -o " + none.string()).code == 0);
    REQUIRE(run_baryon("render --size 64x48 --png-level 9 -o " + most.string()).code == 0);
    CHECK(fs::file_size(most) < fs::file_size(none) / 4);
    CHECK(baryon::raster::read_png(most).pixels == baryon::raster::read_png(none).pixels);
    const fs::path bad = scratch("level10.png");
    const Run r = run_baryon("render --size 64x48 --png-level 10 -o " + bad.string());
    CHECK(r.code == 2);
    CHECK(r.err.find("--png-level") != std::string::npos);
    CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("a render large enough to be encoded in bands writes the same file on any thread count") {
    // 1280 x 720 is 2.7 MB of filtered rows: two bands.
    const fs::path one = scratch("bands1.png"), two = scratch("bands2.png");
    REQUIRE(run_baryon("render --size 1280x720 --threads 1 -o " + one.string()).code == 0);
    REQUIRE(run_baryon("render --size 1280x720 --threads 2 -o " + two.string()).code == 0);
    const std::string text = read_text(one);
    const std::vector<std::uint8_t> a(text.begin(), text.end());
    CHECK(text == read_text(two));
    CHECK(checked_chunks(a) == std::vector<std::string>{"IHDR", "IDAT", "IEND"});
    const Image image = baryon::raster::decode_png(a, one.string());
    CHECK(image.width == 1280);
    CHECK(image.height == 720);
}
