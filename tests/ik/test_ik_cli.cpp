// The ik MCM as a user runs it: `live run` with the task files of tests/data/ik/ on the built-in
// humanoid, its poses read back from --dump-poses; bad parameters refused; the validator.
#include <cmath>

#include "cli_test.hpp"
#include "ik_characters.hpp"
#include "ik_solver.hpp"
#include "live/host/humanoid.hpp"

namespace live::test::cli {
namespace {

fs::path ik_fixture(const std::string& name) {
  return data_dir() / "ik" / name;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const std::vector<std::string> kRightArm = {"RightShoulder", "RightArm", "RightForeArm",
                                            "RightHand"};

bool in_right_arm(const std::string& bone) {
  return std::find(kRightArm.begin(), kRightArm.end(), bone) != kRightArm.end();
}

// The CSV writes floats in their shortest form: 1e-5 m on top of the solver's 1 mm.
constexpr double kThreshold = 0.001 + 1e-5;

TEST_F(CliTest, IkRightHandReachesAPointInFrontOfTheHumanoid) {
  live_ok({"run", "-q", "--tasks", ik_fixture("reach_right_hand.json"), "--duration", "2", "--fps",
           "30", "--dump-poses", "poses.csv", "-o", "out"});
  const PoseTable poses = read_poses(work() / "poses.csv");
  ASSERT_EQ(poses.last_frame(), 60);
  // The goal of reach_right_hand.json; the effector is the RightHand joint (no effector_offset).
  const glm::dvec3 goal(-0.25, 1.25, 0.45);
  // Frame 0 hangs the arm from the rest pose's chest, since the spine's bend is not yet in the
  // previous frame's pose; from frame 1 on, the chest is where the bend put it.
  for (long frame = 1; frame <= 60; ++frame) {
    const glm::dvec3 hand = poses.at(frame, "RightHand").p;
    EXPECT_LE(glm::length(hand - goal), kThreshold) << "frame " << frame;
  }
  // The bend is real: at rest the hand is 0.71 m to the right at shoulder height (1.37 m), and
  // the chest has moved.
  EXPECT_GT(glm::length(poses.at(60, "Chest").p - glm::dvec3(0, 1.2, 0)), 0.01);
}

TEST_F(CliTest, IkLeavesEveryBoneOutsideTheChainAsTheOtherTasksPutIt) {
  live_ok({"run", "-q", "--tasks", ik_fixture("reach_right_hand.json"), "--duration", "2", "--fps",
           "30", "--dump-poses", "with.csv", "-o", "with"});
  live_ok({"run", "-q", "--tasks", ik_fixture("without_ik.json"), "--duration", "2", "--fps", "30",
           "--dump-poses", "without.csv", "-o", "without"});
  const PoseTable with = read_poses(work() / "with.csv");
  const PoseTable without = read_poses(work() / "without.csv");
  ASSERT_EQ(with.rows.size(), without.rows.size());
  size_t compared = 0, moved = 0;
  for (const PoseRow& row : without.rows) {
    const PoseRow& other = with.at(row.frame, row.bone);
    if (in_right_arm(row.bone)) {
      if (glm::length(other.p - row.p) > 0.01) ++moved;
      continue;
    }
    EXPECT_TRUE(same_rotation(other.q, row.q)) << row.bone << " frame " << row.frame;
    EXPECT_TRUE(same_position(other.p, row.p)) << row.bone << " frame " << row.frame;
    ++compared;
  }
  EXPECT_EQ(compared, 61u * 17u);  // 61 frames of the 17 bones outside the right arm
  EXPECT_GT(moved, 61u);           // and the arm did move
}

TEST_F(CliTest, IkOutOfReachStretchesSettlesAndSaysHowFarItStays) {
  const ProcessResult result =
      live({"run", "-q", "--tasks", ik_fixture("out_of_reach.json"), "--duration", "3", "--fps",
            "30", "--dump-poses", "poses.csv", "-o", "out"});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  const PoseTable poses = read_poses(work() / "poses.csv");
  const glm::dvec3 goal(-2.0, 2.5, 1.0);  // out_of_reach.json
  // The log says so when it happens and when the task ends (here at shutdown), not every frame.
  const std::vector<std::string> lines = lines_of(result.stderr_text);
  ASSERT_GE(lines.size(), 2u) << result.stderr_text;
  EXPECT_LE(lines.size(), 4u) << result.stderr_text;
  EXPECT_TRUE(contains(lines.front(), "warning: ik task 'far': the goal is out of reach, "))
      << lines.front();
  const std::string& last = lines.back();
  const std::string prefix = "warning: ik task 'far' ended ";
  ASSERT_EQ(last.rfind(prefix, 0), 0u) << last;
  const double said =
      parse_double(last.substr(prefix.size(), last.find(' ', prefix.size()) - prefix.size()));
  // What it says is what the poses show, to its 3 decimals.
  const glm::dvec3 hand = poses.at(90, "RightHand").p;
  EXPECT_NEAR(said, glm::length(hand - goal), 0.0005 + 1e-5);
  // No nearer than the straight chain comes: the goal is 2.4736 m from the chain's root joint
  // (RightShoulder at (-0.04, 1.37, 0)) and the chain is 0.14 + 0.28 + 0.25 = 0.67 m long.
  EXPECT_GE(glm::length(hand - goal), 2.4736 - 0.67 - 1e-4);
  // Stretched: the arm and forearm (0.28 + 0.25 m) lie straight, the elbow unbent.
  EXPECT_NEAR(glm::length(hand - poses.at(90, "RightArm").p), 0.53, 1e-4);
  // Settled within the first second: from then on no frame moves the hand.
  for (long frame = 31; frame <= 90; ++frame) {
    EXPECT_TRUE(same_position(poses.at(frame, "RightHand").p, poses.at(frame - 1, "RightHand").p))
        << "frame " << frame;
  }
}

// The timeline carries the same word (live.host.task-status/1): beside the task in the summary,
// timeline.json and the SVG's bar, the distance it ended at.
TEST_F(CliTest, IkOutOfReachShowsTheDistanceLeftOnTheTimeline) {
  const ProcessResult result = live(
      {"run", "-q", "--tasks", ik_fixture("out_of_reach.json"), "--duration", "3", "-o", "out"});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  const std::string last = lines_of(result.stderr_text).back();
  const std::string prefix = "warning: ik task 'far' ended ";
  ASSERT_EQ(last.rfind(prefix, 0), 0u) << last;
  const std::string metres =
      last.substr(prefix.size(), last.find(' ', prefix.size()) - prefix.size());
  const std::string status = "ended " + metres + " m from its goal";
  const nlohmann::json timeline = read_json(work() / "out" / "timeline.json");
  ASSERT_EQ(timeline["tasks"].size(), 1u);
  EXPECT_EQ(timeline["tasks"][0]["status"], status);
  EXPECT_TRUE(contains(read_file(work() / "out" / "summary.txt"), "    status: " + status));
  EXPECT_TRUE(contains(read_file(work() / "out" / "timeline.svg"), "far (ik): " + status));
}

// A reachable goal says so once it is reached, and nothing about a distance.
TEST_F(CliTest, IkReachedGoalSaysSoOnTheTimeline) {
  live_ok({"run", "-q", "--tasks", ik_fixture("reach_right_hand.json"), "--duration", "2", "-o",
           "out"});
  const nlohmann::json timeline = read_json(work() / "out" / "timeline.json");
  ASSERT_EQ(timeline["tasks"].size(), 3u);
  EXPECT_EQ(timeline["tasks"][2]["id"], "reach");
  EXPECT_EQ(timeline["tasks"][2]["status"], "goal reached");
  EXPECT_FALSE(timeline["tasks"][0].contains("status"));  // a pose task says nothing
}

// A Catmull-Rom curve through the points, spread evenly over u, written out here from its
// definition rather than taken from the plugin.
glm::dvec3 catmull_rom(const std::vector<glm::dvec3>& p, double u) {
  const double s = u * (p.size() - 1);
  const size_t k = std::min(static_cast<size_t>(s), p.size() - 2);
  const double t = s - k;
  auto tangent = [&](size_t i) {
    if (i == 0) return p[1] - p[0];
    if (i == p.size() - 1) return p[i] - p[i - 1];
    return 0.5 * (p[i + 1] - p[i - 1]);
  };
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * p[k] + (t3 - 2 * t2 + t) * tangent(k) +
         (-2 * t3 + 3 * t2) * p[k + 1] + (t3 - t2) * tangent(k + 1);
}

TEST_F(CliTest, IkRightHandFollowsAPathThroughItsPoints) {
  live_ok({"run", "-q", "--tasks", ik_fixture("path_right_hand.json"), "--duration", "3", "--fps",
           "30", "--dump-poses", "poses.csv", "-o", "out"});
  const PoseTable poses = read_poses(work() / "poses.csv");
  // The points of path_right_hand.json, reached at u = 0, 0.5, 1 (frames 0, 45, 90).
  const std::vector<glm::dvec3> points = {
      {-0.30, 1.20, 0.40}, {-0.15, 1.35, 0.42}, {-0.35, 1.45, 0.35}};
  // The task ends at 3 s, frame 90, where it stops driving the arm: frames 0 to 89, u = f / 90.
  for (long frame = 0; frame < 90; ++frame) {
    const glm::dvec3 expected = catmull_rom(points, frame / 90.0);
    EXPECT_LE(glm::length(poses.at(frame, "RightHand").p - expected), kThreshold)
        << "frame " << frame;
  }
  EXPECT_LE(glm::length(poses.at(0, "RightHand").p - points[0]), kThreshold);
  EXPECT_LE(glm::length(poses.at(45, "RightHand").p - points[1]), kThreshold);
}

TEST_F(CliTest, IkTwoBoneReachesAboveASceneObjectWithTheElbowDown) {
  live_ok({"run", "-q", "--scene", ik_fixture("scene_cup.json"), "--tasks",
           ik_fixture("reach_cup.json"), "--duration", "1", "--fps", "30", "--dump-poses",
           "poses.csv", "-o", "out"});
  const PoseTable poses = read_poses(work() / "poses.csv");
  // The cup at (-0.3, 1.1, 0.4) turned 90 degrees about Y: its frame's +X, the goal_offset's
  // direction, is the world's -Z, so the goal is (-0.3, 1.1, 0.35).
  const glm::dvec3 goal(-0.3, 1.1, 0.35);
  for (long frame = 0; frame <= 30; ++frame) {
    const glm::dvec3 shoulder = poses.at(frame, "RightArm").p;
    const glm::dvec3 elbow = poses.at(frame, "RightForeArm").p;
    const glm::dvec3 wrist = poses.at(frame, "RightHand").p;
    EXPECT_LE(glm::length(wrist - goal), kThreshold) << "frame " << frame;
    // The pole [0, -1, 0]: the elbow hangs below the line from the shoulder to the wrist.
    EXPECT_LT(elbow.y, 0.5 * (shoulder.y + wrist.y)) << "frame " << frame;
  }
}

// A scene object that moves (a "path" in the scene file) is read by the IK every frame: the
// wrist is on the ball at every frame, wherever the looping path has taken it.
TEST_F(CliTest, IkFollowsASceneObjectThatMovesAlongItsPath) {
  live_ok({"run", "-q", "--scene", ik_fixture("scene_moving_ball.json"), "--tasks",
           ik_fixture("follow_ball.json"), "--duration", "5", "--fps", "30", "--dump-poses",
           "poses.csv", "-o", "out"});
  const PoseTable poses = read_poses(work() / "poses.csv");
  // The path of scene_moving_ball.json, linear between its keys, looping every 2 s.
  const glm::dvec3 keys[3] = {{-0.25, 1.15, 0.38}, {-0.1, 1.3, 0.4}, {-0.35, 1.0, 0.3}};
  const auto ball = [&](double t) {
    t = std::fmod(t, 2.0);
    return t < 1.0 ? glm::mix(keys[0], keys[1], t) : glm::mix(keys[1], keys[2], t - 1.0);
  };
  double travelled = 0.0, ball_travelled = 0.0;
  for (long frame = 0; frame <= 150; ++frame) {
    const glm::dvec3 wrist = poses.at(frame, "RightHand").p;
    EXPECT_LE(glm::length(wrist - ball(frame / 30.0)), kThreshold) << "frame " << frame;
    if (frame == 0) continue;
    travelled += glm::length(wrist - poses.at(frame - 1, "RightHand").p);
    ball_travelled += glm::length(ball(frame / 30.0) - ball((frame - 1) / 30.0));
  }
  // The wrist went the ball's way, 2.5 loops of it (1.8 m), not just near its start.
  EXPECT_GT(ball_travelled, 1.7);
  EXPECT_NEAR(travelled, ball_travelled, 0.02);
}

TEST_F(CliTest, SceneObjectPathErrorsNameTheKey) {
  struct Case {
    std::string objects;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {R"({"name": "ball", "path": []})", "objects[0].path: expected an array of 1 to 100000"},
      {R"({"name": "ball", "path": [{"time": 1, "position": [0, 1, 0]}, {"time": 1, "position": [0, 1, 1]}]})",
       "objects[0].path[1].time: expected a time after the previous key's, found 1"},
      {R"({"name": "ball", "path": [{"time": 0}]})",
       "objects[0].path[0]: a key needs a \"time\" and a \"position\""},
      {R"({"name": "ball", "path": [{"time": 0, "position": [0, 1]}]})",
       "objects[0].path[0].position: expected an array of 3 numbers"},
      {R"({"name": "ball", "position": [0, 1, 0], "path": [{"time": 0, "position": [0, 1, 0]}]})",
       "objects[0].path: an object has either a \"position\" or a \"path\", not both"},
      {R"({"name": "ball", "path": [{"time": 0, "position": [0, 1, 0]}], "path_loop": true})",
       "objects[0].path_loop: a loop needs a \"path\" of at least two keys"},
      {R"({"name": "ball", "path": [{"time": -1, "position": [0, 1, 0]}]})",
       "objects[0].path[0].time: expected a number in [0, 86400]"},
  };
  for (const Case& c : cases) {
    const fs::path scene = work() / "bad_path_scene.json";
    write_file(
        scene,
        R"({"characters": [{"name": "humanoid", "model": "builtin:humanoid"}], "objects": [)" +
            c.objects + "]}");
    const ProcessResult result =
        live({"run", "-q", "--scene", scene, "--tasks", ik_fixture("follow_ball.json"),
              "--duration", "1", "-o", "out"});
    EXPECT_NE(result.exit_code, 0) << c.objects;
    EXPECT_TRUE(contains(result.stderr_text, "bad_path_scene.json")) << result.stderr_text;
    EXPECT_TRUE(contains(result.stderr_text, c.expected))
        << "expected: " << c.expected << "\ngot: " << result.stderr_text;
    EXPECT_FALSE(fs::exists(work() / "out" / "poses.csv"));
  }
}

using live::test::ik::solver_limit;

TEST_F(CliTest, IkKeepsEveryChainBoneWithinTheHumanoidsJointLimitsAtEveryFrame) {
  const std::shared_ptr<Character> humanoid = make_humanoid_character();
  const Skeleton& skeleton = *humanoid->skeleton;
  size_t checked = 0, limited = 0;
  for (const char* fixture :
       {"reach_right_hand.json", "out_of_reach.json", "path_right_hand.json"}) {
    SCOPED_TRACE(fixture);
    live_ok({"run", "-q", "--tasks", ik_fixture(fixture), "--duration", "3", "--fps", "30",
             "--dump-poses", "poses.csv", "-o", "out"});
    const PoseTable poses = read_poses(work() / "poses.csv");
    for (const PoseRow& row : poses.rows) {
      if (!in_right_arm(row.bone)) continue;
      const std::optional<uint32_t> found = skeleton.find_bone(row.bone);
      ASSERT_TRUE(found.has_value()) << row.bone;
      const uint32_t bone = *found;
      const live_quat& rest = skeleton.rest_rotations()[bone];
      const glm::dquat delta =
          glm::conjugate(glm::dquat(rest.w, rest.x, rest.y, rest.z)) * glm::normalize(row.q);
      const live::ik::JointLimit limit = solver_limit(humanoid->bone_properties[bone].limit);
      // The CSV's floats hold an angle to about 1e-6 rad.
      EXPECT_TRUE(live::ik::within_limit(limit, delta, 1e-5)) << row.bone << " frame " << row.frame;
      ++checked;
      limited += limit.kind != live::ik::JointLimit::Kind::none ? 1 : 0;
    }
  }
  EXPECT_EQ(checked, 3u * 91u * 4u);
  EXPECT_EQ(limited, checked) << "every bone of the humanoid's right arm has a limit";
}

struct BadIkFile {
  std::string fixture;
  std::string where;  // after "tasks[1]."
  std::vector<std::string> says;
};

void PrintTo(const BadIkFile& bad, std::ostream* out) {
  *out << bad.fixture;
}

class BadIkParameters : public CliTest, public ::testing::WithParamInterface<BadIkFile> {};

TEST_P(BadIkParameters, AreRefusedWithOneMessageNamingTheParameter) {
  const BadIkFile& bad = GetParam();
  const fs::path file = ik_fixture(bad.fixture);
  const ProcessResult result =
      live({"run", "--tasks", file, "--duration", "1", "--dump-poses", "p.csv", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stderr_text);
  ASSERT_EQ(lines.size(), 1u) << result.stderr_text;
  const std::string expected = "error: " + file.string() + ": tasks[1]." + bad.where;
  EXPECT_EQ(lines.front().rfind(expected, 0), 0u)
      << "expected the message to start with\n  " << expected << "\nfound\n  " << lines.front();
  for (const std::string& part : bad.says)
    EXPECT_TRUE(contains(lines.front(), part))
        << "expected \"" << part << "\" in\n  " << lines.front();
  EXPECT_EQ(tree(work()), std::vector<std::string>{}) << "nothing may be written";
}

INSTANTIATE_TEST_SUITE_P(
    Ik, BadIkParameters,
    ::testing::Values(
        BadIkFile{"bad_chain_not_a_line.json",
                  "params.chain: ",
                  {"parent-child line", "'RightHand' (entry 2) is not a child of 'RightArm'"}},
        BadIkFile{"bad_chain_ends_not_a_line.json",
                  "params.chain: ",
                  {"two bones name the chain's ends", "'LeftHand' is not below 'RightArm'"}},
        BadIkFile{"bad_chain_unknown_bone.json",
                  "params.chain: ",
                  {"chain[1]: expected a bone of the character, found \"RightForArm\""}},
        BadIkFile{"bad_chain_not_in_bones.json",
                  "params.chain: ",
                  {"'RightForeArm' is not among the task's bones"}},
        BadIkFile{"bad_chain_group_not_a_line.json",
                  "params.chain: ",
                  {"the group 'arms': expected a parent-child line"}},
        BadIkFile{"bad_threshold_zero.json", "params.threshold: ", {"above 0 m, found 0"}},
        BadIkFile{"bad_threshold_negative.json",
                  "params.threshold: ",
                  {"expected a value in [0, 10] m, found -0.01"}},
        BadIkFile{"bad_empty_path.json",
                  "params.goal: ",
                  {"expected a goal", "path", "an empty path is no path"}},
        BadIkFile{"bad_path_open_end.json", "params.path: ", {"the task needs an end"}},
        BadIkFile{"bad_two_goals.json", "params.path: ", {"expected one goal, found more"}},
        BadIkFile{"bad_unknown_object.json",
                  "params.goal_object: ",
                  {"expected an object of the scene, found \"teapot\""}},
        BadIkFile{"bad_two_bone_chain.json",
                  "params.chain: ",
                  {"the two_bone solver takes 2 or 3 bones", "found 4"}},
        BadIkFile{"bad_no_chain.json", "params: ", {"expected a value for \"chain\""}}),
    [](const auto& info) {
      std::string name = info.param.fixture.substr(0, info.param.fixture.find('.'));
      name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
      return name;
    });

TEST_F(CliTest, IkPluginPassesTheValidator) {
  const ProcessResult result =
      live({"plugin", "validate", (plugin_dir() / "ik.so").string(), "--verbose"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stdout_text);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("PASSED: ", 0), 0u) << result.stdout_text;
  EXPECT_FALSE(contains(result.stdout_text, "  FAIL ")) << result.stdout_text;
}

}  // namespace
}  // namespace live::test::cli
