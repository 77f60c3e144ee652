#include "prehensile/render/image.hpp"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace prehensile::render {

Image::Image(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a)
    : width(w), height(h), rgba(4 * static_cast<std::size_t>(w) * h) {
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = r;
    rgba[i + 1] = g;
    rgba[i + 2] = b;
    rgba[i + 3] = a;
  }
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

void writePng(const Image& image, const std::filesystem::path& path) {
  if (image.empty()) throw std::runtime_error("cannot write an empty image to " + path.string());
  File file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error("cannot open " + path.string() + " for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("libpng: out of memory writing " + path.string());
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng failed writing " + path.string());
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB_ALPHA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0) throw std::runtime_error("error writing " + path.string());
}

Image readPng(const std::filesystem::path& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) throw std::runtime_error("cannot open " + path.string());
  png_byte signature[8] = {};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    throw std::runtime_error(path.string() + " is not a PNG file");
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error("libpng: out of memory reading " + path.string());
  }
  // Declared before setjmp: a longjmp back here must not skip a live object's destructor.
  Image image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("libpng failed reading " + path.string() + " (corrupt file?)");
  }
  png_init_io(png, file.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  // Normalise every PNG flavour to 8-bit RGBA.
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  if (png_get_rowbytes(png, info) != 4 * static_cast<std::size_t>(image.width)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("unsupported PNG layout in " + path.string());
  }
  image.rgba.resize(4 * static_cast<std::size_t>(image.width) * image.height);
  rows.resize(image.height);
  for (int y = 0; y < image.height; ++y) rows[y] = image.pixel(0, y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

ImageComparison compareImages(const Image& expected, const Image& actual, int per_pixel_threshold,
                              double max_fraction) {
  ImageComparison result;
  result.same_size = expected.width == actual.width && expected.height == actual.height &&
                     expected.rgba.size() == actual.rgba.size();
  if (!result.same_size) return result;
  result.diff = Image(expected.width, expected.height);
  result.max_difference = 0;
  std::size_t differing = 0;
  const std::size_t pixels = static_cast<std::size_t>(expected.width) * expected.height;
  for (std::size_t i = 0; i < pixels; ++i) {
    const std::uint8_t* e = &expected.rgba[4 * i];
    const std::uint8_t* a = &actual.rgba[4 * i];
    int worst = 0;
    for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(e[c]) - int(a[c])));
    result.max_difference = std::max(result.max_difference, worst);
    std::uint8_t* d = &result.diff.rgba[4 * i];
    if (worst > per_pixel_threshold) {
      ++differing;
      d[0] = 255;
      d[1] = d[2] = static_cast<std::uint8_t>(255 - std::max(worst, 64));
    } else {
      // The expected picture, faded, so the red marks can be placed on it.
      const auto grey = static_cast<std::uint8_t>(
          191 + (int(e[0]) * 77 + int(e[1]) * 150 + int(e[2]) * 29) / 256 / 4);
      d[0] = d[1] = d[2] = grey;
    }
    d[3] = 255;
  }
  result.differing_fraction = pixels ? static_cast<double>(differing) / pixels : 0.0;
  result.passed = result.differing_fraction <= max_fraction;
  return result;
}

Image contactSheet(const std::vector<Image>& tiles, int columns, std::uint8_t background_grey) {
  if (tiles.empty() || columns < 1) {
    throw std::invalid_argument("contactSheet: no tiles or no columns");
  }
  const int w = tiles.front().width, h = tiles.front().height;
  for (const auto& tile : tiles) {
    if (tile.width != w || tile.height != h) {
      throw std::invalid_argument("contactSheet: tiles differ in size");
    }
  }
  const int cols = std::min<int>(columns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  Image sheet(cols * w, rows * h, background_grey, background_grey, background_grey);
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    const int x0 = static_cast<int>(t) % cols * w, y0 = static_cast<int>(t) / cols * h;
    for (int y = 0; y < h; ++y) {
      std::copy_n(tiles[t].pixel(0, y), 4 * w, sheet.pixel(x0, y0 + y));
    }
  }
  return sheet;
}

Image downsample(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out(image.width / factor, image.height / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* p = image.pixel(x * factor, y * factor + dy);
        for (int dx = 0; dx < factor; ++dx, p += 4) {
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
        }
      }
      std::uint8_t* o = out.pixel(x, y);
      for (int c = 0; c < 4; ++c) o[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return out;
}

}  // namespace prehensile::render
