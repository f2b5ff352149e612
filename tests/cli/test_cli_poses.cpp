// `live run --dump-poses`: the CSV a user opens in a spreadsheet or a script. Its header, one row
// per frame and bone, and values that match what the task file asked for.
#include "cli_test.hpp"
#include "live/host/humanoid.hpp"

namespace live::test::cli {
namespace {

const glm::dquat kIdentity(1, 0, 0, 0);

// World positions by forward kinematics of the humanoid's offsets, computed here in double
// precision from the CSV's own local rotations: p(child) = p(parent) + R(parent) * offset.
std::map<std::string, glm::dvec3> forward_kinematics(const PoseTable& poses, long frame,
                                                     const glm::dvec3& root) {
  const SkeletonSettings humanoid = humanoid_settings();
  std::map<std::string, glm::dquat> world_rotation;
  std::map<std::string, glm::dvec3> world_position;
  for (const BoneSettings& bone : humanoid.bones) {
    const glm::dquat local = glm::normalize(poses.at(frame, bone.name).q);
    if (bone.parent.empty()) {
      world_rotation[bone.name] = local;
      world_position[bone.name] = root;
      continue;
    }
    const glm::dquat parent = world_rotation.at(bone.parent);
    world_position[bone.name] = world_position.at(bone.parent) + parent * glm::dvec3(bone.offset);
    world_rotation[bone.name] = parent * local;
  }
  return world_position;
}

TEST_F(CliTest, DumpPosesHasTheDocumentedHeaderAndOneRowPerFrameAndBone) {
  const ProcessResult result =
      live_ok({"run", "-q", "--tasks", task_fixture("pose_hold.json"), "--duration", "3", "--fps",
               "10", "--dump-poses", "dumped/poses.csv", "-o", "out"});
  // The poses go where --dump-poses says, and the rest to the output folder.
  EXPECT_TRUE(result.stdout_text.find("dumped/poses.csv") != std::string::npos)
      << result.stdout_text;
  EXPECT_FALSE(fs::exists(work() / "out/poses.csv"));
  EXPECT_TRUE(fs::is_regular_file(work() / "out/timeline.json"));

  const PoseTable poses = read_poses(work() / "dumped/poses.csv");
  EXPECT_EQ(poses.header, kPoseHeader);
  const long frames = 3 * 10 + 1;
  ASSERT_EQ(poses.rows.size(), static_cast<size_t>(frames * kHumanoidBones));

  // Frames in order; within each, the 21 bones of the issue, parent before child, once each.
  const SkeletonSettings humanoid = humanoid_settings();
  ASSERT_EQ(humanoid.bones.size(), static_cast<size_t>(kHumanoidBones));
  for (size_t i = 0; i < poses.rows.size(); ++i) {
    const PoseRow& row = poses.rows[i];
    ASSERT_EQ(row.frame, static_cast<long>(i / kHumanoidBones)) << "row " << i;
    ASSERT_EQ(row.bone, humanoid.bones[i % kHumanoidBones].name) << "row " << i;
    ASSERT_EQ(row.character, "humanoid");
    ASSERT_NEAR(glm::length(row.q), 1.0, 1e-6) << "row " << i << " is not a unit quaternion";
  }
  for (const char* bone :
       {"Hips",      "Spine",       "Chest",    "Neck",          "Head",     "LeftShoulder",
        "LeftArm",   "LeftForeArm", "LeftHand", "RightShoulder", "RightArm", "RightForeArm",
        "RightHand", "LeftUpLeg",   "LeftLeg",  "LeftFoot",      "LeftToe",  "RightUpLeg",
        "RightLeg",  "RightFoot",   "RightToe"}) {
    EXPECT_EQ(poses.index.count({0, "humanoid", bone}), 1u) << bone;
  }
}

TEST_F(CliTest, DumpPosesHoldsTheTasksRotationAndLeavesTheRestAlone) {
  // Without the idle, the bones no task drives keep their rest rotation.
  live_ok({"run", "-q", "--tasks", task_fixture("pose_hold.json"), "--duration", "3", "--fps", "10",
           "--dump-poses", "poses.csv", "-o", "out", "--no-idle"});
  const PoseTable poses = read_poses(work() / "poses.csv");
  const glm::dquat held = xyz_degrees(30, 0, 0);
  for (long frame = 0; frame <= 30; ++frame) {
    // The task starts at 2 s (frame 20), and drives the bone from that frame on.
    const glm::dquat expected = frame >= 20 ? held : kIdentity;
    EXPECT_TRUE(same_rotation(poses.at(frame, "RightForeArm").q, expected)) << "frame " << frame;
    for (const PoseRow& row : poses.rows) {
      if (row.frame != frame || row.bone == "RightForeArm") continue;
      EXPECT_TRUE(same_rotation(row.q, kIdentity)) << row.bone << " frame " << frame;
    }
    // No task drives the hips: the root stays where the humanoid stands, 0.95 m up.
    EXPECT_TRUE(same_position(poses.at(frame, "Hips").p, {0, 0.95, 0})) << frame;
  }
  // Values that can be read off the humanoid's offsets: the hand is 0.04 + 0.14 + 0.28 + 0.25 m
  // to the right of the spine and 0.10 + 0.15 + 0.17 m above the hips (a forearm turned about
  // X does not move it); the head is 0.55 m above the hips; the toes 0.14 m in front.
  EXPECT_TRUE(same_position(poses.at(25, "RightHand").p, {-0.71, 1.37, 0}));
  EXPECT_TRUE(same_position(poses.at(25, "Head").p, {0, 1.50, 0}));
  EXPECT_TRUE(same_position(poses.at(25, "LeftToe").p, {0.09, 0.02, 0.14}));
}

TEST_F(CliTest, DumpPosesPositionsFollowForwardKinematics) {
  live_ok({"run", "-q", "--tasks", task_fixture("fk_chain.json"), "--duration", "0.5", "--fps",
           "10", "--dump-poses", "poses.csv", "-o", "out"});
  const PoseTable poses = read_poses(work() / "poses.csv");
  EXPECT_TRUE(same_rotation(poses.at(3, "Spine").q, xyz_degrees(20, 0, 0)));
  EXPECT_TRUE(same_rotation(poses.at(3, "RightArm").q, xyz_degrees(0, 30, 0)));
  EXPECT_TRUE(same_rotation(poses.at(3, "RightForeArm").q, xyz_degrees(0, 0, 40)));
  // The ZYX order is Rz(z) Ry(y) Rx(x).
  const double r = std::acos(-1.0) / 180.0;
  EXPECT_TRUE(same_rotation(
      poses.at(3, "LeftUpLeg").q,
      glm::angleAxis(10 * r, glm::dvec3(0, 0, 1)) * glm::angleAxis(-30 * r, glm::dvec3(1, 0, 0))));

  for (long frame = 0; frame <= 5; ++frame) {
    const auto expected = forward_kinematics(poses, frame, {0, 0.95, 0});
    for (const auto& [bone, position] : expected) {
      EXPECT_TRUE(same_position(poses.at(frame, bone).p, position)) << bone << " frame " << frame;
    }
  }
  // One by hand: the spine bends 20 degrees forward (+Y turns towards +Z), so the head, 0.45 m
  // above the spine's joint, moves to (0, 1.05 + 0.45 cos 20, 0.45 sin 20).
  EXPECT_TRUE(same_position(poses.at(2, "Head").p,
                            {0, 1.05 + 0.45 * std::cos(20 * r), 0.45 * std::sin(20 * r)}));
}

}  // namespace
}  // namespace live::test::cli
