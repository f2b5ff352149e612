// Foot planting for one leg, apart from the plugin so that tests and benchmarks drive it directly.
//
// A leg is three joints, hip, knee and ankle, and a toe joint fixed in the ankle's bone (the
// foot). Each frame the planter is given the motion under it (the leg's local rotations, and where
// the leg hangs this frame) and gives back the leg's rotations, changed only where the foot is
// planted or would go into the ground:
//
//   - contacts: the heel (the ankle joint) and the toe joint are each found planted on the motion
//     under the planter when near their standing height and nearly still, with hysteresis (a
//     contact starts under contact_height and contact_speed and ends above release_height or
//     release_speed). A new contact locks the joint's horizontal position where the planter's own
//     output had it (so the lock starts without a jump) and, for the first joint of a foot, the
//     foot's yaw. Heights follow the motion (a planted foot settles as the motion puts it down).
//   - while locked, a two-bone IK (live::ik::Solver, two_bone, the knee towards its side in the
//     thigh's frame, within the joint limits) holds the ankle and the foot's orientation. With the
//     heel and the toe planted, both are held; with the toe alone the foot turns about the toe as
//     the motion turns it, and further (the heel rolls up) when the ankle would be out of the
//     leg's reach.
//   - release: when the motion lifts a joint, its lock eases out over release_time (smoothstep),
//     once the joint is clear of the ground band (or half that time has passed), so that a joint
//     does not slide along the ground. A lock the leg cannot hold (its error over release_error)
//     lets go the same way, and may not lock again until the motion lifts the joint.
//   - clearance: no joint ever goes below its standing height; a joint that is not planted and
//     moves faster than contact_speed is lifted to at least `clearance` above its standing height
//     (at up to lift_speed), so that a swing foot that skims the ground does not slide on it.
//   - the leg never snaps straight: a target beyond 97 % of the leg's reach (or beyond where the
//     motion under the planter has the ankle, if that is further) is pulled in softly.
//
// World axes: Y up, the ground's heights are the standing heights. Every buffer is owned by the
// planter; step() allocates nothing.
#ifndef LIVE_PLUGINS_IK_PLANT_LEG_HPP
#define LIVE_PLUGINS_IK_PLANT_LEG_HPP

#include <array>
#include <cstdint>

#include "ik_solver.hpp"

namespace live::ik {

struct PlantSettings {
  double contact_height = 0.02;  // m above standing height: a contact may start below this
  double release_height = 0.03;  // m: a contact ends above this (>= contact_height)
  double contact_speed = 1.5;    // m/s, horizontal: a contact may start below this
  double release_speed = 2.0;    // m/s: a contact ends above this (>= contact_speed)
  double release_time = 0.25;    // s: a lock eases back into the motion under it over this
  double release_error = 0.03;   // m: a lock held worse than this lets go
  double clearance = 0.03;       // m: a swinging joint is kept this far above standing height
  double lift_speed = 0.6;       // m/s: how fast that lift comes and goes
};

struct LegSettings {
  // joints[0] hip, [1] knee, [2] ankle; each joint's offset from the previous one, its rest
  // rotation and its limit, as live::ik::ChainJoint (the hip's offset is not used: the hip stands
  // at the frame's base position).
  std::array<ChainJoint, 3> joints;
  glm::dvec3 toe_offset{0.0, 0.0, 0.1};  // the toe joint in the foot's (the ankle bone's) frame
  double heel_height = 0.0;              // standing heights of the ankle and toe joints, world y
  double toe_height = 0.0;
  // Where the knee goes, in the thigh's (the hip bone's) frame; with learn_knee_side (a knee
  // without a hinge limit to tell), only until the motion under the planter bends it, and then
  // where it last bent it.
  glm::dvec3 knee_side{0.0, 0.0, 1.0};
  bool learn_knee_side = false;
  // The foot's side (across it, level when the character stands), in the foot's frame: its yaw
  // is read from it, so that a foot pitched steeply up onto its toe keeps a steady yaw. Zero: the
  // level direction across the toe offset, as if the foot's rest frame were the world's.
  glm::dvec3 foot_side{0.0};
};

// Why a lock let go.
// moved_on: the motion under the planter came to rest with the joint elsewhere (a stance taken
// after a walk): the foot steps there, one foot at a time.
enum class ReleaseReason : uint8_t { none, lifted, unreachable, moved_on };

struct LegFrame {
  ChainBase base;  // the hip joint's world position and its parent bone's world rotation
  // In: the motion under the planter (hip, knee, ankle local rotations); out: the leg's.
  std::array<glm::dquat, 3> rotations{glm::dquat(1, 0, 0, 0), glm::dquat(1, 0, 0, 0),
                                      glm::dquat(1, 0, 0, 0)};
};

struct LegStatus {
  bool heel_planted = false;
  bool toe_planted = false;
  double lock_error = 0.0;  // m: the largest distance of a fully locked joint from its lock
  uint32_t new_contacts = 0;
  ReleaseReason released = ReleaseReason::none;  // a lock that let go this frame, and why
  bool solved = false;    // whether the leg was changed (false: the motion under it, as it came)
  bool stepping = false;  // a joint of the foot is on its way to where the motion rests
  glm::dvec3 heel{0.0};   // where the ankle and toe joints ended, world
  glm::dvec3 toe{0.0};
};

class LegPlanter {
 public:
  LegPlanter(const PlantSettings& plant, const LegSettings& leg);

  // One frame, `dt` seconds after the previous one (0 or less: the first frame, when no contact
  // can start, since no speed is known). `may_step`: the foot may leave a lock to step to where the
  // motion has come to rest (false while the other foot steps). Allocates nothing.
  LegStatus step(double dt, LegFrame& frame, bool may_step = true);

  // Forgets every contact: the next step is a first frame.
  void reset();

  const LegSettings& leg() const { return leg_; }
  double reach() const { return reach_; }

 private:
  struct Joint {
    bool planted = false;
    bool must_lift = false;        // released as unreachable: no new contact until the motion lifts
    bool stepping = false;         // released as moved_on: no new contact until it has arrived
    glm::dvec3 lock{0.0};          // the locked position (x and z are used)
    double weight = 0.0;           // how much the lock holds, 1 while planted
    double release_phase = 1.0;    // 0 to 1 over release_time once the release eases
    double release_age = 0.0;      // s since the release began
    double release_time = 0.0;     // s: how long this release eases
    double lift = 0.0;             // m above standing height that a swinging joint keeps
    double speed = 0.0;            // m/s, horizontal, in the motion under the planter (smoothed)
    glm::dvec3 shown_before{0.0};  // where the output had the joint two frames ago
  };

  // The motion under the planter: where the foot would be.
  struct FootPose {
    glm::dvec3 ankle{0.0};
    glm::dquat rotation{1, 0, 0, 0};
    glm::dvec3 toe{0.0};
  };

  FootPose underlying_foot(const LegFrame& frame) const;
  void update_contact(Joint& joint, double height, double standing, double speed, bool speed_known,
                      const glm::dvec3& shown, double dt, LegStatus& status);
  void ease_release(Joint& joint, double dt, double shown_height, double standing);
  // A handover (the joint left the ground band while the other holds) also waits, like a lock
  // the leg could not reach, for the motion to lift the joint before it may plant again.
  void begin_release(Joint& joint, ReleaseReason reason, LegStatus& status, bool handover = false);
  bool free_foot(FootPose& foot, double heel_speed, double toe_speed, double dt);
  FootPose held_foot(const FootPose& free, const glm::dvec3& hip, double reach_limit, double dt,
                     LegStatus& status);
  void solve_leg(const FootPose& foot, const glm::dvec3& target, LegFrame& frame,
                 LegStatus& status);
  double foot_yaw(const glm::dquat& rotation) const;
  // Turns the foot about `pivot` (a joint of it) so that the other joint rises by `rise`.
  void raise_about(FootPose& foot, bool about_toe, double rise) const;
  glm::dvec3 roll_axis(const FootPose& foot) const;
  // How far the foot may turn about its toe, heel up: until the ankle is right above the toe, at
  // most 70 degrees.
  double most_roll(const FootPose& foot) const;
  // How far the foot must turn about its toe, heel up, for the ankle to be within `limit` of the
  // hip (radians, at most most_roll()).
  double roll_needed(const FootPose& foot, const glm::dvec3& hip, double limit) const;
  void roll_about_toe(FootPose& foot, double angle) const;
  // How far from the hip the ankle may go before the leg is pulled in softly: 97 % of the reach,
  // or as far as the motion under the planter has it (`underlying`).
  double comfortable_reach(double underlying) const;
  glm::dvec3 soft_reach(const glm::dvec3& hip, const glm::dvec3& target, double underlying) const;

  PlantSettings plant_;
  LegSettings leg_;
  Solver solver_;
  SolveSettings solve_;
  double reach_ = 0.0;
  double toe_length_ = 0.0;

  Joint heel_, toe_;
  bool has_previous_ = false;
  bool first_speed_ = true;  // no speed known yet: the next one is not smoothed
  bool may_step_ = true;     // this frame's: a lock may let go to step where the motion rests
  FootPose previous_underlying_;
  FootPose under_;         // this frame's
  FootPose shown_;         // the foot as the planter's output had it last frame
  double yaw_lock_ = 0.0;  // the foot's locked yaw, while a joint of it holds
  double last_yaw_correction_ = 0.0;
  glm::dvec3 knee_side_{0.0, 0.0, 1.0};  // in the thigh's frame: where the knee last bent
  double heel_rise_ = 0.0;  // m: how far the heel is raised onto the toe for the leg's reach
  std::array<glm::dquat, 3> solved_{};
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_PLANT_LEG_HPP
