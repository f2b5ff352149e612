// The demos embedded in the host: the demo task file (assets/demo/tasks.json, `live run --tasks
// builtin:demo`, the paper's Figure 5) and the orders `live run` gives the decision unit when it
// is given neither tasks nor orders (the default run).
#ifndef LIVE_HOST_DEMO_HPP
#define LIVE_HOST_DEMO_HPP

#include <string>
#include <string_view>
#include <vector>

namespace live {

std::string_view embedded_demo_tasks();
inline constexpr const char* kEmbeddedDemoName = "<embedded demo tasks>";

// Walk to the red box, then grasp it (docs/orders.md), one after the other.
inline const std::vector<std::string>& default_orders() {
  static const std::vector<std::string> orders = {"walk to the red box", "grasp the red box"};
  return orders;
}

}  // namespace live

#endif  // LIVE_HOST_DEMO_HPP
