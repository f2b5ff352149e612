// The dynamics core on its own (live_dynamics_core): a compound pendulum against its formula, a
// pendulum hanging from an accelerating base, muscles that bring a pushed arm back, kinematic
// bones that follow their pose exactly, the whole humanoid simulated for a minute (bounded
// energy, determinism), a box that lands on the ground and one that slides on it (Coulomb's
// friction), and a body that blows up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "dynamics_simulation.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live::dynamics {
namespace {

constexpr double kPi = 3.14159265358979323846;
const glm::dquat kIdentity(1.0, 0.0, 0.0, 0.0);

glm::dquat about_z(double radians) {
  return glm::angleAxis(radians, glm::dvec3(0, 0, 1));
}

// A fixed kinematic root at `height` and one bone hanging from its joint: a box of `length`
// along -Y (5 cm square), centred halfway, no muscle, no limit.
CharacterBody pendulum_body(double mass, double length) {
  CharacterBody body;
  body.bones.resize(2);
  body.bones[0].mass = 1.0;
  BoneBody& bob = body.bones[1];
  bob.parent = 0;
  bob.mass = mass;
  bob.shape = LIVE_SHAPE_BOX;
  bob.shape_size = glm::dvec3(0.05, length, 0.05);
  bob.shape_center = glm::dvec3(0.0, -0.5 * length, 0.0);
  bob.stiffness = 0.0;
  bob.damping = 0.0;
  return body;
}

struct PendulumRun {
  Simulation simulation;
  std::vector<glm::dquat> pose;
  glm::dvec3 root;
  PendulumRun(CharacterBody body, glm::dvec3 root_position, double start_angle)
      : simulation(std::move(body), SimulationSettings{}), root(root_position) {
    pose = {kIdentity, about_z(start_angle)};
    simulation.drive(1).ground = false;
    const std::vector<uint8_t> active = {0, 1};
    simulation.set_active(active, KinematicPose{pose, root});
  }
  void step(double dt) { simulation.step(dt, KinematicPose{pose, root}); }
  // The bone's swing about Z from hanging straight down.
  double angle() const {
    const glm::dvec3 down = simulation.world_rotation(1) * glm::dvec3(0, -1, 0);
    return std::atan2(down.x, -down.y);
  }
};

TEST(DynamicsSimulation, CompoundPendulumSwingsWithItsPeriod) {
  const double m = 2.0, L = 0.6, a = 0.05, g = kStandardGravity;
  PendulumRun run(pendulum_body(m, L), glm::dvec3(0, 2, 0), 5.0 * kPi / 180.0);
  // T = 2 pi sqrt(I / (m g d)): I about the pivot = m (L^2 + a^2) / 12 + m d^2, d = L / 2; the
  // 5 degree amplitude lengthens it by 1 + theta0^2 / 16 (the series of the elliptic integral).
  const double d = 0.5 * L;
  const double inertia = m * (L * L + a * a) / 12.0 + m * d * d;
  const double theta0 = 5.0 * kPi / 180.0;
  const double expected =
      2.0 * kPi * std::sqrt(inertia / (m * g * d)) * (1.0 + theta0 * theta0 / 16.0);
  // Frames of 1/240 s; the crossings of zero, from positive to negative, interpolated.
  const double dt = 1.0 / 240.0;
  std::vector<double> crossings;
  double previous = run.angle(), max_angle = previous;
  for (int frame = 1; frame <= 240 * 8; ++frame) {
    run.step(dt);
    const double now = run.angle();
    max_angle = std::max(max_angle, now);
    if (previous > 0.0 && now <= 0.0)
      crossings.push_back((frame - 1 + previous / (previous - now)) * dt);
    previous = now;
  }
  ASSERT_GE(crossings.size(), 5u);
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  EXPECT_NEAR(period, expected, 0.02 * expected) << "expected " << expected << " s";
  // No muscle, no damping: the amplitude stays (within 2 %).
  EXPECT_NEAR(max_angle, theta0, 0.02 * theta0);
  EXPECT_TRUE(run.simulation.failure().empty());
}

TEST(DynamicsSimulation, PendulumOnAnAcceleratingBaseLeansBackByAtanOfAOverG) {
  // A damped pendulum hanging from a base that accelerates along +X at a: in the base's frame
  // gravity becomes g - a, so it settles leaning back (towards -X) at atan(a / g).
  CharacterBody body = pendulum_body(1.0, 0.5);
  body.bones[1].damping = 0.5;
  const double a = 2.0;
  PendulumRun run(std::move(body), glm::dvec3(0, 2, 0), 0.0);
  const double dt = 1.0 / 60.0;
  for (int frame = 1; frame <= 60 * 6; ++frame) {
    const double t = frame * dt;
    run.root = glm::dvec3(0.5 * a * t * t, 2.0, 0.0);
    run.step(dt);
  }
  EXPECT_NEAR(run.angle(), -std::atan(a / kStandardGravity), 0.01);
  // It hangs from the moving joint: the bone's joint is the base's, where the pose puts it.
  EXPECT_LT(glm::length(run.simulation.joint_position(1) - run.root), 1e-9);
}

// A kinematic root and an arm along +X (0.3 m, 2 kg) with a muscle, no gravity: pushed, it swings
// away and comes back to its target, and stays there.
TEST(DynamicsSimulation, PushedArmReturnsToItsTargetAndSettles) {
  CharacterBody body;
  body.bones.resize(2);
  BoneBody& arm = body.bones[1];
  arm.parent = 0;
  arm.mass = 2.0;
  arm.shape = LIVE_SHAPE_BOX;
  arm.shape_size = glm::dvec3(0.3, 0.08, 0.08);
  arm.shape_center = glm::dvec3(0.15, 0, 0);
  arm.stiffness = 30.0 + 20.0 * arm.mass;  // the humanoid's rule: 70 N m/rad
  arm.damping = 1.0;  // under-damped, so that it swings: damping ratio 1 / (2 sqrt(k I)) = 0.24
  Simulation simulation(std::move(body), SimulationSettings{});
  const std::vector<glm::dquat> pose = {kIdentity, kIdentity};
  const glm::dvec3 root(0, 1.4, 0);
  simulation.drive(1).gravity = glm::dvec3(0.0);
  simulation.drive(1).target = kIdentity;
  simulation.set_active(std::vector<uint8_t>{0, 1}, KinematicPose{pose, root});
  const double dt = 1.0 / 30.0;
  double farthest = 0.0;
  for (int frame = 1; frame <= 30 * 4; ++frame) {
    if (frame == 3) simulation.push(1, glm::dvec3(0, 0, 1.5));  // 1.5 N s forward at the centre
    simulation.step(dt, KinematicPose{pose, root});
    farthest = std::max(farthest, test::angle_between(live_quat{0, 0, 0, 1}, [&] {
                          const glm::dquat q = simulation.local_rotation(1);
                          return live_quat{float(q.x), float(q.y), float(q.z), float(q.w)};
                        }()));
  }
  // 1.5 N s on 2 kg at 0.15 m: 0.225 N m s of angular impulse on I = 2 (0.3^2 + 0.08^2) / 12 +
  // 2 * 0.15^2 = 0.0611 kg m^2, 3.7 rad/s: with sqrt(k / I) = 34 rad/s that is 0.11 rad of swing
  // undamped, 0.075 rad with the damping (the first peak, e^(-zeta pi / 2) of it).
  EXPECT_GT(farthest, 0.05);
  const glm::dquat before = simulation.local_rotation(1);
  simulation.step(dt, KinematicPose{pose, root});
  const glm::dquat after = simulation.local_rotation(1);
  EXPECT_LT(2.0 * std::acos(std::min(1.0, std::fabs(after.w))), 0.5 * kPi / 180.0)
      << "back at the target within half a degree";
  EXPECT_LT(2.0 * std::acos(std::min(1.0, std::fabs(glm::dot(before, after)))), 1e-4)
      << "and still";
}

// With gravity, the muscle holds the arm where its spring balances the weight: k theta =
// m g d cos(theta), theta the sag below the target.
TEST(DynamicsSimulation, ArmSagsWhereTheMuscleBalancesGravity) {
  CharacterBody body;
  body.bones.resize(2);
  BoneBody& arm = body.bones[1];
  arm.parent = 0;
  arm.mass = 2.0;
  arm.shape = LIVE_SHAPE_BOX;
  arm.shape_size = glm::dvec3(0.3, 0.08, 0.08);
  arm.shape_center = glm::dvec3(0.15, 0, 0);
  arm.stiffness = 70.0;
  arm.damping = 7.0;
  Simulation simulation(std::move(body), SimulationSettings{});
  const std::vector<glm::dquat> pose = {kIdentity, kIdentity};
  simulation.drive(1).ground = false;
  simulation.set_active(std::vector<uint8_t>{0, 1}, KinematicPose{pose, glm::dvec3(0, 1.4, 0)});
  for (int frame = 1; frame <= 30 * 5; ++frame)
    simulation.step(1.0 / 30.0, KinematicPose{pose, glm::dvec3(0, 1.4, 0)});
  // Solve k theta = m g d cos(theta) by Newton's method.
  const double k = 70.0, mgd = 2.0 * kStandardGravity * 0.15;
  double theta = 0.0;
  for (int i = 0; i < 50; ++i)
    theta -= (k * theta - mgd * std::cos(theta)) / (k + mgd * std::sin(theta));
  const glm::dvec3 along = simulation.world_rotation(1) * glm::dvec3(1, 0, 0);
  EXPECT_NEAR(std::asin(-along.y), theta, 1e-3) << "expected a sag of " << theta << " rad";
}

// The humanoid as the host describes it (live.host.character/1 of a session).
CharacterBody humanoid_body() {
  PluginRegistry plugins;
  Session session(default_scene(), plugins, SessionSettings{});
  const live_host* host = session.host();
  const auto* character =
      static_cast<const live_host_character*>(host->get_extension(host, LIVE_HOST_CHARACTER_ID));
  const live_skeleton* skeleton = host->get_skeleton(host, 0);
  std::vector<live_bone_properties> properties(skeleton->bone_count);
  for (uint32_t b = 0; b < skeleton->bone_count; ++b)
    EXPECT_EQ(character->get_bone_properties(host, 0, b, &properties[b]), LIVE_OK);
  return character_body(*skeleton, properties.data());
}

std::vector<glm::dquat> rest_pose(const CharacterBody& body) {
  std::vector<glm::dquat> pose;
  for (const BoneBody& bone : body.bones)
    pose.push_back(bone.rest_rotation);
  return pose;
}

TEST(DynamicsSimulation, KinematicBonesFollowTheirPoseExactlyWhileActiveOnesMove) {
  const CharacterBody body = humanoid_body();
  Simulation simulation(body, SimulationSettings{});
  std::vector<glm::dquat> pose = rest_pose(body);
  const glm::dvec3 root(0, 0.95, 0);
  std::vector<uint8_t> active(body.bone_count(), 0);
  const std::vector<uint32_t> right_arm = {9, 10, 11, 12};  // humanoid_settings()' order
  for (uint32_t b : right_arm)
    active[b] = 1;
  for (uint32_t b : right_arm)
    simulation.drive(b).target = body.bones[b].rest_rotation;
  simulation.set_active(active, KinematicPose{pose, root});
  double moved = 0.0;
  for (int frame = 1; frame <= 60; ++frame) {
    // The spine and the left arm bend back and forth; the legs walk a little.
    pose[1] = glm::angleAxis(0.3 * std::sin(frame * 0.1), glm::dvec3(1, 0, 0));
    pose[7] = glm::angleAxis(0.8 * std::sin(frame * 0.2), glm::dvec3(0, 0, 1));
    pose[14] = glm::angleAxis(0.5 * std::sin(frame * 0.15), glm::dvec3(1, 0, 0));
    simulation.step(1.0 / 30.0, KinematicPose{pose, root});
    for (uint32_t b = 0; b < body.bone_count(); ++b) {
      const glm::dquat q = simulation.local_rotation(b);
      if (active[b]) {
        moved = std::max(moved, 2.0 * std::acos(std::min(1.0, std::fabs(glm::dot(q, pose[b])))));
        continue;
      }
      EXPECT_EQ(std::memcmp(&q, &pose[b], sizeof q), 0) << "bone " << b << " frame " << frame;
    }
    EXPECT_EQ(simulation.root_translation(), root);
  }
  // The arm, held out in the T-pose by muscles of 30 + 20 m N m/rad, sags under its weight.
  EXPECT_GT(moved, 0.1);
}

struct HumanoidMinute {
  std::vector<double> energies;
  std::vector<glm::dquat> rotations;  // every bone, every second
  std::vector<glm::dvec3> roots;
  std::string failure;
  bool finite = true;
};

HumanoidMinute simulate_humanoid(const CharacterBody& body, int seconds) {
  Simulation simulation(body, SimulationSettings{});
  const std::vector<glm::dquat> pose = rest_pose(body);
  const glm::dvec3 root(0, 0.95, 0);
  const std::vector<uint8_t> active(body.bone_count(), 1);
  for (uint32_t b = 0; b < body.bone_count(); ++b)
    simulation.drive(b).target = body.bones[b].rest_rotation;
  simulation.set_active(active, KinematicPose{pose, root});
  HumanoidMinute out;
  out.energies.push_back(simulation.energy());
  for (int frame = 1; frame <= 60 * seconds; ++frame) {
    simulation.step(1.0 / 60.0, KinematicPose{pose, root});
    for (uint32_t b = 0; b < body.bone_count(); ++b) {
      const glm::dquat q = simulation.local_rotation(b);
      out.finite = out.finite && std::isfinite(q.x + q.y + q.z + q.w);
      if (frame % 60 == 0) out.rotations.push_back(q);
    }
    if (frame % 60 == 0) {
      out.energies.push_back(simulation.energy());
      out.roots.push_back(simulation.root_translation());
    }
  }
  out.failure = simulation.failure();
  return out;
}

TEST(DynamicsSimulation, WholeHumanoidFullyActiveForAMinuteStaysBoundedAndRepeatsBitForBit) {
  const CharacterBody body = humanoid_body();
  const HumanoidMinute first = simulate_humanoid(body, 60);
  EXPECT_TRUE(first.failure.empty()) << first.failure;
  EXPECT_TRUE(first.finite);
  // A passive body with dampers and a ground: it can only lose energy (the contacts' position
  // correction may give back a little: 2 % of the starting energy, about 14 J, is allowed).
  const double start = first.energies.front();
  for (size_t s = 0; s < first.energies.size(); ++s)
    EXPECT_LE(first.energies[s], start + 0.02 * std::fabs(start)) << "second " << s;
  // It collapsed onto the ground and lies there: the hips at most a body's thickness above it,
  // never below the ground by more than the contact slop.
  const glm::dvec3 hips = first.roots.back();
  EXPECT_LT(hips.y, 0.5);
  EXPECT_GT(hips.y, -0.02);
  // Settled: the last two seconds' energies agree within 0.1 J.
  EXPECT_NEAR(first.energies[first.energies.size() - 1], first.energies[first.energies.size() - 2],
              0.1);
  // The same run again, over its first 10 s (the fall, the contacts, the settling: where any
  // difference would show first), gives the same bits.
  const HumanoidMinute second = simulate_humanoid(body, 10);
  ASSERT_EQ(second.rotations.size(), 10u * body.bone_count());
  EXPECT_EQ(std::memcmp(first.rotations.data(), second.rotations.data(),
                        second.rotations.size() * sizeof(glm::dquat)),
            0);
  EXPECT_EQ(std::memcmp(first.roots.data(), second.roots.data(),
                        second.roots.size() * sizeof(glm::dvec3)),
            0);
}

TEST(DynamicsSimulation, ABodyThatBlowsUpIsStoppedReportedAndReturnsToTheKinematicPose) {
  const CharacterBody body = humanoid_body();
  Simulation simulation(body, SimulationSettings{});
  const std::vector<glm::dquat> pose = rest_pose(body);
  const glm::dvec3 root(0, 0.95, 0);
  std::vector<uint8_t> active(body.bone_count(), 0);
  for (uint32_t b : {9u, 10u, 11u, 12u})
    active[b] = 1;
  simulation.set_active(active, KinematicPose{pose, root});
  simulation.step(1.0 / 30.0, KinematicPose{pose, root});
  EXPECT_FALSE(simulation.failed(12));
  // 1000 N s on a 0.45 kg hand: over 2000 m/s, far past any joint speed.
  simulation.push(12, glm::dvec3(0, 1000, 0));
  simulation.step(1.0 / 30.0, KinematicPose{pose, root});
  EXPECT_TRUE(simulation.failed(12));
  EXPECT_TRUE(simulation.failed(9));
  EXPECT_NE(simulation.failure().find("blew up"), std::string::npos) << simulation.failure();
  for (uint32_t b : {9u, 10u, 11u, 12u}) {
    const glm::dquat q = simulation.local_rotation(b);
    EXPECT_EQ(std::memcmp(&q, &pose[b], sizeof q), 0) << "bone " << b;
  }
  // Built again, it runs again.
  simulation.set_active(active, KinematicPose{pose, root});
  simulation.step(1.0 / 30.0, KinematicPose{pose, root});
  EXPECT_FALSE(simulation.failed(12));
  EXPECT_TRUE(simulation.failure().empty());
}

// One free box (40 x 20 x 30 cm, 2 kg, its joint at its centre), its centre `height` above the
// ground, level, no muscle.
struct BoxRun {
  Simulation simulation;
  std::vector<glm::dquat> pose{kIdentity};
  explicit BoxRun(double height) : simulation(box_body(), SimulationSettings{}) {
    const std::vector<uint8_t> active = {1};
    simulation.set_active(active, KinematicPose{pose, glm::dvec3(0.0, height, 0.0)});
  }
  static CharacterBody box_body() {
    CharacterBody body;
    body.bones.resize(1);
    body.bones[0].mass = 2.0;
    body.bones[0].shape = LIVE_SHAPE_BOX;
    body.bones[0].shape_size = glm::dvec3(0.4, 0.2, 0.3);
    body.bones[0].stiffness = 0.0;
    body.bones[0].damping = 0.0;
    return body;
  }
  // Steps `seconds` at 60 Hz; returns the centre's lowest and highest heights over them.
  std::pair<double, double> run(double seconds) {
    double low = 1e9, high = -1e9;
    for (int frame = 0; frame < static_cast<int>(std::lround(seconds * 60.0)); ++frame) {
      simulation.step(1.0 / 60.0, KinematicPose{pose, glm::dvec3(0.0)});
      low = std::min(low, simulation.center_of_mass(0).y);
      high = std::max(high, simulation.center_of_mass(0).y);
    }
    return {low, high};
  }
};

TEST(DynamicsSimulation, ADroppedBoxLandsOnTheGroundWithoutBouncingAndRestsOnIt) {
  BoxRun box(0.5);                  // its bottom 40 cm above the ground
  const auto fall = box.run(0.35);  // 0.29 s to fall 40 cm: it has landed
  EXPECT_LT(fall.first, 0.1 + 1e-3);
  // The contacts are critically damped: after the landing it never rises by a centimetre.
  const auto after = box.run(1.0);
  EXPECT_LT(after.second, 0.1 + 0.01);
  // It rests on the ground: sunk into it by at most 2 mm, level (it may have turned about the
  // vertical), still.
  const glm::dvec3 rest = box.simulation.center_of_mass(0);
  EXPECT_NEAR(rest.y, 0.1, 2e-3);
  const glm::dvec3 up = box.simulation.world_rotation(0) * glm::dvec3(0, 1, 0);
  EXPECT_GT(up.y, std::cos(1e-3));
  box.run(0.5);
  EXPECT_LT(glm::length(box.simulation.center_of_mass(0) - rest), 1e-4);
  EXPECT_TRUE(box.simulation.failure().empty()) << box.simulation.failure();
}

TEST(DynamicsSimulation, ASlidingBoxStopsWhereCoulombFrictionSays) {
  // Given a speed v along the ground, a box slides v^2 / (2 mu g) before it stops.
  for (const double speed : {1.0, 2.0}) {
    BoxRun box(0.1);
    box.run(0.5);
    const glm::dvec3 start = box.simulation.center_of_mass(0);
    box.simulation.push(0, glm::dvec3(2.0 * speed, 0.0, 0.0));
    box.run(1.5);
    const glm::dvec3 end = box.simulation.center_of_mass(0);
    const double expected = speed * speed / (2.0 * 0.8 * kStandardGravity);
    EXPECT_NEAR(end.x - start.x, expected, 0.05 * expected) << "at " << speed << " m/s";
    EXPECT_LT(std::fabs(end.z - start.z), 1e-4) << "it slides straight";
    // It has stopped: the viscous friction that holds a point still lets it creep by less than
    // a tenth of a millimetre in half a second.
    box.run(0.5);
    EXPECT_LT(glm::length(box.simulation.center_of_mass(0) - end), 1e-4);
  }
}

TEST(DynamicsSimulation, BoneInertiaOfACapsuleAndABoxFollowTheirFormulas) {
  BoneBody box;
  box.mass = 3.0;
  box.shape = LIVE_SHAPE_BOX;
  box.shape_size = glm::dvec3(0.1, 0.2, 0.3);
  const glm::dvec3 b = bone_inertia(box);
  EXPECT_NEAR(b.x, 3.0 / 12.0 * (0.04 + 0.09), 1e-12);
  EXPECT_NEAR(b.y, 3.0 / 12.0 * (0.01 + 0.09), 1e-12);
  EXPECT_NEAR(b.z, 3.0 / 12.0 * (0.01 + 0.04), 1e-12);
  // A capsule of zero cylinder is a sphere: 2/5 m r^2 about every axis.
  BoneBody sphere;
  sphere.mass = 2.0;
  sphere.shape = LIVE_SHAPE_CAPSULE;
  sphere.shape_size = glm::dvec3(0.1, 0.0, 0.0);
  const glm::dvec3 s = bone_inertia(sphere);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(s[k], 0.4 * 2.0 * 0.01, 1e-12);
}

}  // namespace
}  // namespace live::dynamics
