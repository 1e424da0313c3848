// Golden-image checks for a test suite: an image compared with a reference PNG, with the metrics
// and, on failure, the actual image and an expected | actual | diff picture written where a person
// can open them. The doctest and GoogleTest adapters (baryon/testing/doctest.h, gtest.h) make it
// one line; this header needs neither framework.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

#include "raster/compare.h"
#include "raster/image.h"

namespace baryon::testing {

// How close the image must be to its golden, and where failures are written. Written as
// {threshold, max_bad} (and optionally max_bad_fraction, output_dir after them); a constructor
// rather than an aggregate, so that leaving the later ones out draws no warning.
struct GoldenOptions {
    GoldenOptions(float threshold_ = 2.0f / 255.0f, std::size_t max_bad_ = 0,
                  std::optional<double> max_bad_fraction_ = std::nullopt,
                  std::filesystem::path output_dir_ = {})
        : threshold(threshold_),
          max_bad(max_bad_),
          max_bad_fraction(max_bad_fraction_),
          output_dir(std::move(output_dir_)) {}

    // Largest channel difference a pixel may have (0..1, a byte difference / 255).
    float threshold;
    // Pixels allowed over the threshold.
    std::size_t max_bad;
    // When set: the fraction (0..1) of the pixels allowed over the threshold, instead of max_bad.
    std::optional<double> max_bad_fraction;
    // The folder for the images of a failure; empty: $BARYON_GOLDEN_OUTPUT if set, else
    // golden-output/ in the working folder (for CTest, the test's build folder).
    std::filesystem::path output_dir;
};

// The tolerance of `options` as raster::compare and raster::within take it.
raster::Tolerance tolerance(const GoldenOptions& options);

enum class GoldenOutcome {
    matched,        // within the tolerance
    updated,        // BARYON_UPDATE_GOLDEN=1: the golden was (re)written from the image
    different,      // over the tolerance
    size_mismatch,  // the golden has another size
    missing,        // there is no golden (it is never created without BARYON_UPDATE_GOLDEN=1)
    unreadable,     // the golden is not a PNG Baryon can read
};

struct GoldenResult {
    GoldenOutcome outcome = GoldenOutcome::matched;
    std::filesystem::path golden;
    // Written on every failure: the image checked, as PNG.
    std::filesystem::path actual;
    // Written when the sizes agree and the pixels do not: expected | actual | diff.
    std::filesystem::path diff;
    // The metrics, whenever the golden could be compared.
    std::optional<raster::ImageDifference> difference;
    raster::Tolerance tolerance;
    // The golden's size or the reader's message, for size_mismatch and unreadable.
    std::string detail;
    // For `updated`: whether the golden's file was written (false: it had the pixels already).
    bool rewritten = false;

    bool passed() const {
        return outcome == GoldenOutcome::matched || outcome == GoldenOutcome::updated;
    }
    explicit operator bool() const { return passed(); }
};

// Compares `image` with the PNG at `golden`. With BARYON_UPDATE_GOLDEN=1 in the environment it
// writes `image` to `golden` instead (creating its folder; a golden with the same pixels is left
// as it is, so its file does not change) and reports `updated`. Every file is written whole or
// not at all. Throws baryon::Error only when a file cannot be written.
GoldenResult check_golden(const raster::Image& image, const std::filesystem::path& golden,
                          const GoldenOptions& options = {});

// What happened, in a few lines: the metrics, the paths of the files written, and on failure how
// to accept the image as the new golden.
std::string describe(const GoldenResult& result);
std::ostream& operator<<(std::ostream& out, const GoldenResult& result);

}  // namespace baryon::testing
