#include "haf_grasp/training/augmentation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace haf_grasp {
namespace training {

std::vector<float> mirrorColumns(const std::vector<float>& in, int w) {
  std::vector<float> out(in.size());
  for (int r = 0; r < w; ++r)
    for (int c = 0; c < w; ++c)
      out[static_cast<std::size_t>(r * w + c)] = in[static_cast<std::size_t>(r * w + (w - 1 - c))];
  return out;
}

std::vector<float> mirrorRows(const std::vector<float>& in, int w) {
  std::vector<float> out(in.size());
  for (int r = 0; r < w; ++r)
    for (int c = 0; c < w; ++c)
      out[static_cast<std::size_t>(r * w + c)] = in[static_cast<std::size_t>((w - 1 - r) * w + c)];
  return out;
}

std::vector<float> truncateRows(const std::vector<float>& in, int w, int keep) {
  std::vector<float> out(in);
  const int centre = w / 2;  // the window centre is the corner between rows centre-1 and centre
  for (int r = 0; r < w; ++r) {
    if (r >= centre - keep && r < centre + keep) continue;
    std::fill(out.begin() + r * w, out.begin() + (r + 1) * w, 0.0f);
  }
  return out;
}

std::vector<float> invertHeights(const std::vector<float>& in) {
  const float top = in.empty() ? 0.0f : *std::max_element(in.begin(), in.end());
  std::vector<float> out(in.size());
  std::transform(in.begin(), in.end(), out.begin(), [top](float h) { return top - h; });
  return out;
}

Dataset augment(const Dataset& in, const AugmentParameters& p, std::vector<int>* source) {
  const int w = in.window;
  const std::size_t cells = static_cast<std::size_t>(w) * w;
  if (in.heights.size() != cells * in.size())
    throw std::invalid_argument("augment: heights/labels size mismatch");
  Dataset out = in;
  if (source) {
    source->resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) (*source)[i] = static_cast<int>(i);
  }
  std::size_t current = 0;  // input example being transformed
  auto add = [&](const std::vector<float>& win, int label) {
    out.heights.insert(out.heights.end(), win.begin(), win.end());
    out.labels.push_back(label);
    if (source) source->push_back(static_cast<int>(current));
  };
  auto each = [&](auto&& transform) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      const std::vector<float> win(in.heights.begin() + static_cast<long>(i * cells),
                                   in.heights.begin() + static_cast<long>((i + 1) * cells));
      current = i;
      transform(win, in.labels[i]);
    }
  };
  if (p.mirror) {
    each([&](const std::vector<float>& x, int y) { add(mirrorColumns(x, w), y); });
    each([&](const std::vector<float>& x, int y) { add(mirrorRows(x, w), y); });
    each([&](const std::vector<float>& x, int y) { add(mirrorRows(mirrorColumns(x, w), w), y); });
  }
  for (double s : p.height_scales) {
    if (!(s > 0)) throw std::invalid_argument("augment: height scales must be > 0");
    each([&](const std::vector<float>& x, int y) {
      std::vector<float> v(x);
      for (float& h : v) h = static_cast<float>(h * s);
      add(v, y);
    });
  }
  if (p.truncate_keep_rows > 0 && p.truncate_keep_rows < w / 2)
    each([&](const std::vector<float>& x, int y) {
      add(truncateRows(x, w, p.truncate_keep_rows), y);
    });
  if (p.invert_positives)
    each([&](const std::vector<float>& x, int y) {
      if (y > 0) add(invertHeights(x), -1);
    });
  return out;
}

Dataset withFlatTableCopies(const Dataset& in, double below, std::vector<int>* source) {
  if (!(below > 0) || !std::isfinite(below))
    throw std::invalid_argument("withFlatTableCopies: the height must be > 0 m");
  Dataset out = in;
  Dataset flat = in;
  for (float& h : flat.heights)
    if (std::abs(h) < below) h = 0.0f;
  out.append(flat);
  if (source) {
    source->resize(2 * in.size());
    for (std::size_t i = 0; i < in.size(); ++i)
      (*source)[i] = (*source)[in.size() + i] = static_cast<int>(i);
  }
  return out;
}

}  // namespace training
}  // namespace haf_grasp
