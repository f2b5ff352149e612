// What the three solvers share: the chain's forward kinematics, limits, the stretch and bend
// moves, and solve() itself. The solvers are in ik_ccd.cpp, ik_two_bone.cpp and ik_dls.cpp.
#include "ik_solver.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "ik_solver_internal.hpp"

namespace live::ik {

Solver::Solver(ChainSettings chain) : chain_(std::move(chain)) {
  const size_t n = chain_.joints.size();
  for (ChainJoint& joint : chain_.joints) {
    joint.rest_rotation = unit_or_identity(joint.rest_rotation);
    if (!(joint.weight >= 0.0) || !std::isfinite(joint.weight)) joint.weight = 0.0;
    limits_.emplace_back(joint.limit);
    limited_ = limited_ || limits_.back().limited();
    length_ += &joint == &chain_.joints.front() ? 0.0 : glm::length(joint.offset);
  }
  length_ += glm::length(chain_.effector_offset);
  // An angle error of one radian weighs as much as a fifth of the chain's length in metres: for
  // an arm, 1 mm of position against a third of a degree.
  angle_scale_ = std::max(0.2 * length_, 1e-3);
  world_.assign(n, glm::dquat(1.0, 0.0, 0.0, 0.0));
  positions_.assign(n + 1, glm::dvec3(0.0));
  params_.assign(n, glm::dvec3(0.0));
  step_.assign(n, glm::dvec3(0.0));
  axes_.assign(3 * n, glm::dvec3(0.0));
  columns_.assign(3 * n, Column{});
  blocked_.assign(3 * n, 0);
  frames_.assign(n, glm::dquat(1.0, 0.0, 0.0, 0.0));
  saved_params_.assign(n, glm::dvec3(0.0));
  best_params_.assign(n, glm::dvec3(0.0));
  saved_locals_.assign(n, glm::dquat(1.0, 0.0, 0.0, 0.0));
  best_locals_.assign(n, glm::dquat(1.0, 0.0, 0.0, 0.0));
}

glm::dquat Solver::parent_world(uint32_t joint) const {
  return joint == 0 ? base_.parent_rotation : world_[joint - 1];
}

void Solver::forward_from(uint32_t first) {
  const uint32_t n = joint_count();
  for (uint32_t i = first; i < n; ++i) {
    positions_[i] =
        i == 0 ? base_.position : positions_[i - 1] + world_[i - 1] * chain_.joints[i].offset;
    world_[i] = parent_world(i) * local_[i];
  }
  positions_[n] = positions_[n - 1] + world_[n - 1] * chain_.effector_offset;
}

void Solver::notify(uint32_t joint) {
  if (observer_ != nullptr && observer_->step != nullptr) {
    observer_->step(observer_->user, iteration_, joint, local_);
  }
}

glm::dquat Solver::allowed_local(uint32_t j, const glm::dquat& wanted) const {
  const ChainJoint& joint = chain_.joints[j];
  if (joint.limit.kind == JointLimit::Kind::none) return wanted;
  const glm::dquat delta = unit_or_identity(glm::conjugate(joint.rest_rotation) * wanted);
  return unit_or_identity(joint.rest_rotation * clamp_to_limit(joint.limit, delta));
}

double Solver::set_world_rotation(uint32_t j, const glm::dquat& world) {
  const glm::dquat before = local_[j];
  turn_to(j, world);
  return angle_between(before, local_[j]);
}

void Solver::turn_to(uint32_t j, const glm::dquat& world) {
  local_[j] = allowed_local(j, unit_or_identity(glm::conjugate(parent_world(j)) * world));
  forward_from(j);
  notify(j);
}

glm::dvec3 Solver::tip() const {
  return positions_[positional_];
}

double Solver::reach() const {
  double length = 0.0;
  for (uint32_t j = 0; j < positional_; ++j)
    length += glm::length(positions_[j + 1] - positions_[j]);
  return length;
}

double Solver::distance_to_goal() const {
  return glm::length(positions_[joint_count()] - goal_.position);
}

bool Solver::met(double distance, double angle) const {
  return distance <= settings_.threshold && angle <= settings_.angle_threshold;
}

void Solver::orient_end() {
  if (goal_.has_rotation) turn_to(joint_count() - 1, goal_.rotation);
}

// Points each segment, root first, along the line to the target: the straight chain that comes
// nearest an out-of-reach target.
bool Solver::stretch() {
  bool moved = false;
  for (uint32_t j = 0; j < positional_; ++j) {
    const glm::dvec3 segment = positions_[j + 1] - positions_[j];
    const glm::dvec3 to_target = target_ - positions_[j];
    if (glm::length(segment) < kTiny || glm::length(to_target) < kTiny) continue;
    moved |= set_world_rotation(j, rotation_between(segment, to_target) * world_[j]) > kNoTurn;
  }
  return moved;
}

// Bends the chain out of a straight line on which every CCD step is zero. An inner joint bends
// first (the end joint would be turned straight back by the next sweep, and the root turns the
// line about itself): the first whose limit lets it turn a little about an axis across the line.
bool Solver::bend() {
  for (uint32_t step = 0; step < positional_; ++step) {
    const uint32_t j = (step + 1) % positional_;  // 1, 2, ..., then the root
    const glm::dvec3 along = positions_[j] - positions_[0];
    const glm::dvec3 line = glm::length(along) > kTiny ? along : tip() - positions_[j];
    if (glm::length(line) < kTiny) continue;
    const glm::dvec3 across = perpendicular(line);
    const glm::dvec3 axes[2] = {across, glm::normalize(glm::cross(line, across))};
    for (const glm::dvec3& axis : axes) {
      for (double sign : {1.0, -1.0}) {
        if (set_world_rotation(j, axis_angle(axis, sign * kBendAngle) * world_[j]) > 1e-9) {
          return true;
        }
      }
    }
  }
  return false;
}

SolveResult Solver::solve(const ChainBase& base, const SolveGoal& goal,
                          const SolveSettings& settings, std::span<glm::dquat> local_rotations,
                          const StepObserver* observer) {
  const uint32_t n = joint_count();
  if (n == 0 || local_rotations.size() < n) return SolveResult{};
  base_ = base;
  base_.parent_rotation = unit_or_identity(base.parent_rotation);
  goal_ = goal;
  if (goal_.has_rotation) goal_.rotation = unit_or_identity(goal.rotation);
  settings_ = settings;
  if (!(settings_.angle_threshold >= 0.0)) settings_.angle_threshold = 0.0;
  if (settings_.has_pole && !(glm::length(settings_.pole) > kTiny)) settings_.has_pole = false;
  local_ = local_rotations.first(n);
  observer_ = observer;
  iteration_ = 0;

  // A pose that starts outside the limits (from another task, or a user's pose) is brought
  // inside them before anything else, all at once, so that no step shows a rotation beyond one.
  for (uint32_t j = 0; j < n; ++j)
    local_[j] = allowed_local(j, unit_or_identity(local_[j]));
  forward_from(0);

  if (goal_.aim) {
    goal_.has_rotation = goal_.has_direction = false;
    goal_.aim_axis =
        glm::length(goal_.aim_axis) > kTiny ? glm::normalize(goal_.aim_axis) : glm::dvec3(0, 0, 1);
  } else if (goal_.has_rotation) {
    goal_.has_direction = false;
  } else if (goal_.has_direction) {
    const double la = glm::length(goal_.direction_axis), ld = glm::length(goal_.direction);
    if (la > kTiny && ld > kTiny) {
      goal_.direction_axis /= la;
      goal_.direction /= ld;
      if (settings_.solver != SolverKind::dls) {
        // CCD and two_bone orient the end bone whole: the turn that brings the axis round from
        // where it starts, which leaves its twist about the direction as it was.
        goal_.has_rotation = true;
        goal_.has_direction = false;
        goal_.rotation = unit_or_identity(
            rotation_between(world_[n - 1] * goal_.direction_axis, goal_.direction) *
            world_[n - 1]);
      }
    } else {
      goal_.has_direction = false;
    }
  }
  positional_ = goal_.has_rotation ? n - 1 : n;
  target_ = goal_.has_rotation ? goal_.position - goal_.rotation * chain_.effector_offset
                               : goal_.position;
  orient_end();

  SolveResult result;
  if (settings_.solver == SolverKind::two_bone && positional_ >= 2 && !goal_.aim) {
    result = two_bone();
  } else if (settings_.solver == SolverKind::ccd) {
    result = ccd();
  } else {
    result = dls();
  }
  observer_ = nullptr;
  local_ = {};
  return result;
}

SolveResult Solver::result_now(uint32_t iterations) const {
  const Residual r = residual();
  SolveResult result;
  result.iterations = iterations;
  result.distance = goal_.aim ? 0.0 : r.distance;
  result.angle = r.angle_error;
  result.reached = met(result.distance, result.angle);
  return result;
}

glm::dvec3 Solver::effector_position(const ChainBase& base,
                                     std::span<const glm::dquat> local_rotations) const {
  const uint32_t n = joint_count();
  if (n == 0 || local_rotations.size() < n) return base.position;
  glm::dquat world = unit_or_identity(base.parent_rotation);
  glm::dvec3 position = base.position;
  for (uint32_t i = 0; i < n; ++i) {
    if (i > 0) position += world * chain_.joints[i].offset;
    world = world * unit_or_identity(local_rotations[i]);
  }
  return position + world * chain_.effector_offset;
}

}  // namespace live::ik
