#pragma once
// RGBA8 pictures, PNG files and tolerant image comparison (for golden-image tests).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prehensile::render {

/// An 8-bit RGBA picture, rows top-down, 4 bytes per pixel, no padding.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  Image() = default;
  /// A width x height picture filled with one colour.
  Image(int width, int height, std::uint8_t r = 0, std::uint8_t g = 0, std::uint8_t b = 0,
        std::uint8_t a = 255);

  bool empty() const { return width == 0 || height == 0; }
  /// @pre 0 <= x < width, 0 <= y < height (y from the top).
  std::uint8_t* pixel(int x, int y) { return &rgba[4 * (static_cast<std::size_t>(y) * width + x)]; }
  const std::uint8_t* pixel(int x, int y) const {
    return &rgba[4 * (static_cast<std::size_t>(y) * width + x)];
  }
  bool operator==(const Image&) const = default;
};

/// Writes an 8-bit RGBA PNG. @throws std::runtime_error naming the path.
void writePng(const Image& image, const std::filesystem::path& path);
/// Reads any PNG (grey, palette, 16-bit and alpha-less files are converted to RGBA8).
/// @throws std::runtime_error naming the path.
Image readPng(const std::filesystem::path& path);

struct ImageComparison {
  bool passed = false;  ///< Same size and differing_fraction <= max_fraction.
  bool same_size = false;
  double differing_fraction = 1.0;  ///< Pixels whose largest channel difference > threshold.
  int max_difference = 255;         ///< Largest channel difference over all pixels (0..255).
  /// The expected picture greyed out, differing pixels in red (empty when sizes differ).
  Image diff;
};

/// Compares two pictures: a pixel differs when any channel differs by more than
/// `per_pixel_threshold` (0..255); the comparison passes when at most `max_fraction` (0..1)
/// of the pixels differ.
ImageComparison compareImages(const Image& expected, const Image& actual,
                              int per_pixel_threshold = 0, double max_fraction = 0.0);

/// Tiles pictures of equal size into a sheet with `columns` columns, row-major, padding the
/// last row with `background`. @throws std::invalid_argument when sizes differ or none given.
Image contactSheet(const std::vector<Image>& tiles, int columns,
                   std::uint8_t background_grey = 255);

/// Averages each factor x factor block (supersampling resolve). @pre dimensions divisible.
Image downsample(const Image& image, int factor);

}  // namespace prehensile::render
