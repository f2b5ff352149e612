// The physics core of the dynamics MCM: a character's bones as articulated bodies in a Bullet
// world (btMultiBody, spherical joints), with muscles, joint limits, gravity, a ground and pushes.
//
// The character is described once (CharacterBody: per bone its parent, offset, rest rotation,
// mass, solid, muscle and limit). At any moment some bones are *active* (simulated) and the others
// *kinematic* (they follow the pose they are given). set_active() builds one multibody per
// maximal active subtree:
//   - its base is the subtree root's parent, a fixed base placed at the kinematic pose on every
//     substep (moved between two poses over a step), so an active arm hangs from a body that the
//     other tasks move; the base's linear acceleration is felt as a fictitious force -m a on each
//     link, so the arm swings when the body starts or stops. When the subtree root is the root
//     bone, the base is that bone itself and floats (a whole ragdoll);
//   - every active bone is a link with a spherical joint whose position is the rotation from the
//     bone's rest rotation (delta = inverse(rest) * local, the joint limits' convention);
//   - a kinematic bone below an active one is a fixed link that follows its pose's local rotation,
//     so its mass hangs where it is drawn.
//
// Muscles are springs towards a target local rotation with the character's stiffness (N m / rad)
// and damping (N m s / rad), each scaled per bone (BoneDrive). Both are joint torques. The spring
// is explicit; the damper is implicit and coupled over the whole body ("stable PD"): the torques
// -(C + h K) w' with w' the joint velocities at the end of the substep, solved for by a few
// conjugate gradient steps on Bullet's own articulated inertia, so it can only slow a joint, never
// reverse it, however light the bone (an explicit damping torque of the humanoid's hand,
// 3.9 N m s/rad on a twist inertia of 0.0003 kg m^2, would not be stable), and a stiff joint does
// not throw its light children. Joint limits are a stiff one-sided spring outside the limit,
// critically damped there. Stiffnesses are capped so that no joint's own oscillation is faster
// than the substep can follow.
//
// The ground is a plane. Each solid's corners (a box's eight, a capsule's two end spheres) that
// are in it push it out through dampers along the normal and a viscous friction bounded by
// Coulomb's cone, solved in the same implicit system as the muscles' dampers (the joints and the
// contacts of one body at once), so nothing reaches Bullet's constraint solver: Bullet integrates
// the articulated bodies (btMultiBody's forward dynamics), the contacts are this file's.
//
// Everything runs at a fixed substep (SimulationSettings::substep_rate) whatever the frame rate,
// single-threaded, so the same inputs give the same output bit for bit. A body that blows up (a
// non-finite value, a joint or a base faster than the settings allow) is stopped: it is taken out
// of the world, its bones report the kinematic pose, and failure() says which and why, until the
// next set_active() builds it again.
#ifndef LIVE_PLUGINS_DYNAMICS_SIMULATION_HPP
#define LIVE_PLUGINS_DYNAMICS_SIMULATION_HPP

#include <live/character.h>
#include <live/skeleton.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ik_solver.hpp"

namespace live::dynamics {

inline constexpr double kStandardGravity = 9.81;  // m/s^2

// One bone as a solid on a ball-and-socket joint.
struct BoneBody {
  int32_t parent = -1;
  glm::dvec3 offset{0.0};  // the joint, from the parent's joint, in the parent's frame
  glm::dquat rest_rotation{1.0, 0.0, 0.0, 0.0};
  double mass = 1.0;       // kg
  double stiffness = 0.0;  // N m / rad
  double damping = 0.0;    // N m s / rad
  live::ik::JointLimit limit;
  uint32_t shape = LIVE_SHAPE_CAPSULE;    // LIVE_SHAPE_CAPSULE or LIVE_SHAPE_BOX
  glm::dvec3 shape_size{0.04, 0.1, 0.0};  // capsule: radius, cylinder length; box: extents
  glm::dvec3 shape_center{0.0};           // in the bone's frame: the centre of mass
  glm::dvec3 shape_axis{0.0, 1.0, 0.0};   // a capsule's axis, in the bone's frame
};

struct CharacterBody {
  std::vector<BoneBody> bones;     // parent before child, as the skeleton
  std::vector<std::string> names;  // per bone, for messages; may be empty
  uint32_t bone_count() const { return static_cast<uint32_t>(bones.size()); }
};

// The body of a character as the host describes it: the skeleton, and per bone the properties of
// live.host.character/1 when `properties` is given (one per bone), else a capsule of 1 kg from
// each joint to its first child with the humanoid's muscle rule (30 + 20 m N m/rad, 10 % damping).
CharacterBody character_body(const live_skeleton& skeleton, const live_bone_properties* properties);

// The inertia tensor's diagonal of a bone's solid about its centre of mass, in the bone's frame
// (off-diagonal terms, non-zero only for a capsule that lies along no axis of the bone, are
// dropped: btMultiBody takes a diagonal inertia).
glm::dvec3 bone_inertia(const BoneBody& bone);

// What pulls one active bone during a step.
struct BoneDrive {
  glm::dquat target{1.0, 0.0, 0.0, 0.0};            // the local rotation its muscle pulls towards
  double stiffness_scale = 1.0;                     // times the bone's stiffness
  double damping_scale = 1.0;                       // times the bone's damping
  glm::dvec3 gravity{0.0, -kStandardGravity, 0.0};  // m/s^2, on this bone
  bool ground = true;                               // whether it collides with the ground
};

// A whole character's kinematic pose: every bone's local rotation and the root's position.
struct KinematicPose {
  std::span<const glm::dquat> local_rotations;
  glm::dvec3 root_translation{0.0};
};

struct SimulationSettings {
  double substep_rate = 240.0;     // Hz, the fixed step
  double ground_height = 0.0;      // the ground plane y = ground_height
  double ground_friction = 0.8;    // Coulomb's coefficient between the bones and the ground
  double max_joint_speed = 200.0;  // rad/s: a joint faster than this has blown up
  double max_base_speed = 50.0;    // m/s: a floating base faster than this has blown up
  double max_step = 0.25;          // s: the most one step() simulates (a longer gap is skipped)
};

class Simulation {
 public:
  Simulation(CharacterBody body, SimulationSettings settings);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const CharacterBody& body() const { return body_; }
  const SimulationSettings& settings() const { return settings_; }
  // Changes the substep; takes effect at once (the step count restarts from the current time).
  void set_substep_rate(double rate);

  // Which bones are simulated (one flag per bone). Builds the multibodies again: a bone that stays
  // active keeps its rotation and velocity, one that becomes active starts at `pose`, at rest; the
  // kinematic bones are placed at `pose`. Allocates: call it when tasks start or end, not per
  // frame.
  void set_active(std::span<const uint8_t> active, const KinematicPose& pose);
  bool is_active(uint32_t bone) const { return active_[bone] != 0; }
  uint32_t active_count() const;

  BoneDrive& drive(uint32_t bone) { return drives_[bone]; }
  const BoneDrive& drive(uint32_t bone) const { return drives_[bone]; }

  // Moves the kinematic bones from the last pose to `pose` over `dt` seconds while simulating
  // the active ones in fixed substeps; the substeps are counted from the start of the simulation,
  // so their number over a run does not depend on how it is cut into steps. Allocates nothing.
  void step(double dt, const KinematicPose& pose);

  // An impulse (N s, world axes) on a bone's centre of mass, given over the next substep. Ignored
  // for a kinematic bone.
  void push(uint32_t bone, const glm::dvec3& impulse);

  // The bone's local rotation: simulated when active, else the last kinematic pose's.
  glm::dquat local_rotation(uint32_t bone) const;
  // The root bone's position: simulated when it is active, else the last kinematic pose's.
  glm::dvec3 root_translation() const;
  // The bone's joint and centre of mass in the world, and its world rotation.
  glm::dvec3 joint_position(uint32_t bone) const;
  glm::dvec3 center_of_mass(uint32_t bone) const;
  glm::dquat world_rotation(uint32_t bone) const;

  // The mechanical energy of the active bodies, joules: kinetic (relative to their bases),
  // gravitational (each bone's gravity), and the elastic energy of muscles and limits.
  double energy() const;

  // Whether the body that holds `bone` blew up since the last set_active().
  bool failed(uint32_t bone) const;
  // Why the last body blew up, or empty.
  const std::string& failure() const { return failure_; }

  double time() const { return time_; }
  uint64_t substeps() const { return substeps_; }

  struct World;   // the Bullet objects, in the .cpp
  struct Island;  // one multibody

 private:
  void forward_kinematics(const KinematicPose& pose);
  void place_bases(double s);
  void substep();
  void check_island(Island& island);
  void gather_contacts(Island& island, double h);
  void damp(Island& island, double h);
  void push_contacts(Island& island);
  double bone_stiffness(uint32_t bone) const;

  CharacterBody body_;
  SimulationSettings settings_;
  std::vector<uint8_t> active_;
  std::vector<BoneDrive> drives_;
  std::unique_ptr<World> world_;
  std::vector<std::unique_ptr<Island>> islands_;
  std::vector<int32_t> island_of_;  // per bone: the island, or -1
  std::vector<int32_t> link_of_;    // per bone: its link in the island, -1 for a floating base
  std::vector<glm::dvec3> pending_impulse_;
  // The kinematic pose: the last one given, and the one before it (where a step starts).
  std::vector<glm::dquat> kinematic_local_;
  std::vector<glm::dquat> world_rotation_now_, world_rotation_before_;
  std::vector<glm::dvec3> joint_now_, joint_before_;
  std::vector<glm::dvec3> joint_velocity_, joint_acceleration_;  // finite differences, per step
  glm::dvec3 root_now_{0.0};
  double last_dt_ = 0.0;
  double time_ = 0.0;      // simulated time since the last change of substep
  uint64_t substeps_ = 0;  // substeps simulated since the last change of substep
  uint64_t total_substeps_ = 0;
  std::string failure_;
};

}  // namespace live::dynamics

#endif  // LIVE_PLUGINS_DYNAMICS_SIMULATION_HPP
