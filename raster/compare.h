// Image comparison for golden-image tests and `baryon compare`: per-pixel channel differences
// summarised as metrics, and a diff image a person can read at a glance.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "raster/image.h"

namespace baryon::raster {

// Channel differences are in 0..1 (a byte difference divided by 255).
struct ImageDifference {
    int width = 0;
    int height = 0;
    float max_difference = 0.0f;       // largest channel difference over all pixels
    double mean_absolute_error = 0.0;  // over all channels of all pixels
    double psnr_db = 0.0;              // +infinity when the images are identical
    std::size_t bad_pixels = 0;        // pixels whose largest channel difference > threshold
    double bad_fraction = 0.0;         // bad_pixels / (width * height)
    float threshold = 2.0f / 255.0f;
};

// How much difference is acceptable: at most `max_bad_pixels` pixels, or at most
// `max_bad_fraction` of the pixels, above the threshold (neither set: none may be).
struct Tolerance {
    float threshold = 2.0f / 255.0f;
    std::optional<std::size_t> max_bad_pixels;
    std::optional<double> max_bad_fraction;
};

// Throws baryon::Error naming both sizes when they differ.
ImageDifference compare(const Image& expected, const Image& actual, float threshold);
bool within(const ImageDifference& difference, const Tolerance& tolerance);

// A greyed, darkened copy of `expected` with every pixel whose largest channel difference
// exceeds `threshold` painted in a heat scale by magnitude (dark red for barely over, through
// orange and yellow, to white for the largest possible difference). Sizes must match.
Image difference_image(const Image& expected, const Image& actual, float threshold);

// expected | actual | diff, left to right.
Image side_by_side(const Image& expected, const Image& actual, const Image& diff);

// The metrics as one JSON object, for `baryon compare --json`.
std::string to_json(const ImageDifference& difference, bool passed);

}  // namespace baryon::raster
