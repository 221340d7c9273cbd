// Minimal RGB raster for the benchmark report (libpng writer, lines, boxes, colour maps).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace haf_grasp {
namespace sim {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class RgbImage {
 public:
  RgbImage(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  void set(int x, int y, Rgb c);  ///< ignores pixels outside the image
  Rgb get(int x, int y) const;
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);  ///< inclusive corners
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  void disc(double x, double y, double radius, Rgb c);
  /// @throw SimError(kIo) naming the file.
  void writePng(const std::string& path) const;

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

/// Colour for t in [0, 1] on a perceptually ordered blue-to-yellow ramp.
Rgb colourRamp(double t);

}  // namespace sim
}  // namespace haf_grasp
