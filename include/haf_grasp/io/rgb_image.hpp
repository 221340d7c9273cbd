// Minimal RGB raster with a libpng writer, for the pictures the tools write.
#pragma once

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
  /// @throw std::runtime_error naming the file.
  void writePng(const std::string& path) const;

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

/// Colour for t in [0, 1] on a dark-blue -> green -> yellow ramp (clamped).
Rgb colourRamp(double t);

}  // namespace haf_grasp
