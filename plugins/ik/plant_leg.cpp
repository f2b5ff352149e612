#include "plant_leg.hpp"

#include <algorithm>
#include <cmath>

namespace live::ik {

namespace {

constexpr double kTiny = 1e-9;
// The leg is pulled in softly past this share of its reach, so that the knee never snaps straight.
constexpr double kSoftReach = 0.97;
// The soft reach pulls the leg in over at least this share of its reach, even when the motion
// under the planter holds the leg straight, so that the knee straightens at a bounded rate.
constexpr double kLeastSoftBand = 0.006;
// A lock further from the hip than this share of the leg's reach (the heel right up, for a toe)
// cannot be held: it lets go.
constexpr double kHoldableReach = 0.995;
// The heel rolls up at most this far about the toe (radians), which the ankle's limits allow.
constexpr double kMaxRoll = 70.0 * kPi / 180.0;
// The fastest a lock easing out moves its joint towards the motion under the planter (m/s).
constexpr double kCatchUpSpeed = 2.5;
// A planted joint's lift slows over about this time as it comes down (s).
constexpr double kLandingTime = 0.05;
// Closer than this (m) is there.
constexpr double kSettled = 1e-4;
// A planted joint whose motion has come to rest (slower than kRestingSpeed, m/s) farther than
// kStepDistance (m) from its lock steps there: the stance after a walk, which the stand under the
// planter takes with feet that never leave the ground.
constexpr double kRestingSpeed = 0.05;
constexpr double kStepDistance = 0.08;
// The time constant of the joints' speeds (s).
constexpr double kSpeedTime = 0.05;
// A knee this far off the line from hip to ankle (a share of the leg's reach, about 2 degrees of
// bend) shows which way it bends.
constexpr double kBentKnee = 0.01;
// How fast the heel rises onto the toe for the leg's reach, and comes back (m/s).
constexpr double kRiseRate = 0.5;
// A foot whose side turns this close to vertical (the foot on its side) has no yaw of its own.
constexpr double kYawlessShare = 0.3;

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
  knee_side_ = leg_.knee_side;
  if (!(glm::length(leg_.foot_side) > kTiny)) leg_.foot_side = glm::cross(kUp, leg_.toe_offset);
  leg_.foot_side = glm::length(leg_.foot_side) > kTiny ? glm::normalize(leg_.foot_side)
                                                       : glm::dvec3(1.0, 0.0, 0.0);
}

void LegPlanter::reset() {
  heel_ = Joint{};
  toe_ = Joint{};
  has_previous_ = false;
  first_speed_ = true;
  yaw_lock_ = 0.0;
  last_yaw_correction_ = 0.0;
  heel_rise_ = 0.0;
  knee_side_ = leg_.knee_side;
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
  const glm::dvec3 side = rotation * leg_.foot_side;
  if (horizontal_length(side) < kYawlessShare) return NAN;  // the foot on its side
  return std::atan2(side.x, side.z);
}
void LegPlanter::update_contact(Joint& joint, double height, double standing, double speed,
                                bool speed_known, const glm::dvec3& shown, double dt,
                                LegStatus& status) {
  if (joint.planted) {
    const glm::dvec3& under = &joint == &heel_ ? under_.ankle : under_.toe;
    if (height > plant_.release_height || (speed_known && speed > plant_.release_speed)) {
      begin_release(joint, ReleaseReason::lifted, status);
    } else if (may_step_ && speed_known && speed < kRestingSpeed &&
               horizontal_length(under - joint.lock) > kStepDistance) {
      begin_release(joint, ReleaseReason::moved_on, status);
      joint.stepping = joint.weight > 0.0;
    }
    return;
  }
  if (joint.stepping) {
    // Until the lock has eased out, the joint is on its way: a contact now would stop it halfway.
    if (joint.weight > 0.0) return;
    joint.stepping = false;
  }
  if (joint.must_lift && height > plant_.release_height) joint.must_lift = false;
  if (joint.must_lift || !speed_known) return;
  // The joint as shown must be down and slow too: a lock easing out still moves it, a heel
  // rolled up onto the toe is up, and locking either where it is would be a pop.
  const double shown_speed = horizontal_length(shown - joint.shown_before) / dt;
  if (height <= plant_.contact_height && speed <= plant_.contact_speed &&
      shown.y - standing <= plant_.contact_height && shown_speed <= plant_.contact_speed) {
    joint.planted = true;
    joint.lock = shown;
    joint.weight = 1.0;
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
  if (clear || joint.release_age >= 0.5 * joint.release_time) {
    joint.release_phase += joint.release_time > 0.0 ? dt / joint.release_time : 1.0;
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

double LegPlanter::most_roll(const FootPose& foot) const {
  // Past the ankle right above the toe the heel would come down again.
  const glm::dvec3 back = foot.ankle - foot.toe;
  const double elevation = std::atan2(back.y, horizontal_length(back));
  return std::clamp(0.5 * kPi - elevation, 0.0, kMaxRoll);
}

double LegPlanter::roll_needed(const FootPose& foot, const glm::dvec3& hip, double limit) const {
  const glm::dvec3 axis = roll_axis(foot);
  if (glm::length(axis) < kTiny) return 0.0;
  const glm::dvec3 back = foot.ankle - foot.toe;
  auto distance = [&](double angle) {
    return glm::length(foot.toe + about(axis, angle) * back - hip);
  };
  if (distance(0.0) <= limit) return 0.0;
  const double most = most_roll(foot);
  if (distance(most) > limit) return most;  // the leg falls short even with the heel right up
  double low = 0.0, high = most;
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

double LegPlanter::comfortable_reach(double underlying) const {
  return std::min(std::max(underlying, kSoftReach * reach_), (1.0 - kLeastSoftBand) * reach_);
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

void LegPlanter::begin_release(Joint& joint, ReleaseReason reason, LegStatus& status,
                               bool handover) {
  joint.planted = false;
  joint.must_lift = reason == ReleaseReason::unreachable || handover;
  joint.release_phase = 0.0;
  joint.release_age = 0.0;
  status.released = reason;
  // The lock eases out over release_time, or longer when the motion under the planter has gone
  // far from it, so that the catching up stays within kCatchUpSpeed (smoothstep's steepest slope
  // is 1.5).
  const glm::dvec3& shown = &joint == &heel_ ? shown_.ankle : shown_.toe;
  const glm::dvec3& under = &joint == &heel_ ? under_.ankle : under_.toe;
  joint.release_time =
      std::max(plant_.release_time, 1.5 * horizontal_length(under - shown) / kCatchUpSpeed);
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
// and goes at lift_speed). Returns whether anything rose.
bool LegPlanter::free_foot(FootPose& foot, double heel_speed, double toe_speed, double dt) {
  const double half_speed = 0.5 * plant_.contact_speed;
  auto swing_share = [&](double speed) {
    return half_speed > 0.0 ? smoothstep((speed - half_speed) / half_speed) : 1.0;
  };
  // The lift is the least height above standing that a swinging joint keeps; it follows the
  // joint's speed at lift_speed, while the foot follows the motion's heights at once.
  // A lock easing out lifts its joint clear first, whatever its speed, so that it does not drag
  // along the ground.
  auto wanted = [&](const Joint& joint, double speed) {
    if (joint.planted) return 0.0;
    return (joint.weight > 0.0 ? 1.0 : swing_share(speed)) * plant_.clearance;
  };
  // A planted joint's lift comes down slowing over its last kLandingTime, so that the leg
  // (often near straight there) lands without a jolt.
  auto lower = [&](Joint& joint, double speed) {
    double rate = plant_.lift_speed;
    if (joint.planted && dt > 0.0) rate = std::min(rate, joint.lift / kLandingTime + kSettled / dt);
    joint.lift = approach(joint.lift, wanted(joint, speed), plant_.lift_speed, rate, dt);
  };
  lower(heel_, heel_speed);
  lower(toe_, toe_speed);
  // Out of the ground first, turning the foot about its lower joint (a foot the motion pitches
  // into the ground lies flat instead); then a swinging joint's lift raises the whole foot, so that
  // a joint skimming the ground does not spin the foot.
  const double heel_under = std::max(0.0, leg_.heel_height - foot.ankle.y);
  const double toe_under = std::max(0.0, leg_.toe_height - foot.toe.y);
  const double both = std::min(heel_under, toe_under);
  foot.ankle.y += both;
  foot.toe.y += both;
  if (heel_under > both) raise_about(foot, true, heel_under - both);
  if (toe_under > both) raise_about(foot, false, toe_under - both);
  const double heel_swing = std::max(0.0, heel_.lift - (foot.ankle.y - leg_.heel_height));
  const double toe_swing = std::max(0.0, toe_.lift - (foot.toe.y - leg_.toe_height));
  if (heel_swing > kTiny || toe_swing > kTiny) {
    // A joint that holds stays down and the foot turns about it; a free foot rises whole; in
    // between (a lock easing out) the foot goes from one to the other with the locks' weights.
    // Holding on one joint: it rises by its own lift, and the foot turns about it for the other's.
    auto held_on = [&](bool on_toe, double own, double other) {
      FootPose pose = foot;
      pose.ankle.y += own;
      pose.toe.y += own;
      if (other > own) raise_about(pose, on_toe, other - own);
      return pose;
    };
    const FootPose on_toe = held_on(true, toe_swing, heel_swing);
    const FootPose on_heel = held_on(false, heel_swing, toe_swing);
    const FootPose on_both = heel_swing < toe_swing ? on_heel : on_toe;
    FootPose lifted = foot;
    const double swing = std::max(heel_swing, toe_swing);
    lifted.ankle.y += swing;
    lifted.toe.y += swing;
    const double h = heel_.weight, t = toe_.weight;
    const double shares[4] = {t * (1.0 - h), h * (1.0 - t), h * t, (1.0 - h) * (1.0 - t)};
    const FootPose* poses[4] = {&on_toe, &on_heel, &on_both, &lifted};
    glm::dvec3 ankle(0.0);
    glm::dquat rotation(0.0, 0.0, 0.0, 0.0);
    for (int k = 0; k < 4; ++k) {
      ankle += shares[k] * poses[k]->ankle;
      const glm::dquat& q = poses[k]->rotation;
      rotation += shares[k] * (glm::dot(q, foot.rotation) < 0.0 ? -q : q);
    }
    foot.ankle = ankle;
    foot.rotation = glm::normalize(rotation);
    foot.toe = foot.ankle + foot.rotation * leg_.toe_offset;
  }
  return heel_under > kTiny || toe_under > kTiny || heel_swing > kTiny || toe_swing > kTiny;
}

// The foot where the locks hold it, at the free foot's heights: turned to the locked yaw and
// moved onto the locked positions. With both joints held the rigid foot cannot keep both where
// they locked as it pitches (the heel rolling up about the toe moves the ankle forward): the two
// share the difference while both are in the ground band; a joint rising out of it hands the foot
// to the other. When the ankle is beyond the leg's
// comfortable reach and the toe holds, the heel rises (rolls up about the toe) at a bounded rate;
// what that has not yet made up, the soft reach of the leg does. The hold eases from the free foot
// to this one.
LegPlanter::FootPose LegPlanter::held_foot(const FootPose& free, const glm::dvec3& hip,
                                           double reach_limit, double dt, LegStatus& status) {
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
      const double toe_part = toe_.weight / (heel_.weight + toe_.weight);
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
  // A lock the leg cannot reach (the hips went too far) lets go, easing out, before the leg is
  // stretched past it.
  if (toe_.planted) {
    FootPose highest = held_with(0.0);
    roll_about_toe(highest, most_roll(highest));
    if (glm::length(highest.ankle - hip) > kHoldableReach * reach_)
      begin_release(toe_, ReleaseReason::unreachable, status);
  }
  if (heel_.planted && !toe_.planted &&
      glm::length(glm::dvec3(heel_.lock.x, free.ankle.y, heel_.lock.z) - hip) >
          kHoldableReach * reach_) {
    begin_release(heel_, ReleaseReason::unreachable, status);
  }
  const double rise = toe_.weight * heel_rise_;
  // A joint that rises out of the ground band while the other holds hands the foot over: the
  // other holds it alone from where it is, and the difference the two shared stays where it is.
  if (heel_.planted && toe_.planted) {
    if (free.ankle.y + rise - leg_.heel_height > plant_.contact_height) {
      begin_release(heel_, ReleaseReason::lifted, status, true);
    } else if (free.toe.y - leg_.toe_height > plant_.contact_height) {
      begin_release(toe_, ReleaseReason::lifted, status, true);
    }
  }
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
  // The knee goes to its side; a knee whose side is learnt goes where the motion under the
  // planter bends it, while it bends it, else where it last did.
  const glm::dvec3 knee = frame.base.position + thigh * leg_.joints[1].offset;
  const glm::dvec3 line = under_.ankle - frame.base.position;
  const glm::dvec3 off = knee - frame.base.position;
  const glm::dvec3 side = glm::length(line) > kTiny
                              ? off - line * (glm::dot(off, line) / glm::dot(line, line))
                              : glm::dvec3(0.0);
  if (leg_.learn_knee_side && glm::length(side) > kBentKnee * reach_)
    knee_side_ = glm::conjugate(thigh) * glm::normalize(side);
  solve_.pole = thigh * knee_side_;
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
  auto on_ground = [&](const Joint& joint) { return joint.planted && joint.weight >= 1.0; };
  const bool heel_down = on_ground(heel_), toe_down = on_ground(toe_);
  const double heel_error = heel_down ? horizontal_length(ankle - heel_.lock) : 0.0;
  const double toe_error = toe_down ? horizontal_length(toe - toe_.lock) : 0.0;
  status.lock_error = std::max(heel_error, toe_error);
  if (heel_down && glm::length(ankle - foot.ankle) > plant_.release_error)
    begin_release(heel_, ReleaseReason::unreachable, status);
  if (toe_down && glm::length(toe - foot.toe) > plant_.release_error)
    begin_release(toe_, ReleaseReason::unreachable, status);
  shown_ = FootPose{ankle, rotation, toe};
}

LegStatus LegPlanter::step(double dt, LegFrame& frame, bool may_step) {
  LegStatus status;
  may_step_ = may_step;
  under_ = underlying_foot(frame);
  const FootPose& under = under_;
  const bool speed_known = has_previous_ && dt > 0.0;
  // A joint the output moves fast (a lock easing out drags it) counts as swinging too.
  auto shown_speed = [&](const Joint& joint, const glm::dvec3& shown) {
    return speed_known ? horizontal_length(shown - joint.shown_before) / dt : 0.0;
  };
  // Speeds are smoothed over a few frames: one frame's glitch in the motion under the planter
  // (a clip's key, a task that starts) must not start or end a contact.
  auto smoothed = [&](double& speed, const glm::dvec3& now, const glm::dvec3& before) {
    if (!speed_known) return speed = 0.0;
    const double raw = horizontal_length(now - before) / dt;
    // The first speed known is taken as it is.
    speed = first_speed_ ? raw : speed + (raw - speed) * std::min(1.0, dt / kSpeedTime);
    return speed;
  };
  const double heel_speed = smoothed(heel_.speed, under.ankle, previous_underlying_.ankle);
  const double toe_speed = smoothed(toe_.speed, under.toe, previous_underlying_.toe);
  first_speed_ = !speed_known;
  const bool heel_was = heel_.planted, toe_was = toe_.planted;
  update_contact(heel_, under.ankle.y - leg_.heel_height, leg_.heel_height, heel_speed, speed_known,
                 shown_.ankle, dt, status);
  update_contact(toe_, under.toe.y - leg_.toe_height, leg_.toe_height, toe_speed, speed_known,
                 shown_.toe, dt, status);
  if ((heel_.planted || toe_.planted) && !heel_was && !toe_was) {
    // A foot's first contact: a lock of the other joint still easing out (from an earlier step)
    // gives way, and the foot's yaw locks as it is shown now.
    if (!(heel_.planted && toe_.planted)) (heel_.planted ? toe_ : heel_).weight = 0.0;
    heel_rise_ = 0.0;
    const double yaw = foot_yaw(shown_.rotation);
    const double under_yaw = foot_yaw(under.rotation);
    yaw_lock_ = std::isfinite(yaw) ? yaw : (std::isfinite(under_yaw) ? under_yaw : 0.0);
  }
  ease_release(heel_, dt, shown_.ankle.y, leg_.heel_height);
  ease_release(toe_, dt, shown_.toe.y, leg_.toe_height);

  const glm::dvec3 hip = frame.base.position;
  const double under_reach = glm::length(under.ankle - hip);
  FootPose foot = under;
  const bool raised = free_foot(foot, std::max(heel_speed, shown_speed(heel_, shown_.ankle)),
                                std::max(toe_speed, shown_speed(toe_, shown_.toe)), dt);
  foot = held_foot(foot, hip, comfortable_reach(under_reach), dt, status);
  const glm::dvec3 target = soft_reach(hip, foot.ankle, under_reach);
  const bool held = heel_.weight > 0.0 || toe_.weight > 0.0;
  previous_underlying_ = under;
  const bool first = !has_previous_;
  has_previous_ = true;
  heel_.shown_before = shown_.ankle;
  toe_.shown_before = shown_.toe;
  if (held || raised || glm::length(target - foot.ankle) > kTiny) {
    solve_leg(foot, target, frame, status);
  } else {
    shown_ = under;  // the motion under the planter, untouched
  }
  if (first) {
    heel_.shown_before = shown_.ankle;
    toe_.shown_before = shown_.toe;
  }
  status.heel = shown_.ankle;
  status.toe = shown_.toe;
  status.heel_planted = heel_.planted;
  status.toe_planted = toe_.planted;
  status.stepping = heel_.stepping || toe_.stepping;
  return status;
}

}  // namespace live::ik
