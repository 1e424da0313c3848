// Golden-image checks in a GoogleTest suite, one line each:
//   EXPECT_TRUE(baryon::testing::matches_golden(image, "golden/teapot.png"));
//   BARYON_EXPECT_GOLDEN(image, "golden/teapot.png", {2.0f / 255.0f, 10});
// A failure prints check_golden's description (metrics, the files written, how to update); an
// update under BARYON_UPDATE_GOLDEN=1 is printed to standard output.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "baryon/testing/golden.h"

namespace baryon::testing {

inline ::testing::AssertionResult matches_golden(const raster::Image& image,
                                                 const std::filesystem::path& golden,
                                                 const GoldenOptions& options = {}) {
    const GoldenResult result = check_golden(image, golden, options);
    if (result.outcome == GoldenOutcome::updated) std::cout << describe(result) << '\n';
    return (result.passed() ? ::testing::AssertionSuccess() : ::testing::AssertionFailure())
           << describe(result);
}

}  // namespace baryon::testing

#define BARYON_EXPECT_GOLDEN(image, ...) \
    EXPECT_TRUE(::baryon::testing::matches_golden(image, __VA_ARGS__))
#define BARYON_ASSERT_GOLDEN(image, ...) \
    ASSERT_TRUE(::baryon::testing::matches_golden(image, __VA_ARGS__))
