// The playback plugin as a user runs it: `live run` with the scene and task files of
// tests/data/playback, reading the pose CSV it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cli_test.hpp"

namespace live::test::cli {
namespace {

fs::path playback_data(const std::string& name) {
  return data_dir() / "playback" / name;
}

class PlaybackCli : public CliTest {
 protected:
  // Runs `live run` on a scene and a task file; returns the poses it wrote.
  // Without the idle: these runs compare clips, on characters whose libraries (so idles) differ.
  PoseTable run(const std::string& scene, const std::string& tasks, double duration) {
    const fs::path csv = work() / (tasks + ".csv");
    live_ok({"run", "--scene", playback_data(scene).string(), "--tasks",
             playback_data(tasks).string(), "--duration", std::to_string(duration), "--fps", "30",
             "--output", (work() / "out").string(), "--dump-poses", csv.string(), "--no-idle"});
    return read_poses(csv);
  }
};

std::vector<std::string> bones_of(const PoseTable& table) {
  std::vector<std::string> bones;
  for (const PoseRow& row : table.rows) {
    if (row.frame != 0) break;
    bones.push_back(row.bone);
  }
  return bones;
}

// The largest rotation of any bone between frames `a` and `b`, degrees.
double largest_change(const PoseTable& table, const std::vector<std::string>& bones, long a, long b,
                      const std::string& character) {
  double largest = 0.0;
  for (const std::string& bone : bones) {
    largest = std::max(
        largest, degrees_between(table.at(a, bone, character).q, table.at(b, bone, character).q));
  }
  return largest;
}

TEST_F(PlaybackCli, ParameterErrorsAreRefusedNamingTheParameter) {
  const std::pair<const char*, const char*> cases[] = {
      {"bad_unknown_clip.json",
       "tasks[0].params.clip: MCM 'playback' refused: expected a clip of character \"fox\" "
       "(\"Survey\", \"Walk\", \"Run\"), found \"Trot\""},
      {"bad_negative_init_time.json",
       "tasks[0].params.init_time: expected a value in [0, 60] s, found -0.5"},
      {"bad_speed_zero.json",
       "tasks[0].params.speed: MCM 'playback' refused: expected a speed other than 0"},
      {"bad_heading_object.json",
       "tasks[0].params.heading_object: MCM 'playback' refused: expected an object of the scene "
       "(\"red box\"), found \"blue box\""}};
  for (const auto& [file, message] : cases) {
    SCOPED_TRACE(file);
    const ProcessResult result =
        live({"run", "--scene", playback_data("fox.scene.json").string(), "--tasks",
              playback_data(file).string(), "--output", (work() / "out").string()});
    EXPECT_EQ(result.exit_code, 1) << result.describe();
    EXPECT_NE(result.stderr_text.find(message), std::string::npos) << result.describe();
    EXPECT_FALSE(fs::exists(work() / "out" / "summary.txt"));
  }
}

TEST_F(PlaybackCli, TheValidatorPassesThePlugin) {
  const ProcessResult result =
      live({"plugin", "validate", (plugin_dir() / "playback.so").string(), "--verbose"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  EXPECT_NE(result.stdout_text.find("PASS playback: parameter heading_object"), std::string::npos)
      << result.describe();
  EXPECT_EQ(lines_of(result.stdout_text).back().rfind("PASSED: ", 0), 0u) << result.describe();
}

TEST_F(PlaybackCli, InitTimeStartsWithoutAJumpAndThenFollowsTheClip) {
  // Survey plays from 0 s; at 1 s (frame 30) a high-priority Walk starts over every bone, with an
  // init time of 0.5 s in one run and none in the other.
  const PoseTable smooth = run("fox.scene.json", "fox_init_time.json", 2.5);
  const PoseTable abrupt = run("fox.scene.json", "fox_no_init_time.json", 2.5);
  const std::vector<std::string> bones = bones_of(smooth);
  ASSERT_EQ(bones.size(), 24u);
  double survey_step = 0.0;  // Survey's own largest step per frame
  for (long f = 1; f < 30; ++f)
    survey_step = std::max(survey_step, largest_change(smooth, bones, f - 1, f, "fox"));
  double walk_step = 0.0;  // Walk's own, once it plays alone
  for (long f = 47; f < 75; ++f)
    walk_step = std::max(walk_step, largest_change(smooth, bones, f - 1, f, "fox"));
  // START is frame 30: with the init time it moves no more than the motions themselves do.
  for (long f = 30; f <= 46; ++f) {
    EXPECT_LE(largest_change(smooth, bones, f - 1, f, "fox"), std::max(survey_step, walk_step))
        << "frame " << f;
  }
  // At START the transition begins at the current pose, the previous frame's: no jump at all.
  for (const std::string& bone : bones) {
    EXPECT_TRUE(same_rotation(smooth.at(30, bone, "fox").q, smooth.at(29, bone, "fox").q)) << bone;
  }
  // Without it the pose changes at once to the walk's (by 43 degrees somewhere).
  EXPECT_GT(largest_change(abrupt, bones, 29, 30, "fox"), 10.0);
  // From 1.5 s (frame 45) on, the pose is the clip's.
  for (long f = 45; f <= 75; ++f) {
    for (const std::string& bone : bones) {
      EXPECT_TRUE(same_rotation(smooth.at(f, bone, "fox").q, abrupt.at(f, bone, "fox").q))
          << "frame " << f << " " << bone;
    }
  }
}

TEST_F(PlaybackCli, AfterStandbyTheWalkContinuesWhereItsTimeSays) {
  // A high-priority pose task holds every bone from 1 s to 2 s: the walk is in STANDBY, its time
  // running on; after 2 s its pose is the walk's at that time, as in a run without the hold.
  const PoseTable held = run("fox.scene.json", "fox_standby.json", 3.0);
  const PoseTable alone = run("fox.scene.json", "fox_walk.json", 3.0);
  const std::vector<std::string> bones = bones_of(held);
  double held_apart = 0.0;  // at 1.5 s the hold has the bones, not the walk
  for (const std::string& bone : bones) {
    held_apart = std::max(held_apart,
                          degrees_between(held.at(45, bone, "fox").q, alone.at(45, bone, "fox").q));
  }
  EXPECT_GT(held_apart, 1.0);
  for (long f : {0L, 20L, 62L, 70L, 89L}) {
    for (const std::string& bone : bones) {
      EXPECT_TRUE(same_rotation(held.at(f, bone, "fox").q, alone.at(f, bone, "fox").q))
          << "frame " << f << " " << bone;
    }
  }
}

// The root's horizontal travel from frame 0 to `frame`.
glm::dvec3 travel(const PoseTable& table, long frame, const std::string& root,
                  const std::string& character) {
  glm::dvec3 d = table.at(frame, root, character).p - table.at(0, root, character).p;
  d.y = 0.0;
  return d;
}

TEST_F(PlaybackCli, RootMotionTravelsAlongTheHeadingAndAccumulatesOverCycles) {
  // cmu_131_01_walk played at speed 2: a cycle (its key span, 8.274967 s, plus the closing frame
  // of 1/120 s: 8.283300 s) takes 4.141650 task seconds. Its per-cycle travel is 4.6005 m: the
  // horizontal distance between the file's first and last Hips positions, (5.2300, -33.8986) and
  // (2.2348, 11.9624) at the guessed 0.1 m per unit, times 8.283300 / 8.274967.
  const PoseTable table = run("walker.scene.json", "walker_heading.json", 8.5);
  const double per_cycle = 4.6005;
  for (int cycles : {1, 2}) {
    // The frames nearest whole cycles: 4.14165 s is frame 124.25, 8.2833 s frame 248.5.
    const long frame = std::lround(cycles * 4.14165 * 30.0);
    const glm::dvec3 d = travel(table, frame, "Hips", "walker");
    EXPECT_NEAR(std::atan2(d.x, d.z) * 180.0 / 3.14159265358979, 90.0, 1.0) << cycles;
    // Within the distance of a frame (0.6 m/s * 2 / 30) of N cycles.
    EXPECT_NEAR(glm::length(d), cycles * per_cycle, 0.05) << cycles;
  }
}

TEST_F(PlaybackCli, RootMotionWalksTowardsTheHeadingObject) {
  const PoseTable table = run("walker.scene.json", "walker_heading_object.json", 8.5);
  // The red box stands at (10.5, 0.1, 6.6); the character starts where frame 0 has its root.
  const glm::dvec3 start = table.at(0, "Hips", "walker").p;
  const double expected = std::atan2(10.5 - start.x, 6.6 - start.z) * 180.0 / 3.14159265358979;
  const glm::dvec3 d = travel(table, std::lround(2 * 4.14165 * 30.0), "Hips", "walker");
  EXPECT_NEAR(std::atan2(d.x, d.z) * 180.0 / 3.14159265358979, expected, 1.0);
}

TEST_F(PlaybackCli, ClipBonesTheCharacterLacksAreReportedOnceAtStart) {
  const ProcessResult result = live_ok(
      {"run", "--scene", playback_data("humanoid_makehuman.scene.json").string(), "--tasks",
       playback_data("humanoid_makehuman.json").string(), "--output", (work() / "out").string()});
  int reports = 0;
  for (const std::string& line : lines_of(result.stderr_text)) {
    if (line.rfind("warning: playback task \"walk\": clip \"makehuman_walk1\" animates bones that "
                   "character \"humanoid\" does not have, so they are not played: Root, Spine1,",
                   0) == 0) {
      ++reports;
      EXPECT_NE(line.find(", __Jaw, "), std::string::npos) << line;
    }
  }
  EXPECT_EQ(reports, 1) << result.describe();
}

// `clip` may name a file and a clip in it, instead of a library clip: the file's clips join the
// library, and the run is the one the library clip gives.
TEST_F(PlaybackCli, AClipGivenAsAFileAndANamePlaysLikeTheLibrarysOwn) {
  // The fox's own Walk (its model's animation) and the same one named by file: one library clip.
  const PoseTable own = run("fox.scene.json", "fox_walk.json", 3.0);
  const PoseTable named = run("fox.scene.json", "fox_walk_from_file.json", 3.0);
  ASSERT_EQ(own.rows.size(), named.rows.size());
  for (size_t i = 0; i < own.rows.size(); ++i) {
    EXPECT_TRUE(same_rotation(own.rows[i].q, named.rows[i].q)) << own.rows[i].bone;
    EXPECT_TRUE(same_position(own.rows[i].p, named.rows[i].p)) << own.rows[i].bone;
  }
  // A file the scene never loaded: its first clip, on the built-in humanoid of the default scene.
  const fs::path csv = work() / "file.csv";
  live_ok({"run", "--tasks", playback_data("humanoid_makehuman_from_file.json").string(),
           "--duration", "1", "--dump-poses", csv.string(), "-o", (work() / "out").string(),
           "--no-idle"});
  const PoseTable from_file = read_poses(csv);
  const PoseTable from_scene = run("humanoid_makehuman.scene.json", "humanoid_makehuman.json", 1.0);
  ASSERT_EQ(from_file.rows.size(), from_scene.rows.size());
  for (size_t i = 0; i < from_file.rows.size(); ++i)
    EXPECT_TRUE(same_rotation(from_file.rows[i].q, from_scene.rows[i].q)) << from_file.rows[i].bone;
}

TEST_F(PlaybackCli, AClipFileThatLacksTheClipOrIsMissingIsRefusedNamingIt) {
  const ProcessResult unknown =
      live({"run", "--scene", playback_data("fox.scene.json").string(), "--tasks",
            playback_data("bad_clip_file_no_such_clip.json").string(), "-o", "out"});
  EXPECT_EQ(unknown.exit_code, 1) << unknown.describe();
  EXPECT_NE(unknown.stderr_text.find(
                "bad_clip_file_no_such_clip.json: tasks[0].params.clip: ../gltf/Fox.glb has no "
                "clip named \"Jump\"; it has: Survey, Walk, Run"),
            std::string::npos)
      << unknown.stderr_text;
  const ProcessResult missing =
      live({"run", "--tasks", playback_data("bad_clip_file_missing.json").string(), "-o", "out"});
  EXPECT_EQ(missing.exit_code, 1) << missing.describe();
  EXPECT_NE(missing.stderr_text.find("bad_clip_file_missing.json: tasks[0].params.clip: "),
            std::string::npos)
      << missing.stderr_text;
  EXPECT_NE(missing.stderr_text.find("no_such_walk.bvh"), std::string::npos) << missing.stderr_text;
  EXPECT_FALSE(fs::exists(work() / "out"));
}

}  // namespace
}  // namespace live::test::cli
