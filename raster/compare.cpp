#include "raster/compare.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>

#include "core/error.h"

namespace baryon::raster {

namespace {

std::string size_text(const Image& image) {
    return std::to_string(image.width) + "x" + std::to_string(image.height);
}

// Images are built by hand in tests and tools, so a pixel buffer that does not match the size
// is refused here rather than read out of bounds.
void check_consistent(const Image& image) {
    if (image.width < 0 || image.height < 0 ||
        image.pixels.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
        throw Error("image of size " + size_text(image) + " has " +
                    std::to_string(image.pixels.size()) +
                    " bytes of pixels, not width * height * 3");
}

void check_same_size(const Image& expected, const Image& actual) {
    check_consistent(expected);
    check_consistent(actual);
    if (expected.width != actual.width || expected.height != actual.height)
        throw Error("image sizes differ: expected " + size_text(expected) + ", actual " +
                    size_text(actual));
}

// The largest channel difference of one pixel, in bytes.
int pixel_difference(const std::uint8_t* a, const std::uint8_t* b) {
    int largest = 0;
    for (int c = 0; c < 3; ++c) largest = std::max(largest, std::abs(int(a[c]) - int(b[c])));
    return largest;
}

// A byte difference in 0..1 units, computed exactly as ImageDifference::max_difference is, so
// that a threshold written as k / 255.0f is met exactly by a difference of k (and not exceeded).
float unit_difference(int bytes) {
    return float(bytes) / 255.0f;
}

// The heat scale, t in 0..1: dark red, red, orange, yellow, white. Every step raises one
// channel, so brightness grows with t. Dark red starts at 140 so that even the smallest
// difference stands out against the darkened grey (at most 102) around it.
void heat(double t, std::uint8_t* out) {
    struct Stop {
        double r, g, b;
    };
    static constexpr Stop kStops[] = {
        {140, 0, 0}, {255, 0, 0}, {255, 140, 0}, {255, 255, 0}, {255, 255, 255}};
    constexpr int kSegments = int(std::size(kStops)) - 1;
    const double s = std::clamp(t, 0.0, 1.0) * kSegments;
    const int i = std::min(int(s), kSegments - 1);
    const double f = s - i;
    const Stop& a = kStops[i];
    const Stop& b = kStops[i + 1];
    out[0] = std::uint8_t(std::lround(a.r + (b.r - a.r) * f));
    out[1] = std::uint8_t(std::lround(a.g + (b.g - a.g) * f));
    out[2] = std::uint8_t(std::lround(a.b + (b.b - a.b) * f));
}

// Shortest text that reads back as the same value (std::to_chars without a precision).
template <typename T>
std::string number(T value) {
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    return ec == std::errc() ? std::string(buffer, end) : std::string("0");
}

}  // namespace

ImageDifference compare(const Image& expected, const Image& actual, float threshold) {
    check_same_size(expected, actual);
    ImageDifference d;
    d.width = expected.width;
    d.height = expected.height;
    d.threshold = threshold;

    // Sums in integer bytes: exact, and independent of the order pixels are visited in.
    std::uint64_t sum = 0, sum_squares = 0;
    int largest = 0;
    const std::size_t pixels = std::size_t(expected.width) * std::size_t(expected.height);
    for (std::size_t i = 0; i < pixels; ++i) {
        const std::uint8_t* a = &expected.pixels[i * 3];
        const std::uint8_t* b = &actual.pixels[i * 3];
        for (int c = 0; c < 3; ++c) {
            const int diff = std::abs(int(a[c]) - int(b[c]));
            sum += std::uint64_t(diff);
            sum_squares += std::uint64_t(diff * diff);
        }
        const int pixel = pixel_difference(a, b);
        largest = std::max(largest, pixel);
        if (unit_difference(pixel) > threshold) ++d.bad_pixels;
    }

    d.max_difference = unit_difference(largest);
    if (pixels == 0) {
        d.psnr_db = std::numeric_limits<double>::infinity();
        return d;
    }
    const double channels = double(pixels) * 3.0;
    d.mean_absolute_error = double(sum) / 255.0 / channels;
    // PSNR with MAX = 1: 10 log10(1 / MSE), MSE over every channel in 0..1 units.
    const double mse = double(sum_squares) / (255.0 * 255.0) / channels;
    d.psnr_db =
        sum_squares == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(1.0 / mse);
    d.bad_fraction = double(d.bad_pixels) / double(pixels);
    return d;
}

bool within(const ImageDifference& difference, const Tolerance& tolerance) {
    if (tolerance.max_bad_pixels) return difference.bad_pixels <= *tolerance.max_bad_pixels;
    if (tolerance.max_bad_fraction) return difference.bad_fraction <= *tolerance.max_bad_fraction;
    return difference.bad_pixels == 0;
}

Image difference_image(const Image& expected, const Image& actual, float threshold) {
    check_same_size(expected, actual);
    Image out(expected.width, expected.height);
    // The heat scale runs on a log scale from the threshold to 1, so that a difference just
    // over a small threshold is still distinct from a large one; a zero threshold starts the
    // scale at the smallest possible difference, 1/255.
    const double low = std::max(double(threshold), 1.0 / 255.0);
    const double span = low < 1.0 ? std::log(1.0 / low) : 1.0;
    const std::size_t pixels = std::size_t(expected.width) * std::size_t(expected.height);
    for (std::size_t i = 0; i < pixels; ++i) {
        const std::uint8_t* a = &expected.pixels[i * 3];
        const std::uint8_t* b = &actual.pixels[i * 3];
        std::uint8_t* o = &out.pixels[i * 3];
        const int pixel = pixel_difference(a, b);
        if (unit_difference(pixel) > threshold) {
            const double magnitude = double(unit_difference(pixel));
            heat(low < 1.0 ? std::log(magnitude / low) / span : 1.0, o);
        } else {
            // Rec. 709 luminance, darkened to 40 %, so that the colours of the heat scale are
            // the only saturated thing in the picture.
            const double luminance = 0.2126 * a[0] + 0.7152 * a[1] + 0.0722 * a[2];
            const auto grey = std::uint8_t(std::lround(0.4 * luminance));
            o[0] = o[1] = o[2] = grey;
        }
    }
    return out;
}

Image side_by_side(const Image& expected, const Image& actual, const Image& diff) {
    check_same_size(expected, actual);
    check_same_size(expected, diff);
    if (expected.width > INT_MAX / 3)
        throw Error("image too wide to place three side by side: " + size_text(expected));
    Image out(expected.width * 3, expected.height);
    const std::size_t row_bytes = std::size_t(expected.width) * 3;
    for (int y = 0; y < expected.height; ++y) {
        int panel = 0;
        for (const Image* image : {&expected, &actual, &diff}) {
            if (row_bytes > 0)
                std::memcpy(out.at(panel * expected.width, y), image->at(0, y), row_bytes);
            ++panel;
        }
    }
    return out;
}

std::string to_json(const ImageDifference& difference, bool passed) {
    // JSON has no infinity; identical images report the string "inf".
    const std::string psnr =
        std::isinf(difference.psnr_db) ? "\"inf\"" : number(difference.psnr_db);
    return "{\"width\": " + std::to_string(difference.width) +
           ", \"height\": " + std::to_string(difference.height) +
           ", \"max_difference\": " + number(difference.max_difference) +
           ", \"mean_absolute_error\": " + number(difference.mean_absolute_error) +
           ", \"psnr_db\": " + psnr + ", \"bad_pixels\": " + std::to_string(difference.bad_pixels) +
           ", \"bad_fraction\": " + number(difference.bad_fraction) +
           ", \"threshold\": " + number(difference.threshold) +
           ", \"passed\": " + (passed ? "true" : "false") + "}";
}

}  // namespace baryon::raster
