// Weight functions of normalised task time u in [0, 1] (docs/DESIGN.md, "Tasks").
#ifndef LIVE_HOST_WEIGHT_HPP
#define LIVE_HOST_WEIGHT_HPP

#include <live/task.h>

#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace live {

struct WeightFunction {
  live_weight_shape shape = LIVE_WEIGHT_CONSTANT;
  double value = 1.0;                           // the scale of constant, rise, ease_in and bell
  std::vector<std::pair<double, double>> keys;  // (u, weight), u ascending, for keys

  // The weight at u (clamped to [0, 1]); never negative.
  float evaluate(double u) const;

  // Only constant and keys make sense without an end (u stays 0).
  bool needs_end() const { return shape != LIVE_WEIGHT_CONSTANT && shape != LIVE_WEIGHT_KEYS; }
};

// "constant", "rise", "ease_in", "bell", "keys".
std::optional<live_weight_shape> parse_weight_shape(std::string_view name);
const char* weight_shape_name(live_weight_shape shape);

}  // namespace live

#endif  // LIVE_HOST_WEIGHT_HPP
