// The inverse-kinematics solvers of the ik MCM, apart from the plugin so that tests and
// benchmarks drive them directly.
//
// A chain is a parent-child line of joints, root first. Each joint turns its bone about the
// joint's position; the effector is a point fixed in the end bone's frame. A solve moves the
// chain's local rotations so that the effector reaches a goal:
//
//   - CCD (Cyclic Coordinate Descent, Welman 1993): joint by joint from the end towards the root,
//     each turns the effector towards the goal; sweeps repeat until the effector is within the
//     threshold or the iteration cap is reached. A goal beyond the chain's reach is met by
//     stretching the chain straight towards it, so that an unreachable goal settles instead of
//     oscillating. A chain lying straight on the line to a nearer goal (where every CCD step is
//     zero) is bent a little first.
//   - two bone: analytic, for an arm or a leg: the first joint (shoulder, hip) and the second
//     (elbow, knee) form a triangle whose apex goes to the side of a pole direction. Where joint
//     limits stop that answer short of the goal, CCD sweeps go on from it within the cap.
//
// With a goal rotation the end bone takes that world orientation, and the other joints bring the
// end bone's joint to where the effector lands on the goal.
//
// Joint limits (swing and twist, or Euler ranges) are on the rotation relative to the bone's
// rest rotation, delta = inverse(rest) * local, and every rotation a solve writes is clamped to
// them, at every step: no iteration ever holds a rotation outside its limit.
//
// Every buffer is allocated when the Solver is built; solve() allocates nothing. Results are
// deterministic: the same inputs give the same rotations, bit for bit.
#ifndef LIVE_PLUGINS_IK_IK_SOLVER_HPP
#define LIVE_PLUGINS_IK_IK_SOLVER_HPP

#include <live/character.h>
#include <live/cpp/euler.hpp>

#include <cstdint>
#include <span>
#include <vector>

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

// The rotation nearest to `delta` that the limit allows, per component: the twist and the swing
// angles (or each Euler angle) clamped into their ranges. Within the limit, delta comes back
// unchanged.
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

struct ChainJoint {
  glm::dvec3 offset{0.0};  // this joint from the previous one, in the previous bone's frame
                           // (unused for the root, which stands at the solve's base position)
  glm::dquat rest_rotation{1.0, 0.0, 0.0, 0.0};
  JointLimit limit;
};

struct ChainSettings {
  std::vector<ChainJoint> joints;   // root first; at least one
  glm::dvec3 effector_offset{0.0};  // in the end bone's frame
};

enum class SolverKind : uint8_t { ccd, two_bone };

// What a solve aims at, frame by frame.
struct SolveGoal {
  glm::dvec3 position{0.0};  // world
  bool has_rotation = false;
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // the end bone's world orientation
};

// Where the chain hangs: the world position of its root joint and the world rotation of the
// root's parent bone (the identity when the root is the skeleton's root).
struct ChainBase {
  glm::dvec3 position{0.0};
  glm::dquat parent_rotation{1.0, 0.0, 0.0, 0.0};
};

struct SolveSettings {
  SolverKind solver = SolverKind::ccd;
  double threshold = 0.001;  // metres
  uint32_t max_iterations = 20;
  // two_bone: the side the middle joint goes to, a world direction; without one, the side it is
  // on now (the current bend plane).
  bool has_pole = false;
  glm::dvec3 pole{0.0};
};

struct SolveResult {
  uint32_t iterations = 0;  // CCD sweeps (a stretch or a bend counts as one); two_bone's is 1
  double distance = 0.0;    // from the effector to the goal at the end, metres
  bool reached = false;     // distance <= threshold
};

// Called after every change a solve makes to one joint, with all the chain's local rotations;
// tests use it to see each step. A plain function pointer: no allocation.
struct StepObserver {
  void (*step)(void* user, uint32_t iteration, uint32_t joint,
               std::span<const glm::dquat> local_rotations) = nullptr;
  void* user = nullptr;
};

class Solver {
 public:
  explicit Solver(ChainSettings chain);

  uint32_t joint_count() const { return static_cast<uint32_t>(chain_.joints.size()); }
  const ChainSettings& chain() const { return chain_; }

  // Moves `local_rotations` ([joint_count], in and out, unit) towards the goal. Allocates nothing.
  SolveResult solve(const ChainBase& base, const SolveGoal& goal, const SolveSettings& settings,
                    std::span<glm::dquat> local_rotations, const StepObserver* observer = nullptr);

  // Forward kinematics of the chain: the effector's world position for these rotations.
  glm::dvec3 effector_position(const ChainBase& base,
                               std::span<const glm::dquat> local_rotations) const;
  // The world positions of the joints ([joint_count]) and of the effector, as of the last call
  // to solve() or effector_position().
  std::span<const glm::dvec3> joint_positions() const { return positions_; }

 private:
  void forward_from(uint32_t first);
  glm::dquat parent_world(uint32_t joint) const;
  // The local rotation nearest `wanted` that joint j's limit allows.
  glm::dquat allowed_local(uint32_t j, const glm::dquat& wanted) const;
  // Gives joint `j` the world rotation `world`, clamped to its limit; returns the angle it moved.
  double set_world_rotation(uint32_t j, const glm::dquat& world);
  // The point the positional joints move and where it should go: the effector and the goal, or,
  // with a goal rotation, the end bone's joint and the goal less the rotated effector offset.
  glm::dvec3 tip() const;
  double reach() const;
  void orient_end();
  void notify(uint32_t joint);
  bool stretch();
  bool bend();
  SolveResult ccd();
  SolveResult two_bone();
  double distance_to_goal() const;

  ChainSettings chain_;
  // Per solve.
  std::vector<glm::dquat> world_;      // [n] world rotations of the chain's bones
  std::vector<glm::dvec3> positions_;  // [n + 1] joints, then the effector
  std::span<glm::dquat> local_;
  ChainBase base_;
  SolveGoal goal_;
  SolveSettings settings_;
  glm::dvec3 target_{0.0};   // where tip() should go
  uint32_t positional_ = 0;  // joints that move the tip: all, or all but the end bone
  uint32_t iteration_ = 0;
  const StepObserver* observer_ = nullptr;
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_IK_SOLVER_HPP
