// The plant MCM: holds planted feet in place with leg IK over the motion under the task.
//
// A task on the legs (the built-in humanoid's `legs` or `lower_body`), at high priority, follows
// the blend of every other task on its bones (live.host.underlying-pose) and changes only the legs
// whose feet are planted or would go into the ground (plant_leg.hpp says how). It is the second
// MCM of the ik plugin; ik_mcm.cpp lists it in the plugin's entry.
#ifndef LIVE_PLUGINS_IK_PLANT_MCM_HPP
#define LIVE_PLUGINS_IK_PLANT_MCM_HPP

#include <live/cpp/plugin.hpp>

#include <memory>

namespace live::ik {

class PlantMcm final : public sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor();

  PlantMcm(const sdk::Host& host, const live_character& character);

  live_status validate(const live_task_info& task, const sdk::Params& params,
                       sdk::Error& error) override;
  std::unique_ptr<sdk::Task> start(const live_task_info& task, const sdk::Params& params,
                                   const live_eval_context& context, sdk::Error& error) override;

 private:
  sdk::Host host_;
  live_character character_;
  const live_skeleton& skeleton_;
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_PLANT_MCM_HPP
