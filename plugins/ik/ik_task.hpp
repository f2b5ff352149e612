// One running task of the ik MCM: what start() worked out (TaskSetup), and the task itself,
// which each frame reads where the chain hangs and where its goal is, solves, writes the chain's
// rotations and says how it went (status, log, metrics).
#ifndef LIVE_PLUGINS_IK_IK_TASK_HPP
#define LIVE_PLUGINS_IK_IK_TASK_HPP

#include <live/status.h>
#include <live/cpp/plugin.hpp>

#include <string>
#include <vector>

#include "ik_path.hpp"
#include "ik_solver.hpp"

namespace live::ik {

enum class GoalKind { point, object, path };

struct TaskSetup {
  std::string id;
  uint32_t character = 0;
  std::vector<uint32_t> chain;       // skeleton bones, root first
  std::vector<uint32_t> view_slots;  // where each chain bone is in the task's pose view
  uint32_t view_bone_count = 0;
  int32_t base_parent = -1;  // the chain root's parent bone
  ChainBase rest_base;       // where the chain hangs at rest, if the host has no pose
  ChainSettings chain_settings;
  SolveSettings solve;
  GoalKind goal_kind = GoalKind::point;
  glm::dvec3 goal{0.0};
  std::string goal_object;
  glm::dvec3 goal_offset{0.0};
  HermitePath path;
  bool has_goal_rotation = false;
  glm::dquat goal_rotation{1.0, 0.0, 0.0, 0.0};
  // Aim instead of reach: the end bone's axis (its frame) points at the goal.
  bool aim = false;
  glm::dvec3 aim_axis{0.0, 0.0, 1.0};
  // contact "surface": the effector `surface_offset` off the goal object's surface, the palm
  // normal (end bone frame) against it.
  bool surface = false;
  double surface_offset = 0.0;
  glm::dvec3 palm_normal{0.0, -1.0, 0.0};
  // two_bone's pole: none, a world point, or a scene object's position.
  bool has_pole_point = false;
  glm::dvec3 pole_point{0.0};
  std::string pole_object;
};

class IkTask final : public sdk::Task {
 public:
  IkTask(const sdk::Host& host, TaskSetup setup);

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       sdk::Error& error) override;
  void end(live_end_reason, const live_eval_context& context) override;

 private:
  ChainBase chain_base() const;
  void update_goal(const live_eval_context& context, const ChainBase& base);
  void surface_goal(const live_scene_object& object, const ChainBase& base);
  void update_pole(const ChainBase& base);
  SolveSettings settings_for(const ChainBase& base) const;
  void report(const live_eval_context& context);
  void report_metrics();
  void set_status(const char* text);
  void log(live_log_level level, const char* text);

  sdk::Host host_;
  TaskSetup setup_;
  Solver solver_;
  std::vector<glm::dquat> locals_;
  SolveGoal goal_;
  SolveResult last_;
  bool evaluated_ = false;
  // Where a surface contact approaches from, in the object's frame (the effector where the task
  // began), so the hand goes to the nearest part of the face and stays there as the object moves.
  bool has_approach_ = false;
  glm::dvec3 approach_{0.0};
  // Restarts run on a frame that misses only when the goal or the chain's root moved since the
  // last frame that ran them: from the same place they would find the same answer again.
  bool restarted_ = false;
  glm::dvec3 restart_goal_{0.0}, restart_base_{0.0};
  double reported_ = 0;  // the distance (m) or aim error (deg) last logged as missed
  bool said_reached_ = false;
  const live_host_task_status* status_ = nullptr;
  const live_host_task_metric* metric_ = nullptr;
  char message_[LIVE_ERROR_MESSAGE_CAPACITY] = {};
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_IK_TASK_HPP
