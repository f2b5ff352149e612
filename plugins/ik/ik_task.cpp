// The ik MCM's running task. Each frame starts from the previous frame's blended pose (what the
// pose view holds on entry), so the chain adapts what the other tasks are doing and moves
// coherently from frame to frame. Nothing here allocates after start().
#include "ik_task.hpp"

#include <cmath>
#include <cstdio>

#include "ik_surface.hpp"

namespace live::ik {

namespace {

constexpr double kDegrees = 180.0 / kPi;

glm::dquat to_dquat(const live_quat& q) {
  return glm::dquat(q.w, q.x, q.y, q.z);
}

glm::dvec3 to_dvec3(const live_vec3& v) {
  return glm::dvec3(v.x, v.y, v.z);
}

// The rotation of a rigid bone-to-world matrix.
glm::dquat rotation_of(const live_mat4& m) {
  const glm::dmat3 r(m.m[0], m.m[1], m.m[2], m.m[4], m.m[5], m.m[6], m.m[8], m.m[9], m.m[10]);
  return glm::normalize(glm::quat_cast(r));
}

}  // namespace

IkTask::IkTask(const sdk::Host& host, TaskSetup setup)
    : host_(host),
      setup_(std::move(setup)),
      solver_(setup_.chain_settings),
      locals_(setup_.chain.size()) {
  goal_.position = setup_.goal;
  goal_.aim = setup_.aim;
  goal_.aim_axis = setup_.aim_axis;
  const live_host* c_host = host_.c_host();
  if (c_host != nullptr && c_host->get_extension != nullptr) {
    status_ = static_cast<const live_host_task_status*>(
        c_host->get_extension(c_host, LIVE_HOST_TASK_STATUS_ID));
    metric_ = static_cast<const live_host_task_metric*>(
        c_host->get_extension(c_host, LIVE_HOST_TASK_METRIC_ID));
  }
}

live_status IkTask::evaluate(const live_eval_context& context, live_pose_view& pose,
                             sdk::Error& error) {
  if (pose.bone_count != setup_.view_bone_count || pose.rotations == nullptr) {
    return error.failed("the pose view does not hold the task's bones");
  }
  const ChainBase base = chain_base();
  for (size_t k = 0; k < locals_.size(); ++k)
    locals_[k] = to_dquat(pose.rotations[setup_.view_slots[k]]);
  update_goal(context, base);
  update_pole(base);
  const SolveSettings settings = settings_for(base);
  last_ = solver_.solve(base, goal_, settings, locals_);
  if (last_.reached) {
    restarted_ = false;
  } else if (settings.restarts > 0) {
    restarted_ = true;
    restart_goal_ = goal_.position;
    restart_base_ = base.position;
  }
  for (size_t k = 0; k < locals_.size(); ++k) {
    const glm::quat q = glm::normalize(glm::quat(locals_[k]));
    pose.rotations[setup_.view_slots[k]] = live_quat{q.x, q.y, q.z, q.w};
  }
  report(context);
  return LIVE_OK;
}

void IkTask::end(live_end_reason, const live_eval_context& context) {
  if (!evaluated_ || last_.reached) return;
  if (setup_.aim) {
    std::snprintf(message_, sizeof message_,
                  "ik task '%s' ended %.1f deg off its aim (its joints stop it), at %.3f s",
                  setup_.id.c_str(), last_.angle * kDegrees, context.time);
    log(LIVE_LOG_WARNING, message_);
    std::snprintf(message_, sizeof message_, "ended %.1f deg off its aim", last_.angle * kDegrees);
  } else {
    std::snprintf(message_, sizeof message_,
                  "ik task '%s' ended %.3f m from its goal (the goal is out of reach), at %.3f s",
                  setup_.id.c_str(), last_.distance, context.time);
    log(LIVE_LOG_WARNING, message_);
    std::snprintf(message_, sizeof message_, "ended %.3f m from its goal", last_.distance);
  }
  set_status(message_);
}

// Where the chain hangs this frame: from the previous frame's blended pose.
ChainBase IkTask::chain_base() const {
  live_pose_snapshot snapshot{};
  const uint32_t root = setup_.chain.front();
  if (!host_.previous_pose(setup_.character, snapshot) || snapshot.world_matrices == nullptr ||
      snapshot.bone_count <= root) {
    return setup_.rest_base;
  }
  ChainBase base;
  const live_mat4& m = snapshot.world_matrices[root];
  base.position = glm::dvec3(m.m[12], m.m[13], m.m[14]);
  if (setup_.base_parent >= 0) {
    base.parent_rotation = rotation_of(snapshot.world_matrices[setup_.base_parent]);
  }
  return base;
}

void IkTask::update_goal(const live_eval_context& context, const ChainBase& base) {
  switch (setup_.goal_kind) {
    case GoalKind::point:
      goal_.position = setup_.goal;
      goal_.rotation = setup_.goal_rotation;
      break;
    case GoalKind::path:
      goal_.position = setup_.path.at(context.u);
      goal_.rotation = setup_.goal_rotation;
      break;
    case GoalKind::object: {
      // The object may move, or go: without it the last goal it gave stays.
      live_scene_object object{};
      if (!host_.find_object(setup_.goal_object.c_str(), object)) break;
      if (setup_.surface) {
        surface_goal(object, base);
        break;
      }
      const glm::dquat rotation = glm::normalize(to_dquat(object.rotation));
      goal_.position = to_dvec3(object.position) + rotation * setup_.goal_offset;
      goal_.rotation = rotation * setup_.goal_rotation;
      break;
    }
  }
  goal_.has_rotation = setup_.has_goal_rotation;
}

// The palm onto the face of the object that looks at the chain's root, at the point nearest
// where the hand came from; the effector off it by the surface offset, the palm against it.
void IkTask::surface_goal(const live_scene_object& object, const ChainBase& base) {
  SurfaceObject surface;
  surface.shape = object.shape;
  surface.size = to_dvec3(object.size);
  surface.position = to_dvec3(object.position);
  surface.rotation = glm::normalize(to_dquat(object.rotation));
  if (!has_approach_) {
    approach_ = glm::conjugate(surface.rotation) *
                (solver_.effector_position(base, locals_) - surface.position);
    has_approach_ = true;
  }
  const glm::dvec3 approach = surface.position + surface.rotation * approach_;
  const SurfacePoint on = surface_point(surface, base.position, approach, setup_.surface_offset);
  goal_.position = on.point + setup_.surface_offset * on.normal;
  goal_.has_direction = true;
  goal_.direction_axis = setup_.palm_normal;
  goal_.direction = -on.normal;
}

// two_bone's pole as the solver takes it: the direction from the chain's root to the pole.
void IkTask::update_pole(const ChainBase& base) {
  if (setup_.pole_object.empty()) {
    if (setup_.has_pole_point) setup_.solve.pole = setup_.pole_point - base.position;
    return;
  }
  live_scene_object object{};
  if (host_.find_object(setup_.pole_object.c_str(), object)) {
    setup_.solve.has_pole = true;
    setup_.solve.pole = to_dvec3(object.position) - base.position;
  }
}

SolveSettings IkTask::settings_for(const ChainBase& base) const {
  SolveSettings settings = setup_.solve;
  const double moved = std::max(glm::length(goal_.position - restart_goal_),
                                glm::length(base.position - restart_base_));
  if (restarted_ && moved <= settings.threshold) settings.restarts = 0;
  return settings;
}

// Says when the goal goes out of reach (or the aim is stopped short), and again only when the
// distance left has doubled since it last said so: a few lines per task at most, never one per
// frame. The timeline shows the same (live.host.task-status/1), and "reached" once it is.
void IkTask::report(const live_eval_context& context) {
  evaluated_ = true;
  report_metrics();
  if (last_.reached) {
    if (reported_ > 0.0 || !said_reached_) set_status(setup_.aim ? "aimed" : "goal reached");
    reported_ = 0.0;
    said_reached_ = true;
    return;
  }
  const double missed = setup_.aim ? last_.angle * kDegrees : last_.distance;
  if (!setup_.aim && last_.distance <= setup_.solve.threshold) {
    // The position is reached; the orientation is what the limits stop.
    if (reported_ > 0.0 || !said_reached_) set_status("position reached, orientation off");
    reported_ = 0.0;
    said_reached_ = true;
    return;
  }
  if (missed <= 2.0 * reported_) return;
  reported_ = missed;
  said_reached_ = false;
  if (setup_.aim) {
    std::snprintf(message_, sizeof message_,
                  "ik task '%s': its joints stop the aim %.1f deg short, at %.3f s",
                  setup_.id.c_str(), missed, context.time);
    log(LIVE_LOG_WARNING, message_);
    std::snprintf(message_, sizeof message_, "aim stopped by the joints: %.1f deg off", missed);
  } else {
    std::snprintf(message_, sizeof message_,
                  "ik task '%s': the goal is out of reach, %.3f m from the effector, at %.3f s",
                  setup_.id.c_str(), missed, context.time);
    log(LIVE_LOG_WARNING, message_);
    std::snprintf(message_, sizeof message_, "goal out of reach: %.3f m left", missed);
  }
  set_status(message_);
}

// Every frame: the host keeps the last value of each (live.host.task-metric/1), and reporting a
// name again does not allocate.
void IkTask::report_metrics() {
  if (metric_ == nullptr || metric_->set_task_metric == nullptr) return;
  const live_host* host = host_.c_host();
  if (setup_.aim) {
    metric_->set_task_metric(host, setup_.id.c_str(), "aim_error_deg", last_.angle * kDegrees);
    return;
  }
  metric_->set_task_metric(host, setup_.id.c_str(), "error_m", last_.distance);
  if (goal_.has_rotation || goal_.has_direction)
    metric_->set_task_metric(host, setup_.id.c_str(), "rotation_error_deg", last_.angle * kDegrees);
}

void IkTask::set_status(const char* text) {
  if (status_ != nullptr && status_->set_task_status != nullptr)
    status_->set_task_status(host_.c_host(), setup_.id.c_str(), text);
}

// Writes from a fixed buffer: evaluate() allocates nothing.
void IkTask::log(live_log_level level, const char* text) {
  const live_host* host = host_.c_host();
  if (host != nullptr && host->log != nullptr) host->log(host, level, text);
}

}  // namespace live::ik
