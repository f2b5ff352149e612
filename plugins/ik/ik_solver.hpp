// The inverse-kinematics solvers of the ik MCM, apart from the plugin so that tests and
// benchmarks drive them directly.
//
// A chain is a parent-child line of joints, root first. Each joint turns its bone about the
// joint's position; the effector is a point fixed in the end bone's frame. A solve moves the
// chain's local rotations so that the effector reaches a goal (a point, with or without an
// orientation of the end bone or a direction of one of its axes), or so that an axis of the end
// bone aims at a point. Three solvers:
//
//   - DLS (the default): damped least squares on the chain's Jacobian (Levenberg-Marquardt
//     steps), in each joint's limit parameters (ik_limits.hpp), so that a joint at its limit
//     slides along it instead of stopping the chain. Position, orientation and aim are one
//     least-squares problem, weighted per joint (ChainJoint::weight: a stiff spine takes a small
//     share of every step). A solve that ends short of its goal starts again from a few other
//     in-limit poses (the rest pose, the chain stretched towards the goal, quasi-random ones) and
//     keeps the pose nearest the goal, so that an unreachable goal ends at the closest in-limit
//     configuration the solver can find and a reachable one is not given up in a local minimum.
//   - CCD (Cyclic Coordinate Descent, Welman 1993): joint by joint from the end towards the root,
//     each turns the effector towards the goal; sweeps repeat until the effector is within the
//     threshold or the iteration cap is reached. Limit-aware: a joint with Euler limits turns
//     about each of its axes in turn, each angle clamped to its range, so a hinge still bends
//     when the wanted turn is mostly across it. A goal beyond the chain's reach is met by
//     stretching the chain straight towards it; a chain lying straight on the line to a nearer
//     goal (where every CCD step is zero) is bent a little first.
//   - two bone: analytic, for an arm or a leg: the first joint (shoulder, hip) and the second
//     (elbow, knee) form a triangle whose apex goes to the side of a pole direction, or, without
//     one, to the side the current pose or the middle joint's limits prefer (both are tried when
//     the joints have limits, and the nearer result kept). Where limits stop that answer short of
//     the goal, DLS steps go on from it within the cap.
//
// With a goal rotation the end bone takes that world orientation, and the other joints bring the
// end bone's joint to where the effector lands on the goal (DLS solves both together).
//
// Every rotation a solve writes is within its joint's limit, at every step: no iteration ever
// holds a rotation outside its limit. Every buffer is allocated when the Solver is built;
// solve() allocates nothing. Results are deterministic: the same inputs give the same rotations,
// bit for bit.
#ifndef LIVE_PLUGINS_IK_IK_SOLVER_HPP
#define LIVE_PLUGINS_IK_IK_SOLVER_HPP

#include <cstdint>
#include <span>
#include <vector>

#include "ik_limits.hpp"

namespace live::ik {

struct ChainJoint {
  glm::dvec3 offset{0.0};  // this joint from the previous one, in the previous bone's frame
                           // (unused for the root, which stands at the solve's base position)
  glm::dquat rest_rotation{1.0, 0.0, 0.0, 0.0};
  JointLimit limit;
  // How readily the joint moves, >= 0: DLS gives it this share of every step (a spine of 0.2
  // moves a fifth as much as an arm of 1 for the same pull), CCD turns it this fraction of the
  // way. 0 holds the joint where it is.
  double weight = 1.0;
};

struct ChainSettings {
  std::vector<ChainJoint> joints;   // root first; at least one
  glm::dvec3 effector_offset{0.0};  // in the end bone's frame
};

enum class SolverKind : uint8_t { ccd, two_bone, dls };

// What a solve aims at, frame by frame.
struct SolveGoal {
  glm::dvec3 position{0.0};  // world: where the effector goes, or the point an aim looks at
  bool has_rotation = false;
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // the end bone's world orientation
  // An axis of the end bone (in its frame) turned along a world direction: a palm against a
  // surface. Two of the three degrees of an orientation; ignored with has_rotation.
  bool has_direction = false;
  glm::dvec3 direction_axis{0.0, 0.0, 1.0};
  glm::dvec3 direction{0.0, 0.0, 1.0};
  // Aim instead of reach: the end bone's `aim_axis` (its frame), from the effector, points at
  // `position`; the effector goes nowhere in particular.
  bool aim = false;
  glm::dvec3 aim_axis{0.0, 0.0, 1.0};
};

// Where the chain hangs: the world position of its root joint and the world rotation of the
// root's parent bone (the identity when the root is the skeleton's root).
struct ChainBase {
  glm::dvec3 position{0.0};
  glm::dquat parent_rotation{1.0, 0.0, 0.0, 0.0};
};

struct SolveSettings {
  SolverKind solver = SolverKind::dls;
  double threshold = 0.001;                  // metres
  double angle_threshold = 0.5 * kPi / 180;  // radians: an orientation or an aim is met within it
  // The most iterations of one solve: CCD sweeps, or DLS steps over every start (the first
  // descent takes at most half of them, each restart at most 30). A reachable goal mostly needs
  // 5 to 20; the cap matters for goals out of reach or hard to find.
  uint32_t max_iterations = 150;
  // DLS: how many other starts a solve that ends short of its goal tries; 0 keeps the first
  // descent's answer. two_bone's DLS steps never restart.
  uint32_t restarts = 8;
  // two_bone: the side the middle joint goes to, a world direction (the pole point less the
  // chain's root); without one, the side the current pose or the limits prefer.
  bool has_pole = false;
  glm::dvec3 pole{0.0};
};

struct SolveResult {
  uint32_t iterations = 0;  // CCD sweeps (a stretch or a bend counts as one), DLS steps tried
                            // (over every start), two_bone's analytic answer counts as 1
  double distance = 0.0;    // from the effector to the goal at the end, metres (0 for an aim)
  double angle = 0.0;       // radians: the orientation's or the aim's error (0 without either)
  bool reached = false;     // distance <= threshold and angle <= angle_threshold
};

// Called after every change a solve makes, with all the chain's local rotations; `joint` is the
// joint that changed, or joint_count() when a DLS step moved every joint. Tests use it to see
// each step. A plain function pointer: no allocation.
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
  // The chain's length from the root joint to the effector, metres.
  double length() const { return length_; }

  // Moves `local_rotations` ([joint_count], in and out, unit) towards the goal. Allocates nothing.
  SolveResult solve(const ChainBase& base, const SolveGoal& goal, const SolveSettings& settings,
                    std::span<glm::dquat> local_rotations, const StepObserver* observer = nullptr);

  // Forward kinematics of the chain: the effector's world position for these rotations.
  glm::dvec3 effector_position(const ChainBase& base,
                               std::span<const glm::dquat> local_rotations) const;
  // The world positions of the joints ([joint_count]) and of the effector, as of the last call
  // to solve().
  std::span<const glm::dvec3> joint_positions() const { return positions_; }
  // The end bone's world rotation as of the last call to solve().
  const glm::dquat& end_rotation() const { return world_.back(); }

 private:
  // Rows of a least-squares problem: position (metres) and angle (radians, scaled to metres).
  struct Column {
    double v[6] = {};  // position rows, then angle rows
  };
  struct Residual {
    glm::dvec3 position{0.0};
    glm::dvec3 angle{0.0};  // unscaled radians
    double distance = 0.0;
    double angle_error = 0.0;
  };

  void forward_from(uint32_t first);
  glm::dquat parent_world(uint32_t joint) const;
  // The local rotation nearest `wanted` that joint j's limit allows.
  glm::dquat allowed_local(uint32_t j, const glm::dquat& wanted) const;
  // Gives joint `j` the world rotation `world`, clamped to its limit; returns the angle it moved.
  double set_world_rotation(uint32_t j, const glm::dquat& world);
  // The same, without measuring the angle.
  void turn_to(uint32_t j, const glm::dquat& world);
  // The point the positional joints move and where it should go: the effector and the goal, or,
  // with a goal rotation, the end bone's joint and the goal less the rotated effector offset.
  glm::dvec3 tip() const;
  double reach() const;
  void orient_end();
  void notify(uint32_t joint);
  bool stretch();
  bool bend();
  bool met(double distance, double angle) const;

  // CCD (ik_ccd.cpp).
  SolveResult ccd();
  double ccd_turn(uint32_t j, const glm::dquat& turn);
  double ccd_turn_euler(uint32_t j);
  double ccd_aim(uint32_t j);
  // two bone (ik_two_bone.cpp).
  SolveResult two_bone();
  SolveResult two_sides(const glm::dvec3& current, const glm::dvec3& preferred, double reachable,
                        const glm::dvec3& direction, double l1, double l2);
  void place_two_bone(const glm::dvec3& up, double reachable, const glm::dvec3& direction,
                      double l1, double l2);
  bool preferred_bend_side(glm::dvec3& up, const glm::dvec3& direction) const;
  // DLS (ik_dls.cpp).
  SolveResult dls();
  void dls_descent(uint32_t max_steps);
  void descend(uint32_t max_steps);
  bool dls_bend();
  bool restart_better(double best_cost);
  Residual residual() const;
  double cost(const Residual& r) const;
  void jacobian();
  bool dls_step(const Residual& r, double damping);
  template <int M>
  bool dls_step_rows(const Residual& r, double damping, int first);
  template <int M>
  void held_columns(uint32_t j, int first, double out[3][6]) const;
  bool hold_pushed(uint32_t j);
  void apply_step(double scale);
  void read_params();
  void save_pose(std::vector<glm::dvec3>& params, std::vector<glm::dquat>& locals) const;
  void load_pose(const std::vector<glm::dvec3>& params, const std::vector<glm::dquat>& locals);
  void seed(uint32_t start);
  double distance_to_goal() const;
  SolveResult result_now(uint32_t iterations) const;

  ChainSettings chain_;
  std::vector<LimitParams> limits_;  // [n]
  bool limited_ = false;             // whether any joint has a limit
  double length_ = 0.0;
  double angle_scale_ = 0.1;  // metres per radian in DLS's angle rows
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
  // DLS: each joint's limit parameters (for an unlimited joint, the step just taken), its
  // parameters' world axes and Jacobian columns, the step, and poses kept across starts.
  std::vector<glm::dvec3> params_, step_;
  std::vector<glm::dvec3> axes_;  // [3n]
  std::vector<Column> columns_;   // [3n]
  std::vector<uint8_t> blocked_;  // [3n] a parameter held at its bound for this step
  int step_rows_ = 0;             // the last step's rows: its error and the model's residual
  double step_error_[6] = {}, step_model_[6] = {};
  std::vector<glm::dquat> frames_;  // [n] each joint's parent world rotation at the last Jacobian
  std::vector<glm::dvec3> saved_params_, best_params_;
  std::vector<glm::dquat> saved_locals_, best_locals_;
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_IK_SOLVER_HPP
