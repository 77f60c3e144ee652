// The legend overlay, drawn on the CPU into the finished picture so every backend shows the
// same legend. Text uses a small built-in 5x9 bitmap font (lower case, digits, a little
// punctuation and N; other upper case letters fall back to lower case), enough for labels.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string_view>

#include "prehensile/render/renderer.hpp"

namespace prehensile::render {

namespace {

constexpr int kGlyphWidth = 5, kGlyphHeight = 9;

struct Glyph {
  char c;
  const char* rows[kGlyphHeight];
};

// '#' = ink. Rows 0-6 are the body, 7-8 hold descenders.
constexpr Glyph kGlyphs[] = {
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####", ".....", "....."}},
    {'b', {"#....", "#....", "####.", "#...#", "#...#", "#...#", "####.", ".....", "....."}},
    {'c', {".....", ".....", ".###.", "#....", "#....", "#....", ".###.", ".....", "....."}},
    {'d', {"....#", "....#", ".####", "#...#", "#...#", "#...#", ".####", ".....", "....."}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###.", ".....", "....."}},
    {'f', {"..##.", ".#...", "####.", ".#...", ".#...", ".#...", ".#...", ".....", "....."}},
    {'g', {".....", ".....", ".####", "#...#", "#...#", "#...#", ".####", "....#", ".###."}},
    {'h', {"#....", "#....", "####.", "#...#", "#...#", "#...#", "#...#", ".....", "....."}},
    {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###.", ".....", "....."}},
    {'j', {"...#.", ".....", "..##.", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#.", ".....", "....."}},
    {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###.", ".....", "....."}},
    {'m', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#.#.#", "#.#.#", ".....", "....."}},
    {'n', {".....", ".....", "####.", "#...#", "#...#", "#...#", "#...#", ".....", "....."}},
    {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###.", ".....", "....."}},
    {'p', {".....", ".....", "####.", "#...#", "#...#", "#...#", "####.", "#....", "#...."}},
    {'q', {".....", ".....", ".####", "#...#", "#...#", "#...#", ".####", "....#", "....#"}},
    {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#....", ".....", "....."}},
    {'s', {".....", ".....", ".####", "#....", ".###.", "....#", "####.", ".....", "....."}},
    {'t', {".#...", ".#...", "####.", ".#...", ".#...", ".#..#", "..##.", ".....", "....."}},
    {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#", ".....", "....."}},
    {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#..", ".....", "....."}},
    {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#.", ".....", "....."}},
    {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", ".....", "....."}},
    {'y', {".....", ".....", "#...#", "#...#", "#...#", "#...#", ".####", "....#", ".###."}},
    {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####", ".....", "....."}},
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###.", ".....", "....."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###.", ".....", "....."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####", ".....", "....."}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###.", ".....", "....."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#.", ".....", "....."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###.", ".....", "....."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###.", ".....", "....."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#...", ".....", "....."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###.", ".....", "....."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##..", ".....", "....."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##..", ".....", "....."}},
    {',', {".....", ".....", ".....", ".....", ".....", ".##..", ".##..", "..#..", ".#..."}},
    {'-', {".....", ".....", ".....", ".###.", ".....", ".....", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", ".....", ".....", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", ".....", ".....", "....."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", ".....", ".....", "....."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", ".....", ".....", "....."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#.", ".....", "....."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#...", ".....", "....."}},
    {'N', {"#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#", "#...#", ".....", "....."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####", ".....", "....."}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#..", ".....", "....."}},
};

const Glyph& glyphFor(char c) {
  for (const auto& glyph : kGlyphs) {
    if (glyph.c == c) return glyph;
  }
  const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& glyph : kGlyphs) {
    if (glyph.c == lower) return glyph;
  }
  for (const auto& glyph : kGlyphs) {
    if (glyph.c == '?') return glyph;
  }
  return kGlyphs[0];
}

std::uint8_t toByte(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

// Blends colour (r, g, b) with coverage alpha over the pixels of a clipped rectangle.
void fillRect(Image& image, int x0, int y0, int w, int h, std::array<std::uint8_t, 3> rgb,
              float alpha) {
  const int x1 = std::min(image.width, x0 + w), y1 = std::min(image.height, y0 + h);
  for (int y = std::max(0, y0); y < y1; ++y) {
    for (int x = std::max(0, x0); x < x1; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        p[c] = static_cast<std::uint8_t>(std::lround(p[c] + alpha * (rgb[c] - p[c])));
      }
    }
  }
}

void drawText(Image& image, std::string_view text, int x, int y, int scale,
              std::array<std::uint8_t, 3> rgb) {
  for (char c : text) {
    const Glyph& glyph = glyphFor(c);
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (glyph.rows[row][col] == '#') {
          fillRect(image, x + col * scale, y + row * scale, scale, scale, rgb, 1.0f);
        }
      }
    }
    x += (kGlyphWidth + 1) * scale;
  }
}

}  // namespace

namespace {

// Text about 1/50 of the picture height, never below the font's own size.
int legendScale(int height) { return std::clamp(height / 420, 1, 6); }

// Width of a legend bar's track, in units of the text scale (eight glyphs).
constexpr int kBarTrack = 48;

}  // namespace

PixelBox legendBox(const Scene& scene, int width, int height) {
  if ((scene.legend.empty() && scene.legend_bars.empty()) || width <= 0 || height <= 0) return {};
  const int s = legendScale(height);
  int inner = 0;  // widest row inside the padding
  for (const auto& entry : scene.legend)
    inner = std::max(inner, 8 * s + 4 * s + static_cast<int>(entry.label.size()) * 6 * s);
  for (const auto& bar : scene.legend_bars)
    inner = std::max(inner, kBarTrack * s + 4 * s + static_cast<int>(bar.label.size()) * 6 * s);
  const int rows = static_cast<int>(scene.legend.size() + scene.legend_bars.size());
  return {8 * s, 8 * s, 2 * 5 * s + inner, 2 * 5 * s + rows * 12 * s - 3 * s};
}

void drawLegend(const Scene& scene, Image& image) {
  if ((scene.legend.empty() && scene.legend_bars.empty()) || image.empty()) return;
  const int s = legendScale(image.height);
  const int margin = 8 * s, pad = 5 * s, line = 12 * s, swatch = 8 * s;
  const PixelBox box = legendBox(scene, image.width, image.height);
  const int panel_w = box.width, panel_h = box.height;
  fillRect(image, margin, margin, panel_w, panel_h, {255, 255, 255}, 0.85f);
  const std::array<std::uint8_t, 3> border{170, 170, 170};
  fillRect(image, margin, margin, panel_w, 1, border, 1.0f);
  fillRect(image, margin, margin + panel_h - 1, panel_w, 1, border, 1.0f);
  fillRect(image, margin, margin, 1, panel_h, border, 1.0f);
  fillRect(image, margin + panel_w - 1, margin, 1, panel_h, border, 1.0f);
  int y = margin + pad;
  const int x = margin + pad;
  for (const auto& entry : scene.legend) {
    // Translucent things show their colour at their alpha over white, as in the picture,
    // but never so faint that the swatch disappears.
    const float alpha = std::max(entry.color.a, 0.5f);
    fillRect(image, x, y, swatch, swatch, {60, 60, 60}, 1.0f);
    fillRect(image, x + 1, y + 1, swatch - 2, swatch - 2, {255, 255, 255}, 1.0f);
    fillRect(image, x + 1, y + 1, swatch - 2, swatch - 2,
             {toByte(entry.color.r), toByte(entry.color.g), toByte(entry.color.b)}, alpha);
    drawText(image, entry.label, x + swatch + 4 * s, y - s, s, {40, 40, 40});
    y += line;
  }
  for (const auto& bar : scene.legend_bars) {
    // The track is the range; the fill runs from zero (clamped into the range) to the value.
    const int track = kBarTrack * s, inside = track - 2;
    fillRect(image, x, y, track, swatch, {60, 60, 60}, 1.0f);
    fillRect(image, x + 1, y + 1, inside, swatch - 2, {255, 255, 255}, 1.0f);
    const double span = bar.upper - bar.lower;
    const auto at = [&](double v) {
      const double f = span > 0.0 ? std::clamp((v - bar.lower) / span, 0.0, 1.0) : 0.5;
      return x + 1 + static_cast<int>(std::lround(f * (inside - 1)));
    };
    const int zero = at(0.0), value = std::isfinite(bar.value) ? at(bar.value) : zero;
    const int from = std::min(zero, value), to = std::max(zero, value);
    fillRect(image, from, y + 1, to - from + 1, swatch - 2,
             {toByte(bar.color.r), toByte(bar.color.g), toByte(bar.color.b)},
             std::max(bar.color.a, 0.5f));
    if (zero > x + 1 && zero < x + inside) fillRect(image, zero, y, 1, swatch, {60, 60, 60}, 1.0f);
    drawText(image, bar.label, x + track + 4 * s, y - s, s, {40, 40, 40});
    y += line;
  }
}

}  // namespace prehensile::render
