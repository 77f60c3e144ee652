#include <gtest/gtest.h>

#include <filesystem>

#include "prehensile/render/image.hpp"
#include "render_test_support.hpp"

namespace prehensile::render {
namespace {

// Shifts a picture right by dx pixels, repeating the first column.
Image shifted(const Image& image, int dx) {
  Image out = image;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* src = image.pixel(std::max(0, x - dx), y);
      std::copy_n(src, 4, out.pixel(x, y));
    }
  }
  return out;
}

TEST(Image, PngRoundTrip) {
  Image image(37, 21, 10, 20, 30, 255);
  image.pixel(5, 7)[0] = 200;
  image.pixel(36, 20)[3] = 128;
  const auto path = std::filesystem::path(PREHENSILE_RENDER_TEST_OUTPUT) / "roundtrip.png";
  std::filesystem::create_directories(path.parent_path());
  writePng(image, path);
  EXPECT_TRUE(readPng(path) == image);
}

TEST(Image, ReadPngNamesTheFile) {
  try {
    readPng("/nonexistent/picture.png");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/picture.png"), std::string::npos);
  }
  const auto path = std::filesystem::path(PREHENSILE_RENDER_TEST_OUTPUT) / "not-a.png";
  std::filesystem::create_directories(path.parent_path());
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("hello, not a png", f);
    std::fclose(f);
  }
  EXPECT_THROW(readPng(path), std::runtime_error);
}

TEST(CompareImages, IdenticalPicturesPass) {
  const Image image = test::sharedRenderer().render(test::cubeScene(), 80, 60);
  const ImageComparison result = compareImages(image, image);
  EXPECT_TRUE(result.passed);
  EXPECT_EQ(result.differing_fraction, 0.0);
  EXPECT_EQ(result.max_difference, 0);
  EXPECT_EQ(result.diff.width, 80);
}

TEST(CompareImages, ShiftedPictureFails) {
  const Image image = test::sharedRenderer().render(test::cubeScene(), 80, 60);
  const ImageComparison result = compareImages(image, shifted(image, 3), 16, 0.01);
  EXPECT_FALSE(result.passed);
  EXPECT_GT(result.differing_fraction, 0.01);
  EXPECT_GT(result.max_difference, 100);
  // The diff marks the differing pixels in red.
  int red = 0;
  for (std::size_t i = 0; i < result.diff.rgba.size(); i += 4) {
    red += result.diff.rgba[i] == 255 && result.diff.rgba[i + 1] < 200;
  }
  EXPECT_EQ(red, static_cast<int>(std::lround(result.differing_fraction * 80 * 60)));
}

TEST(CompareImages, ThresholdAndFractionTolerateSmallDifferences) {
  Image a(50, 50, 100, 100, 100), b = a;
  for (int i = 0; i < 50; ++i) b.pixel(i, i)[1] = 103;  // 2% off by 3
  b.pixel(10, 20)[2] = 180;                             // one pixel far off
  EXPECT_TRUE(compareImages(a, b, 3, 0.0005).passed);
  EXPECT_FALSE(compareImages(a, b, 2, 0.01).passed);
  EXPECT_TRUE(compareImages(a, b, 2, 0.03).passed);
  EXPECT_EQ(compareImages(a, b, 2, 0.03).max_difference, 80);
}

TEST(CompareImages, DifferentSizesFail) {
  const ImageComparison result = compareImages(Image(10, 10), Image(10, 11), 255, 1.0);
  EXPECT_FALSE(result.passed);
  EXPECT_FALSE(result.same_size);
}

TEST(ContactSheet, TilesRowMajor) {
  const std::vector<Image> tiles = {Image(4, 3, 10), Image(4, 3, 20), Image(4, 3, 30)};
  const Image sheet = contactSheet(tiles, 2);
  EXPECT_EQ(sheet.width, 8);
  EXPECT_EQ(sheet.height, 6);
  EXPECT_EQ(sheet.pixel(0, 0)[0], 10);
  EXPECT_EQ(sheet.pixel(4, 0)[0], 20);
  EXPECT_EQ(sheet.pixel(0, 3)[0], 30);
  EXPECT_EQ(sheet.pixel(4, 3)[0], 255);  // padding
  EXPECT_THROW(contactSheet({Image(4, 3), Image(3, 4)}, 2), std::invalid_argument);
}

TEST(Downsample, AveragesBlocks) {
  Image image(4, 2, 0);
  image.pixel(0, 0)[0] = 255;
  image.pixel(1, 1)[0] = 255;
  const Image small = downsample(image, 2);
  EXPECT_EQ(small.width, 2);
  EXPECT_EQ(small.height, 1);
  EXPECT_EQ(small.pixel(0, 0)[0], 128);
  EXPECT_EQ(small.pixel(1, 0)[0], 0);
}

}  // namespace
}  // namespace prehensile::render
