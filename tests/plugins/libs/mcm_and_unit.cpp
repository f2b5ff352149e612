// One plugin, one LIVE_SDK_PLUGIN, both kinds: an MCM ("still", which holds bones at the identity)
// and a decision unit ("still_unit") whose one order, "hold <bone> still", asks for a task of that
// MCM on the bone as written. The validator passes it only if it runs the unit's tasks against
// the plugin's own MCM, as the host would.
#include "identity_mcm.hpp"

#include <string>
#include <vector>

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {"org.live.test.mcm-and-unit", "MCM and unit",
                                                      "LIVE tests", "1.0.0",
                                                      "An MCM and a decision unit in one plugin."};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "still", "Still", "LIVE tests", "1.0.0", "Holds its bones at the identity.");
    return kDescriptor;
  }
};

using StillMcm = live_test_plugin::IdentityMcm<Descriptor>;

class StillUnit final : public live::sdk::DecisionUnit {
 public:
  static const live_decision_descriptor& descriptor() {
    static constexpr live_decision_descriptor kDescriptor = live::sdk::decision_descriptor(
        "still_unit", "Still unit", "LIVE tests", "1.0.0", "Holds a bone still.", "");
    return kDescriptor;
  }

  live::sdk::Outcome handle_order(const live::sdk::Order& order, live::sdk::Tasks& tasks,
                                  live::sdk::Diagnostics&) override {
    const std::string_view prefix = "hold ", suffix = " still";
    const std::string_view text = order.normalized;
    if (text.size() <= prefix.size() + suffix.size() || text.substr(0, prefix.size()) != prefix ||
        text.substr(text.size() - suffix.size()) != suffix) {
      return live::sdk::Outcome::not_understood();
    }
    // The bone's name is read from the order as written ("Head", not "head").
    live::sdk::TaskRequest request;
    request.mcm = "still";
    request.bones = {std::string(order.written(prefix.size(), text.size() - suffix.size()))};
    request.end = 1;
    if (auto refused = tasks.add(request)) return live::sdk::Outcome::failed(refused->message);
    return live::sdk::Outcome::done();
  }

  std::vector<std::string> orders() const override { return {"hold Head still"}; }
};

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, StillMcm, StillUnit);
