// Magnified images (raster::magnify, render --zoom): every pixel becomes a block of its own
// colour, nothing is smoothed, and the size stays within the image limit.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "raster/image.h"
#include "raster/render_options.h"

using namespace baryon;

namespace {

// Every pixel of `big` is the pixel of `small` whose block it lies in.
bool is_block_copy(const raster::Image& small, const raster::Image& big, int factor) {
    if (big.width != small.width * factor || big.height != small.height * factor) return false;
    for (int y = 0; y < big.height; ++y)
        for (int x = 0; x < big.width; ++x)
            if (!std::equal(big.at(x, y), big.at(x, y) + 3, small.at(x / factor, y / factor)))
                return false;
    return true;
}

}  // namespace

TEST_CASE("a magnified image repeats each pixel as a factor x factor block") {
    raster::Image small(3, 2);
    for (std::size_t i = 0; i < small.pixels.size(); ++i) small.pixels[i] = std::uint8_t(i * 13);
    CHECK(is_block_copy(small, raster::magnify(small, 1), 1));
    CHECK(is_block_copy(small, raster::magnify(small, 4), 4));
    CHECK(raster::magnify(small, 1).pixels == small.pixels);
}

TEST_CASE("magnify refuses a factor below 1 and results beyond the image limit") {
    const raster::Image small(4, 2);
    CHECK_THROWS_AS(raster::magnify(small, 0), Error);
    CHECK_THROWS_AS(raster::magnify(small, -3), Error);
    CHECK_THROWS_AS(raster::magnify(small, raster::kMaxImageDimension / 4 + 1), Error);
    CHECK_NOTHROW(raster::magnify(small, raster::kMaxImageDimension / 4));
}

TEST_CASE("render --zoom writes the render magnified, a bad zoom is exit 2 and writes nothing") {
    using namespace baryon::test;
    const std::filesystem::path plain = scratch("plain.png"), big = scratch("zoomed.png");
    REQUIRE(run_baryon("render --size 24x16 --shading barycentric -o " + plain.string()).code == 0);
    REQUIRE(
        run_baryon("render --size 24x16 --shading barycentric --zoom 5 -o " + big.string()).code ==
        0);
    CHECK(is_block_copy(raster::read_png(plain), raster::read_png(big), 5));
    for (const char* args :
         {"--zoom 0", "--zoom 65", "--zoom 1.5", "--zoom x", "--size 8000x10 --zoom 3"}) {
        CAPTURE(std::string(args));
        const std::filesystem::path out = scratch("bad.png");
        const Run r = run_baryon(std::string("render ") + args + " -o " + out.string());
        CHECK(r.code == 2);
        CHECK(r.err.find("--zoom") != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}
