// PNG bands compressed apart and joined into one zlib stream (raster/detail/deflate_join.h): the
// walker finds each stream's final block where it is, the joined stream inflates (by libdeflate's
// decompressor, and through stb_image's PNG reader) to exactly the data, the file is the same for
// every thread count, and broken streams are refused without reading out of bounds.
#include <doctest/doctest.h>
#include <libdeflate.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "raster/detail/deflate_join.h"
#include "raster/image.h"

using baryon::raster::Image;
using namespace baryon::raster::detail;

namespace {

// Data of the kinds a compressor treats differently: runs, repeats far apart, noise, and rows
// like a rendered image's after the Sub filter.
std::vector<std::uint8_t> sample_data(std::size_t size, int kind, std::mt19937& rng) {
    std::vector<std::uint8_t> data(size);
    for (std::size_t i = 0; i < size; ++i) {
        switch (kind) {
            case 0:
                data[i] = std::uint8_t(i / 5000);
                break;
            case 1:
                data[i] = std::uint8_t(rng());
                break;
            case 2:
                data[i] = (i / 997) % 3 == 0 ? std::uint8_t(rng()) : std::uint8_t(i % 7);
                break;
            default:
                data[i] = std::uint8_t(i % 4099 < 200 ? rng() % 4 : 0);
                break;
        }
    }
    return data;
}

std::vector<std::uint8_t> deflate_raw(std::span<const std::uint8_t> data, int level) {
    libdeflate_compressor* c = libdeflate_alloc_compressor(level);
    REQUIRE(c != nullptr);
    std::vector<std::uint8_t> out(libdeflate_deflate_compress_bound(c, data.size()));
    out.resize(libdeflate_deflate_compress(c, data.data(), data.size(), out.data(), out.size()));
    libdeflate_free_compressor(c);
    REQUIRE(!out.empty());
    return out;
}

// The raw stream inflated, or nothing when libdeflate refuses it.
bool inflates_to(std::span<const std::uint8_t> stream, std::span<const std::uint8_t> expected,
                 bool zlib) {
    libdeflate_decompressor* d = libdeflate_alloc_decompressor();
    REQUIRE(d != nullptr);
    std::vector<std::uint8_t> out(expected.size() + 1);
    std::size_t produced = 0;
    const libdeflate_result r =
        zlib ? libdeflate_zlib_decompress(d, stream.data(), stream.size(), out.data(), out.size(),
                                          &produced)
             : libdeflate_deflate_decompress(d, stream.data(), stream.size(), out.data(),
                                             out.size(), &produced);
    libdeflate_free_decompressor(d);
    return r == LIBDEFLATE_SUCCESS && produced == expected.size() &&
           std::equal(expected.begin(), expected.end(), out.begin());
}

}  // namespace

TEST_CASE("the final block of a DEFLATE stream is found where it ends") {
    std::mt19937 rng(5);
    int cases = 0;
    for (int level = 0; level <= 12; level += 3)
        for (int kind = 0; kind < 4; ++kind)
            for (const std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{700},
                                           std::size_t{70000}, std::size_t{900000}}) {
                CAPTURE(level);
                CAPTURE(kind);
                CAPTURE(size);
                const std::vector<std::uint8_t> data = sample_data(size, kind, rng);
                const std::vector<std::uint8_t> stream = deflate_raw(data, level);
                FinalBlock final;
                REQUIRE(find_final_block(stream, final));
                // It ends in the stream's last byte, after its own header.
                CHECK((final.end_bit + 7) / 8 == stream.size());
                CHECK(final.header_bit + 3 <= final.end_bit);
                // Its header's first bit is set: BFINAL.
                CHECK((stream[final.header_bit / 8] >> (final.header_bit % 8) & 1) == 1);
                ++cases;
            }
    CHECK(cases == 100);
}

TEST_CASE("streams compressed apart and joined inflate to the data, at any split and level") {
    std::mt19937 rng(9);
    for (int round = 0; round < 60; ++round) {
        CAPTURE(round);
        const std::vector<std::uint8_t> data =
            sample_data(std::size_t(rng() % 400000), round % 4, rng);
        // Up to five parts, cut anywhere (an empty part too), each at its own level.
        std::vector<std::size_t> cuts = {0, data.size()};
        for (int k = int(rng() % 5); k > 0; --k)
            cuts.push_back(data.empty() ? 0 : rng() % data.size());
        std::sort(cuts.begin(), cuts.end());
        std::vector<std::uint8_t> joined;
        for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
            const std::span<const std::uint8_t> part(data.data() + cuts[p], cuts[p + 1] - cuts[p]);
            const std::vector<std::uint8_t> stream = deflate_raw(part, int(rng() % 13));
            if (p + 2 == cuts.size()) {
                joined.insert(joined.end(), stream.begin(), stream.end());
                break;
            }
            FinalBlock final;
            REQUIRE(find_final_block(stream, final));
            append_continued(joined, stream, final);
        }
        CHECK(inflates_to(joined, data, false));
    }
}

TEST_CASE("a broken DEFLATE stream is refused, never read past its end") {
    std::mt19937 rng(13);
    const std::vector<std::uint8_t> data = sample_data(200000, 2, rng);
    const std::vector<std::uint8_t> stream = deflate_raw(data, 6);
    FinalBlock final;
    // Cut short anywhere: the final block's end is missing (a copy of exactly the bytes, so
    // that the sanitizers see any read past them).
    int cuts = 0, refused = 0;
    for (std::size_t keep = 0; keep < stream.size(); keep += 1 + keep / 3, ++cuts) {
        const std::vector<std::uint8_t> cut(stream.begin(), stream.begin() + std::ptrdiff_t(keep));
        refused += !find_final_block(cut, final);
    }
    CHECK(cuts > 20);
    CHECK(refused == cuts);
    // Noise: whatever it decides, it decides within the bytes.
    for (int round = 0; round < 300; ++round) {
        std::vector<std::uint8_t> noise(rng() % 600);
        for (std::uint8_t& b : noise) b = std::uint8_t(rng());
        if (find_final_block(noise, final)) CHECK(final.end_bit <= 8 * noise.size());
    }
    // A reserved block type (3) is refused.
    CHECK_FALSE(find_final_block(std::vector<std::uint8_t>{0x07, 0, 0, 0}, final));
}

TEST_CASE("a banded PNG stream is one valid zlib stream, the same for every thread count") {
    // Big enough for several bands of kMinPngBand bytes.
    const std::size_t row = 3 * 1500 + 1, rows = 1000;
    std::mt19937 rng(17);
    const std::vector<std::uint8_t> data = sample_data(row * rows, 2, rng);
    REQUIRE(data.size() / kMinPngBand >= 4);
    for (const int level : {0, 2, 9}) {
        CAPTURE(level);
        const std::vector<std::uint8_t> one = zlib_stream(data.data(), data.size(), row, level, 1);
        CHECK(inflates_to(one, data, true));
        for (const int threads : {2, 3, 16})
            CHECK(zlib_stream(data.data(), data.size(), row, level, threads) == one);
    }
}

TEST_CASE("a PNG written in bands holds the exact pixels") {
    // 1600 x 900: six bands.
    Image image(1600, 900);
    std::mt19937 rng(21);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            std::uint8_t* p = image.at(x, y);
            const bool noisy = (x / 40 + y / 30) % 4 == 0;
            p[0] = std::uint8_t(noisy ? rng() : x / 7);
            p[1] = std::uint8_t(noisy ? rng() : y / 5);
            p[2] = std::uint8_t((x ^ y) & 0x3f);
        }
    const std::vector<std::uint8_t> png = baryon::raster::encode_png(image);
    const Image back = baryon::raster::decode_png(png, "banded.png");
    REQUIRE(back.width == image.width);
    REQUIRE(back.height == image.height);
    CHECK(back.pixels == image.pixels);
}
