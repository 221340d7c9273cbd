#include "haf_grasp/io/rgb_image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

namespace haf_grasp {

RgbImage::RgbImage(int width, int height, Rgb background)
    : width_(std::max(1, width)), height_(std::max(1, height)) {
  rgb_.resize(static_cast<std::size_t>(width_) * height_ * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

void RgbImage::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  std::uint8_t* p = &rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3];
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

Rgb RgbImage::get(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return {};
  const std::uint8_t* p = &rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3];
  return {p[0], p[1], p[2]};
}

void RgbImage::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y <= std::min(height_ - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(width_ - 1, x1); ++x) set(x, y, c);
}

void RgbImage::disc(double cx, double cy, double radius, Rgb c) {
  const int r = static_cast<int>(std::ceil(radius));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= radius * radius)
        set(static_cast<int>(std::lround(cx)) + dx, static_cast<int>(std::lround(cy)) + dy, c);
}

void RgbImage::line(double x0, double y0, double x1, double y1, Rgb c, int thickness) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    disc(x0 + t * (x1 - x0), y0 + t * (y1 - y0), 0.5 * thickness, c);
  }
}

void RgbImage::writePng(const std::string& path) const {
  std::unique_ptr<FILE, int (*)(FILE*)> fp(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!fp) throw std::runtime_error(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": PNG write failed");
  }
  png_init_io(png, fp.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width_), static_cast<png_uint_32>(height_), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height_; ++y)
    png_write_row(png, const_cast<png_bytep>(&rgb_[static_cast<std::size_t>(y) * width_ * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

namespace {

// The font, drawn for this project: one entry per character, its rows top to bottom separated
// by spaces ('#' = ink). Seven rows; an eighth holds the descenders of g j p q y , ;.
struct GlyphArt {
  char32_t code;
  const char* rows;
};
const GlyphArt kFont[] = {
    {U' ', "..... ..... ..... ..... ..... ..... ....."},
    {U'0', ".###. #...# #..## #.#.# ##..# #...# .###."},
    {U'1', "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'2', ".###. #...# ....# ...#. ..#.. .#... #####"},
    {U'3', "##### ...#. ..#.. ...#. ....# #...# .###."},
    {U'4', "...#. ..##. .#.#. #..#. ##### ...#. ...#."},
    {U'5', "##### #.... ####. ....# ....# #...# .###."},
    {U'6', "..##. .#... #.... ####. #...# #...# .###."},
    {U'7', "##### ....# ...#. ..#.. .#... .#... .#..."},
    {U'8', ".###. #...# #...# .###. #...# #...# .###."},
    {U'9', ".###. #...# #...# .#### ....# ...#. .##.."},
    {U'A', ".###. #...# #...# ##### #...# #...# #...#"},
    {U'B', "####. #...# #...# ####. #...# #...# ####."},
    {U'C', ".###. #...# #.... #.... #.... #...# .###."},
    {U'D', "###.. #..#. #...# #...# #...# #..#. ###.."},
    {U'E', "##### #.... #.... ####. #.... #.... #####"},
    {U'F', "##### #.... #.... ####. #.... #.... #...."},
    {U'G', ".###. #...# #.... #.### #...# #...# .####"},
    {U'H', "#...# #...# #...# ##### #...# #...# #...#"},
    {U'I', ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'J', "..### ...#. ...#. ...#. ...#. #..#. .##.."},
    {U'K', "#...# #..#. #.#.. ##... #.#.. #..#. #...#"},
    {U'L', "#.... #.... #.... #.... #.... #.... #####"},
    {U'M', "#...# ##.## #.#.# #.#.# #...# #...# #...#"},
    {U'N', "#...# #...# ##..# #.#.# #..## #...# #...#"},
    {U'O', ".###. #...# #...# #...# #...# #...# .###."},
    {U'P', "####. #...# #...# ####. #.... #.... #...."},
    {U'Q', ".###. #...# #...# #...# #.#.# #..#. .##.#"},
    {U'R', "####. #...# #...# ####. #.#.. #..#. #...#"},
    {U'S', ".#### #.... #.... .###. ....# ....# ####."},
    {U'T', "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#.."},
    {U'U', "#...# #...# #...# #...# #...# #...# .###."},
    {U'V', "#...# #...# #...# #...# #...# .#.#. ..#.."},
    {U'W', "#...# #...# #...# #.#.# #.#.# #.#.# .#.#."},
    {U'X', "#...# #...# .#.#. ..#.. .#.#. #...# #...#"},
    {U'Y', "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#.."},
    {U'Z', "##### ....# ...#. ..#.. .#... #.... #####"},
    {U'a', "..... ..... .###. ....# .#### #...# .####"},
    {U'b', "#.... #.... ####. #...# #...# #...# ####."},
    {U'c', "..... ..... .###. #.... #.... #...# .###."},
    {U'd', "....# ....# .#### #...# #...# #...# .####"},
    {U'e', "..... ..... .###. #...# ##### #.... .###."},
    {U'f', "..##. .#..# .#... ###.. .#... .#... .#..."},
    {U'g', "..... ..... .#### #...# #...# .#### ....# .###."},
    {U'h', "#.... #.... #.##. ##..# #...# #...# #...#"},
    {U'i', "..#.. ..... .##.. ..#.. ..#.. ..#.. .###."},
    {U'j', "...#. ..... ..##. ...#. ...#. ...#. #..#. .##.."},
    {U'k', "#.... #.... #..#. #.#.. ##... #.#.. #..#."},
    {U'l', ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'm', "..... ..... ##.#. #.#.# #.#.# #...# #...#"},
    {U'n', "..... ..... #.##. ##..# #...# #...# #...#"},
    {U'o', "..... ..... .###. #...# #...# #...# .###."},
    {U'p', "..... ..... ####. #...# #...# ####. #.... #...."},
    {U'q', "..... ..... .#### #...# #...# .#### ....# ....#"},
    {U'r', "..... ..... #.##. ##..# #.... #.... #...."},
    {U's', "..... ..... .#### #.... .###. ....# ####."},
    {U't', ".#... .#... ###.. .#... .#... .#..# ..##."},
    {U'u', "..... ..... #...# #...# #...# #..## .##.#"},
    {U'v', "..... ..... #...# #...# #...# .#.#. ..#.."},
    {U'w', "..... ..... #...# #...# #.#.# #.#.# .#.#."},
    {U'x', "..... ..... #...# .#.#. ..#.. .#.#. #...#"},
    {U'y', "..... ..... #...# #...# #...# .#### ....# .###."},
    {U'z', "..... ..... ##### ...#. ..#.. .#... #####"},
    {U'.', "..... ..... ..... ..... ..... .##.. .##.."},
    {U',', "..... ..... ..... ..... ..... .##.. ..#.. .#..."},
    {U':', "..... .##.. .##.. ..... .##.. .##.. ....."},
    {U';', "..... .##.. .##.. ..... .##.. ..#.. .#..."},
    {U'-', "..... ..... ..... .###. ..... ..... ....."},
    {U'+', "..... ..#.. ..#.. ##### ..#.. ..#.. ....."},
    {U'(', "...#. ..#.. .#... .#... .#... ..#.. ...#."},
    {U')', ".#... ..#.. ...#. ...#. ...#. ..#.. .#..."},
    {U'/', "..... ....# ...#. ..#.. .#... #.... ....."},
    {U'=', "..... ..... ##### ..... ##### ..... ....."},
    {U'%', "##... ##..# ...#. ..#.. .#... #..## ...##"},
    {U'\'', "..#.. ..#.. .#... ..... ..... ..... ....."},
    {U'[', ".###. .#... .#... .#... .#... .#... .###."},
    {U']', ".###. ...#. ...#. ...#. ...#. ...#. .###."},
    {U'_', "..... ..... ..... ..... ..... ..... #####"},
    {U'!', "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#.."},
    {U'?', ".###. #...# ....# ...#. ..#.. ..... ..#.."},
    {U'<', "..... ....# ..##. ##... ..##. ....# ....."},
    {U'>', "..... #.... .##.. ...## .##.. #.... ....."},
    {U'\u00B0', ".##.. #..#. #..#. .##.. ..... ..... ....."},
    {U'\u00D7', "..... #...# .#.#. ..#.. .#.#. #...# ....."},
};

Glyph parseGlyph(const GlyphArt& art) {
  Glyph g{};
  int row = 0, col = 0;
  for (const char* p = art.rows; *p; ++p) {
    if (*p == ' ') {
      if (col != kGlyphWidth) throw std::logic_error("font: bad row width");
      ++row;
      col = 0;
      continue;
    }
    if (row >= kGlyphHeight || col >= kGlyphWidth) throw std::logic_error("font: glyph too large");
    if (*p == '#') g[row] |= static_cast<std::uint8_t>(1u << (kGlyphWidth - 1 - col));
    ++col;
  }
  if (col != kGlyphWidth || row < 6) throw std::logic_error("font: glyph too small");
  return g;
}

const std::map<char32_t, Glyph>& font() {
  static const std::map<char32_t, Glyph> f = [] {
    std::map<char32_t, Glyph> m;
    for (const GlyphArt& a : kFont) m[a.code] = parseGlyph(a);
    return m;
  }();
  return f;
}

// Drawn for characters the font lacks: a box.
const Glyph kMissing = {0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F, 0x00};

}  // namespace

const Glyph* glyph(char32_t c) {
  const auto& f = font();
  const auto it = f.find(c);
  return it == f.end() ? nullptr : &it->second;
}

std::u32string decodeUtf8(const std::string& text) {
  std::u32string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    const int extra = b < 0x80           ? 0
                      : (b >> 5) == 0x6  ? 1
                      : (b >> 4) == 0xE  ? 2
                      : (b >> 3) == 0x1E ? 3
                                         : -1;
    bool ok = extra >= 0 && i + extra < text.size();
    char32_t c = extra == 0 ? b : extra == 1 ? (b & 0x1F) : extra == 2 ? (b & 0x0F) : (b & 0x07);
    for (int k = 1; ok && k <= extra; ++k) {
      const auto n = static_cast<unsigned char>(text[i + k]);
      ok = (n >> 6) == 0x2;
      c = (c << 6) | (n & 0x3F);
    }
    out.push_back(ok ? c : U'\uFFFD');
    i += ok ? extra + 1 : 1;
  }
  return out;
}

int textWidth(const std::string& text, int scale) {
  const auto n = static_cast<int>(decodeUtf8(text).size());
  return n == 0 ? 0 : (n * kGlyphAdvance - 1) * scale;
}

void RgbImage::text(int x, int y, const std::string& text, Rgb c, int scale) {
  for (const char32_t code : decodeUtf8(text)) {
    const Glyph* g = glyph(code);
    const Glyph& bits = g ? *g : kMissing;
    for (int r = 0; r < kGlyphHeight; ++r)
      for (int col = 0; col < kGlyphWidth; ++col)
        if (bits[r] & (1u << (kGlyphWidth - 1 - col)))
          fillRect(x + col * scale, y + r * scale, x + (col + 1) * scale - 1,
                   y + (r + 1) * scale - 1, c);
    x += kGlyphAdvance * scale;
  }
}

Rgb colourRamp(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  // Piecewise-linear: dark blue, teal, green, yellow.
  static const double stops[4][3] = {{20, 30, 90}, {30, 130, 150}, {80, 190, 70}, {250, 230, 40}};
  const double s = t * 3.0;
  const int i = std::min(2, static_cast<int>(s));
  const double f = s - i;
  auto mix = [&](int k) {
    return static_cast<std::uint8_t>(
        std::lround(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])));
  };
  return {mix(0), mix(1), mix(2)};
}

}  // namespace haf_grasp
