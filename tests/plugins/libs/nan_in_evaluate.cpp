// A sound plugin whose evaluate() writes NaN rotations: the blending layer would spread them to
// every bone below, so the validator must refuse any output that is not a finite unit quaternion.
#include <limits>

#include "identity_mcm.hpp"

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {"org.live.test.nan-in-evaluate",
                                                      "NaN in evaluate", "LIVE tests", "1.0.0",
                                                      "Writes NaN rotations in evaluate()."};

class NanTask final : public live::sdk::Task {
 public:
  live_status evaluate(const live_eval_context&, live_pose_view& pose, live::sdk::Error&) override {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (uint32_t i = 0; i < pose.bone_count; ++i)
      pose.rotations[i] = live_quat{nan, nan, nan, nan};
    return LIVE_OK;
  }
};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "nan_in_evaluate", "NaN in evaluate", "LIVE tests", "1.0.0", "Writes NaN rotations.");
    return kDescriptor;
  }
};

using Mcm = live_test_plugin::IdentityMcm<Descriptor, NanTask>;

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, Mcm);
