// What most C++ test plugins share: an MCM, written with the SDK's C++ layer, whose tasks hold
// their bones at the identity rotation. A plugin file names its descriptor and, where it is
// special, overrides the one step it does differently.
#ifndef LIVE_TESTS_PLUGINS_IDENTITY_MCM_HPP
#define LIVE_TESTS_PLUGINS_IDENTITY_MCM_HPP

#include <live/cpp/plugin.hpp>

#include <memory>

namespace live_test_plugin {

class IdentityTask : public live::sdk::Task {
 public:
  live_status evaluate(const live_eval_context&, live_pose_view& pose, live::sdk::Error&) override {
    for (uint32_t i = 0; i < pose.bone_count; ++i)
      pose.rotations[i] = live_quat{0, 0, 0, 1};
    return LIVE_OK;
  }
};

// DescriptorT provides `static const live_mcm_descriptor& descriptor()`; TaskT the tasks.
template <class DescriptorT, class TaskT = IdentityTask>
class IdentityMcm : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() { return DescriptorT::descriptor(); }

  IdentityMcm(const live::sdk::Host&, const live_character&) {}

  std::unique_ptr<live::sdk::Task> start(const live_task_info&, const live::sdk::Params&,
                                         const live_eval_context&, live::sdk::Error&) override {
    return std::make_unique<TaskT>();
  }
};

}  // namespace live_test_plugin

#endif  // LIVE_TESTS_PLUGINS_IDENTITY_MCM_HPP
