#include "live/host/task.hpp"

namespace live {

namespace {
constexpr const char* kPriorityNames[] = {"low", "medium", "high", "base"};  // by value
constexpr const char* kStateNames[] = {"WAIT", "START", "RUN", "STANDBY", "KILL"};
}  // namespace

std::optional<live_priority> parse_priority(std::string_view name) {
  for (int i = 0; i < 4; ++i) {
    if (name == kPriorityNames[i]) return static_cast<live_priority>(i);
  }
  return std::nullopt;
}

const char* priority_name(live_priority priority) {
  return priority >= 0 && priority < 4 ? kPriorityNames[priority] : "unknown";
}

const char* task_state_name(live_task_state state) {
  return state >= 0 && state < 5 ? kStateNames[state] : "UNKNOWN";
}

}  // namespace live
