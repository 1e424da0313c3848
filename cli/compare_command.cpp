#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/error.h"
#include "raster/compare.h"

namespace baryon::cli {

namespace {

const char* const kCompareHelp = R"(usage: baryon compare EXPECTED.png ACTUAL.png [options]

Compares ACTUAL with EXPECTED pixel by pixel and prints the metrics. A pixel is over the
threshold when its largest channel difference (in 0..1, a byte difference / 255) is strictly
greater than T. The images agree within tolerance when no pixel is over the threshold, or
no more than --max-bad-pixels / --max-bad-fraction allow.

  --threshold T           largest channel difference a pixel may have, in 0..1
                          (default: 0.00784, i.e. 2/255)
  --max-bad-pixels N      allow up to N pixels over the threshold (default: 0)
  --max-bad-fraction F    allow up to the fraction F (0..1) of the pixels over the threshold;
                          not together with --max-bad-pixels
  --diff FILE             write a difference image to FILE (PNG), whether or not the images
                          agree: EXPECTED in darkened grey, pixels over the threshold in a heat
                          scale from dark red (barely over) through orange and yellow to white
                          (the largest difference); written whole or not at all, never over an
                          input
  --side-by-side          with --diff: write EXPECTED | ACTUAL | difference side by side instead
  --json                  print the metrics as one JSON object (PSNR of identical images: "inf")
  -h, --help              show this text

Metrics: the largest channel difference, the mean absolute error over all channels, PSNR in dB
(with a peak of 1; inf for identical images), and the pixels over the threshold.

Exit status: 0 when the images agree within tolerance, 1 when they differ, 2 on bad usage or
trouble (an unreadable image, images of different sizes, an unwritable diff image), as cmp and
diff do.
)";

struct CompareRequest {
    std::vector<std::filesystem::path> files;
    std::optional<std::filesystem::path> diff;
    raster::Tolerance tolerance;
    bool side_by_side = false;
    bool json = false;
    bool help = false;
};

CompareRequest parse_compare_args(const std::vector<std::string>& argv) {
    CompareRequest r;
    Args args(argv);
    while (!args.done()) {
        const std::string flag = args.next();
        if (flag.empty() || flag[0] != '-') {
            r.files.emplace_back(flag);
        } else if (flag == "-h" || flag == "--help") {
            r.help = true;
        } else if (flag == "--diff") {
            r.diff = args.value(flag);
            if (r.diff->empty()) throw UsageError(flag + " needs a file name");
        } else if (flag == "--side-by-side") {
            args.no_value(flag);
            r.side_by_side = true;
        } else if (flag == "--json") {
            args.no_value(flag);
            r.json = true;
        } else if (flag == "--threshold") {
            const float t = parse_float(flag, args.value(flag));
            if (!(t >= 0.0f && t <= 1.0f)) throw UsageError(flag + " must be between 0 and 1");
            r.tolerance.threshold = t;
        } else if (flag == "--max-bad-pixels") {
            const int n = parse_int(flag, args.value(flag));
            if (n < 0) throw UsageError(flag + " must not be negative");
            r.tolerance.max_bad_pixels = std::size_t(n);
        } else if (flag == "--max-bad-fraction") {
            const float f = parse_float(flag, args.value(flag));
            if (!(f >= 0.0f && f <= 1.0f)) throw UsageError(flag + " must be between 0 and 1");
            r.tolerance.max_bad_fraction = f;
        } else {
            throw UsageError("compare: unknown option '" + flag + "' (see baryon compare --help)");
        }
    }
    if (r.help) return r;
    if (r.files.size() != 2)
        throw UsageError("compare: expected two images, EXPECTED.png and ACTUAL.png, got " +
                         std::to_string(r.files.size()) + " (see baryon compare --help)");
    if (r.tolerance.max_bad_pixels && r.tolerance.max_bad_fraction)
        throw UsageError("compare: give --max-bad-pixels or --max-bad-fraction, not both");
    if (r.side_by_side && !r.diff)
        throw UsageError("compare: --side-by-side needs --diff FILE to write the image to");
    if (r.diff) {
        for (const std::filesystem::path& input : r.files) {
            std::error_code ec;
            const bool same = r.diff->lexically_normal() == input.lexically_normal() ||
                              (std::filesystem::exists(*r.diff, ec) &&
                               std::filesystem::equivalent(*r.diff, input, ec));
            if (same)
                throw UsageError("compare: refusing to write the diff image over the input " +
                                 input.string());
        }
    }
    return r;
}

// Trouble (as opposed to a difference) exits 2, unlike baryon::Error elsewhere in the CLI.
int trouble(const Error& e) {
    std::cerr << "baryon: error: " << compose(e.place(), e.problem()) << '\n';
    return 2;
}

void print_metrics(const raster::ImageDifference& d, const raster::Tolerance& tolerance,
                   bool passed) {
    std::printf("size: %dx%d\n", d.width, d.height);
    std::printf("max difference: %.4g (%ld/255)\n", double(d.max_difference),
                std::lround(double(d.max_difference) * 255.0));
    std::printf("mean absolute error: %.6g\n", d.mean_absolute_error);
    if (std::isinf(d.psnr_db))
        std::printf("PSNR: inf dB\n");
    else
        std::printf("PSNR: %.2f dB\n", d.psnr_db);
    std::printf("threshold: %.4g (%.3g/255)\n", double(d.threshold), double(d.threshold) * 255.0);
    std::printf("pixels over threshold: %zu of %zu (%.3g%%)\n", d.bad_pixels,
                std::size_t(d.width) * std::size_t(d.height), d.bad_fraction * 100.0);
    if (tolerance.max_bad_pixels)
        std::printf("allowed over threshold: %zu pixels\n", *tolerance.max_bad_pixels);
    else if (tolerance.max_bad_fraction)
        std::printf("allowed over threshold: %.3g%% of the pixels\n",
                    *tolerance.max_bad_fraction * 100.0);
    else
        std::printf("allowed over threshold: none\n");
    std::printf("result: %s\n", passed ? "within tolerance" : "DIFFERENT");
}

}  // namespace

int compare_command(const std::vector<std::string>& argv) {
    const CompareRequest r = parse_compare_args(argv);
    if (r.help) {
        std::cout << kCompareHelp;
        return 0;
    }

    // read_png's messages name the file; the size check's does not, so both names are added.
    raster::Image expected, actual;
    raster::ImageDifference difference;
    try {
        expected = raster::read_png(r.files[0]);
        actual = raster::read_png(r.files[1]);
    } catch (const Error& e) {
        return trouble(e);
    }
    try {
        difference = raster::compare(expected, actual, r.tolerance.threshold);
    } catch (const Error& e) {
        // The size check does not know the files' names.
        return trouble(Error(in_file(e.place(), r.files[0].string() + ", " + r.files[1].string()),
                             e.problem()));
    }
    const bool passed = raster::within(difference, r.tolerance);

    if (r.diff) {
        try {
            raster::Image diff = raster::difference_image(expected, actual, r.tolerance.threshold);
            if (r.side_by_side) diff = raster::side_by_side(expected, actual, diff);
            raster::write_png(diff, *r.diff);
        } catch (const Error& e) {
            return trouble(e);
        }
    }

    if (r.json)
        std::cout << raster::to_json(difference, passed) << '\n';
    else
        print_metrics(difference, r.tolerance, passed);
    return passed ? 0 : 1;
}

}  // namespace baryon::cli
