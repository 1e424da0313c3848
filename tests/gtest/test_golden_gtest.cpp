// baryon/testing/gtest.h: the golden helper as GoogleTest assertions. What the helper decides is
// tested in tests/test_golden_check.cpp; here, that the adapter passes, fails and reports as it.
#include "baryon/testing/gtest.h"

#include <stdlib.h>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using baryon::raster::Image;
using baryon::testing::GoldenOptions;
using baryon::testing::matches_golden;

namespace {

class GoldenAdapter : public ::testing::Test {
  protected:
    void SetUp() override {
        ::unsetenv("BARYON_UPDATE_GOLDEN");
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        for (int i = 0; i < 8; ++i) image_.at(i, i)[1] = 200;
        baryon::raster::write_png(image_, golden_);
    }

    const fs::path dir_ =
        fs::path(BARYON_TEST_TMP) /
        ("gtest-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    const fs::path golden_ = dir_ / "square.png";
    const GoldenOptions options_{2.0f / 255.0f, 0, std::nullopt, dir_ / "out"};
    Image image_{8, 8};
};

TEST_F(GoldenAdapter, SameImagePasses) {
    BARYON_EXPECT_GOLDEN(image_, golden_, options_);
    EXPECT_TRUE(matches_golden(image_, golden_, options_));
}

TEST_F(GoldenAdapter, FailureMessageNamesTheImagesWritten) {
    Image changed = image_;
    changed.at(3, 5)[0] = 255;
    const ::testing::AssertionResult r = matches_golden(changed, golden_, options_);
    ASSERT_FALSE(r);
    const std::string message = r.message();
    EXPECT_NE(message.find("1 of 64 pixels differ"), std::string::npos) << message;
    EXPECT_NE(message.find((dir_ / "out" / "square.diff.png").string()), std::string::npos)
        << message;
    EXPECT_TRUE(fs::exists(dir_ / "out" / "square.actual.png"));
}

TEST_F(GoldenAdapter, MissingGoldenFailsAndIsNotCreated) {
    const fs::path missing = dir_ / "missing.png";
    const ::testing::AssertionResult r = matches_golden(image_, missing, options_);
    EXPECT_FALSE(r);
    EXPECT_NE(std::string(r.message()).find("BARYON_UPDATE_GOLDEN=1"), std::string::npos);
    EXPECT_FALSE(fs::exists(missing));
}

TEST_F(GoldenAdapter, UpdateModePassesAndRewrites) {
    Image changed = image_;
    changed.at(0, 7)[2] = 255;
    ::setenv("BARYON_UPDATE_GOLDEN", "1", 1);
    const ::testing::AssertionResult r = matches_golden(changed, golden_, options_);
    ::unsetenv("BARYON_UPDATE_GOLDEN");
    EXPECT_TRUE(r);
    EXPECT_NE(std::string(r.message()).find("updated golden"), std::string::npos);
    EXPECT_EQ(baryon::raster::read_png(golden_).pixels, changed.pixels);
}

}  // namespace
