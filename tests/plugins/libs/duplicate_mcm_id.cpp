// A sound plugin with an id of its own whose MCM reuses the id of the real pose MCM, "pose":
// tasks name MCMs by id, so two plugins cannot both offer one.
#include "identity_mcm.hpp"

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.test.duplicate-mcm-id", "Duplicate MCM id", "LIVE tests", "1.0.0",
    "Offers an MCM under the pose plugin's MCM id."};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = {LIVE_ABI_VERSION_INIT,
                                                        "pose",
                                                        "Not the pose MCM",
                                                        "LIVE tests",
                                                        "1.0.0",
                                                        "Holds its bones at rest.",
                                                        0,
                                                        nullptr};
    return kDescriptor;
  }
};

using Mcm = live_test_plugin::IdentityMcm<Descriptor>;

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, Mcm);
