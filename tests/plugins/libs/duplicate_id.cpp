// A sound plugin that takes an id another plugin already has, built twice (see CMakeLists.txt):
//   duplicate_plugin_id reuses the real pose plugin's id, "org.live.pose": whichever of the two
//                       the host loads first wins, the other is skipped naming the first's file;
//   duplicate_mcm_id    has an id of its own but offers an MCM under the pose MCM's id, "pose":
//                       tasks name MCMs by id, so two plugins cannot both offer one.
#include "identity_mcm.hpp"

#ifndef DUPLICATE_PLUGIN_ID
#error "build with DUPLICATE_PLUGIN_ID, DUPLICATE_MCM_ID and DUPLICATE_NAME defined"
#endif

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {
    DUPLICATE_PLUGIN_ID, DUPLICATE_NAME, "LIVE tests", "1.0.0",
    "Takes an id that the pose plugin already has."};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        DUPLICATE_MCM_ID, DUPLICATE_NAME, "LIVE tests", "1.0.0", "Holds its bones at rest.");
    return kDescriptor;
  }
};

using Mcm = live_test_plugin::IdentityMcm<Descriptor>;

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, Mcm);
