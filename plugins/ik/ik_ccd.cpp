// Cyclic Coordinate Descent (Welman 1993), aware of the joints' limits and weights.
#include <algorithm>
#include <cmath>

#include "ik_solver.hpp"
#include "ik_solver_internal.hpp"

namespace live::ik {

namespace {

// A turn scaled to a fraction of its angle (a joint's weight).
glm::dquat part_of(const glm::dquat& turn, double fraction) {
  if (fraction >= 1.0) return turn;
  return rotation_exp(fraction * rotation_log(turn));
}

}  // namespace

// Joint j turns the tip towards the target; returns the angle it moved. A joint with Euler
// limits turns about each of its axes in turn, each angle clamped into its range: the part of
// the wanted turn that the joint can make, where clamping the whole turn at once might leave a
// hinge where it was.
double Solver::ccd_turn(uint32_t j, const glm::dquat& turn) {
  const ChainJoint& joint = chain_.joints[j];
  if (joint.weight <= 0.0) return 0.0;
  if (joint.limit.kind == JointLimit::Kind::euler) return ccd_turn_euler(j);
  return set_world_rotation(j, part_of(turn, joint.weight) * world_[j]);
}

double Solver::ccd_turn_euler(uint32_t j) {
  const ChainJoint& joint = chain_.joints[j];
  const LimitParams& limit = limits_[j];
  glm::dvec3 p = limit.from_rotation(glm::conjugate(joint.rest_rotation) * local_[j]);
  const glm::dquat before = local_[j];
  int axes[3];
  sdk::euler_order_axes(joint.limit.order, axes);
  for (int axis : axes) {
    const glm::dvec3 from = tip() - positions_[j];
    const glm::dvec3 to = target_ - positions_[j];
    glm::dvec3 world_axes[3];
    limit.axes(p, parent_world(j) * joint.rest_rotation, world_axes);
    const glm::dvec3 w = glm::normalize(world_axes[axis]);
    const glm::dvec3 f = from - glm::dot(from, w) * w, t = to - glm::dot(to, w) * w;
    if (glm::length(f) < kTiny || glm::length(t) < kTiny) continue;
    const double angle = std::atan2(glm::dot(w, glm::cross(f, t)), glm::dot(f, t));
    p[axis] += joint.weight * angle;
    limit.clamp(p);
    local_[j] = unit_or_identity(joint.rest_rotation * limit.to_rotation(p));
    forward_from(j);
    notify(j);
  }
  return angle_between(before, local_[j]);
}

// Aiming: joint j turns the aimed axis towards the point, as far as its weight and limit let it.
double Solver::ccd_aim(uint32_t j) {
  const ChainJoint& joint = chain_.joints[j];
  if (joint.weight <= 0.0) return 0.0;
  const uint32_t n = joint_count();
  const glm::dvec3 axis = world_[n - 1] * goal_.aim_axis;
  const glm::dvec3 to = goal_.position - positions_[n];
  if (glm::length(to) < kTiny) return 0.0;
  return set_world_rotation(j, part_of(rotation_between(axis, to), joint.weight) * world_[j]);
}

SolveResult Solver::ccd() {
  const uint32_t n = joint_count();
  if (goal_.aim) {
    while (result_now(iteration_).angle > settings_.angle_threshold &&
           iteration_ < settings_.max_iterations) {
      ++iteration_;
      double moved = 0.0;
      for (uint32_t j = n; j-- > 0;)
        moved += ccd_aim(j);
      if (moved < kNoTurn) break;  // the limits hold every joint where it is
    }
    return result_now(iteration_);
  }
  double distance = distance_to_goal();
  const double threshold = settings_.threshold;
  if (distance > threshold && settings_.max_iterations > 0 &&
      glm::length(target_ - positions_[0]) >= reach()) {
    iteration_ = 1;
    stretch();
    orient_end();
    distance = distance_to_goal();
  }
  while (distance > threshold && iteration_ < settings_.max_iterations) {
    ++iteration_;
    double wanted = 0.0, moved = 0.0;
    for (uint32_t j = positional_; j-- > 0;) {
      const glm::dvec3 from = tip() - positions_[j];
      const glm::dvec3 to = target_ - positions_[j];
      if (glm::length(from) < kTiny || glm::length(to) < kTiny) continue;
      const glm::dquat turn = rotation_between(from, to);
      wanted = std::max(wanted, rotation_angle(turn));
      moved += ccd_turn(j, turn);
      // Without a goal rotation the sweep may stop as soon as the effector is close enough.
      if (!goal_.has_rotation && distance_to_goal() <= threshold) break;
    }
    orient_end();
    distance = distance_to_goal();
    if (wanted < kNoTurn) {
      // Every joint already points the tip at the target, so the chain lies on one line with
      // it: straight towards a target beyond its reach (nothing is left to gain), or folded or
      // straight on the line to a target in reach, which it must bend to reach.
      const bool in_reach = glm::length(target_ - positions_[0]) < reach();
      if (!in_reach || !bend()) break;
      orient_end();
      distance = distance_to_goal();
      continue;
    }
    if (moved < kNoTurn) break;  // the limits hold every joint where it is
  }
  return result_now(iteration_);
}

}  // namespace live::ik
