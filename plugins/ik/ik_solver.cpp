#include "ik_solver.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace live::ik {

namespace {

// Lengths below this are no length: a zero-length bone, a goal on a joint.
constexpr double kTiny = 1e-9;
// A step that turns less than this (radians) changes nothing.
constexpr double kNoTurn = 1e-12;
// How far a chain lying straight on the line to a nearer goal is bent to get CCD going.
constexpr double kBendAngle = 0.3;

glm::dvec3 vector_part(const glm::dquat& q) {
  return glm::dvec3(q.x, q.y, q.z);
}

// The angle of a rotation, in [0, pi], whatever the sign of the quaternion.
double rotation_angle(const glm::dquat& q) {
  return 2.0 * std::atan2(glm::length(vector_part(q)), std::fabs(q.w));
}

double angle_between(const glm::dquat& a, const glm::dquat& b) {
  return rotation_angle(glm::conjugate(a) * b);
}

// A unit vector perpendicular to `v` (which is not zero), chosen by v alone.
glm::dvec3 perpendicular(const glm::dvec3& v) {
  const glm::dvec3 a = glm::abs(v);
  const glm::dvec3 axis = a.x <= a.y && a.x <= a.z ? glm::dvec3(1, 0, 0)
                          : a.y <= a.z             ? glm::dvec3(0, 1, 0)
                                                   : glm::dvec3(0, 0, 1);
  return glm::normalize(glm::cross(v, axis));
}

glm::dquat axis_angle(const glm::dvec3& unit_axis, double angle) {
  const double s = std::sin(0.5 * angle);
  return glm::dquat(std::cos(0.5 * angle), unit_axis.x * s, unit_axis.y * s, unit_axis.z * s);
}

glm::dquat unit_or_identity(const glm::dquat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(n > kTiny) || !std::isfinite(n)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  return glm::dquat(q.w / n, q.x / n, q.y / n, q.z / n);
}

// The axes of an order, first to last (XYZ: 0, 1, 2), and whether they run cyclically.
void order_axes(sdk::EulerOrder order, int& i, int& j, int& k, double& sign) {
  int axes[3];
  sdk::euler_order_axes(order, axes);
  i = axes[0];
  j = axes[1];
  k = axes[2];
  sign = j == (i + 1) % 3 ? 1.0 : -1.0;
}

// Twist angle about `axis` in [-pi, pi] and swing angle in [0, pi].
void swing_twist_angles(const glm::dquat& swing, const glm::dquat& twist, const glm::dvec3& axis,
                        double& swing_angle, double& twist_angle) {
  const glm::dquat t = twist.w < 0 ? -twist : twist;
  twist_angle = 2.0 * std::atan2(glm::dot(vector_part(t), axis), t.w);
  swing_angle = rotation_angle(swing);
}

}  // namespace

JointLimit limit_from(const live_bone_properties& p) {
  JointLimit limit;
  if (p.limit_kind == LIVE_JOINT_LIMIT_SWING_TWIST) {
    const glm::dvec3 axis(p.twist_axis.x, p.twist_axis.y, p.twist_axis.z);
    const double length = glm::length(axis);
    limit.kind = JointLimit::Kind::swing_twist;
    limit.twist_axis =
        length > kTiny && std::isfinite(length) ? axis / length : glm::dvec3(0, 1, 0);
    limit.swing_max = p.swing_max;
    limit.twist_min = p.twist_min;
    limit.twist_max = p.twist_max;
  } else if (p.limit_kind == LIVE_JOINT_LIMIT_EULER && p.euler_order <= LIVE_EULER_ZYX) {
    limit.kind = JointLimit::Kind::euler;
    // live_euler_order and sdk::EulerOrder list the orders alike.
    limit.order = static_cast<sdk::EulerOrder>(p.euler_order);
    limit.euler_min = glm::dvec3(p.euler_min[0], p.euler_min[1], p.euler_min[2]);
    limit.euler_max = glm::dvec3(p.euler_max[0], p.euler_max[1], p.euler_max[2]);
  }
  return limit;
}

glm::dvec3 to_euler(const glm::dquat& rotation, sdk::EulerOrder order) {
  int i, j, k;
  double s;
  order_axes(order, i, j, k, s);
  const glm::dmat3 r = glm::mat3_cast(unit_or_identity(rotation));
  auto m = [&](int row, int column) { return r[column][row]; };  // GLM is column-major
  glm::dvec3 angles(0.0);
  const double sin_middle = std::clamp(s * m(i, k), -1.0, 1.0);
  angles[j] = std::asin(sin_middle);
  if (std::fabs(sin_middle) < 1.0 - 1e-12) {
    angles[i] = std::atan2(-s * m(j, k), m(k, k));
    angles[k] = std::atan2(-s * m(i, j), m(i, i));
  } else {
    // Gimbal lock: the first and last axes coincide; the last angle is taken as zero.
    angles[i] = std::atan2(s * m(k, j), m(j, j));
    angles[k] = 0.0;
  }
  return angles;
}

glm::dquat from_euler(const glm::dvec3& angles, sdk::EulerOrder order) {
  int axes[3];
  sdk::euler_order_axes(order, axes);
  glm::dquat q(1.0, 0.0, 0.0, 0.0);
  for (int axis : axes) {
    glm::dvec3 unit(0.0);
    unit[axis] = 1.0;
    q = q * axis_angle(unit, angles[axis]);
  }
  return q;
}

void swing_twist(const glm::dquat& rotation, const glm::dvec3& axis, glm::dquat& swing,
                 glm::dquat& twist) {
  const glm::dvec3 along = glm::dot(vector_part(rotation), axis) * axis;
  const glm::dquat raw(rotation.w, along.x, along.y, along.z);
  const double n = std::sqrt(raw.w * raw.w + glm::dot(along, along));
  // A half-turn swing leaves no twist to find: any twist would do, none is simplest.
  twist = n > kTiny ? glm::dquat(raw.w / n, along.x / n, along.y / n, along.z / n)
                    : glm::dquat(1.0, 0.0, 0.0, 0.0);
  swing = rotation * glm::conjugate(twist);
}

glm::dquat clamp_to_limit(const JointLimit& limit, const glm::dquat& delta) {
  switch (limit.kind) {
    case JointLimit::Kind::none:
      return delta;
    case JointLimit::Kind::swing_twist: {
      glm::dquat swing, twist;
      swing_twist(delta, limit.twist_axis, swing, twist);
      double swing_angle, twist_angle;
      swing_twist_angles(swing, twist, limit.twist_axis, swing_angle, twist_angle);
      const double twist_clamped = std::clamp(twist_angle, limit.twist_min, limit.twist_max);
      const bool swing_over = swing_angle > limit.swing_max;
      if (!swing_over && twist_clamped == twist_angle) return delta;
      if (swing_over) {
        const glm::dvec3 v = vector_part(swing.w < 0 ? -swing : swing);
        const double length = glm::length(v);
        swing = length > kTiny ? axis_angle(v / length, std::max(0.0, limit.swing_max))
                               : glm::dquat(1.0, 0.0, 0.0, 0.0);
      }
      return unit_or_identity(swing * axis_angle(limit.twist_axis, twist_clamped));
    }
    case JointLimit::Kind::euler: {
      const glm::dvec3 angles = to_euler(delta, limit.order);
      const glm::dvec3 clamped = glm::clamp(angles, limit.euler_min, limit.euler_max);
      if (clamped == angles) return delta;
      return unit_or_identity(from_euler(clamped, limit.order));
    }
  }
  return delta;
}

bool within_limit(const JointLimit& limit, const glm::dquat& delta, double tolerance) {
  switch (limit.kind) {
    case JointLimit::Kind::none:
      return true;
    case JointLimit::Kind::swing_twist: {
      glm::dquat swing, twist;
      swing_twist(unit_or_identity(delta), limit.twist_axis, swing, twist);
      double swing_angle, twist_angle;
      swing_twist_angles(swing, twist, limit.twist_axis, swing_angle, twist_angle);
      return swing_angle <= limit.swing_max + tolerance &&
             twist_angle >= limit.twist_min - tolerance &&
             twist_angle <= limit.twist_max + tolerance;
    }
    case JointLimit::Kind::euler: {
      const glm::dvec3 angles = to_euler(delta, limit.order);
      for (int a = 0; a < 3; ++a) {
        if (angles[a] < limit.euler_min[a] - tolerance ||
            angles[a] > limit.euler_max[a] + tolerance)
          return false;
      }
      return true;
    }
  }
  return true;
}

glm::dquat rotation_between(const glm::dvec3& from, const glm::dvec3& to) {
  const double lf = glm::length(from), lt = glm::length(to);
  if (!(lf > kTiny) || !(lt > kTiny)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  const glm::dvec3 f = from / lf, t = to / lt;
  const double d = glm::dot(f, t);
  const glm::dvec3 c = glm::cross(f, t);
  if (d < 0.0 && glm::length(c) < 1e-12) return axis_angle(perpendicular(f), kPi);
  // Half-way quaternion: (1 + cos, sin * axis), normalised; stable except for opposite vectors.
  return unit_or_identity(glm::dquat(1.0 + d, c.x, c.y, c.z));
}

Solver::Solver(ChainSettings chain) : chain_(std::move(chain)) {
  const size_t n = chain_.joints.size();
  for (ChainJoint& joint : chain_.joints)
    joint.rest_rotation = unit_or_identity(joint.rest_rotation);
  world_.assign(n, glm::dquat(1.0, 0.0, 0.0, 0.0));
  positions_.assign(n + 1, glm::dvec3(0.0));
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
  const glm::dquat allowed =
      allowed_local(j, unit_or_identity(glm::conjugate(parent_world(j)) * world));
  const double moved = angle_between(local_[j], allowed);
  local_[j] = allowed;
  forward_from(j);
  notify(j);
  return moved;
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

void Solver::orient_end() {
  if (goal_.has_rotation) set_world_rotation(joint_count() - 1, goal_.rotation);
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

SolveResult Solver::ccd() {
  SolveResult result;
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
      moved += set_world_rotation(j, turn * world_[j]);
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
  result.iterations = iteration_;
  result.distance = distance;
  result.reached = distance <= threshold;
  return result;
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
    set_world_rotation(j, rotation_between(c - positions_[j], target_ - positions_[j]) * world_[j]);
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
    const glm::dvec3 candidates[3] = {settings_.has_pole ? settings_.pole : b - a, c - b,
                                      perpendicular(direction)};
    for (const glm::dvec3& candidate : candidates) {
      up = candidate - direction * glm::dot(candidate, direction);
      if (glm::length(up) > 1e-6 * std::max(1.0, glm::length(candidate))) break;
    }
    up = glm::normalize(up);
    const double cos_root =
        reachable > kTiny
            ? std::clamp((l1 * l1 + reachable * reachable - l2 * l2) / (2.0 * l1 * reachable), -1.0,
                         1.0)
            : 0.0;
    const double sin_root = std::sqrt(std::max(0.0, 1.0 - cos_root * cos_root));
    const glm::dvec3 middle = a + l1 * (cos_root * direction + sin_root * up);
    set_world_rotation(0, rotation_between(b - a, middle - a) * world_[0]);
    const glm::dvec3 aim = a + reachable * direction;
    set_world_rotation(1, rotation_between(tip() - positions_[1], aim - positions_[1]) * world_[1]);
  }
  orient_end();
  if (distance_to_goal() > settings_.threshold && settings_.max_iterations > 1) {
    // The limits stopped the analytic answer (a hinge that cannot bend in the plane it chose):
    // CCD sweeps, from where it got to, use the iterations left.
    return ccd();
  }
  SolveResult result;
  result.iterations = 1;
  result.distance = distance_to_goal();
  result.reached = result.distance <= settings_.threshold;
  return result;
}

SolveResult Solver::solve(const ChainBase& base, const SolveGoal& goal,
                          const SolveSettings& settings, std::span<glm::dquat> local_rotations,
                          const StepObserver* observer) {
  const uint32_t n = joint_count();
  if (n == 0 || local_rotations.size() < n) return SolveResult{};
  base_ = base;
  base_.parent_rotation = unit_or_identity(base.parent_rotation);
  goal_ = goal;
  goal_.rotation = unit_or_identity(goal.rotation);
  settings_ = settings;
  if (settings_.has_pole && !(glm::length(settings_.pole) > kTiny)) settings_.has_pole = false;
  local_ = local_rotations.first(n);
  observer_ = observer;
  iteration_ = 0;
  positional_ = goal_.has_rotation ? n - 1 : n;
  target_ = goal_.has_rotation ? goal_.position - goal_.rotation * chain_.effector_offset
                               : goal_.position;

  // A pose that starts outside the limits (from another task, or a user's pose) is brought
  // inside them before anything else, all at once, so that no step shows a rotation beyond one.
  for (uint32_t j = 0; j < n; ++j)
    local_[j] = allowed_local(j, unit_or_identity(local_[j]));
  forward_from(0);
  orient_end();

  SolveResult result;
  if (settings_.solver == SolverKind::two_bone && positional_ >= 2) {
    result = two_bone();
  } else {
    result = ccd();
  }
  observer_ = nullptr;
  local_ = {};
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
