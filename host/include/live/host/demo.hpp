// The demo task file embedded in the host (assets/demo/tasks.json), run by `live run` when no
// tasks are given.
#ifndef LIVE_HOST_DEMO_HPP
#define LIVE_HOST_DEMO_HPP

#include <string_view>

namespace live {

std::string_view embedded_demo_tasks();
inline constexpr const char* kEmbeddedDemoName = "<embedded demo tasks>";

}  // namespace live

#endif  // LIVE_HOST_DEMO_HPP
