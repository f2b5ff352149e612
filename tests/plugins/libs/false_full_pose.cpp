// A plugin whose tasks declare live.mcm.full-pose/1 (they write every rotation of the pose view,
// so the host need not fill it first) but write only the first bone: a host that believes the
// claim would show whatever the view held for the others. The validator fills the view of a task
// that makes the claim with NaN, so the bones left alone show.
#include "identity_mcm.hpp"

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.test.false-full-pose", "False full pose", "LIVE tests", "1.0.0",
    "Claims to write every rotation, writes the first."};

class FirstBoneTask final : public live::sdk::Task {
 public:
  live_status evaluate(const live_eval_context&, live_pose_view& pose, live::sdk::Error&) override {
    if (pose.bone_count > 0) pose.rotations[0] = live_quat{0, 0, 0, 1};
    return LIVE_OK;
  }
  bool writes_every_rotation() const override { return true; }
};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor =
        live::sdk::mcm_descriptor("false_full_pose", "False full pose", "LIVE tests", "1.0.0",
                                  "Claims to write every rotation, writes the first.");
    return kDescriptor;
  }
};

using Mcm = live_test_plugin::IdentityMcm<Descriptor, FirstBoneTask>;

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, Mcm);
