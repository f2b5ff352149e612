// The dynamics plugin through the host: in a Session (a dynamic arm on a body that walks by
// keyframes, the hand-over at a kill, determinism), and through `live` (task files of
// tests/dynamics/data/, bad parameters, a blow-up, the validator).
#include <cmath>
#include <cstring>

#include "cli_test.hpp"
#include "live/host/humanoid.hpp"
#include "live/host/session.hpp"

namespace live::test::cli {
namespace {

fs::path dynamics_fixture(const std::string& name) {
  return fs::path(LIVE_SOURCE_DIR) / "tests" / "dynamics" / "data" / name;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const std::vector<std::string> kRightArm = {"RightShoulder", "RightArm", "RightForeArm",
                                            "RightHand"};

bool in_right_arm(const std::string& bone) {
  return std::find(kRightArm.begin(), kRightArm.end(), bone) != kRightArm.end();
}

TaskSpec dynamics_task(const PluginRegistry& plugins, std::vector<std::string> bones) {
  TaskSpec spec;
  spec.id = "arm";
  spec.mcm = "dynamics";
  spec.bones = std::move(bones);
  spec.priority = LIVE_PRIORITY_HIGH;
  spec.params = ParamSet::defaults(*plugins.find_mcm("dynamics").descriptor);
  return spec;
}

TaskSpec walk_task(const PluginRegistry& plugins) {
  TaskSpec spec;
  spec.id = "walk";
  spec.mcm = "playback";
  spec.bones = {"lower_body", "spine", "head", "left_arm"};
  spec.params = ParamSet::defaults(*plugins.find_mcm("playback").descriptor);
  spec.params.find("clip")->text = "walk";
  spec.params.find("cyclic")->number = 1;
  return spec;
}

struct Frames {
  std::vector<std::vector<live_quat>> rotations;  // per frame, every bone
  std::vector<glm::vec3> roots;
};

Frames run(const PluginRegistry& plugins, const std::vector<TaskSpec>& tasks, int frames,
           double kill_at = kOpenEnd) {
  Session session(default_scene(), plugins, SessionSettings{});
  std::vector<TaskRef> refs;
  for (const TaskSpec& spec : tasks) {
    auto added = session.add_task(spec);
    EXPECT_TRUE(added) << added.error().message;
    if (added) refs.push_back(added.value());
  }
  if (std::isfinite(kill_at) && !refs.empty()) session.kill(refs.back(), kill_at);
  Frames out;
  for (int f = 0; f < frames; ++f) {
    session.step();
    const Pose& pose = session.scheduler(0).pose();
    out.rotations.push_back(pose.local_rotations);
    out.roots.push_back(pose.root_translation);
  }
  return out;
}

class DynamicsSession : public ::testing::Test {
 protected:
  void SetUp() override {
    load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("dynamics").descriptor, nullptr);
  }
  PluginRegistry plugins_;
};

TEST_F(DynamicsSession, ADynamicArmSwingsOnABodyThatWalksByKeyframes) {
  const std::shared_ptr<const Skeleton> skeleton = builtin_humanoid();
  TaskSpec arm = dynamics_task(plugins_, {"right_arm"});
  arm.params.find("target")->text = "rest";
  const Frames with = run(plugins_, {walk_task(plugins_), arm}, 90);
  const Frames without = run(plugins_, {walk_task(plugins_)}, 90);
  double moved = 0.0;
  for (size_t f = 0; f < with.rotations.size(); ++f) {
    for (uint32_t b = 0; b < skeleton->bone_count(); ++b) {
      const live_quat& q = with.rotations[f][b];
      if (in_right_arm(skeleton->bone_name(b))) {
        EXPECT_TRUE(std::isfinite(q.x + q.y + q.z + q.w));
        moved = std::max(moved, angle_between(q, without.rotations[f][b]));
        continue;
      }
      // Every kinematic bone shows exactly what the walk gives it.
      EXPECT_EQ(std::memcmp(&q, &without.rotations[f][b], sizeof q), 0)
          << skeleton->bone_name(b) << " frame " << f;
    }
    EXPECT_EQ(with.roots[f], without.roots[f]) << "frame " << f;
  }
  // Without the dynamics the arm stays in the T-pose; with it the arm falls under its weight
  // against muscles of 30 + 20 m N m/rad, far more than a tenth of a radian.
  EXPECT_GT(moved, 0.3);
}

TEST_F(DynamicsSession, AKilledTaskHandsItsBonesBackOverItsFadeOutWithoutAJump) {
  const std::shared_ptr<const Skeleton> skeleton = builtin_humanoid();
  // The upper arm: the elbow's limit holds the forearm within 5 degrees of its rest about Z.
  const uint32_t arm_bone = *skeleton->find_bone("RightArm");
  auto largest_step = [&](const Frames& frames, size_t from, size_t to) {
    double largest = 0.0;
    for (size_t f = from; f < to; ++f)
      largest = std::max(
          largest, angle_between(frames.rotations[f][arm_bone], frames.rotations[f + 1][arm_bone]));
    return largest;
  };
  TaskSpec arm = dynamics_task(plugins_, {"right_arm"});
  arm.fade_out = 0.5;
  arm.params.find("stiffness")->number = 0.2;           // weak muscles: the arm hangs well down
  const Frames faded = run(plugins_, {arm}, 120, 2.0);  // killed at 2 s = frame 60
  const live_quat rest = skeleton->rest_rotations()[arm_bone];
  const double sag = angle_between(faded.rotations[59][arm_bone], rest);
  ASSERT_GT(sag, 0.1) << "the arm hangs away from its rest rotation before the kill";
  // After the fade (2.5 s, frame 75) the arm is kinematic again: no task drives it, so it
  // shows its rest rotation exactly.
  for (size_t f = 76; f < 120; ++f)
    EXPECT_EQ(std::memcmp(&faded.rotations[f][arm_bone], &rest, sizeof rest), 0) << "frame " << f;
  // Over the fade no frame turns it by more than a quarter of the sag (15 frames share it).
  EXPECT_LT(largest_step(faded, 55, 80), 0.25 * sag);
  // Without a fade-out the same kill jumps by the whole sag in one frame.
  arm.fade_out = 0.0;
  const Frames cut = run(plugins_, {arm}, 70, 2.0);
  EXPECT_GT(largest_step(cut, 55, 69), 0.9 * sag);
}

TEST_F(DynamicsSession, TheSameRunGivesTheSameBits) {
  TaskSpec arm = dynamics_task(plugins_, {"arms"});
  arm.params.find("push")->numbers = {0, 0, 2};
  arm.params.find("push_time")->number = 0.5;
  const Frames first = run(plugins_, {walk_task(plugins_), arm}, 60);
  const Frames second = run(plugins_, {walk_task(plugins_), arm}, 60);
  for (size_t f = 0; f < first.rotations.size(); ++f)
    EXPECT_EQ(std::memcmp(first.rotations[f].data(), second.rotations[f].data(),
                          first.rotations[f].size() * sizeof(live_quat)),
              0)
        << "frame " << f;
}

// `target: animated` follows the motion under the task (live.host.underlying-pose/2): the walk
// clip keys the right arm at medium priority (the arm hanging and swinging 18 degrees either way,
// the elbow folding between 12 and 28 degrees, once every 1.1 s) and a stiff dynamics task holds
// the same bones at high priority, so what is drawn is the dynamic arm, pulled towards the keys
// beneath it. (Not the wave: its forearm turns 25 to 75 degrees about Z, where the humanoid's
// elbow allows 5, so a dynamic forearm cannot follow it.)
TEST_F(DynamicsSession, AnAnimatedTargetFollowsTheKeyframedMotionUnderTheTask) {
  const std::shared_ptr<const Skeleton> skeleton = builtin_humanoid();
  const std::vector<std::string> bones = {"RightArm", "RightForeArm", "RightHand"};
  const uint32_t upper = *skeleton->find_bone("RightArm");
  const uint32_t forearm = *skeleton->find_bone("RightForeArm");
  TaskSpec keys;
  keys.id = "keys";
  keys.mcm = "playback";
  keys.bones = bones;
  keys.priority = LIVE_PRIORITY_MEDIUM;
  keys.params = ParamSet::defaults(*plugins_.find_mcm("playback").descriptor);
  keys.params.find("clip")->text = "walk";
  keys.params.find("cyclic")->number = 1;
  TaskSpec held = dynamics_task(plugins_, bones);
  held.params.find("stiffness")->number = 100;
  // No gravity: what is left between the dynamic arm and the keys is how the muscles track them.
  held.params.find("gravity")->numbers = {0, 0, 0};
  const int frames = 150;  // 5 s at 30 frames per second
  const Frames keyed = run(plugins_, {keys}, frames);
  const Frames animated = run(plugins_, {keys, held}, frames);
  held.params.find("target")->text = "rest";
  const Frames rest = run(plugins_, {keys, held}, frames);
  // From 1 s on, when the start (the arm taken at the rest pose, pulled to the keys') is over.
  const size_t settled = 30;
  double farthest = 0.0, keyed_swing = 0.0, swing = 0.0, rest_swing = 0.0, rest_nearest = 10.0;
  for (size_t f = settled; f < keyed.rotations.size(); ++f) {
    for (uint32_t bone : {upper, forearm})
      farthest =
          std::max(farthest, angle_between(animated.rotations[f][bone], keyed.rotations[f][bone]));
    keyed_swing = std::max(
        keyed_swing, angle_between(keyed.rotations[f][upper], keyed.rotations[settled][upper]));
    swing = std::max(
        swing, angle_between(animated.rotations[f][upper], animated.rotations[settled][upper]));
    rest_swing = std::max(rest_swing,
                          angle_between(rest.rotations[f][upper], rest.rotations[settled][upper]));
    rest_nearest =
        std::min(rest_nearest, angle_between(rest.rotations[f][upper], keyed.rotations[f][upper]));
  }
  const double degree = 3.14159265358979323846 / 180.0;
  ASSERT_GT(keyed_swing, 25.0 * degree) << "the keys swing the arm (36 degrees end to end)";
  // Following: the target is this frame's keys (live.host.underlying-pose/2 blends them just
  // before the dynamics task's evaluate(); with /1 it was the previous frame's, 3.4 degrees
  // behind at the arm's 103 deg/s, and 3.7 degrees were measured in all), and the shoulder's
  // spring (capped at 105 N m/rad at 240 Hz) on the arm (some 0.3 kg m^2 about the shoulder:
  // omega_n = 19 rad/s, damping ratio 0.4) lags the 0.9 Hz swing (0.3 of omega_n) by about
  // 0.25 rad of phase, at most 4.5 degrees of the 18: within 6 degrees (2.5 measured).
  EXPECT_LT(farthest, 6.0 * degree)
      << "the dynamic arm strays " << farthest / degree << " degrees from the keys";
  // ... and moving as the keys do: not a pose taken once and held.
  EXPECT_GT(swing, 0.8 * keyed_swing) << "the dynamic arm swings " << swing / degree
                                      << " degrees, the keys " << keyed_swing / degree;
  // With `target: rest` the same muscles hold the T-pose: the arm stays far from the keys (which
  // hang it down) and does not swing.
  EXPECT_GT(rest_nearest, 45.0 * degree)
      << "the rest-held arm comes within " << rest_nearest / degree << " degrees of the keys";
  EXPECT_LT(rest_swing, 2.0 * degree)
      << "the rest-held arm swings " << rest_swing / degree << " degrees";
}

TEST_F(CliTest, DynamicsArmOnAWalkingBodyRunsThroughLive) {
  live_ok({"run", "-q", "--tasks", dynamics_fixture("arm_on_walking_body.json"), "--duration", "3",
           "--fps", "30", "--dump-poses", "with.csv", "-o", "with"});
  live_ok({"run", "-q", "--tasks", dynamics_fixture("walking_body.json"), "--duration", "3",
           "--fps", "30", "--dump-poses", "without.csv", "-o", "without"});
  const PoseTable with = read_poses(work() / "with.csv");
  const PoseTable without = read_poses(work() / "without.csv");
  ASSERT_EQ(with.rows.size(), without.rows.size());
  size_t compared = 0;
  double hand_moved = 0.0;
  for (const PoseRow& row : without.rows) {
    const PoseRow& other = with.at(row.frame, row.bone);
    if (in_right_arm(row.bone)) {
      if (row.bone == "RightHand") hand_moved = std::max(hand_moved, glm::length(other.p - row.p));
      continue;
    }
    EXPECT_TRUE(same_rotation(other.q, row.q)) << row.bone << " frame " << row.frame;
    EXPECT_TRUE(same_position(other.p, row.p)) << row.bone << " frame " << row.frame;
    ++compared;
  }
  EXPECT_EQ(compared, 91u * 17u);
  // The hand, 0.67 m from the shoulder in the T-pose, falls towards the hip: tens of centimetres.
  EXPECT_GT(hand_moved, 0.2);
}

TEST_F(CliTest, DynamicsBodyThatBlowsUpIsStoppedAndReported) {
  const ProcessResult result =
      live({"run", "-q", "--tasks", dynamics_fixture("blow_up.json"), "--duration", "1", "--fps",
            "30", "--dump-poses", "poses.csv", "-o", "out"});
  // A failed task makes the run fail, its outputs written.
  ASSERT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text,
                       "warning: dynamics task 'arm': the body from bone 'RightShoulder' blew up: "
                       "bone "))
      << result.stderr_text;
  EXPECT_TRUE(contains(result.stderr_text, "error: task arm failed: evaluate: the body from bone"))
      << result.stderr_text;
  // Every pose written is finite; after the failure the arm is back at its rest rotation.
  const PoseTable poses = read_poses(work() / "poses.csv");
  for (const PoseRow& row : poses.rows) {
    EXPECT_TRUE(std::isfinite(row.q.x + row.q.y + row.q.z + row.q.w)) << row.bone;
    EXPECT_TRUE(std::isfinite(row.p.x + row.p.y + row.p.z)) << row.bone;
  }
  EXPECT_TRUE(same_rotation(poses.at(30, "RightForeArm").q, glm::dquat(1, 0, 0, 0)));
}

struct BadDynamicsFile {
  std::string fixture;
  std::string where;  // after "tasks[0]."
  std::vector<std::string> says;
};

void PrintTo(const BadDynamicsFile& bad, std::ostream* out) {
  *out << bad.fixture;
}

class BadDynamicsParameters : public CliTest,
                              public ::testing::WithParamInterface<BadDynamicsFile> {};

TEST_P(BadDynamicsParameters, AreRefusedWithOneMessageNamingTheParameter) {
  const BadDynamicsFile& bad = GetParam();
  const fs::path file = dynamics_fixture(bad.fixture);
  const ProcessResult result =
      live({"run", "--tasks", file, "--duration", "1", "--dump-poses", "p.csv", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stderr_text);
  ASSERT_EQ(lines.size(), 1u) << result.stderr_text;
  const std::string expected = "error: " + file.string() + ": tasks[0]." + bad.where;
  EXPECT_EQ(lines.front().rfind(expected, 0), 0u)
      << "expected the message to start with\n  " << expected << "\nfound\n  " << lines.front();
  for (const std::string& part : bad.says)
    EXPECT_TRUE(contains(lines.front(), part))
        << "expected \"" << part << "\" in\n  " << lines.front();
  EXPECT_EQ(tree(work()), std::vector<std::string>{}) << "nothing may be written";
}

INSTANTIATE_TEST_SUITE_P(
    Dynamics, BadDynamicsParameters,
    ::testing::Values(
        BadDynamicsFile{"bad_stiffness_negative.json",
                        "params.stiffness: ",
                        {"expected a value in [0, 100] x, found -1"}},
        BadDynamicsFile{"bad_target_unknown.json",
                        "params.target: ",
                        {"expected one of animated, rest, found \"floppy\""}},
        BadDynamicsFile{"bad_gravity_two_numbers.json", "params.gravity: ", {"expected 3 numbers"}},
        BadDynamicsFile{"bad_push_bone_unknown.json",
                        "params.push_bone: ",
                        {"expected a bone of the character, found \"RightHnad\""}},
        BadDynamicsFile{"bad_push_bone_not_in_task.json",
                        "params.push_bone: ",
                        {"'LeftHand' is not among the task's bones"}},
        BadDynamicsFile{"bad_substep_rate_low.json",
                        "params.substep_rate: ",
                        {"expected a value in [30, 4000] Hz, found 10"}},
        BadDynamicsFile{"bad_push_time_negative.json",
                        "params.push_time: ",
                        {"expected a value in [0, 3600] s, found -1"}}),
    [](const auto& info) {
      std::string name = info.param.fixture.substr(0, info.param.fixture.find('.'));
      name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
      return name;
    });

TEST_F(CliTest, DynamicsPluginPassesTheValidator) {
  const ProcessResult result =
      live({"plugin", "validate", (plugin_dir() / "dynamics.so").string(), "--verbose"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stdout_text);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("PASSED: ", 0), 0u) << result.stdout_text;
  EXPECT_FALSE(contains(result.stdout_text, "  FAIL ")) << result.stdout_text;
}

}  // namespace
}  // namespace live::test::cli
