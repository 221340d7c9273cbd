// Minimal RGB raster with a libpng writer and a built-in bitmap font, for the pictures the
// tools write (there is no font library in the project).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace haf_grasp {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class RgbImage {
 public:
  RgbImage(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  void set(int x, int y, Rgb c);  ///< pixels outside the image are ignored
  Rgb get(int x, int y) const;
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);  ///< inclusive corners, clipped
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  void disc(double x, double y, double radius, Rgb c);
  /// Draws UTF-8 @p text with the built-in font (glyph()), its top-left corner at (x, y), each
  /// font pixel a @p scale x @p scale block. Characters without a glyph are drawn as a box.
  void text(int x, int y, const std::string& text, Rgb c, int scale = 1);
  /// @throw std::runtime_error naming the file.
  void writePng(const std::string& path) const;

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

/// The built-in font: 5 x 7 pixel glyphs (capitals and digits use rows 0-6, row 7 holds the
/// descenders of g j p q y , ;) for printable ASCII letters, digits, common punctuation, the
/// degree sign and the multiplication sign.
constexpr int kGlyphWidth = 5;
constexpr int kGlyphHeight = 8;
constexpr int kGlyphAdvance = 6;  ///< [font pixels] per character, including one blank column
using Glyph =
    std::array<std::uint8_t, kGlyphHeight>;  ///< rows top to bottom; bit 4 = leftmost column
/// The glyph of Unicode code point @p c, or nullptr when the font has none.
const Glyph* glyph(char32_t c);
/// Code points of UTF-8 @p text (an invalid byte becomes U+FFFD).
std::u32string decodeUtf8(const std::string& text);
/// Width in pixels of @p text drawn at @p scale (no trailing blank column); 0 for "".
int textWidth(const std::string& text, int scale = 1);
/// Height in pixels of one line at @p scale (glyph rows, descender included).
inline int textHeight(int scale = 1) { return kGlyphHeight * scale; }

/// Colour for t in [0, 1] on a dark-blue -> green -> yellow ramp (clamped).
Rgb colourRamp(double t);

}  // namespace haf_grasp
