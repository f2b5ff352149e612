// Joint limits and the rotation arithmetic the IK solvers share (the dynamics plugin uses the
// limits too).
//
// A limit is on the rotation relative to the bone's rest rotation, delta = inverse(rest) * local:
// swing and twist (a cone and a twist range about an axis), or a range per Euler angle. Each is a
// box (or a disc and a box) in the limit's own parameters, so every solver works in those
// parameters: LimitParams turns a rotation into them and back, and clamping is per parameter.
#ifndef LIVE_PLUGINS_IK_IK_LIMITS_HPP
#define LIVE_PLUGINS_IK_IK_LIMITS_HPP

#include <live/character.h>
#include <live/cpp/euler.hpp>

#include <cstdint>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace live::ik {

inline constexpr double kPi = 3.14159265358979323846;

// How far a joint may turn from its rest rotation; the fields of live_bone_properties.
struct JointLimit {
  enum class Kind : uint8_t { none, swing_twist, euler };
  Kind kind = Kind::none;
  // swing_twist: delta = swing * twist, twist about `twist_axis` (unit, the bone's rest frame)
  // within [twist_min, twist_max], swing about an axis perpendicular to it of at most swing_max.
  glm::dvec3 twist_axis{0.0, 1.0, 0.0};
  double swing_max = kPi;
  double twist_min = -kPi;
  double twist_max = kPi;
  // euler: delta's angles (x, y, z) in `order` within [euler_min, euler_max], per axis.
  sdk::EulerOrder order = sdk::EulerOrder::XYZ;
  glm::dvec3 euler_min{-kPi};
  glm::dvec3 euler_max{kPi};
};

// The limit the host describes; LIVE_JOINT_LIMIT_NONE and unknown kinds give no limit.
JointLimit limit_from(const live_bone_properties& properties);

// The rotation nearest to `delta` that the limit allows, per parameter: the twist and the swing
// angles (or each Euler angle) clamped into their ranges. Within the limit, delta comes back
// unchanged. An Euler limit reads delta in whichever of its two decompositions lies nearer its
// ranges, so an elbow bent past 90 degrees is read as bent, not as turned over.
glm::dquat clamp_to_limit(const JointLimit& limit, const glm::dquat& delta);

// Whether `delta` is within the limit, each angle allowed `tolerance` radians past its range.
bool within_limit(const JointLimit& limit, const glm::dquat& delta, double tolerance);

// Euler angles (x, y, z), radians, of a rotation in `order`; the middle angle is in
// [-pi/2, pi/2]. from_euler() composes them again: R = R_first * R_second * R_third.
glm::dvec3 to_euler(const glm::dquat& rotation, sdk::EulerOrder order);
glm::dquat from_euler(const glm::dvec3& angles, sdk::EulerOrder order);

// Swing-twist decomposition about a unit axis: rotation = swing * twist, twist about the axis.
void swing_twist(const glm::dquat& rotation, const glm::dvec3& axis, glm::dquat& swing,
                 glm::dquat& twist);

// The shortest rotation taking direction `from` to direction `to` (neither need be unit). Opposite
// directions give a half turn about a perpendicular axis; a zero direction gives the identity.
glm::dquat rotation_between(const glm::dvec3& from, const glm::dvec3& to);

// Small rotation helpers.
glm::dquat axis_angle(const glm::dvec3& unit_axis, double angle);
glm::dquat unit_or_identity(const glm::dquat& q);
// The angle of a rotation, in [0, pi], whatever the sign of the quaternion.
double rotation_angle(const glm::dquat& q);
double angle_between(const glm::dquat& a, const glm::dquat& b);
// The rotation vector (axis times angle, |v| <= pi) of a rotation, and back.
glm::dvec3 rotation_log(const glm::dquat& q);
glm::dquat rotation_exp(const glm::dvec3& v);
// A unit vector perpendicular to `v` (which is not zero), chosen by v alone.
glm::dvec3 perpendicular(const glm::dvec3& v);

// A limited joint's rotation as the limit's three parameters, in which the limit is a box (and a
// disc): swing_twist: (swing vector along u, along v, twist angle), the swing a rotation vector
// perpendicular to the twist axis and u, v a basis of that plane; euler: the angles (x, y, z).
// Built once per joint; nothing here allocates.
class LimitParams {
 public:
  LimitParams() = default;
  explicit LimitParams(const JointLimit& limit);

  const JointLimit& limit() const { return limit_; }
  bool limited() const { return limit_.kind != JointLimit::Kind::none; }

  // The parameters of `delta` (for euler, the decomposition nearest the ranges).
  glm::dvec3 from_rotation(const glm::dquat& delta) const;
  glm::dquat to_rotation(const glm::dvec3& params) const;
  // The parameters brought into the limit; returns whether anything changed.
  bool clamp(glm::dvec3& params) const;
  // The world angular velocity per unit of each parameter at `params`, given the world rotation
  // of the limit's frame (the parent's world rotation times the rest rotation).
  void axes(const glm::dvec3& params, const glm::dquat& frame, glm::dvec3 out[3]) const;
  // Which way each parameter may not go further at `params` (within `slack` of its bound):
  // -1 at its minimum, +1 at its maximum, 0 free. The swing's disc is reported by
  // swing_at_bound().
  int at_bound(const glm::dvec3& params, int index, double slack) const;
  bool swing_at_bound(const glm::dvec3& params, double slack) const;
  // The parameters at (r1, r2, r3) in [0, 1)^3, spread evenly over what the limit allows (the
  // swing's disc by area); without a limit, a rotation of up to a half turn about any axis.
  glm::dvec3 sample(double r1, double r2, double r3) const;
  bool is_swing(int index) const {
    return limit_.kind == JointLimit::Kind::swing_twist && index < 2;
  }

 private:
  JointLimit limit_;
  glm::dvec3 u_{1, 0, 0}, v_{0, 0, 1};  // swing_twist: the swing plane's basis
  int order_axes_[3] = {0, 1, 2};       // euler: the axes, first to last
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_IK_LIMITS_HPP
