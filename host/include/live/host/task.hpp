// A task as a task file, a script or the GUI describes it: the settings the scheduler runs.
#ifndef LIVE_HOST_TASK_HPP
#define LIVE_HOST_TASK_HPP

#include <live/task.h>

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/params.hpp"
#include "live/host/weight.hpp"

namespace live {

inline constexpr double kOpenEnd = std::numeric_limits<double>::infinity();

struct TaskSpec {
  std::string id;
  std::string mcm;                 // the MCM's id
  std::string character;           // empty: the scene's first character
  std::vector<std::string> bones;  // bone and group names
  double start = 0.0;
  double end = kOpenEnd;
  live_priority priority = LIVE_PRIORITY_LOW;
  WeightFunction weight;
  double fade_in = 0.0;
  double fade_out = 0.0;
  double kill_at = kOpenEnd;  // a kill command at this time
  ParamSet params;            // complete, in the MCM's declaration order
};

// "base", "low", "medium" or "high".
std::optional<live_priority> parse_priority(std::string_view name);
const char* priority_name(live_priority priority);
// What the parse_priority() error messages say is expected.
inline constexpr const char* kPriorityChoices = "base, low, medium or high";

// The blending layer's level of a priority, the one place where priorities become an order:
// base 0, low 1, medium 2, high 3 (live_priority's values keep the ABI's order of appending). A
// higher level hides the lower ones on the bones it drives (blend.hpp).
inline constexpr uint8_t blend_level(live_priority priority) {
  switch (priority) {
    case LIVE_PRIORITY_BASE:
      return 0;
    case LIVE_PRIORITY_LOW:
      return 1;
    case LIVE_PRIORITY_MEDIUM:
      return 2;
    case LIVE_PRIORITY_HIGH:
      return 3;
  }
  return 1;
}
// The priorities from the lowest level to the highest.
inline constexpr live_priority kPrioritiesByLevel[] = {LIVE_PRIORITY_BASE, LIVE_PRIORITY_LOW,
                                                       LIVE_PRIORITY_MEDIUM, LIVE_PRIORITY_HIGH};
const char* task_state_name(live_task_state state);

}  // namespace live

#endif  // LIVE_HOST_TASK_HPP
