// The analytic two-bone solver (an arm or a leg), with the bend plane the pole, the current pose
// or the middle joint's limits choose, and DLS steps where the limits stop the analytic answer.
#include <algorithm>
#include <cmath>

#include "ik_solver.hpp"
#include "ik_solver_internal.hpp"

namespace live::ik {

// Puts the middle joint at the apex of the triangle shoulder-middle-target on the side `up`
// (unit, across `direction`), then aims the lower segment at the target.
void Solver::place_two_bone(const glm::dvec3& up, double reachable, const glm::dvec3& direction,
                            double l1, double l2) {
  const glm::dvec3 a = positions_[0];
  const double cos_root =
      reachable > kTiny
          ? std::clamp((l1 * l1 + reachable * reachable - l2 * l2) / (2.0 * l1 * reachable), -1.0,
                       1.0)
          : 0.0;
  const double sin_root = std::sqrt(std::max(0.0, 1.0 - cos_root * cos_root));
  const glm::dvec3 middle = a + l1 * (cos_root * direction + sin_root * up);
  const glm::dvec3 aim = a + reachable * direction;
  const glm::dquat upper = rotation_between(positions_[1] - a, middle - a);
  if (limits_[0].limited() || limits_[1].limited() || observer_ != nullptr) {
    // Joint by joint, each clamped to its limit before the next is placed from where it went.
    turn_to(0, upper * world_[0]);
    turn_to(1, rotation_between(tip() - positions_[1], aim - positions_[1]) * world_[1]);
    return;
  }
  // Without limits both turns follow from the start pose: the lower segment turns with the upper
  // bone, then about the middle joint; one forward pass places the chain.
  const glm::dquat upper_world = upper * world_[0];
  const glm::dquat lower =
      rotation_between(upper * (tip() - positions_[1]), aim - middle) * upper * world_[1];
  local_[0] = unit_or_identity(glm::conjugate(parent_world(0)) * upper_world);
  local_[1] = unit_or_identity(glm::conjugate(upper_world) * lower);
  forward_from(0);
}

// The side the middle joint's limits bend it to: its parameter that bends the lower segment
// furthest from where it is (a hinge's axis), turned the way its range allows most. Bending by
// a positive turn about that axis N moves the lower segment towards N x segment, so the middle
// joint itself goes to the side direction x N of the line to the target. False when the limit
// prefers no side (a cone, or no limit).
bool Solver::preferred_bend_side(glm::dvec3& up, const glm::dvec3& direction) const {
  const ChainJoint& middle = chain_.joints[1];
  if (middle.limit.kind != JointLimit::Kind::euler) return false;
  const LimitParams& limit = limits_[1];
  const glm::dvec3 p = limit.from_rotation(glm::conjugate(middle.rest_rotation) * local_[1]);
  glm::dvec3 axes[3];
  limit.axes(p, parent_world(1) * middle.rest_rotation, axes);
  const glm::dvec3 segment = tip() - positions_[1];
  if (glm::length(segment) < kTiny) return false;
  const glm::dvec3 s = glm::normalize(segment);
  double best = 0.0;
  glm::dvec3 hinge(0.0);
  for (int k = 0; k < 3; ++k) {
    const double leverage = glm::length(glm::cross(axes[k], s));
    const double room_up = middle.limit.euler_max[k] - p[k];
    const double room_down = p[k] - middle.limit.euler_min[k];
    const double room = std::max(room_up, room_down) * leverage;
    if (room > best) {
      best = room;
      hinge = room_up >= room_down ? axes[k] : -axes[k];
    }
  }
  if (!(best > 1e-6)) return false;
  const glm::dvec3 side = glm::cross(direction, hinge);
  if (glm::length(side) < 1e-9) return false;
  up = glm::normalize(side);
  return true;
}

SolveResult Solver::two_bone() {
  iteration_ = 1;
  const glm::dvec3 a = positions_[0];
  const glm::dvec3 b = positions_[1];
  const glm::dvec3 c = tip();
  const double l1 = glm::length(b - a), l2 = glm::length(c - b);
  if (l1 < kTiny || l2 < kTiny) {
    // One segment has no length: the other is simply aimed at the target.
    const uint32_t j = l1 < kTiny ? 1 : 0;
    turn_to(j, rotation_between(c - positions_[j], target_ - positions_[j]) * world_[j]);
  } else {
    const glm::dvec3 to_target = target_ - a;
    const double distance = glm::length(to_target);
    glm::dvec3 direction;
    if (distance > kTiny) {
      direction = to_target / distance;
    } else {
      direction = glm::length(c - a) > kTiny ? glm::normalize(c - a) : glm::normalize(b - a);
    }
    const double reachable = std::clamp(distance, std::fabs(l1 - l2), l1 + l2);
    // The side the middle joint goes to: the pole, else where it is now, else any.
    glm::dvec3 up(0.0);
    bool found = false;
    for (const glm::dvec3& candidate : {settings_.has_pole ? settings_.pole : b - a, c - b}) {
      up = candidate - direction * glm::dot(candidate, direction);
      const double length2 = glm::dot(up, up);
      if (length2 > 1e-12 * std::max(1.0, glm::dot(candidate, candidate))) {
        up /= std::sqrt(length2);
        found = true;
        break;
      }
    }
    if (!found) up = perpendicular(direction);
    glm::dvec3 preferred;
    const bool limited = limits_[0].limited() || limits_[1].limited();
    if (!settings_.has_pole && limited && preferred_bend_side(preferred, direction) &&
        glm::dot(preferred, up) < 1.0 - 1e-9) {
      return two_sides(up, preferred, reachable, direction, l1, l2);
    }
    place_two_bone(up, reachable, direction, l1, l2);
  }
  orient_end();
  SolveResult result = result_now(iteration_);
  if (!result.reached && settings_.max_iterations > 1) {
    // The limits stopped the analytic answer (a hinge that cannot bend in the plane it chose):
    // DLS steps, from where it got to, use the iterations left. No restarts: an arm or a leg
    // keeps the bend plane it was given.
    dls_descent(settings_.max_iterations - 1);
    result = result_now(iteration_);
  }
  return result;
}

// The current side and the limits' side differ: each (and the side opposite the current one) is
// placed from the same start, and DLS
// steps go on from it when the limits stop it short; the side that comes nearer is kept (the
// current one when they tie), and one that reaches ends the search.
SolveResult Solver::two_sides(const glm::dvec3& current, const glm::dvec3& preferred,
                              double reachable, const glm::dvec3& direction, double l1, double l2) {
  const glm::dquat start[2] = {local_[0], local_[1]};
  double best = 1e300;
  // The current side, the limits' side, and the side opposite the current one.
  const glm::dvec3 sides[3] = {current, preferred, -current};
  for (int side = 0; side < 3; ++side) {
    if (side > 0) {
      std::copy(saved_locals_.begin(), saved_locals_.begin() + joint_count(), local_.begin());
      local_[0] = start[0];
      local_[1] = start[1];
      forward_from(0);
    } else {
      std::copy(local_.begin(), local_.end(), saved_locals_.begin());
    }
    place_two_bone(sides[side], reachable, direction, l1, l2);
    orient_end();
    if (!result_now(iteration_).reached && iteration_ < settings_.max_iterations) {
      // Each side may take a share of what is left, the last all of it.
      const uint32_t left = settings_.max_iterations - iteration_;
      dls_descent(side < 2 ? std::max(1u, left / (3 - side)) : left);
    }
    const double reached_cost = cost(residual());
    if (reached_cost < best - 1e-12) {
      best = reached_cost;
      read_params();
      save_pose(best_params_, best_locals_);
    }
    if (result_now(iteration_).reached) break;
  }
  load_pose(best_params_, best_locals_);
  return result_now(iteration_);
}

}  // namespace live::ik
