// PNG reading as `baryon compare` does it: the bytes decoded by decode_png() (what read_png()
// does after reading the file), then compared with a copy that differs in a few pixels: the
// metrics, the tolerance check, the difference image, the side-by-side panels and the JSON.
// The first input byte is the threshold; the rest is the image file. A decoded image must also
// survive a round trip through encode_png().
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "core/error.h"
#include "fuzz_targets.h"
#include "raster/compare.h"
#include "raster/image.h"

int baryon::fuzz::png_input(const std::uint8_t* data, std::size_t size) {
    using baryon::raster::Image;
    if (size < 1) return 0;
    const float threshold = float(data[0]) / 255.0f;
    Image expected;
    try {
        expected = baryon::raster::decode_png(std::span(data + 1, size - 1), "input.png");
    } catch (const baryon::Error&) {
        return 0;
    }
    if (expected.width <= 0 || expected.height <= 0 ||
        expected.pixels.size() != std::size_t(expected.width) * expected.height * 3)
        std::abort();

    Image actual = expected;
    for (std::size_t i = 0; i < actual.pixels.size(); i += 7) actual.pixels[i] ^= data[i % size];
    const auto difference = baryon::raster::compare(expected, actual, threshold);
    baryon::raster::Tolerance tolerance;
    tolerance.threshold = threshold;
    tolerance.max_bad_fraction = 0.5;
    (void)baryon::raster::within(difference, tolerance);
    (void)baryon::raster::to_json(difference, true);
    const Image diff = baryon::raster::difference_image(expected, actual, threshold);
    // Three panels side by side are three times as wide; keep the fuzzer's memory small.
    if (std::size_t(expected.width) * expected.height <= 1u << 20)
        (void)baryon::raster::side_by_side(expected, actual, diff);

    // What compare writes must read back as it was.
    if (std::size_t(expected.width) * expected.height <= 1u << 16) {
        const std::vector<std::uint8_t> png = baryon::raster::encode_png(diff);
        const Image back = baryon::raster::decode_png(png, "round trip");
        if (back.width != diff.width || back.height != diff.height || back.pixels != diff.pixels)
            std::abort();
    }
    return 0;
}

#ifndef BARYON_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return baryon::fuzz::png_input(data, size);
}
#endif
