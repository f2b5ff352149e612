// MotionMetricsJob on constructed motions whose figures are known by hand: feet planted and
// sliding, the contact thresholds at their edges, the standing reference, depth below the
// standing height and the ground, joint-limit excess (swing, twist and Euler), angular speed and
// its jumps, at task boundaries or not.
#include <gtest/gtest.h>

#include <functional>
#include <numbers>

#include "live/host/forward_kinematics.hpp"
#include "live/host/humanoid.hpp"
#include "live/host/motion_metrics.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr double kFps = 30.0;

// A motion being built, frame by frame, on a character.
class Motion {
 public:
  explicit Motion(std::shared_ptr<const Character> character, double fps = kFps)
      : character_(std::move(character)), fps_(fps) {}

  // Appends a frame: `local` rotations (identity for the bones it leaves out), the root there.
  void add(const std::vector<live_quat>& local, glm::vec3 root) {
    const uint32_t n = character_->skeleton->bone_count();
    std::vector<glm::quat> rotations(n);
    std::vector<glm::vec3> positions(n);
    std::vector<live_mat4> matrices(n);
    LocalToWorldJob fk;
    fk.skeleton = character_->skeleton.get();
    fk.local_rotations = local;
    fk.root_translation = root;
    fk.world_rotations = rotations;
    fk.world_positions = positions;
    fk.world_matrices = matrices;
    ASSERT_TRUE(fk.run());
    rotations_.insert(rotations_.end(), local.begin(), local.end());
    positions_.insert(positions_.end(), positions.begin(), positions.end());
  }
  void add_rest(glm::vec3 root) { add(rest(), root); }
  std::vector<live_quat> rest() const {
    const auto r = character_->skeleton->rest_rotations();
    return std::vector<live_quat>(r.begin(), r.end());
  }
  uint32_t bone(const char* name) const { return *character_->skeleton->find_bone(name); }
  // A joint's world position on a frame already added, to move by hand.
  glm::vec3& position(uint64_t frame, const char* name) {
    return positions_[frame * character_->skeleton->bone_count() + bone(name)];
  }
  uint64_t frames() const { return positions_.size() / character_->skeleton->bone_count(); }

  CharacterMotionMetrics run(std::span<const MotionTask> tasks = {},
                             glm::vec3 rest_root = kHumanoidRootHeight) const {
    CharacterMotionMetrics out;
    MotionMetricsJob job;
    job.character = character_.get();
    job.rest_root_translation = rest_root;
    job.fps = fps_;
    job.local_rotations = rotations_;
    job.world_positions = positions_;
    job.tasks = tasks;
    job.output = &out;
    EXPECT_TRUE(job.run());
    return out;
  }

 private:
  std::shared_ptr<const Character> character_;
  double fps_;
  std::vector<live_quat> rotations_;
  std::vector<glm::vec3> positions_;
};

std::shared_ptr<const Character> humanoid() {
  static const std::shared_ptr<const Character> character = make_humanoid_character();
  return character;
}

const FootContact* contact_of(const CharacterMotionMetrics& m, const Motion& motion,
                              const char* bone, size_t nth = 0) {
  for (const FootContact& contact : m.contacts)
    if (m.foot_joints[contact.joint].bone == motion.bone(bone) && nth-- == 0) return &contact;
  return nullptr;
}

size_t contacts_of(const CharacterMotionMetrics& m, const Motion& motion, const char* bone) {
  size_t count = 0;
  for (const FootContact& contact : m.contacts)
    count += m.foot_joints[contact.joint].bone == motion.bone(bone);
  return count;
}

TEST(MotionMetricsJob, FeetAreTheFootGroupsHeelThenToe) {
  Motion motion(humanoid());
  motion.add_rest(kHumanoidRootHeight);
  const CharacterMotionMetrics m = motion.run();
  ASSERT_EQ(m.foot_joints.size(), 4u);
  const char* bones[] = {"LeftFoot", "LeftToe", "RightFoot", "RightToe"};
  for (size_t j = 0; j < 4; ++j) {
    EXPECT_EQ(m.foot_joints[j].bone, motion.bone(bones[j])) << j;
    EXPECT_EQ(m.foot_joints[j].foot, j / 2) << j;
    EXPECT_EQ(m.foot_joints[j].kind, j % 2 == 0 ? FootJointKind::heel : FootJointKind::toe);
  }
  // The humanoid's rest pose: hips at 0.95 m, heels 0.87 m and toes 0.93 m below them.
  EXPECT_NEAR(m.foot_joints[0].standing_height_m, 0.08, 1e-6);
  EXPECT_NEAR(m.foot_joints[1].standing_height_m, 0.02, 1e-6);
}

TEST(MotionMetricsJob, FeetHeldInPlaceDoNotSlide) {
  Motion motion(humanoid());
  for (int f = 0; f < 90; ++f)
    motion.add_rest(kHumanoidRootHeight + glm::vec3(0.5f, 0, 1.0f));
  const CharacterMotionMetrics m = motion.run({}, kHumanoidRootHeight + glm::vec3(0.5f, 0, 1.0f));
  EXPECT_EQ(m.standing_reference, StandingReference::first_frame);
  ASSERT_EQ(m.contacts.size(), 4u) << "one contact per joint, the whole run long";
  for (const FootContact& contact : m.contacts) {
    EXPECT_EQ(contact.frames, 90u);
    EXPECT_DOUBLE_EQ(contact.from_s, 0.0);
    EXPECT_DOUBLE_EQ(contact.to_s, 89.0 / kFps);
    EXPECT_EQ(contact.slide_m, 0.0);
    EXPECT_EQ(contact.path_m, 0.0);
  }
  EXPECT_EQ(m.toe_slide.contacts, 2u);
  EXPECT_EQ(m.heel_slide.contacts, 2u);
  EXPECT_EQ(m.toe_slide.max_m, 0.0);
  EXPECT_EQ(m.heel_slide.median_m, 0.0);
  for (const FootJointMetrics& joint : m.foot_joints)
    EXPECT_EQ(joint.lowest_relative_m, 0.0);
}

TEST(MotionMetricsJob, ARootGlidingWithTheLegsHeldSlidesByItsDistance) {
  // 1.2 m/s along +X and 0.5 m/s along -Z for 1 s, the legs held: every joint slides the root's
  // distance hypot(1.2, 0.5) = 1.3 m, on a straight path as long.
  Motion motion(humanoid());
  for (int f = 0; f <= 30; ++f) {
    const float t = static_cast<float>(f) / 30.0f;
    motion.add_rest(kHumanoidRootHeight + glm::vec3(1.2f * t, 0.0f, -0.5f * t));
  }
  const CharacterMotionMetrics m = motion.run();
  ASSERT_EQ(m.contacts.size(), 4u);
  for (const FootContact& contact : m.contacts) {
    EXPECT_NEAR(contact.slide_m, 1.3, 1e-5);
    EXPECT_NEAR(contact.path_m, 1.3, 1e-5);
  }
  EXPECT_NEAR(m.toe_slide.median_m, 1.3, 1e-5);
  EXPECT_NEAR(m.heel_slide.max_m, 1.3, 1e-5);
  ASSERT_GE(m.worst_contact, 0);
}

TEST(MotionMetricsJob, TheSlideIsTheLargestDistanceFromWhereTheContactBegan) {
  // The left heel goes 3 cm forward and back again, then 1 cm sideways: its slide is 3 cm (the
  // farthest it got), its path 3 + 3 + 1 cm.
  Motion motion(humanoid());
  for (int f = 0; f < 13; ++f)
    motion.add_rest(kHumanoidRootHeight);
  const glm::vec3 start = motion.position(0, "LeftFoot");
  const float z[] = {0, 0.01f, 0.02f, 0.03f, 0.02f, 0.01f, 0, 0, 0, 0, 0, 0, 0};
  for (int f = 0; f < 13; ++f)
    motion.position(f, "LeftFoot") = start + glm::vec3(0, 0, z[f]);
  motion.position(12, "LeftFoot").x += 0.01f;
  const CharacterMotionMetrics m = motion.run();
  const FootContact* heel = contact_of(m, motion, "LeftFoot");
  ASSERT_NE(heel, nullptr);
  EXPECT_NEAR(heel->slide_m, 0.03, 1e-6);
  EXPECT_NEAR(heel->path_m, 0.07, 1e-6);
  EXPECT_NEAR(m.heel_slide.max_m, 0.03, 1e-6);
  // Median of the heels' slides (3 cm and 0): their mean, 1.5 cm.
  EXPECT_NEAR(m.heel_slide.median_m, 0.015, 1e-6);
  EXPECT_EQ(m.foot_joints[m.contacts[m.worst_contact].joint].bone, motion.bone("LeftFoot"));
}

TEST(MotionMetricsJob, AContactIsWithinTwoCentimetresForAtLeastATenthOfASecond) {
  // The right toe (standing at 0.02 m): 4 frames at 1.9 cm above (0.1 s: a contact), 2.1 cm
  // above for a frame, 3 frames at 1.9 cm below (0.067 s: too short), lifted, then 5 frames
  // standing (a contact to the end). The left heel is up on the first frame, so that the rest
  // pose gives the standing heights.
  Motion motion(humanoid());
  const float offsets[] = {0.019f, 0.019f, 0.019f, 0.019f, 0.021f, -0.019f, -0.019f, -0.019f,
                           0.1f,   0.1f,   0.0f,   0.0f,   0.0f,   0.0f,    0.0f};
  for (float dy : offsets) {
    motion.add_rest(kHumanoidRootHeight);
    motion.position(motion.frames() - 1, "RightToe").y += dy;
  }
  motion.position(0, "LeftFoot").y += 0.05f;
  const CharacterMotionMetrics m = motion.run();
  ASSERT_EQ(m.standing_reference, StandingReference::rest_pose);
  ASSERT_EQ(contacts_of(m, motion, "RightToe"), 2u);
  const FootContact* first = contact_of(m, motion, "RightToe", 0);
  const FootContact* second = contact_of(m, motion, "RightToe", 1);
  EXPECT_EQ(first->frames, 4u);
  EXPECT_DOUBLE_EQ(first->from_s, 0.0);
  EXPECT_DOUBLE_EQ(first->to_s, 3.0 / kFps);
  EXPECT_EQ(second->frames, 5u);
  EXPECT_DOUBLE_EQ(second->from_s, 10.0 / kFps);
  EXPECT_DOUBLE_EQ(second->to_s, 14.0 / kFps);
}

TEST(MotionMetricsJob, AFirstFrameWithinTwoCentimetresOfTheRestPoseIsTheReference) {
  // The right toe 1.9 cm up on the first frame, and there throughout: the first frame stands,
  // and gives the toe its standing height.
  Motion motion(humanoid());
  for (int f = 0; f < 10; ++f) {
    motion.add_rest(kHumanoidRootHeight);
    motion.position(f, "RightToe").y += 0.019f;
  }
  const CharacterMotionMetrics m = motion.run();
  EXPECT_EQ(m.standing_reference, StandingReference::first_frame);
  EXPECT_NEAR(m.foot_joints[3].standing_height_m, 0.039, 1e-6);
  EXPECT_NEAR(m.foot_joints[3].lowest_relative_m, 0.0, 1e-9);
}

TEST(MotionMetricsJob, AFirstFrameThatDoesNotStandLeavesTheRestPoseAsReference) {
  // A stride on the first frame: the left heel 5 cm up. The rest pose gives the heights, and the
  // heel, back on the ground, goes 3 cm below its standing height at 0.5 s.
  Motion motion(humanoid());
  for (int f = 0; f < 30; ++f)
    motion.add_rest(kHumanoidRootHeight);
  motion.position(0, "LeftFoot").y += 0.05f;
  motion.position(15, "LeftFoot").y -= 0.03f;
  const CharacterMotionMetrics m = motion.run();
  EXPECT_EQ(m.standing_reference, StandingReference::rest_pose);
  EXPECT_NEAR(m.foot_joints[0].standing_height_m, 0.08, 1e-6);
  EXPECT_NEAR(m.foot_joints[0].lowest_relative_m, -0.03, 1e-6);
  EXPECT_NEAR(m.foot_joints[0].lowest_time_s, 0.5, 1e-9);
  ASSERT_GE(m.deepest_joint, 0);
  EXPECT_EQ(m.foot_joints[m.deepest_joint].bone, motion.bone("LeftFoot"));
  // Its contacts: frames 1-14 and 16-29 (frame 15 is 3 cm under).
  ASSERT_EQ(contacts_of(m, motion, "LeftFoot"), 2u);
  EXPECT_EQ(contact_of(m, motion, "LeftFoot", 0)->frames, 14u);
}

// A character of one or two bones whose solid is given, to pose it by hand.
std::shared_ptr<Character> solid_character(live_shape shape, glm::vec3 size, glm::vec3 centre,
                                           glm::vec3 axis = {0, 1, 0}) {
  SkeletonSettings settings;
  settings.bones = {BoneSettings{"Body", "", {}, {}}};
  auto character = std::make_shared<Character>();
  character->skeleton = settings.create().value();
  character->bone_properties.resize(1);
  character->bone_properties[0].shape = shape;
  character->bone_properties[0].shape_size = size;
  character->bone_properties[0].shape_center = centre;
  character->bone_properties[0].limit.twist_axis = axis;
  return character;
}

TEST(MotionMetricsJob, TheLowestPointOfACapsule) {
  // A capsule of radius 0.1 along +Y, its cylinder 0.8 long, centred 0.5 above the joint: at
  // 0.2 m, its bottom is at 0.2 + 0.5 - 0.4 - 0.1 = 0.2 m. Lying (90 degrees about Z), its
  // centre comes to the joint's height and its bottom to 0.2 - 0.1 = 0.1 m. Sunk 0.3 m further:
  // 0.2 m below the ground.
  auto capsule = solid_character(LIVE_SHAPE_CAPSULE, {0.1f, 0.8f, 0}, {0, 0.5f, 0});
  Motion motion(capsule);
  motion.add({kIdentityQuat}, {0, 0.2f, 0});
  EXPECT_NEAR(motion.run({}, {0, 0.2f, 0}).lowest_solid_m, 0.2, 1e-6);
  const live_quat lying = test::from_degrees(0, 0, 90);
  motion.add({lying}, {0, 0.2f, 0});
  CharacterMotionMetrics m = motion.run({}, {0, 0.2f, 0});
  EXPECT_NEAR(m.lowest_solid_m, 0.1, 1e-6);
  EXPECT_EQ(m.lowest_solid_frame, 1u);
  motion.add({lying}, {0, -0.1f, 0});
  m = motion.run({}, {0, 0.2f, 0});
  EXPECT_NEAR(m.lowest_solid_m, -0.2, 1e-6);
  EXPECT_EQ(m.lowest_solid_frame, 2u);
  EXPECT_EQ(m.lowest_solid_bone, 0u);
  EXPECT_TRUE(m.foot_joints.empty()) << "no foot groups, no feet";
  EXPECT_TRUE(m.contacts.empty());
}

TEST(MotionMetricsJob, TheLowestCornerOfABox) {
  // A box 0.2 x 0.4 x 0.6 centred on its joint at 1 m: its bottom face at 0.8 m; turned 90
  // degrees about X, the 0.6 m side stands up: 0.7 m; turned 45 degrees about Z, the lowest
  // edge is 1 - (0.1 + 0.2) / sqrt(2) m.
  auto box = solid_character(LIVE_SHAPE_BOX, {0.2f, 0.4f, 0.6f}, {0, 0, 0});
  for (auto [rotation, expected] :
       {std::pair{kIdentityQuat, 0.8}, std::pair{test::from_degrees(90, 0, 0), 0.7},
        std::pair{test::from_degrees(0, 0, 45), 1.0 - 0.3 / std::sqrt(2.0)}}) {
    Motion motion(box);
    motion.add({rotation}, {3.0f, 1.0f, -2.0f});
    EXPECT_NEAR(motion.run({}, {0, 1, 0}).lowest_solid_m, expected, 1e-6);
  }
}

TEST(MotionMetricsJob, TheHumanoidsRestPoseTouchesTheGroundWithItsToes) {
  // Its toe capsules reach down to about the ground; nothing of it is below.
  Motion motion(humanoid());
  motion.add_rest(kHumanoidRootHeight);
  const CharacterMotionMetrics m = motion.run();
  EXPECT_GE(m.lowest_solid_m, 0.0);
  EXPECT_LT(m.lowest_solid_m, 0.01);
  const std::string lowest = humanoid()->skeleton->bone_name(m.lowest_solid_bone);
  EXPECT_TRUE(lowest == "LeftToe" || lowest == "RightToe") << lowest;
}

TEST(MotionMetricsJob, EulerLimitExcessAndItsFrames) {
  // The humanoid's knee (LeftLeg) folds about +X within [0, 150] degrees, [-5, 5] about Y and Z:
  // 20 degrees the wrong way for 10 frames is 20 degrees of excess on 10 frames; 30 degrees
  // folded is within its range.
  Motion motion(humanoid());
  const uint32_t knee = motion.bone("LeftLeg");
  for (int f = 0; f < 30; ++f) {
    std::vector<live_quat> local = motion.rest();
    if (f >= 5 && f < 15) local[knee] = test::from_degrees(-20, 0, 0);
    if (f >= 15) local[knee] = test::from_degrees(30, 0, 0);
    motion.add(local, kHumanoidRootHeight);
  }
  const CharacterMotionMetrics m = motion.run();
  ASSERT_EQ(m.limit_violations.size(), 1u);
  EXPECT_EQ(m.limit_violations[0].bone, knee);
  EXPECT_NEAR(m.limit_violations[0].max_excess_deg, 20.0, 1e-3);
  EXPECT_EQ(m.limit_violations[0].frames, 10u);
  EXPECT_EQ(m.limit_violations[0].worst_frame, 5u);
}

TEST(MotionMetricsJob, AnElbowBentPastNinetyDegreesIsReadAsBent) {
  // The right elbow (RightForeArm) folds about +Y within [0, 150] degrees, [-90, 90] about X and
  // [-5, 5] about Z. Bent 120 degrees, the usual Euler reading (middle angle within +-90) is
  // (180, 60, 180), far outside; the other reading, (0, 120, 0), is within: no violation. Bent
  // 160 degrees: 10 past.
  for (const auto& [bend, excess] : {std::pair{120.0, 0.0}, std::pair{160.0, 10.0}}) {
    Motion motion(humanoid());
    std::vector<live_quat> local = motion.rest();
    local[motion.bone("RightForeArm")] = test::from_degrees(0, bend, 0);
    motion.add(local, kHumanoidRootHeight);
    const CharacterMotionMetrics m = motion.run();
    if (excess == 0.0) {
      EXPECT_TRUE(m.limit_violations.empty()) << m.limit_violations[0].max_excess_deg;
      continue;
    }
    ASSERT_EQ(m.limit_violations.size(), 1u);
    EXPECT_NEAR(m.limit_violations[0].max_excess_deg, excess, 1e-3);
  }
}

TEST(MotionMetricsJob, SwingAndTwistLimitExcess) {
  // The hip (LeftUpLeg) swings up to 110 degrees and twists within +-45 degrees about its twist
  // axis, down the thigh (-Y). 120 degrees of swing about X: 10 past; 60 degrees about +Y (a
  // twist of -60 about -Y): 15 past; both within a rotation of 40 about X: none.
  const std::vector<std::pair<live_quat, double>> cases = {{test::from_degrees(120, 0, 0), 10.0},
                                                           {test::from_degrees(0, 60, 0), 15.0},
                                                           {test::from_degrees(40, 0, 0), 0.0}};
  for (const auto& [rotation, excess] : cases) {
    Motion motion(humanoid());
    std::vector<live_quat> local = motion.rest();
    local[motion.bone("LeftUpLeg")] = rotation;
    motion.add(local, kHumanoidRootHeight);
    const CharacterMotionMetrics m = motion.run();
    if (excess == 0.0) {
      EXPECT_TRUE(m.limit_violations.empty());
      continue;
    }
    ASSERT_EQ(m.limit_violations.size(), 1u) << excess;
    EXPECT_EQ(m.limit_violations[0].bone, motion.bone("LeftUpLeg"));
    EXPECT_NEAR(m.limit_violations[0].max_excess_deg, excess, 1e-3);
    EXPECT_EQ(m.limit_violations[0].frames, 1u);
  }
}

// The left arm turning about +X at 60 frames per second, by `speed(f)` degrees per second from
// frame f - 1 to frame f.
Motion turning_arm(int frames, const std::function<double(int)>& speed) {
  Motion motion(humanoid(), 60.0);
  double angle = 0.0;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) angle += speed(f) / 60.0;
    std::vector<live_quat> local = motion.rest();
    local[motion.bone("LeftArm")] =
        to_live(glm::quat(glm::angleAxis(angle * std::numbers::pi / 180.0, glm::dvec3(1, 0, 0))));
    motion.add(local, kHumanoidRootHeight);
  }
  return motion;
}

// At `speed` degrees per second from frame `from` to frame `to`, still before and after.
Motion turning_arm(int frames, int from, int to, double speed) {
  return turning_arm(frames, [=](int f) { return f > from && f <= to ? speed : 0.0; });
}

const BoneMotion& bone_motion(const CharacterMotionMetrics& m, const Motion& motion,
                              const char* bone) {
  return m.bones[motion.bone(bone)];
}

TEST(MotionMetricsJob, AngularSpeedAndItsJumps) {
  // 90 degrees per second from frame 30 to frame 90: the speed is 90 from frame 31 to frame 90,
  // and jumps by 90 on frame 31 (from rest) and on frame 91 (to rest).
  const Motion motion = turning_arm(121, 30, 90, 90.0);
  const CharacterMotionMetrics m = motion.run();
  ASSERT_EQ(m.bones.size(), humanoid()->skeleton->bone_count());
  const BoneMotion& arm = bone_motion(m, motion, "LeftArm");
  EXPECT_NEAR(arm.max_speed_deg_s, 90.0, 1e-2);
  EXPECT_GE(arm.max_speed_frame, 31u);
  EXPECT_LE(arm.max_speed_frame, 90u);
  EXPECT_NEAR(arm.max_jump_deg_s, 90.0, 1e-2);
  EXPECT_TRUE(arm.max_jump_frame == 31u || arm.max_jump_frame == 91u) << arm.max_jump_frame;
  EXPECT_EQ(arm.boundary_speed.task, -1) << "no task, no boundary";
  // The forearm turns with the arm, but its local rotation does not.
  EXPECT_EQ(bone_motion(m, motion, "LeftForeArm").max_speed_deg_s, 0.0);
}

TEST(MotionMetricsJob, AReversalJumpsByTwiceTheSpeedAndATurnOfAxisByItsDifference) {
  // 120 degrees per second about +X, then -120: a jump of 240.
  Motion motion(humanoid(), 60.0);
  const uint32_t arm = motion.bone("LeftArm");
  for (int f = 0; f < 20; ++f) {
    const double degrees = f <= 10 ? 2.0 * f : 2.0 * (20 - f);
    std::vector<live_quat> local = motion.rest();
    local[arm] = test::from_degrees(degrees, 0, 0);
    motion.add(local, kHumanoidRootHeight);
  }
  EXPECT_NEAR(motion.run().bones[arm].max_jump_deg_s, 240.0, 1e-2);
  // 90 degrees per second about X, then about Y (from where it got): 90 sqrt(2) = 127.3.
  Motion turn(humanoid(), 60.0);
  for (int f = 0; f < 20; ++f) {
    std::vector<live_quat> local = turn.rest();
    const double x = 1.5 * std::min(f, 10), y = 1.5 * std::max(0, f - 10);
    local[arm] = to_live(glm::normalize(glm::quat(to_glm(test::from_degrees(0, y, 0))) *
                                        to_glm(test::from_degrees(x, 0, 0))));
    turn.add(local, kHumanoidRootHeight);
  }
  EXPECT_NEAR(turn.run().bones[arm].max_jump_deg_s, 90.0 * std::sqrt(2.0), 0.05);
}

MotionTask task_on(const Motion& motion, const char* id, std::vector<const char*> bones,
                   double start, double end, double planned_end, double fade_in = 0.0,
                   double fade_out = 0.0) {
  MotionTask task;
  task.id = id;
  task.mcm = "pose";
  task.start = start;
  task.end = end;
  task.planned_end = planned_end;
  task.fade_in = fade_in;
  task.fade_out = fade_out;
  for (const char* bone : bones)
    task.bones.push_back(motion.bone(bone));
  std::sort(task.bones.begin(), task.bones.end());
  return task;
}

TEST(MotionMetricsJob, AngularSpeedAtTheBoundariesOfTheTasksThatWonTheBone) {
  // The arm turns at 90 degrees per second from 0.5 s (frame 30) to 1 s, then at 45 until 1.5 s
  // (frame 90): jumps of 90 on frame 31, then 45 on frames 61 and 91. "swing" won it from 0.5 to
  // 1.5 s: its start sees the jump of 90. "far" starts at 3 s, away from any jump; "other" won
  // the head only.
  const Motion motion = turning_arm(241, [](int f) {
    return f > 30 && f <= 60 ? 90.0 : f > 60 && f <= 90 ? 45.0 : 0.0;
  });
  const std::vector<MotionTask> tasks = {
      task_on(motion, "far", {"LeftArm"}, 3.0, kOpenEnd, kOpenEnd),
      task_on(motion, "swing", {"LeftArm", "LeftForeArm"}, 0.5, 1.5, 1.5),
      task_on(motion, "other", {"Head"}, 0.5, 1.5, 1.5)};
  const CharacterMotionMetrics m = motion.run(tasks);
  const BoneMotion& arm = bone_motion(m, motion, "LeftArm");
  EXPECT_NEAR(arm.boundary_jump_deg_s, 90.0, 1e-2);
  EXPECT_EQ(arm.boundary_jump.task, 1);
  EXPECT_EQ(arm.boundary_jump.kind, BoundaryKind::start);
  EXPECT_EQ(arm.boundary_jump.frame, 30u);
  EXPECT_NEAR(arm.boundary_speed_deg_s, 90.0, 1e-2);
  EXPECT_EQ(arm.boundary_speed.kind, BoundaryKind::start);
  // Overall, the largest speed and jump are the same 90 on frame 31.
  EXPECT_NEAR(arm.max_jump_deg_s, 90.0, 1e-2);
  EXPECT_EQ(arm.max_jump_frame, 31u);
  // The head never moved: its boundaries (of "other") see nothing.
  const BoneMotion& head = bone_motion(m, motion, "Head");
  EXPECT_EQ(head.boundary_jump.task, 2);
  EXPECT_EQ(head.boundary_jump_deg_s, 0.0);
  // A bone no task won has no boundary at all.
  EXPECT_EQ(bone_motion(m, motion, "RightArm").boundary_speed.task, -1);
}

TEST(MotionMetricsJob, BoundariesAreStartsFadeEndsEndsAndKills) {
  // The arm turns at 60 degrees per second from 1.25 s (frame 75) to frame 85, then at 30 until
  // 1.5 s (frame 90): jumps of 60 on frame 76, 30 on frames 86 and 91.
  const Motion motion = turning_arm(181, [](int f) {
    return f > 75 && f <= 85 ? 60.0 : f > 85 && f <= 90 ? 30.0 : 0.0;
  });
  auto arm_jump = [&](const MotionTask& task) {
    const std::vector<MotionTask> tasks = {task};
    return bone_motion(motion.run(tasks), motion, "LeftArm");
  };
  // Started at 0.25 s with a fade-in of 0.25 s, killed at 1.5 s (before its planned end at 3 s)
  // with a fade-out of 0.25 s: the fade-out starts on frame 75, next to the jump of 60.
  BoneMotion arm = arm_jump(task_on(motion, "wave", {"LeftArm"}, 0.25, 1.5, 3.0, 0.25, 0.25));
  EXPECT_NEAR(arm.boundary_jump_deg_s, 60.0, 1e-2);
  EXPECT_EQ(arm.boundary_jump.kind, BoundaryKind::fade_out_start);
  EXPECT_EQ(arm.boundary_jump.frame, 75u);
  // Without the fade-out, the kill (frame 90) sees the jump of 30 on frame 91.
  arm = arm_jump(task_on(motion, "wave", {"LeftArm"}, 0.25, 1.5, 3.0, 0.25, 0.0));
  EXPECT_EQ(arm.boundary_jump.kind, BoundaryKind::kill);
  EXPECT_EQ(arm.boundary_jump.frame, 90u);
  EXPECT_NEAR(arm.boundary_jump_deg_s, 30.0, 1e-2);
  // Ended at its planned end, the same boundary is an end.
  arm = arm_jump(task_on(motion, "wave", {"LeftArm"}, 0.25, 1.5, 1.5, 0.25, 0.0));
  EXPECT_EQ(arm.boundary_jump.kind, BoundaryKind::end);
  // Started at 1 s with a fade-in of 0.25 s and no end: the fade-in ends on frame 75.
  arm = arm_jump(task_on(motion, "wave", {"LeftArm"}, 1.0, kOpenEnd, kOpenEnd, 0.25, 0.0));
  EXPECT_EQ(arm.boundary_jump.kind, BoundaryKind::fade_in_end);
  EXPECT_EQ(arm.boundary_jump.frame, 75u);
  EXPECT_NEAR(arm.boundary_jump_deg_s, 60.0, 1e-2);
  // A task that never started has no boundary.
  arm = arm_jump(task_on(motion, "wave", {"LeftArm"}, kOpenEnd, kOpenEnd, kOpenEnd));
  EXPECT_EQ(arm.boundary_jump.task, -1);
}

TEST(MotionMetricsJob, TaskFiguresPassThrough) {
  Motion motion(humanoid());
  motion.add_rest(kHumanoidRootHeight);
  std::vector<MotionTask> tasks = {task_on(motion, "reach", {"RightArm"}, 0, 1, 1),
                                   task_on(motion, "quiet", {"Head"}, 0, 1, 1)};
  tasks[0].figures = {{"aim_error_deg", 1.5}, {"error_m", 0.004}};
  const CharacterMotionMetrics m = motion.run(tasks);
  ASSERT_EQ(m.task_figures.size(), 1u);
  EXPECT_EQ(m.task_figures[0].first, 0u);
  EXPECT_EQ(m.task_figures[0].second, tasks[0].figures);
}

TEST(MotionMetricsJob, ValidateRefusesInputsThatDoNotFit) {
  Motion motion(humanoid());
  motion.add_rest(kHumanoidRootHeight);
  const uint32_t n = humanoid()->skeleton->bone_count();
  std::vector<live_quat> rotations(2 * n, kIdentityQuat);
  std::vector<glm::vec3> positions(2 * n);
  CharacterMotionMetrics out;
  MotionMetricsJob job;
  job.character = humanoid().get();
  job.fps = 30.0;
  job.local_rotations = rotations;
  job.world_positions = positions;
  job.output = &out;
  EXPECT_TRUE(job.validate());
  MotionMetricsJob bad = job;
  bad.character = nullptr;
  EXPECT_FALSE(bad.validate());
  bad = job;
  bad.output = nullptr;
  EXPECT_FALSE(bad.run());
  for (double fps : {0.0, -30.0, std::nan("")}) {
    bad = job;
    bad.fps = fps;
    EXPECT_FALSE(bad.validate()) << fps;
  }
  bad = job;
  bad.world_positions = std::span<const glm::vec3>(positions).first(n);
  EXPECT_FALSE(bad.validate()) << "positions and rotations of different frame counts";
  bad = job;
  bad.local_rotations = std::span<const live_quat>(rotations).first(n + 1);
  bad.world_positions = std::span<const glm::vec3>(positions).first(n + 1);
  EXPECT_FALSE(bad.validate()) << "not a whole number of frames";
  bad = job;
  bad.local_rotations = {};
  bad.world_positions = {};
  EXPECT_FALSE(bad.validate()) << "no frame";
  const std::vector<MotionTask> tasks = {MotionTask{"t", "pose", 0, 1, 1, 0, 0, {n}, {}}};
  bad = job;
  bad.tasks = tasks;
  EXPECT_FALSE(bad.validate()) << "a task bone beyond the skeleton";
}

}  // namespace
}  // namespace live
