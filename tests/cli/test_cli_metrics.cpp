// The motion report of `live run` (metrics.json, summary.txt's Motion section) and `live metrics`
// on real runs: feet held by pose tasks do not slide, a root gliding under held legs slides by
// the distance its clip travels, a hand-over without a fade jumps where one with fades does not,
// the default demo's contacts are those an independent count finds in its poses and its planted
// feet stay within a centimetre or so, a pose dump gives the run's report byte for byte, and every
// malformed dump is refused with its file, line and column.
#include <algorithm>

#include "cli_test.hpp"

namespace live::test::cli {
namespace {

fs::path metrics_fixture(const std::string& name) {
  return data_dir() / "metrics" / name;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

nlohmann::json character_report(const nlohmann::json& report, const std::string& name) {
  for (const nlohmann::json& c : report["characters"])
    if (c["name"] == name) return c;
  ADD_FAILURE() << "no character " << name << " in " << report.dump().substr(0, 200);
  return nlohmann::json::object();
}

nlohmann::json bone_motion(const nlohmann::json& character, const std::string& bone) {
  for (const nlohmann::json& b : character["angular_speed"]["bones"])
    if (b["bone"] == bone) return b;
  ADD_FAILURE() << "no angular speed for " << bone;
  return nlohmann::json::object();
}

// A contact as this test finds it in poses.csv, independently of the report: a joint within
// 2 cm of its height on frame 0 on consecutive frames spanning 0.1 s or more; the largest
// horizontal distance from where it began.
struct Contact {
  std::string bone;
  long first = 0, last = 0;
  double slide = 0.0;
};

std::vector<Contact> contacts_in(const PoseTable& poses, double fps) {
  std::vector<Contact> found;
  for (const char* bone : {"LeftFoot", "LeftToe", "RightFoot", "RightToe"}) {
    const double standing = poses.at(0, bone).p.y;
    auto planted = [&](long f) { return std::fabs(poses.at(f, bone).p.y - standing) <= 0.02; };
    for (long f = 0; f <= poses.last_frame();) {
      if (!planted(f)) {
        ++f;
        continue;
      }
      long g = f;
      while (g + 1 <= poses.last_frame() && planted(g + 1))
        ++g;
      if ((g - f) / fps >= 0.1 - 1e-6) {
        Contact contact{bone, f, g, 0.0};
        const glm::dvec3 origin = poses.at(f, bone).p;
        for (long k = f; k <= g; ++k) {
          const glm::dvec3 p = poses.at(k, bone).p;
          contact.slide = std::max(contact.slide, std::hypot(p.x - origin.x, p.z - origin.z));
        }
        found.push_back(contact);
      }
      f = g + 1;
    }
  }
  return found;
}

TEST_F(CliTest, FeetHeldByPoseTasksDoNotSlide) {
  // Knees bent and feet flat, held from the first frame; the root stands still.
  live_ok({"run", "-q", "--tasks", metrics_fixture("planted.json"), "--duration", "3"});
  const nlohmann::json report = read_json(work() / "live-output/metrics.json");
  EXPECT_EQ(report["schema"], "live.motion-report/1");
  EXPECT_EQ(report["fps"], 30.0);
  const nlohmann::json humanoid = character_report(report, "humanoid");
  EXPECT_EQ(humanoid["frames"], 91);
  const nlohmann::json feet = humanoid["feet"];
  EXPECT_EQ(feet["standing_reference"], "first_frame");
  const PoseTable poses = read_poses(work() / "live-output/poses.csv");
  for (const nlohmann::json& joint : feet["joints"])
    EXPECT_NEAR(joint["standing_height_m"].get<double>(),
                poses.at(0, joint["bone"].get<std::string>()).p.y, 1e-6)
        << joint.dump();
  ASSERT_EQ(feet["contacts"].size(), 4u) << feet.dump(1);
  for (const nlohmann::json& contact : feet["contacts"]) {
    EXPECT_EQ(contact["from_s"], 0.0);
    EXPECT_EQ(contact["to_s"], 3.0);
    EXPECT_EQ(contact["frames"], 91);
    EXPECT_EQ(contact["slide_m"], 0.0) << contact.dump();
    EXPECT_EQ(contact["path_m"], 0.0);
  }
  for (const char* kind : {"toe", "heel"}) {
    EXPECT_EQ(feet["slide"][kind]["contacts"], 2);
    EXPECT_EQ(feet["slide"][kind]["median_m"], 0.0);
    EXPECT_EQ(feet["slide"][kind]["max_m"], 0.0);
  }
  EXPECT_EQ(humanoid["ground"]["deepest_foot_joint"]["below_standing_m"], 0.0);
  EXPECT_TRUE(humanoid["joint_limits"].empty()) << humanoid["joint_limits"].dump();
  // The summary says the same in words.
  const std::string summary = read_file(work() / "live-output/summary.txt");
  EXPECT_TRUE(contains(summary,
                       "foot slide per contact: toe 2 contacts, median 0.0 cm, max 0.0 "
                       "cm; heel 2 contacts, median 0.0 cm, max 0.0 cm"))
      << summary;
}

TEST_F(CliTest, ARootGlidingUnderHeldLegsSlidesByTheDistanceItsClipTravels) {
  // slide.gltf moves the hips from (0, 0.95, 0) to (0, 0.95, 1.5) in 2 s; the legs are held at
  // rest: every foot joint slides 1.5 m along +Z, in a straight line.
  live_ok({"run", "-q", "--scene", metrics_fixture("slide.scene.json"), "--tasks",
           metrics_fixture("slide.json"), "--duration", "3"});
  const PoseTable poses = read_poses(work() / "live-output/poses.csv");
  EXPECT_TRUE(same_position(poses.at(0, "Hips").p, {1, 0.95, -2}));
  EXPECT_TRUE(same_position(poses.at(90, "Hips").p, {1, 0.95, -0.5}));
  const nlohmann::json feet =
      character_report(read_json(work() / "live-output/metrics.json"), "humanoid")["feet"];
  ASSERT_EQ(feet["contacts"].size(), 4u) << feet.dump(1);
  for (const nlohmann::json& contact : feet["contacts"]) {
    EXPECT_NEAR(contact["slide_m"].get<double>(), 1.5, 1e-5) << contact.dump();
    EXPECT_NEAR(contact["path_m"].get<double>(), 1.5, 1e-5) << contact.dump();
  }
  EXPECT_NEAR(feet["slide"]["toe"]["median_m"].get<double>(), 1.5, 1e-5);
  EXPECT_NEAR(feet["slide"]["heel"]["max_m"].get<double>(), 1.5, 1e-5);
  EXPECT_NEAR(feet["worst_contact"]["slide_m"].get<double>(), 1.5, 1e-5);
}

TEST_F(CliTest, AHandOverWithoutAFadeJumpsWhereOneWithFadesDoesNot) {
  // planted.json's wave turns the right arm 60 degrees about Z between 0.5 and 2.5 s with fades
  // of 0.5 s: a smoothstep, whose angular speed peaks at 1.5 * 60 / 0.5 = 180 deg/s and changes
  // by less than 50 deg/s a frame. The same wave without fades turns 60 degrees in one frame:
  // 1800 deg/s at 30 fps, from and back to stillness, at its start and its end. Both without the
  // host's idle, so that the arm turns from and back to its rest rotation, the figures' origin.
  live_ok({"run", "-q", "--tasks", metrics_fixture("planted.json"), "--duration", "3"});
  const nlohmann::json faded = bone_motion(
      character_report(read_json(work() / "live-output/metrics.json"), "humanoid"), "RightArm");
  EXPECT_NEAR(faded["max_speed_deg_s"].get<double>(), 180.0, 5.0) << faded.dump();
  EXPECT_LT(faded["max_jump_deg_s"].get<double>(), 50.0) << faded.dump();
  EXPECT_EQ(faded["at_boundaries"]["jump_task"], "wave");
  EXPECT_LT(faded["at_boundaries"]["jump_deg_s"].get<double>(), 50.0);

  write_file(work() / "hard.json", R"({ "idle": false, "tasks": [
    { "id": "wave", "mcm": "pose", "bones": ["RightArm"], "start": 0.5, "end": 2.5,
      "params": { "euler_deg": [0, 0, 60] } } ] })");
  live_ok({"run", "-q", "--tasks", "hard.json", "--duration", "3", "-o", "hard"});
  const nlohmann::json character =
      character_report(read_json(work() / "hard/metrics.json"), "humanoid");
  const nlohmann::json hard = bone_motion(character, "RightArm");
  EXPECT_NEAR(hard["max_speed_deg_s"].get<double>(), 1800.0, 0.5) << hard.dump();
  EXPECT_NEAR(hard["max_jump_deg_s"].get<double>(), 1800.0, 0.5);
  EXPECT_EQ(hard["at_boundaries"]["jump_task"], "wave");
  EXPECT_EQ(hard["at_boundaries"]["jump_event"], "start");
  EXPECT_EQ(hard["at_boundaries"]["jump_time_s"], 0.5);
  EXPECT_NEAR(hard["at_boundaries"]["jump_deg_s"].get<double>(), 1800.0, 0.5);
  const nlohmann::json worst = character["angular_speed"]["at_boundaries"]["max_jump"];
  EXPECT_EQ(worst["bone"], "RightArm");
  EXPECT_EQ(worst["task"], "wave");
  EXPECT_NEAR(worst["jump_deg_s"].get<double>(), 1800.0, 0.5);
}

TEST_F(CliTest, TheDefaultDemosFeetStayWhereTheyLand) {
  // The demo's walk runs under a plant task (docs/orders.md): the report finds the contacts an
  // independent count of poses.csv finds, and each planted joint stays within a centimetre or
  // so of where it landed (without the plant the keyed legs slid 20 to 50 cm per contact).
  const ProcessResult result = live_ok({"run"});
  EXPECT_TRUE(contains(result.stdout_text, "live-output/metrics.json")) << result.stdout_text;
  const nlohmann::json humanoid =
      character_report(read_json(work() / "live-output/metrics.json"), "humanoid");
  const nlohmann::json feet = humanoid["feet"];
  ASSERT_EQ(feet["standing_reference"], "first_frame");
  const PoseTable poses = read_poses(work() / "live-output/poses.csv");
  const std::vector<Contact> expected = contacts_in(poses, 30.0);
  ASSERT_EQ(feet["contacts"].size(), expected.size()) << feet["contacts"].dump(1);
  for (size_t c = 0; c < expected.size(); ++c) {
    const nlohmann::json contact = feet["contacts"][c];
    EXPECT_EQ(contact["bone"], expected[c].bone) << c;
    EXPECT_NEAR(contact["from_s"].get<double>(), expected[c].first / 30.0, 1e-6) << c;
    EXPECT_NEAR(contact["to_s"].get<double>(), expected[c].last / 30.0, 1e-6) << c;
    EXPECT_NEAR(contact["slide_m"].get<double>(), expected[c].slide, 1e-5) << c;
  }
  EXPECT_GE(feet["slide"]["toe"]["contacts"].get<int>(), 2);
  EXPECT_GE(feet["slide"]["heel"]["contacts"].get<int>(), 2);
  for (const char* kind : {"toe", "heel"}) {
    EXPECT_LT(feet["slide"][kind]["median_m"].get<double>(), 0.01) << kind << feet.dump(1);
    EXPECT_LT(feet["slide"][kind]["max_m"].get<double>(), 0.03) << kind;
  }
  EXPECT_LT(feet["worst_contact"]["slide_m"].get<double>(), 0.03);
  // The walk stops mid-stride and the stand under it wants the feet side by side: the plant lets
  // each foot step there, one after the other, so the run ends standing as at its start (the
  // heels 18 cm apart), not with a leg held back where the walk left it.
  const long last = poses.last_frame();
  const auto heel = [&](long frame, const char* bone) {
    const glm::dvec3 p = poses.at(frame, bone).p;
    return glm::dvec2(p.x, p.z);
  };
  EXPECT_NEAR(glm::distance(heel(0, "LeftFoot"), heel(0, "RightFoot")), 0.18, 1e-3);
  EXPECT_NEAR(glm::distance(heel(last, "LeftFoot"), heel(last, "RightFoot")), 0.18, 0.03);
  // No foot joint goes a centimetre below its standing height, and every task is listed.
  EXPECT_LT(humanoid["ground"]["deepest_foot_joint"]["below_standing_m"].get<double>(), 0.01);
  std::vector<std::string> ids, timeline_ids;
  for (const nlohmann::json& task : humanoid["tasks"])
    ids.push_back(task["id"]);
  // The document is held: a range-for over a part of a temporary would read a destroyed object.
  const nlohmann::json timeline = read_json(work() / "live-output/timeline.json");
  for (const nlohmann::json& task : timeline["tasks"])
    timeline_ids.push_back(task["id"]);
  EXPECT_EQ(ids, timeline_ids);
  EXPECT_GE(ids.size(), 4u) << "a walk, a stand, a plant and a grasp at least";
  // The grasp's IK reports its error (live.host.task-metric/1), which the report lists.
  int ik_tasks = 0;
  for (const nlohmann::json& task : humanoid["tasks"]) {
    if (task["mcm"] != "ik") continue;
    ++ik_tasks;
    ASSERT_TRUE(task["figures"].contains("error_m")) << task.dump();
    EXPECT_TRUE(task["figures"]["error_m"].is_number()) << task.dump();
  }
  EXPECT_EQ(ik_tasks, 1);
  // The plant locked the feet it held (and says how well), and no bone turns faster than
  // 720 degrees a second.
  const auto plant = std::find_if(humanoid["tasks"].begin(), humanoid["tasks"].end(),
                                  [](const nlohmann::json& t) { return t["mcm"] == "plant"; });
  ASSERT_NE(plant, humanoid["tasks"].end());
  EXPECT_GE((*plant)["figures"]["contacts"].get<double>(), 4.0) << plant->dump();
  EXPECT_LT((*plant)["figures"]["lock_error_m"].get<double>(), 0.01) << plant->dump();
  EXPECT_LT(humanoid["angular_speed"]["max"]["speed_deg_s"].get<double>(), 720.0)
      << humanoid["angular_speed"]["max"].dump();
  const std::string summary = read_file(work() / "live-output/summary.txt");
  EXPECT_TRUE(contains(summary,
                       "\nMotion (a foot contact: a toe or heel joint within 2 cm of its "
                       "standing height for 0.1 s or more"))
      << summary;
  EXPECT_TRUE(contains(summary, "    worst contact: ")) << summary;
}

// The Motion section of a summary: from its "Motion" line to the end.
std::string motion_section(const std::string& summary) {
  const size_t at = summary.find("\nMotion ");
  return at == std::string::npos ? std::string() : summary.substr(at + 1);
}

TEST_F(CliTest, APoseDumpAndItsTimelineGiveTheRunsReportByteForByte) {
  live_ok({"run", "-q"});
  const ProcessResult metrics =
      live_ok({"metrics", "live-output/poses.csv", "--timeline", "live-output/timeline.json",
               "--out", "again/metrics.json"});
  EXPECT_EQ(read_file(work() / "again/metrics.json"),
            read_file(work() / "live-output/metrics.json"));
  const std::string section = motion_section(read_file(work() / "live-output/summary.txt"));
  ASSERT_FALSE(section.empty());
  EXPECT_EQ(metrics.stdout_text, section + "Report: again/metrics.json\n");

  // Without the timeline: the same feet, ground and limits, but no task boundary or figure.
  live_ok({"metrics", "live-output/poses.csv", "--out", "bare.json", "-q"});
  const nlohmann::json run =
      character_report(read_json(work() / "live-output/metrics.json"), "humanoid");
  const nlohmann::json bare = character_report(read_json(work() / "bare.json"), "humanoid");
  EXPECT_EQ(bare["feet"], run["feet"]);
  EXPECT_EQ(bare["ground"], run["ground"]);
  EXPECT_EQ(bare["joint_limits"], run["joint_limits"]);
  EXPECT_EQ(bare["angular_speed"]["max"], run["angular_speed"]["max"]);
  EXPECT_TRUE(bare["tasks"].empty());
  EXPECT_TRUE(bare["angular_speed"]["at_boundaries"]["max"].is_null());
}

TEST_F(CliTest, TwoCharactersAreReportedApartFromTheirDumpToo) {
  // Without the host's idle, so that only bob's task moves anything.
  live_ok({"run", "-q", "--no-idle", "--scene", scene_fixture("two_characters.json"), "--tasks",
           task_fixture("bob_waves.json"), "--duration", "2"});
  const nlohmann::json report = read_json(work() / "live-output/metrics.json");
  ASSERT_EQ(report["characters"].size(), 2u);
  EXPECT_EQ(report["characters"][0]["name"], "alice");
  EXPECT_EQ(report["characters"][1]["name"], "bob");
  // bob's forearm turns 45 degrees about Z in the first frame: past its limit of 5 degrees.
  const nlohmann::json bob = character_report(report, "bob");
  ASSERT_EQ(bob["joint_limits"].size(), 1u) << bob["joint_limits"].dump();
  EXPECT_EQ(bob["joint_limits"][0]["bone"], "RightForeArm");
  EXPECT_NEAR(bob["joint_limits"][0]["max_excess_deg"].get<double>(), 40.0, 1e-3);
  EXPECT_EQ(bob["joint_limits"][0]["frames"], 61);
  EXPECT_TRUE(character_report(report, "alice")["joint_limits"].empty());
  EXPECT_EQ(bob["tasks"].size(), 1u);
  EXPECT_TRUE(character_report(report, "alice")["tasks"].empty());
  live_ok({"metrics", "live-output/poses.csv", "--scene", scene_fixture("two_characters.json"),
           "--timeline", "live-output/timeline.json", "--out", "again.json"});
  EXPECT_EQ(read_file(work() / "again.json"), read_file(work() / "live-output/metrics.json"));
}

// ---------------------------------------------------------------------------------------------
// live metrics on dumps that are not what they should be

class MetricsInput : public CliTest {
 protected:
  void SetUp() override {
    // A short real dump: the held pose, 0.5 s at 10 fps (6 frames of 21 bones).
    live_ok({"run", "-q", "--tasks", task_fixture("pose_hold.json"), "--duration", "0.5", "--fps",
             "10", "-o", "run"});
    lines_ = lines_of(read_file(work() / "run/poses.csv"));
    ASSERT_EQ(lines_.size(), 1u + 6u * kHumanoidBones);
  }
  // Writes the dump's lines as `name` and runs `live metrics` on it.
  ProcessResult metrics_of(const std::vector<std::string>& lines,
                           std::vector<std::string> extra = {}) {
    std::string text;
    for (const std::string& line : lines)
      text += line + "\n";
    write_file(work() / "dump.csv", text);
    std::vector<std::string> args = {"metrics", "dump.csv"};
    args.insert(args.end(), extra.begin(), extra.end());
    return live(args);
  }
  // Expects exit 1 and one error line that says `message`.
  void expect_refused(const ProcessResult& result, const std::string& message) {
    EXPECT_EQ(result.exit_code, 1) << result.describe();
    EXPECT_EQ(result.stdout_text, "");
    EXPECT_EQ(result.stderr_text, "error: " + message + "\n") << result.describe();
  }
  std::vector<std::string> lines_;
};

TEST_F(MetricsInput, AMalformedNumberNamesItsLineAndColumn) {
  std::vector<std::string> lines = lines_;
  std::vector<std::string> fields = split(lines[2], ',');
  fields[4] = "0.5x";
  lines[2] = fields[0];
  for (size_t k = 1; k < fields.size(); ++k)
    lines[2] += "," + fields[k];
  expect_refused(metrics_of(lines),
                 "dump.csv: line 3, column 5 (qx): expected a number, found \"0.5x\"");
}

TEST_F(MetricsInput, AnUnknownBoneOrCharacterIsNamed) {
  std::vector<std::string> lines = lines_;
  const size_t at = lines[3].find(",Chest,");
  ASSERT_NE(at, std::string::npos) << lines[3];
  lines[3].replace(at, 7, ",Tail,");
  expect_refused(metrics_of(lines),
                 "dump.csv: line 4, column 4 (bone): character \"humanoid\" has no bone \"Tail\"");
  lines = lines_;
  lines[7].replace(lines[7].find(",humanoid,"), 10, ",bob,");
  expect_refused(metrics_of(lines),
                 "dump.csv: line 8, column 3 (character): the scene <embedded default> has no "
                 "character \"bob\" (it has humanoid)");
}

TEST_F(MetricsInput, AMissingColumnOrAWrongFieldCountIsRefused) {
  std::vector<std::string> lines = lines_;
  lines[0] = "frame,time,character,bone,qx,qy,qz,w,px,py,pz";
  expect_refused(metrics_of(lines),
                 "dump.csv: line 1: missing column \"qw\"; expected a header with "
                 "frame,time,character,bone,qx,qy,qz,qw,px,py,pz");
  lines = lines_;
  lines[4] = lines[4].substr(0, lines[4].rfind(','));
  expect_refused(metrics_of(lines),
                 "dump.csv: line 5: expected 11 fields as the header has, found 10");
  lines = lines_;
  lines[3] += ",\"unclosed";
  expect_refused(metrics_of(lines), "dump.csv: line 4: a quote is not closed");
}

TEST_F(MetricsInput, MissingAndDuplicateRowsAreRefused) {
  std::vector<std::string> lines = lines_;
  lines.erase(lines.begin() + 1 + kHumanoidBones + 1);  // frame 1's second bone, Spine
  expect_refused(metrics_of(lines),
                 "dump.csv: frame 1 of \"humanoid\" has no row for bone \"Spine\"");
  lines = lines_;
  lines.push_back(lines[2]);
  expect_refused(metrics_of(lines), "dump.csv: line " + std::to_string(lines.size()) +
                                        ": a second row for frame 0 of \"humanoid\".Spine (the "
                                        "first is on line 3)");
}

TEST_F(MetricsInput, ABadQuaternionFrameOrTimeIsRefused) {
  std::vector<std::string> lines = lines_;
  lines[1] = "0,0,humanoid,Hips,0,0,0,0.5,0,0.95,0";
  expect_refused(metrics_of(lines),
                 "dump.csv: line 2, column 5 (qx): expected a unit quaternion in qx, qy, qz, qw");
  lines = lines_;
  lines[1].replace(0, 1, "-1");
  expect_refused(metrics_of(lines),
                 "dump.csv: line 2, column 1 (frame): expected a frame number (0, 1, ...), found "
                 "\"-1\"");
  lines = lines_;
  lines[1].replace(0, 1, "99999");
  expect_refused(metrics_of(lines),
                 "dump.csv: line 2, column 1 (frame): frame 99999 is beyond "
                 "what a file of 127 lines can hold");
  // Frame 2 (lines 44 to 64) at 0.25 s where the other frames say 10 fps.
  lines = lines_;
  for (size_t i = 1 + 2 * kHumanoidBones; i < 1 + 3 * kHumanoidBones; ++i)
    lines[i].replace(lines[i].find(",0.2,"), 5, ",0.25,");
  expect_refused(metrics_of(lines),
                 "dump.csv: line 44, column 2 (time): frame 2 at 0.25 s does not match the rate "
                 "of the last frame (10 fps: 0.2 s); give --fps to ignore times");
  // ... which --fps then ignores.
  EXPECT_EQ(metrics_of(lines, {"--fps", "10"}).exit_code, 0);
  // One frame's time is not one time.
  lines = lines_;
  lines[3].replace(lines[3].find(",0,"), 3, ",0.5,");
  expect_refused(metrics_of(lines),
                 "dump.csv: line 4, column 2 (time): frame 0 is at 0.5 s here "
                 "but at 0 s on line 2");
}

TEST_F(MetricsInput, EmptyShortAndUnreadableDumpsAreRefused) {
  expect_refused(metrics_of({}),
                 "dump.csv: line 1: expected the header frame,time,character,bone,qx,qy,qz,qw,"
                 "px,py,pz");
  expect_refused(metrics_of({lines_[0]}), "dump.csv: no row after the header");
  std::vector<std::string> one(lines_.begin(), lines_.begin() + 1 + kHumanoidBones);
  expect_refused(metrics_of(one),
                 "dump.csv: one frame only, whose time gives no frame rate: give --fps");
  EXPECT_EQ(metrics_of(one, {"--fps", "30"}).exit_code, 0);
  const ProcessResult missing = live({"metrics", "nowhere.csv"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(contains(missing.stderr_text, "error: nowhere.csv: ")) << missing.stderr_text;
}

TEST_F(MetricsInput, ColumnsAreFoundByNameSoThatAppendedOrMovedOnesReadTheSame) {
  live_ok({"metrics", "run/poses.csv", "--out", "plain.json", "-q"});
  // A column appended at the end, and the columns in another order.
  std::vector<std::string> appended = lines_, moved = lines_;
  appended[0] += ",contact";
  for (size_t i = 1; i < appended.size(); ++i)
    appended[i] += ",1";
  for (std::string& line : moved) {
    const std::vector<std::string> f = split(line, ',');
    line = f[3] + "," + f[2] + "," + f[10] + "," + f[9] + "," + f[8] + "," + f[7] + "," + f[6] +
           "," + f[5] + "," + f[4] + "," + f[1] + "," + f[0];
  }
  for (const auto* lines : {&appended, &moved}) {
    EXPECT_EQ(metrics_of(*lines, {"--out", "read.json", "-q"}).exit_code, 0);
    EXPECT_EQ(read_file(work() / "read.json"), read_file(work() / "plain.json"));
  }
}

TEST_F(MetricsInput, ABadTimelineIsRefusedWithItsPlace) {
  write_file(work() / "broken.json", "{\"tasks\": [}");
  const ProcessResult broken = live({"metrics", "run/poses.csv", "--timeline", "broken.json"});
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_TRUE(contains(broken.stderr_text, "error: broken.json:1:12: malformed JSON"))
      << broken.stderr_text;
  nlohmann::json timeline = read_json(work() / "run/timeline.json");
  timeline["tasks"][0]["character"] = "bob";
  write_file(work() / "bob.json", timeline.dump());
  expect_refused(live({"metrics", "run/poses.csv", "--timeline", "bob.json"}),
                 "bob.json: tasks[0].character: the scene <embedded default> has no character "
                 "\"bob\"");
  timeline = read_json(work() / "run/timeline.json");
  timeline["tasks"][0]["states"][0]["state"] = "SLEEP";
  write_file(work() / "sleep.json", timeline.dump());
  expect_refused(live({"metrics", "run/poses.csv", "--timeline", "sleep.json"}),
                 "sleep.json: tasks[0].states[0].state: expected WAIT, START, RUN, STANDBY or "
                 "KILL, found \"SLEEP\"");
  expect_refused(
      live({"metrics", "run/poses.csv", "--timeline", "run/timeline.json", "--fps", "20"}),
      "run/timeline.json: fps: 10, but run/poses.csv is at 20 fps");
}

TEST_F(CliTest, MetricsUsageErrorsExitWithTwo) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"metrics"},
                                               {"metrics", "a.csv", "--fps", "0"},
                                               {"metrics", "a.csv", "--bogus"}}) {
    const ProcessResult result = live(args);
    EXPECT_EQ(result.exit_code, 2) << result.describe();
    EXPECT_TRUE(contains(result.stderr_text, "live metrics: ")) << result.stderr_text;
  }
  const ProcessResult help = live({"metrics", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(contains(help.stdout_text, "Usage: live metrics POSES.csv")) << help.stdout_text;
}

}  // namespace
}  // namespace live::test::cli
