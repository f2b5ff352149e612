#include "plant_leg.hpp"

#include <algorithm>
#include <cmath>

namespace live::ik {

namespace {

constexpr double kTiny = 1e-9;
// The leg is pulled in softly past this share of its reach, so that the knee never snaps straight.
constexpr double kSoftReach = 0.97;
// The heel rolls up at most this far about the toe (radians), which the ankle's limits allow.
constexpr double kMaxRoll = 70.0 * kPi / 180.0;
// A held joint above the ground band still keeps this share of the foot, so that the share of two
// joints never sums to zero.
constexpr double kLeastShare = 0.05;
// How fast the heel rises onto the toe for the leg's reach, and comes back (m/s).
constexpr double kRiseRate = 0.5;
// A held joint that rises out of the ground band hands the foot to the other over this time at
// least (s), so that the other does not jump back to its lock.
constexpr double kShareTime = 0.1;
// A foot whose toe offset turns this close to vertical has no yaw of its own.
constexpr double kYawlessShare = 0.3;
// The swing lift rises this many times faster than it falls: a foot coming down fast must not
// dip into the ground band before the lift catches up.
constexpr double kLiftRiseFactor = 3.0;

const glm::dvec3 kUp(0.0, 1.0, 0.0);

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double horizontal_length(const glm::dvec3& v) {
  return std::sqrt(v.x * v.x + v.z * v.z);
}

glm::dvec3 horizontal(const glm::dvec3& v) {
  return glm::dvec3(v.x, 0.0, v.z);
}

double wrap_angle(double a) {
  while (a > kPi)
    a -= 2.0 * kPi;
  while (a <= -kPi)
    a += 2.0 * kPi;
  return a;
}

glm::dquat about(const glm::dvec3& unit_axis, double angle) {
  return glm::angleAxis(angle, unit_axis);
}

double approach(double value, double target, double up_rate, double down_rate, double dt) {
  if (!(dt > 0.0)) return target > value ? target : value;
  if (target > value) return std::min(target, value + up_rate * dt);
  return std::max(target, value - down_rate * dt);
}

}  // namespace

LegPlanter::LegPlanter(const PlantSettings& plant, const LegSettings& leg)
    : plant_(plant),
      leg_(leg),
      solver_(ChainSettings{{leg.joints.begin(), leg.joints.end()}, glm::dvec3(0.0)}) {
  solve_.solver = SolverKind::two_bone;
  solve_.threshold = 1e-4;
  solve_.max_iterations = 8;
  solve_.has_pole = true;
  reach_ = glm::length(leg_.joints[1].offset) + glm::length(leg_.joints[2].offset);
  toe_length_ = glm::length(leg_.toe_offset);
  if (glm::length(leg_.knee_side) > kTiny) leg_.knee_side = glm::normalize(leg_.knee_side);
}

void LegPlanter::reset() {
  heel_ = Joint{};
  toe_ = Joint{};
  has_previous_ = false;
  yaw_lock_ = 0.0;
  last_yaw_correction_ = 0.0;
  heel_rise_ = 0.0;
}

LegPlanter::FootPose LegPlanter::underlying_foot(const LegFrame& frame) const {
  const glm::dquat thigh = frame.base.parent_rotation * frame.rotations[0];
  const glm::dvec3 knee = frame.base.position + thigh * leg_.joints[1].offset;
  const glm::dquat shin = thigh * frame.rotations[1];
  FootPose foot;
  foot.ankle = knee + shin * leg_.joints[2].offset;
  foot.rotation = glm::normalize(shin * frame.rotations[2]);
  foot.toe = foot.ankle + foot.rotation * leg_.toe_offset;
  return foot;
}

double LegPlanter::foot_yaw(const glm::dquat& rotation) const {
  const glm::dvec3 forward = rotation * leg_.toe_offset;
  if (horizontal_length(forward) < kYawlessShare * toe_length_) return NAN;
  return std::atan2(forward.x, forward.z);
}

void LegPlanter::update_contact(Joint& joint, double height, double speed, bool speed_known,
                                const glm::dvec3& shown, LegStatus& status) {
  if (joint.planted) {
    if (height > plant_.release_height || (speed_known && speed > plant_.release_speed))
      begin_release(joint, ReleaseReason::lifted, status);
    return;
  }
  if (joint.must_lift && height > plant_.release_height) joint.must_lift = false;
  if (joint.must_lift || !speed_known) return;
  if (height <= plant_.contact_height && speed <= plant_.contact_speed) {
    joint.planted = true;
    joint.lock = shown;
    joint.weight = 1.0;
    joint.share = 1.0;
    joint.release_phase = 1.0;
    ++status.new_contacts;
  }
}

void LegPlanter::ease_release(Joint& joint, double dt, double shown_height, double standing) {
  if (joint.planted || joint.weight <= 0.0 || !(dt > 0.0)) return;
  joint.release_age += dt;
  // The joint first leaves the ground band (the motion, or the swing lift, raises it); only then
  // does it move sideways, so that a release never drags it along the ground.
  const bool clear = shown_height - standing > plant_.contact_height;
  if (clear || joint.release_age >= 0.5 * plant_.release_time) {
    joint.release_phase += plant_.release_time > 0.0 ? dt / plant_.release_time : 1.0;
  }
  joint.weight = joint.release_phase >= 1.0 ? 0.0 : 1.0 - smoothstep(joint.release_phase);
}

void LegPlanter::raise_about(FootPose& foot, bool about_toe, double rise) const {
  const glm::dvec3 pivot = about_toe ? foot.toe : foot.ankle;
  const glm::dvec3 other = about_toe ? foot.ankle : foot.toe;
  const glm::dvec3 v = other - pivot;
  const double length = glm::length(v);
  const double across = horizontal_length(v);
  if (length < kTiny || across < kTiny) return;
  const double y = std::clamp(v.y + rise, -length, length);
  const double scale = std::sqrt(std::max(0.0, length * length - y * y)) / across;
  const glm::dvec3 raised(v.x * scale, y, v.z * scale);
  foot.rotation = glm::normalize(rotation_between(v, raised) * foot.rotation);
  if (about_toe) {
    foot.ankle = pivot + raised;
  } else {
    foot.toe = pivot + raised;
  }
}

// The axis that turns the foot about its toe with the heel going up.
glm::dvec3 LegPlanter::roll_axis(const FootPose& foot) const {
  const glm::dvec3 side = glm::cross(horizontal(foot.ankle - foot.toe), kUp);
  return glm::length(side) < kTiny ? glm::dvec3(0.0) : glm::normalize(side);
}

double LegPlanter::roll_needed(const FootPose& foot, const glm::dvec3& hip, double limit) const {
  const glm::dvec3 axis = roll_axis(foot);
  if (glm::length(axis) < kTiny) return 0.0;
  const glm::dvec3 back = foot.ankle - foot.toe;
  auto distance = [&](double angle) {
    return glm::length(foot.toe + about(axis, angle) * back - hip);
  };
  if (distance(0.0) <= limit) return 0.0;
  // The leg falls short even with the heel right up: roll as far as allowed.
  if (distance(kMaxRoll) > limit) return kMaxRoll;
  double low = 0.0, high = kMaxRoll;
  for (int k = 0; k < 20; ++k) {
    const double mid = 0.5 * (low + high);
    (distance(mid) > limit ? low : high) = mid;
  }
  return high;
}

void LegPlanter::roll_about_toe(FootPose& foot, double angle) const {
  const glm::dvec3 axis = roll_axis(foot);
  if (glm::length(axis) < kTiny) return;
  const glm::dquat roll = about(axis, angle);
  foot.rotation = glm::normalize(roll * foot.rotation);
  foot.ankle = foot.toe + roll * (foot.ankle - foot.toe);
}

double LegPlanter::band_share(double above) const {
  const double band = plant_.release_height - plant_.contact_height;
  const double out = band > 0.0 ? smoothstep((above - plant_.contact_height) / band)
                                : (above > plant_.contact_height ? 1.0 : 0.0);
  return std::max(kLeastShare, 1.0 - out);
}

double LegPlanter::comfortable_reach(double underlying) const {
  return std::max(underlying, kSoftReach * reach_);
}

glm::dvec3 LegPlanter::soft_reach(const glm::dvec3& hip, const glm::dvec3& target,
                                  double underlying) const {
  const glm::dvec3 to = target - hip;
  const double d = glm::length(to);
  const double start = comfortable_reach(underlying);
  if (d <= start || reach_ <= start) return target;
  const double band = reach_ - start;
  const double reached = reach_ - band * std::exp(-(d - start) / band);
  return hip + to * (reached / d);
}

void LegPlanter::begin_release(Joint& joint, ReleaseReason reason, LegStatus& status) {
  joint.planted = false;
  joint.must_lift = reason == ReleaseReason::unreachable;
  joint.release_phase = 0.0;
  joint.release_age = 0.0;
  status.released = reason;
  Joint& other = &joint == &heel_ ? toe_ : heel_;
  if (other.planted) {
    // The other joint holds the foot on its own from where it is now: no easing is needed, and
    // it does not move back to where it first locked.
    joint.weight = 0.0;
    joint.release_phase = 1.0;
    other.lock = &other == &heel_ ? shown_.ankle : shown_.toe;
  }
}

// The foot free of its locks: the motion's foot, raised where it would go below its standing
// height or where a swinging joint comes closer to the ground than `clearance` (that lift comes
// and goes at lift_speed). Both joints rise by the smaller need and the foot turns about the lower
// one for the rest. Returns whether anything rose.
bool LegPlanter::free_foot(FootPose& foot, double heel_speed, double toe_speed, double dt) {
  const double half_speed = 0.5 * plant_.contact_speed;
  auto swing_share = [&](double speed) {
    return half_speed > 0.0 ? smoothstep((speed - half_speed) / half_speed) : 1.0;
  };
  // The lift is the least height above standing that a swinging joint keeps.
  const double rise = kLiftRiseFactor * plant_.lift_speed;
  heel_.lift =
      approach(heel_.lift, heel_.planted ? 0.0 : swing_share(heel_speed) * plant_.clearance, rise,
               plant_.lift_speed, dt);
  toe_.lift = approach(toe_.lift, toe_.planted ? 0.0 : swing_share(toe_speed) * plant_.clearance,
                       rise, plant_.lift_speed, dt);
  const double heel_above = foot.ankle.y - leg_.heel_height;
  const double toe_above = foot.toe.y - leg_.toe_height;
  const double heel_need = std::max(0.0, std::max(0.0, heel_.lift) - heel_above);
  const double toe_need = std::max(0.0, std::max(0.0, toe_.lift) - toe_above);
  if (!(heel_need > 0.0) && !(toe_need > 0.0)) return false;
  const double both = std::min(heel_need, toe_need);
  foot.ankle.y += both;
  foot.toe.y += both;
  if (heel_need > both) raise_about(foot, true, heel_need - both);
  if (toe_need > both) raise_about(foot, false, toe_need - both);
  return true;
}

// The foot where the locks hold it, at the free foot's heights: turned to the locked yaw and
// moved onto the locked positions. With both joints held the rigid foot cannot keep both where
// they locked as it pitches (the heel rolling up about the toe moves the ankle forward): the two
// share the difference while in the ground band, and a joint rising out of it (still planted,
// short of release_height) gives way to the other. When the ankle is beyond the leg's
// comfortable reach and the toe holds, the heel rises (rolls up about the toe) at a bounded rate;
// what that has not yet made up, the soft reach of the leg does. The hold eases from the free foot
// to this one.
LegPlanter::FootPose LegPlanter::held_foot(const FootPose& free, const glm::dvec3& hip,
                                           double reach_limit, double dt) {
  const double hold = std::max(heel_.weight, toe_.weight);
  if (!(hold > 0.0)) {
    heel_rise_ = 0.0;
    return free;
  }
  const double free_yaw = foot_yaw(free.rotation);
  if (std::isfinite(free_yaw)) last_yaw_correction_ = wrap_angle(yaw_lock_ - free_yaw);
  const glm::dquat turned = glm::normalize(about(kUp, last_yaw_correction_) * free.rotation);
  auto held_with = [&](double rise) {
    const double heel_y = free.ankle.y + rise;
    FootPose held;
    if (heel_.weight > 0.0 && toe_.weight > 0.0) {
      // The heights are the free foot's; horizontally, the locks are as far apart as the foot's
      // pitch allows, each joint giving its share of the difference.
      glm::dvec3 across = horizontal(toe_.lock - heel_.lock);
      const double apart = glm::length(across);
      across = apart > kTiny ? across / apart : horizontal(turned * leg_.toe_offset);
      const double rise_to_toe = free.toe.y - heel_y;
      const double fits =
          std::sqrt(std::max(0.0, toe_length_ * toe_length_ - rise_to_toe * rise_to_toe));
      const double toe_part = toe_.share / (heel_.share + toe_.share);
      held.ankle =
          glm::dvec3(heel_.lock.x, heel_y, heel_.lock.z) + toe_part * (apart - fits) * across;
      const glm::dvec3 toe = glm::dvec3(toe_.lock.x, free.toe.y, toe_.lock.z) -
                             (1.0 - toe_part) * (apart - fits) * across;
      held.rotation =
          glm::normalize(rotation_between(turned * leg_.toe_offset, toe - held.ankle) * turned);
    } else if (heel_.weight > 0.0) {
      held.rotation = turned;
      held.ankle = glm::dvec3(heel_.lock.x, heel_y, heel_.lock.z);
    } else {
      held.rotation = turned;
      held.toe = glm::dvec3(toe_.lock.x, free.toe.y, toe_.lock.z);
      held.ankle = held.toe - turned * leg_.toe_offset;
      if (rise > 0.0) raise_about(held, true, rise);
    }
    held.toe = held.ankle + held.rotation * leg_.toe_offset;
    return held;
  };
  // How far the heel must rise (about the toe) for the ankle to be in reach, from the foot as the
  // locks alone would put it.
  double wanted_rise = 0.0;
  if (toe_.weight > 0.0) {
    const FootPose flat = held_with(0.0);
    FootPose rolled = flat;
    roll_about_toe(rolled, roll_needed(flat, hip, reach_limit));
    wanted_rise = rolled.ankle.y - flat.ankle.y;
  }
  heel_rise_ = approach(heel_rise_, wanted_rise, kRiseRate, kRiseRate, dt);
  const double rise = toe_.weight * heel_rise_;
  // A joint rising out of the ground band gives way to the other over kShareTime at least.
  const double share_rate = 1.0 / kShareTime;
  heel_.share =
      approach(heel_.share, heel_.weight * band_share(free.ankle.y + rise - leg_.heel_height),
               share_rate, share_rate, dt);
  toe_.share = approach(toe_.share, toe_.weight * band_share(free.toe.y - leg_.toe_height),
                        share_rate, share_rate, dt);
  const FootPose held = held_with(rise);
  FootPose foot;
  foot.ankle = free.ankle + hold * (held.ankle - free.ankle);
  foot.rotation = glm::normalize(glm::slerp(free.rotation, held.rotation, hold));
  foot.toe = foot.ankle + foot.rotation * leg_.toe_offset;
  return foot;
}

void LegPlanter::solve_leg(const FootPose& foot, const glm::dvec3& target, LegFrame& frame,
                           LegStatus& status) {
  solved_ = frame.rotations;
  const glm::dquat thigh = frame.base.parent_rotation * frame.rotations[0];
  solve_.pole = thigh * leg_.knee_side;
  SolveGoal goal;
  goal.position = target;
  goal.has_rotation = true;
  goal.rotation = foot.rotation;
  solver_.solve(frame.base, goal, solve_, solved_);
  frame.rotations = solved_;
  status.solved = true;

  const glm::dvec3 ankle = solver_.joint_positions()[2];
  const glm::dquat rotation =
      glm::normalize(frame.base.parent_rotation * solved_[0] * solved_[1] * solved_[2]);
  const glm::dvec3 toe = ankle + rotation * leg_.toe_offset;
  // A joint planted on the ground (in the band, fully held) is judged against its lock; the
  // leg's failure to put it where the foot wanted it (out of reach, limits) lets the lock go.
  auto on_ground = [&](const Joint& joint, double share) {
    return joint.planted && joint.weight >= 1.0 && share >= 1.0;
  };
  const bool heel_down = on_ground(heel_, heel_.share), toe_down = on_ground(toe_, toe_.share);
  const double heel_error = heel_down ? horizontal_length(ankle - heel_.lock) : 0.0;
  const double toe_error = toe_down ? horizontal_length(toe - toe_.lock) : 0.0;
  status.lock_error = std::max(heel_error, toe_error);
  if (heel_down && glm::length(ankle - foot.ankle) > plant_.release_error)
    begin_release(heel_, ReleaseReason::unreachable, status);
  if (toe_down && glm::length(toe - foot.toe) > plant_.release_error)
    begin_release(toe_, ReleaseReason::unreachable, status);
  shown_ = FootPose{ankle, rotation, toe};
}

LegStatus LegPlanter::step(double dt, LegFrame& frame) {
  LegStatus status;
  const FootPose under = underlying_foot(frame);
  const bool speed_known = has_previous_ && dt > 0.0;
  const double heel_speed =
      speed_known ? horizontal_length(under.ankle - previous_underlying_.ankle) / dt : 0.0;
  const double toe_speed =
      speed_known ? horizontal_length(under.toe - previous_underlying_.toe) / dt : 0.0;

  const bool heel_was = heel_.planted, toe_was = toe_.planted;
  update_contact(heel_, under.ankle.y - leg_.heel_height, heel_speed, speed_known, shown_.ankle,
                 status);
  update_contact(toe_, under.toe.y - leg_.toe_height, toe_speed, speed_known, shown_.toe, status);
  if ((heel_.planted && !heel_was && !toe_.planted) ||
      (toe_.planted && !toe_was && !heel_.planted)) {
    // A foot's first contact: a lock of the other joint still easing out (from an earlier step)
    // gives way, and the foot's yaw locks as it is shown now.
    (heel_.planted ? toe_ : heel_).weight = 0.0;
    const double yaw = foot_yaw(shown_.rotation);
    const double under_yaw = foot_yaw(under.rotation);
    yaw_lock_ = std::isfinite(yaw) ? yaw : (std::isfinite(under_yaw) ? under_yaw : 0.0);
  }
  ease_release(heel_, dt, shown_.ankle.y, leg_.heel_height);
  ease_release(toe_, dt, shown_.toe.y, leg_.toe_height);

  const glm::dvec3 hip = frame.base.position;
  const double under_reach = glm::length(under.ankle - hip);
  FootPose foot = under;
  const bool raised = free_foot(foot, heel_speed, toe_speed, dt);
  foot = held_foot(foot, hip, comfortable_reach(under_reach), dt);
  const glm::dvec3 target = soft_reach(hip, foot.ankle, under_reach);
  const bool held = heel_.weight > 0.0 || toe_.weight > 0.0;
  previous_underlying_ = under;
  has_previous_ = true;
  if (held || raised || glm::length(target - foot.ankle) > kTiny) {
    solve_leg(foot, target, frame, status);
  } else {
    shown_ = under;  // the motion under the planter, untouched
  }
  status.heel = shown_.ankle;
  status.toe = shown_.toe;
  status.heel_planted = heel_.planted;
  status.toe_planted = toe_.planted;
  return status;
}

}  // namespace live::ik
