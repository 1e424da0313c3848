#include "baryon/testing/golden.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string_view>
#include <system_error>

#include "core/error.h"
#include "raster/panels.h"

namespace baryon::testing {

namespace fs = std::filesystem;

namespace {

bool update_requested() {
    const char* update = std::getenv("BARYON_UPDATE_GOLDEN");
    return update != nullptr && std::string_view(update) == "1";
}

fs::path output_folder(const GoldenOptions& options) {
    if (!options.output_dir.empty()) return fs::absolute(options.output_dir);
    const char* env = std::getenv("BARYON_GOLDEN_OUTPUT");
    if (env != nullptr && *env != '\0') return fs::absolute(env);
    return fs::absolute("golden-output");
}

std::string size_text(const raster::Image& image) {
    return std::to_string(image.width) + "x" + std::to_string(image.height);
}

// The golden's pixels, or nullopt with `result` saying why there are none.
std::optional<raster::Image> read_golden(GoldenResult& result) {
    std::error_code ec;
    if (!fs::exists(result.golden, ec)) {
        result.outcome = GoldenOutcome::missing;
        return std::nullopt;
    }
    try {
        return raster::read_png(result.golden);
    } catch (const Error& e) {
        result.outcome = GoldenOutcome::unreadable;
        result.detail = e.what();
        return std::nullopt;
    }
}

// A golden that already has the image's pixels is not rewritten: PNG encoders differ in the bytes
// they write for the same pixels, and an update should touch only the goldens that changed.
GoldenResult update(const raster::Image& image, GoldenResult result) {
    const std::optional<raster::Image> old = read_golden(result);
    result.outcome = GoldenOutcome::updated;
    if (old && old->width == image.width && old->height == image.height &&
        old->pixels == image.pixels) {
        return result;
    }
    if (result.golden.has_parent_path()) fs::create_directories(result.golden.parent_path());
    raster::write_png(image, result.golden);
    result.rewritten = true;
    return result;
}

// Writes the failure's pictures and removes those of an earlier failure that no longer apply, so
// that what the folder holds always belongs to the last run.
void write_failure_images(const raster::Image& image, const raster::Image* expected,
                          const GoldenOptions& options, GoldenResult& result) {
    const fs::path folder = output_folder(options);
    const std::string stem = result.golden.stem().string();
    fs::create_directories(folder);
    result.actual = folder / (stem + ".actual.png");
    raster::write_png(image, result.actual);
    const fs::path diff = folder / (stem + ".diff.png");
    if (expected == nullptr) {
        std::error_code ec;
        fs::remove(diff, ec);
        return;
    }
    const raster::Image difference =
        raster::difference_image(*expected, image, result.tolerance.threshold);
    raster::write_png(raster::side_by_side(*expected, image, difference), diff);
    result.diff = diff;
}

void remove_failure_images(const GoldenOptions& options, const GoldenResult& result) {
    const fs::path folder = output_folder(options);
    const std::string stem = result.golden.stem().string();
    std::error_code ec;
    fs::remove(folder / (stem + ".actual.png"), ec);
    fs::remove(folder / (stem + ".diff.png"), ec);
}

}  // namespace

raster::Tolerance tolerance(const GoldenOptions& options) {
    raster::Tolerance t;
    t.threshold = options.threshold;
    if (options.max_bad_fraction)
        t.max_bad_fraction = options.max_bad_fraction;
    else
        t.max_bad_pixels = options.max_bad;
    return t;
}

GoldenResult check_golden(const raster::Image& image, const fs::path& golden,
                          const GoldenOptions& options) {
    GoldenResult result;
    result.golden = fs::absolute(golden);
    result.tolerance = tolerance(options);
    if (update_requested()) return update(image, std::move(result));

    const std::optional<raster::Image> expected = read_golden(result);
    if (!expected) {
        write_failure_images(image, nullptr, options, result);
        return result;
    }
    if (expected->width != image.width || expected->height != image.height) {
        result.outcome = GoldenOutcome::size_mismatch;
        result.detail = size_text(*expected) + ", the image " + size_text(image);
        write_failure_images(image, nullptr, options, result);
        return result;
    }
    result.difference = raster::compare(*expected, image, result.tolerance.threshold);
    if (raster::within(*result.difference, result.tolerance)) {
        result.outcome = GoldenOutcome::matched;
        remove_failure_images(options, result);
        return result;
    }
    result.outcome = GoldenOutcome::different;
    write_failure_images(image, &*expected, options, result);
    return result;
}

namespace {

std::string allowed_text(const raster::Tolerance& t) {
    std::ostringstream out;
    if (t.max_bad_pixels && *t.max_bad_pixels > 0)
        out << *t.max_bad_pixels << " allowed";
    else if (t.max_bad_fraction)
        out << *t.max_bad_fraction * 100.0 << "% allowed";
    else
        out << "none allowed";
    return out.str();
}

void describe_difference(std::ostream& out, const raster::ImageDifference& d,
                         const raster::Tolerance& t) {
    out << d.bad_pixels << " of " << std::size_t(d.width) * std::size_t(d.height)
        << " pixels differ by more than " << t.threshold << " (" << allowed_text(t)
        << "); largest difference " << d.max_difference << " ("
        << std::lround(double(d.max_difference) * 255.0) << "/255), PSNR ";
    if (std::isinf(d.psnr_db))
        out << "inf";
    else
        out << d.psnr_db;
    out << " dB";
}

const char* const kHowToUpdate =
    "\n  to accept the actual image as the golden, rerun with BARYON_UPDATE_GOLDEN=1";

}  // namespace

std::string describe(const GoldenResult& r) {
    std::ostringstream out;
    const std::string golden = r.golden.string();
    switch (r.outcome) {
        case GoldenOutcome::matched:
            out << "golden " << golden << " matches: ";
            describe_difference(out, *r.difference, r.tolerance);
            return out.str();
        case GoldenOutcome::updated:
            if (r.rewritten)
                out << "updated golden " << golden << " (BARYON_UPDATE_GOLDEN=1)";
            else
                out << "golden " << golden
                    << " already has these pixels, left as it is (BARYON_UPDATE_GOLDEN=1)";
            return out.str();
        case GoldenOutcome::different:
            out << "golden " << golden << " differs: ";
            describe_difference(out, *r.difference, r.tolerance);
            break;
        case GoldenOutcome::size_mismatch:
            out << "golden " << golden << " is " << r.detail;
            break;
        case GoldenOutcome::missing:
            out << "missing golden " << golden << " (it is never created by a check)";
            break;
        case GoldenOutcome::unreadable:
            out << "cannot read golden " << golden << ": " << r.detail;
            break;
    }
    out << "\n  expected: " << golden << "\n  actual:   " << r.actual.string();
    if (!r.diff.empty())
        out << "\n  diff:     " << r.diff.string() << " (expected | actual | diff)";
    out << (r.outcome == GoldenOutcome::missing
                ? "\n  to create it from the actual image, rerun with BARYON_UPDATE_GOLDEN=1"
                : kHowToUpdate);
    return out.str();
}

std::ostream& operator<<(std::ostream& out, const GoldenResult& result) {
    return out << describe(result);
}

}  // namespace baryon::testing
