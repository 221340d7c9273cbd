// The haf_detect picture: the built-in font, the panel layout, the titles and the PNG itself.
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/io/grasp_output.hpp"
#include "haf_grasp/io/rgb_image.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace {

using namespace haf_grasp;

bool ink(const RgbImage& img, int x, int y) { return img.get(x, y).r < 128; }

// '4' as drawn in src/io/rgb_image.cpp, checked by hand: rows top to bottom.
const char* const kFour[8] = {"...#.", "..##.", ".#.#.", "#..#.",
                              "#####", "...#.", "...#.", "....."};

TEST(Font, DrawsTheHandCheckedGlyphOfFour) {
  RgbImage img(9, 12, {255, 255, 255});
  img.text(2, 1, "4", {0, 0, 0});
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 9; ++x) {
      const bool inside = x >= 2 && x < 7 && y >= 1 && y < 9;
      const bool want = inside && kFour[y - 1][x - 2] == '#';
      EXPECT_EQ(ink(img, x, y), want) << "x " << x << " y " << y;
    }
}

TEST(Font, ScaleTwoDrawsTwoByTwoBlocks) {
  RgbImage img(12, 16, {255, 255, 255});
  img.text(0, 0, "4", {0, 0, 0}, 2);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 10; ++x)
      EXPECT_EQ(ink(img, x, y), kFour[y / 2][x / 2] == '#') << x << "," << y;
}

TEST(Font, GlyphBitsAndWidths) {
  const Glyph* one = glyph(U'1');
  ASSERT_NE(one, nullptr);
  // "..#.." ".##.." "..#.." x4 ".###."  (bit 4 = leftmost column)
  const Glyph want = {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E, 0x00};
  EXPECT_EQ(*one, want);
  // the degree sign used in the titles, and a descender row for 'g'
  ASSERT_NE(glyph(U'\u00B0'), nullptr);
  EXPECT_NE((*glyph(U'g'))[7], 0);
  for (const char32_t c : decodeUtf8("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                     "0123456789 .,:;-+()/=%'[]_!?<>\u00B0\u00D7"))
    EXPECT_NE(glyph(c), nullptr) << static_cast<int>(c);
  EXPECT_EQ(glyph(U'\u263A'), nullptr);
  EXPECT_EQ(textWidth(""), 0);
  EXPECT_EQ(textWidth("ab"), 11);           // 2 x 6 - the trailing blank column
  EXPECT_EQ(textWidth("75\u00B0", 2), 34);  // UTF-8 degree sign is one character
}

TEST(Font, UnknownCharacterIsABox) {
  RgbImage img(7, 10, {255, 255, 255});
  img.text(1, 1, "\xE2\x98\xBA", {0, 0, 0});  // U+263A
  EXPECT_TRUE(ink(img, 1, 1));
  EXPECT_TRUE(ink(img, 5, 7));
  EXPECT_FALSE(ink(img, 3, 4));
}

TEST(PanelLayout, GridsShareOneHeightAndOnlyTheFixedBordersStayEmpty) {
  namespace pic = picture;
  const PictureLayout l = layoutPanels({{66, 60, "height grid with top-5 grasps (red = best)"},
                                        {82, 80, "SVM indicator at roll 75\u00B0"},
                                        {82, 80, "weighted evaluation at roll 75\u00B0"}});
  ASSERT_EQ(l.panels.size(), 3u);
  EXPECT_EQ(l.grid_height, 82 * pic::kCellPx);  // the tallest grid at its native 6 px per cell
  EXPECT_NEAR(l.panels[0].cell_px, 492.0 / 66, 1e-12);
  EXPECT_EQ(l.panels[0].grid_width, static_cast<int>(std::lround(60 * 492.0 / 66)));  // 447
  EXPECT_EQ(l.panels[1].grid_width, 480);
  int x = pic::kBorder;
  for (const PanelLayout& p : l.panels) {
    EXPECT_EQ(p.x, x);
    EXPECT_EQ(p.width, p.grid_width);  // wide enough grids: no side margins
    EXPECT_EQ(p.grid_x, p.x);
    for (const std::string& line : p.title_lines)
      EXPECT_LE(textWidth(line, pic::kTextScale), p.width);
    x += p.width + pic::kPanelGap;
  }
  EXPECT_EQ(l.width, x - pic::kPanelGap + pic::kBorder);
  // first title wraps into two lines (43 characters at 12 px > 447 px); the others fit in one
  EXPECT_EQ(l.panels[0].title_lines.size(), 2u);
  EXPECT_EQ(l.panels[1].title_lines.size(), 1u);
  const int line = textHeight(pic::kTextScale);
  EXPECT_EQ(l.title_y, pic::kBorder);
  EXPECT_EQ(l.title_height, 2 * line + 4);
  EXPECT_EQ(l.grid_y, l.title_y + l.title_height + pic::kGap);
  EXPECT_EQ(l.colour_bar_y, l.grid_y + l.grid_height + pic::kGap);
  EXPECT_EQ(l.label_y, l.colour_bar_y + pic::kColourBarHeight + pic::kGap / 2);
  EXPECT_EQ(l.scale_bar_y, l.label_y + line + pic::kGap);
  EXPECT_EQ(l.height, l.scale_bar_y + line + pic::kBorder);
}

TEST(PanelLayout, StretchedGridsAreDrawnInTheSceneProportions) {
  // a grid of opening fraction 1/2 has twice the columns for the same width in metres
  const PictureLayout l = layoutPanels({{60, 60, "a", 1.0}, {60, 120, "b", 2.0}});
  EXPECT_EQ(l.panels[0].grid_width, l.panels[1].grid_width);
  EXPECT_NEAR(l.panels[1].cell_px_x, 0.5 * l.panels[1].cell_px, 1e-12);
}

TEST(PanelLayout, SmallGridsAreEnlargedAndNarrowOnesCentred) {
  const PictureLayout l = layoutPanels({{20, 10, "a"}, {30, 30, "b"}});
  EXPECT_EQ(l.grid_height, picture::kMinGridHeight);
  EXPECT_NEAR(l.panels[1].cell_px, 12.0, 1e-12);
  EXPECT_EQ(l.panels[0].grid_width, 180);
  EXPECT_EQ(l.panels[0].width, picture::kMinPanelWidth);
  EXPECT_EQ(l.panels[0].grid_x, l.panels[0].x + (picture::kMinPanelWidth - 180) / 2);
}

TEST(PictureTitles, NameThePanelAndTheRoll) {
  DetectionResult r;
  r.grasps.resize(3);
  r.best_hypothesis = {75.0 * kPi / 180.0, 0.0, 1.0};
  auto t = pictureTitles(r);
  EXPECT_EQ(t[0], "height grid with top-3 grasps");
  EXPECT_EQ(t[1], "classifier indicator at roll 75\u00B0");
  EXPECT_EQ(t[2], "weighted evaluation at roll 75\u00B0");
  r.best_hypothesis = {345.0 * kPi / 180.0, 20.0 * kPi / 180.0, 0.5};
  t = pictureTitles(r);
  EXPECT_EQ(t[1], "classifier indicator at roll 345\u00B0, tilt 20\u00B0, opening 50%");
  r.grasps.clear();
  EXPECT_EQ(pictureTitles(r)[0], "height grid (no grasp found)");
}

// A 4 x 12 x 6 cm box in the middle of a 30 x 30 cm table.
pcl::PointCloud<pcl::PointXYZ> boxCloud() {
  pcl::PointCloud<pcl::PointXYZ> c;
  for (float x = -0.15f; x <= 0.15f; x += 0.005f)
    for (float y = -0.15f; y <= 0.15f; y += 0.005f)
      c.push_back({x, y, std::abs(x) <= 0.02f && std::abs(y) <= 0.06f ? 0.06f : 0.0f});
  return c;
}

bool whiteRow(const RgbImage& img, int y, int x0, int x1) {
  for (int x = x0; x < x1; ++x) {
    const Rgb c = img.get(x, y);
    if (c.r != 255 || c.g != 255 || c.b != 255) return false;
  }
  return true;
}

bool whiteColumn(const RgbImage& img, int x) {
  for (int y = 0; y < img.height(); ++y) {
    const Rgb c = img.get(x, y);
    if (c.r != 255 || c.g != 255 || c.b != 255) return false;
  }
  return true;
}

TEST(GraspPicture, PngHasTheLayoutSizeAndNoEmptyArea) {
  DetectorParameters p = DetectorParameters::top();
  p.top_k = 3;
  const auto det = GraspDetector::fromModelDir(std::string(HAF_SOURCE_DIR) + "/data/model", p);
  const auto cloud = boxCloud();
  const DetectionResult r = det.detect(cloud);
  ASSERT_FALSE(r.grasps.empty());
  const RgbImage img = renderGraspPicture(det, cloud, r);

  const HypothesisGrids top = det.evaluate(cloud, Hypothesis{});
  const HypothesisGrids best = det.evaluate(cloud, r.best_hypothesis);
  const PictureLayout l = graspPictureLayout(top.grid, best.grid, r);
  // the box scene's first panel is narrow: the legend moves into its title
  EXPECT_FALSE(l.legend_in_footer);
  std::string title;
  for (const auto& line : l.panels[0].title_lines) title += (title.empty() ? "" : " ") + line;
  EXPECT_EQ(title,
            "height grid with top-" + std::to_string(r.grasps.size()) + " grasps (red = best)");
  const auto titles = pictureTitles(r);
  const PictureLayout plain =
      layoutPanels({{top.grid.rows(), top.grid.cols(), titles[0], top.grid.scale_x},
                    {best.grid.rows(), best.grid.cols(), titles[1], best.grid.scale_x},
                    {best.grid.rows(), best.grid.cols(), titles[2], best.grid.scale_x}});
  EXPECT_EQ(plain.width, l.width);
  EXPECT_EQ(img.width(), l.width);
  EXPECT_EQ(img.height(), l.height);

  // Per panel, white rows are the borders, the gaps between title, grid, bar, labels and scale
  // bar, and the blank rows of the text lines; the grid rows are never white.
  for (const PanelLayout& panel : l.panels) {
    int white_rows = 0;
    for (int y = 0; y < img.height(); ++y)
      white_rows += whiteRow(img, y, panel.x, panel.x + panel.width);
    EXPECT_LE(white_rows, 2 * picture::kBorder + 4 * picture::kGap + l.title_height / 2 + 8);
    for (int y = l.grid_y; y < l.grid_y + l.grid_height; ++y)
      EXPECT_FALSE(whiteRow(img, y, panel.grid_x, panel.grid_x + panel.grid_width)) << y;
  }
  // White columns: the borders and the gaps between the panels only.
  int white_columns = 0;
  for (int x = 0; x < img.width(); ++x) white_columns += whiteColumn(img, x);
  // (the box scene's grids are narrower than the panels' minimum width: their side margins count)
  for (const PanelLayout& panel : l.panels) white_columns -= panel.width - panel.grid_width;
  EXPECT_LE(white_columns, 2 * picture::kBorder + 2 * picture::kPanelGap);

  const std::string path = test::scratchDir("png_panels_test") + "/box.png";
  writeGraspPicture(path, det, cloud, r);
  std::ifstream in(path, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), 24);
  ASSERT_TRUE(in);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(header) + 12, 4), "IHDR");
  auto be32 = [&](int o) {
    return (header[o] << 24) | (header[o + 1] << 16) | (header[o + 2] << 8) | header[o + 3];
  };
  EXPECT_EQ(be32(16), l.width);
  EXPECT_EQ(be32(20), l.height);
}

}  // namespace
