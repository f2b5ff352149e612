#include "live/host/weight.hpp"

#include <algorithm>
#include <cmath>

namespace live {

namespace {
constexpr const char* kShapeNames[] = {"constant", "rise", "ease_in", "bell", "keys"};
constexpr double kPi = 3.14159265358979323846;
}  // namespace

float WeightFunction::evaluate(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  double w = 0.0;
  switch (shape) {
    case LIVE_WEIGHT_CONSTANT:
      w = value;
      break;
    case LIVE_WEIGHT_RISE:
      w = value * u;
      break;
    case LIVE_WEIGHT_EASE_IN:
      w = value * u * u * (3.0 - 2.0 * u);
      break;
    case LIVE_WEIGHT_BELL: {
      const double s = std::sin(kPi * u);
      w = value * s * s;
      break;
    }
    case LIVE_WEIGHT_KEYS: {
      if (keys.empty()) break;
      if (u <= keys.front().first) {
        w = keys.front().second;
        break;
      }
      if (u >= keys.back().first) {
        w = keys.back().second;
        break;
      }
      // Few keys (a hand-drawn curve): a linear walk is the fastest search.
      size_t i = 1;
      while (keys[i].first < u)
        ++i;
      const auto& [u0, w0] = keys[i - 1];
      const auto& [u1, w1] = keys[i];
      w = w0 + (w1 - w0) * (u - u0) / (u1 - u0);
      break;
    }
  }
  return static_cast<float>(std::max(w, 0.0));
}

std::optional<live_weight_shape> parse_weight_shape(std::string_view name) {
  for (int i = 0; i < 5; ++i) {
    if (name == kShapeNames[i]) return static_cast<live_weight_shape>(i);
  }
  return std::nullopt;
}

const char* weight_shape_name(live_weight_shape shape) {
  return shape >= 0 && shape < 5 ? kShapeNames[shape] : "unknown";
}

}  // namespace live
