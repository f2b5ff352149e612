// What the GL suites measure in a rendered picture: which pixels are the figure (or an object),
// and in how many pieces they come.
#ifndef LIVE_STUDIO_TESTS_IMAGE_MEASURES_HPP
#define LIVE_STUDIO_TESTS_IMAGE_MEASURES_HPP

#include <QColor>
#include <QImage>

#include <algorithm>
#include <cstdlib>
#include <queue>
#include <vector>

namespace live::studio::test {

// The saturated pixels: neither the sky's flat colour (SceneRenderer's clear colour) nor the
// grey ground, grid and labels. The body's clay, the capsules' and the objects' colours are
// saturated; those are not.
inline std::vector<bool> figure_mask(const QImage& image) {
  const QColor sky = QColor::fromRgbF(0.62f, 0.70f, 0.78f);
  std::vector<bool> mask(static_cast<size_t>(image.width()) * image.height(), false);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      const bool is_sky = std::abs(c.red() - sky.red()) <= 2 &&
                          std::abs(c.green() - sky.green()) <= 2 &&
                          std::abs(c.blue() - sky.blue()) <= 2;
      mask[static_cast<size_t>(y) * image.width() + x] = !is_sky && c.hsvSaturationF() > 0.15f;
    }
  return mask;
}

// The sizes of the mask's pieces (4-connected) of at least `least` pixels, largest first.
inline std::vector<int> pieces(const std::vector<bool>& mask, int width, int height,
                               int least = 20) {
  std::vector<int> label(mask.size(), -1), sizes;
  for (size_t start = 0; start < mask.size(); ++start) {
    if (!mask[start] || label[start] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    int size = 0;
    std::queue<size_t> open;
    open.push(start);
    label[start] = id;
    while (!open.empty()) {
      const size_t at = open.front();
      open.pop();
      ++size;
      const int x = static_cast<int>(at % width), y = static_cast<int>(at / width);
      const int next[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const auto& [nx, ny] : next) {
        if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
        const size_t n = static_cast<size_t>(ny) * width + nx;
        if (mask[n] && label[n] < 0) {
          label[n] = id;
          open.push(n);
        }
      }
    }
    sizes.push_back(size);
  }
  std::vector<int> kept;
  for (int size : sizes)
    if (size >= least) kept.push_back(size);
  std::sort(kept.rbegin(), kept.rend());
  return kept;
}

inline std::vector<int> pieces(const QImage& image, int least = 20) {
  return pieces(figure_mask(image), image.width(), image.height(), least);
}

}  // namespace live::studio::test

#endif  // LIVE_STUDIO_TESTS_IMAGE_MEASURES_HPP
