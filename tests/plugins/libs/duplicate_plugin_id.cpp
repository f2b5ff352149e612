// A sound plugin that reuses the plugin id of the real pose plugin, "org.live.pose". Whichever of
// the two the host loads first must win; the other is skipped, naming the first one's file.
#include "identity_mcm.hpp"

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.pose", "Not the pose plugin", "LIVE tests", "1.0.0",
    "Takes the pose plugin's id, and offers an MCM of its own."};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = {LIVE_ABI_VERSION_INIT,
                                                        "duplicate_plugin_id",
                                                        "Duplicate plugin id",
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
