// `live run` end to end: the embedded demo and the paper's Figure 5, the options that shape a run
// (--fps, --duration, --scene, --blend-mode, --plugin-path), and bit-for-bit determinism.
#include "cli_test.hpp"

namespace live::test::cli {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The paths on the line `live run` prints last: "Outputs: a, b, c, d".
std::vector<std::string> printed_outputs(const std::string& out) {
  for (const std::string& line : lines_of(out)) {
    if (line.rfind("Outputs: ", 0) != 0) continue;
    std::vector<std::string> paths;
    for (const std::string& field : split(line.substr(9), ',')) {
      paths.push_back(field.substr(field.find_first_not_of(' ')));
    }
    return paths;
  }
  return {};
}

// The summary's lines for one bone: those under "  <character>.<bone>" up to the next bone or
// the next section (a line that does not start with a space, such as "Motion ...").
std::vector<std::string> summary_bone(const std::string& summary, const std::string& bone) {
  std::vector<std::string> found;
  bool inside = false;
  for (const std::string& line : lines_of(summary)) {
    if (line.rfind(" ", 0) != 0) {
      inside = false;
      continue;
    }
    if (line.rfind("  ", 0) == 0 && line.rfind("   ", 0) != 0) {
      inside = line == "  " + bone;
      continue;
    }
    if (inside) found.push_back(line);
  }
  return found;
}

std::string summary_task(const std::string& summary, const std::string& id) {
  for (const std::string& line : lines_of(summary)) {
    if (line.rfind("  " + id + " (", 0) == 0) return line;
  }
  return "";
}

TEST_F(CliTest, BuiltinDemoWritesItsOutputsUnderOneFolderAndSaysWhere) {
  const ProcessResult result = live_ok({"run", "--tasks", "builtin:demo"});
  EXPECT_EQ(result.stderr_text, "");
  const std::vector<std::string> expected = {"live-output/poses.csv", "live-output/timeline.json",
                                             "live-output/timeline.svg", "live-output/summary.txt",
                                             "live-output/metrics.json"};
  EXPECT_EQ(printed_outputs(result.stdout_text), expected) << result.stdout_text;
  // Exactly these, and no temporary file beside them.
  EXPECT_EQ(tree(work()),
            (std::vector<std::string>{"live-output", "live-output/metrics.json",
                                      "live-output/poses.csv", "live-output/summary.txt",
                                      "live-output/timeline.json", "live-output/timeline.svg"}));
  for (const std::string& path : expected)
    EXPECT_GT(fs::file_size(work() / path), 0u) << path;

  const std::string svg = read_file(work() / "live-output/timeline.svg");
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u) << svg.substr(0, 80);
  EXPECT_TRUE(svg.ends_with("</svg>\n"));
  for (const char* id : {"bend-elbow-40", "bend-elbow-80", "twist-forearm", "bow", "lean"}) {
    EXPECT_TRUE(contains(svg, id)) << id;
  }
  // What the terminal shows is the summary the folder keeps, then where the outputs are.
  const std::string summary = read_file(work() / "live-output/summary.txt");
  EXPECT_EQ(result.stdout_text.rfind(summary, 0), 0u) << result.stdout_text;
  EXPECT_EQ(read_json(work() / "live-output/timeline.json")["blend_mode"], "euler");
}

TEST_F(CliTest, BuiltinDemoShowsFigure5OnTheRightForearm) {
  live_ok({"run", "--tasks", "builtin:demo", "-q"});
  const std::string summary = read_file(work() / "live-output/summary.txt");
  EXPECT_TRUE(contains(summary, "961 frames at 30 fps (32 s), euler blending")) << summary;

  // The paper's task 1 (bend-elbow-40) runs from 2 s, waits in STANDBY while task 2
  // (bend-elbow-80, higher priority) holds the bone, and is killed at its end; tasks 2 and 3
  // (twist-forearm) never wait.
  const std::string task1 = summary_task(summary, "bend-elbow-40");
  EXPECT_TRUE(contains(task1, "START 2.00-2.03 RUN 2.03-10.00 STANDBY 10.00-30.00 KILL at 30.00"))
      << task1;
  EXPECT_TRUE(contains(summary_task(summary, "bend-elbow-80"), "RUN 10.03-30.00 KILL at 30.00"));
  EXPECT_TRUE(contains(summary_task(summary, "twist-forearm"), "RUN 20.03-30.00 KILL at 30.00"));
  EXPECT_FALSE(contains(summary_task(summary, "bend-elbow-80"), "STANDBY"));
  EXPECT_FALSE(contains(summary_task(summary, "twist-forearm"), "STANDBY"));

  // ori2 = (0, 80, 0), ori3 = (30, 20, 0): (2 ori2 + 3 ori3) / 5 = (18, 44, 0). Before and after
  // them the host's idle holds the forearm in its stance (the `stand` clip's elbow, 10 degrees
  // about Y), never averaged with them.
  const std::vector<std::string> bone = summary_bone(summary, "humanoid.RightForeArm");
  ASSERT_EQ(bone.size(), 5u) << summary;
  EXPECT_EQ(squeeze_spaces(bone[0]), "0.00- 2.00 s idle: (0.0, 10.0, 0.0)");
  EXPECT_EQ(squeeze_spaces(bone[1]), "2.00- 10.00 s bend-elbow-40: (0.0, 40.0, 0.0)");
  EXPECT_EQ(squeeze_spaces(bone[2]), "10.00- 20.00 s bend-elbow-80: (0.0, 80.0, 0.0)");
  EXPECT_EQ(squeeze_spaces(bone[3]),
            "20.00- 30.00 s bend-elbow-80 + twist-forearm: (18.0, 44.0, 0.0)");
  EXPECT_EQ(squeeze_spaces(bone[4]), "30.00- 32.00 s idle: (0.0, 10.0, 0.0)");

  // The same in the poses, frame by frame, to float precision.
  const PoseTable poses = read_poses(work() / "live-output/poses.csv");
  for (long frame : {60L, 150L, 299L}) {
    EXPECT_TRUE(same_rotation(poses.at(frame, "RightForeArm").q, xyz_degrees(0, 40, 0))) << frame;
  }
  for (long frame : {300L, 450L, 599L}) {
    EXPECT_TRUE(same_rotation(poses.at(frame, "RightForeArm").q, xyz_degrees(0, 80, 0))) << frame;
  }
  for (long frame : {600L, 750L, 899L}) {
    EXPECT_TRUE(same_rotation(poses.at(frame, "RightForeArm").q, xyz_degrees(18, 44, 0))) << frame;
  }
  EXPECT_TRUE(same_rotation(poses.at(59, "RightForeArm").q, xyz_degrees(0, 10, 0)));
}

TEST_F(CliTest, QuietPrintsOnlyWhereTheOutputsAre) {
  const ProcessResult result = live_ok(
      {"run", "-q", "--tasks", task_fixture("pose_hold.json"), "--duration", "1", "-o", "quiet"});
  EXPECT_EQ(lines_of(result.stdout_text).size(), 1u) << result.stdout_text;
  EXPECT_EQ(printed_outputs(result.stdout_text).size(), 5u) << result.stdout_text;
  EXPECT_TRUE(fs::is_regular_file(work() / "quiet/summary.txt"));
}

TEST_F(CliTest, TwoIdenticalRunsWriteIdenticalBytes) {
  live_ok({"run", "--tasks", "builtin:demo", "-q", "-o", "first"});
  live_ok({"run", "--tasks", "builtin:demo", "-q", "-o", "second"});
  for (const char* file : {"poses.csv", "timeline.json", "timeline.svg", "summary.txt"}) {
    const std::string a = read_file(work() / "first" / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == read_file(work() / "second" / file)) << file << " differs between runs";
  }
}

TEST_F(CliTest, FpsSetsTheFrameCountAndTheFrameTimes) {
  struct Case {
    std::string fps;
    std::string duration;
    long frames;  // floor(duration * fps) + 1
  };
  for (const Case& c : {Case{"12", "1.5", 19}, Case{"24", "0.99", 24}, Case{"29.97", "2", 60}}) {
    const fs::path csv = work() / ("fps" + c.fps + ".csv");
    const ProcessResult result =
        live_ok({"run", "-q", "--tasks", task_fixture("pose_hold.json"), "--fps", c.fps,
                 "--duration", c.duration, "--dump-poses", csv, "-o", "out" + c.fps});
    const PoseTable poses = read_poses(csv);
    ASSERT_EQ(poses.rows.size(), static_cast<size_t>(c.frames * kHumanoidBones)) << c.fps;
    const double fps = parse_double(c.fps);
    for (const PoseRow& row : poses.rows) {
      ASSERT_NEAR(row.time, static_cast<double>(row.frame) / fps, 1e-12) << c.fps;
    }
    EXPECT_EQ(poses.last_frame(), c.frames - 1);
    EXPECT_EQ(read_json(work() / ("out" + c.fps) / "timeline.json")["fps"].get<double>(), fps);
    EXPECT_TRUE(contains(read_file(work() / ("out" + c.fps) / "summary.txt"),
                         std::to_string(c.frames) + " frames at " + c.fps + " fps"))
        << read_file(work() / ("out" + c.fps) / "summary.txt");
  }
}

TEST_F(CliTest, DurationDefaultsToTheLastEndPlusTwoSeconds) {
  live_ok({"run", "-q", "--tasks", task_fixture("end_at_3.json"), "-o", "default"});
  EXPECT_EQ(read_poses(work() / "default/poses.csv").rows.size(), 151u * kHumanoidBones);
  EXPECT_EQ(read_json(work() / "default/timeline.json")["duration"].get<double>(), 5.0);

  // Shorter than the tasks: they are cut at the end of the run.
  live_ok({"run", "-q", "--tasks", task_fixture("end_at_3.json"), "--duration", "2", "-o", "cut"});
  EXPECT_EQ(read_poses(work() / "cut/poses.csv").rows.size(), 61u * kHumanoidBones);
  const nlohmann::json timeline = read_json(work() / "cut/timeline.json");
  EXPECT_EQ(timeline["duration"].get<double>(), 2.0);
  const nlohmann::json& late = timeline["tasks"][1];
  ASSERT_EQ(late["id"], "late");
  EXPECT_EQ(late["states"].back()["state"], "KILL");
  EXPECT_EQ(late["states"].back()["from"].get<double>(), 2.0);
}

TEST_F(CliTest, AScenesBuiltinHumanoidHasItsClipsSoTheOrdersWork) {
  // The README's scene format: a humanoid by "model": "builtin:humanoid" has the same library as
  // the default scene's (before, every order failed there: no clip "walk"), and so its idle.
  write_file(work() / "box.scene.json", R"({
    "characters": [ { "name": "humanoid", "model": "builtin:humanoid" } ],
    "objects": [ { "name": "red box", "shape": "box", "size": [0.2, 0.2, 0.2],
                   "position": [0.5, 0.9, 2.0] } ] })");
  live_ok({"run", "-q", "--scene", "box.scene.json", "--order", "walk to the red box"});
  const nlohmann::json timeline = read_json(work() / "live-output/timeline.json");
  std::vector<std::string> ids;
  for (const nlohmann::json& task : timeline["tasks"])
    ids.push_back(task["id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"idle", "walk", "stand", "plant"})) << timeline.dump();
  const std::string info = live_ok({"clip", "info", "builtin:humanoid"}).stdout_text;
  EXPECT_TRUE(contains(info, "clips: 5")) << info;
  for (const char* clip : {"walk", "stand", "sit", "reach", "wave"})
    EXPECT_TRUE(contains(info, clip)) << clip << "\n" << info;
}

TEST_F(CliTest, SceneWithTwoCharactersWritesBothAndPlacesThem) {
  const fs::path scene = scene_fixture("two_characters.json");
  const ProcessResult result =
      live_ok({"run", "-q", "--no-idle", "--scene", scene, "--tasks",
               task_fixture("bob_waves.json"), "--duration", "1", "--fps", "10", "-o", "out"});
  const PoseTable poses = read_poses(work() / "out/poses.csv");
  ASSERT_EQ(poses.rows.size(), 11u * 2 * kHumanoidBones);
  // Characters in the scene's order, each with its bones, in every frame.
  EXPECT_EQ(poses.rows[0].character, "alice");
  EXPECT_EQ(poses.rows[kHumanoidBones].character, "bob");
  for (long frame = 0; frame <= 10; ++frame) {
    EXPECT_TRUE(same_position(poses.at(frame, "Hips", "alice").p, {0, 0.95, 0})) << frame;
    EXPECT_TRUE(same_position(poses.at(frame, "Hips", "bob").p, {2, 0.95, 1})) << frame;
    EXPECT_TRUE(same_rotation(poses.at(frame, "RightForeArm", "bob").q, xyz_degrees(0, 0, 45)));
    EXPECT_TRUE(same_rotation(poses.at(frame, "RightForeArm", "alice").q, glm::dquat(1, 0, 0, 0)));
  }
  // Bob's hand hangs from his forearm, rotated 45 degrees about Z: -0.25 m along X turns down.
  const glm::dvec3 forearm = poses.at(5, "RightForeArm", "bob").p;
  const double r = std::sqrt(0.5) * 0.25;
  EXPECT_TRUE(same_position(poses.at(5, "RightHand", "bob").p, forearm + glm::dvec3(-r, -r, 0)));

  const std::string summary = read_file(work() / "out/summary.txt");
  EXPECT_TRUE(contains(summary, "scene " + scene.string())) << summary;
  const nlohmann::json timeline = read_json(work() / "out/timeline.json");
  ASSERT_EQ(timeline["bones"].size(), 1u);
  EXPECT_EQ(timeline["bones"][0]["character"], "bob");
  EXPECT_EQ(timeline["tasks"][0]["character"], "bob");
}

TEST_F(CliTest, BlendModeChoosesEulerAverageOrQuaternionSlerp) {
  const fs::path tasks = task_fixture("concurrency.json");
  live_ok({"run", "-q", "--tasks", tasks, "--duration", "1", "--blend-mode", "euler", "-o", "e"});
  live_ok(
      {"run", "-q", "--tasks", tasks, "--duration", "1", "--blend-mode", "quaternion", "-o", "q"});
  live_ok({"run", "-q", "--tasks", tasks, "--duration", "1", "-o", "default"});
  const PoseTable euler = read_poses(work() / "e/poses.csv");
  const PoseTable quaternion = read_poses(work() / "q/poses.csv");

  // Weights 2 and 3: the paper's average of the angles, or the slerp three fifths of the way.
  const glm::dquat a = xyz_degrees(0, 80, 0), b = xyz_degrees(30, 20, 0);
  const glm::dquat slerp = glm::slerp(a, b, 3.0 / 5.0);
  const glm::dquat averaged = xyz_degrees(18, 44, 0);
  ASSERT_GT(degrees_between(slerp, averaged), 1.0) << "the case must tell the two modes apart";
  for (long frame : {0L, 15L, 30L}) {
    EXPECT_TRUE(same_rotation(euler.at(frame, "RightForeArm").q, averaged)) << frame;
    EXPECT_TRUE(same_rotation(quaternion.at(frame, "RightForeArm").q, slerp)) << frame;
  }
  EXPECT_EQ(read_json(work() / "e/timeline.json")["blend_mode"], "euler");
  EXPECT_EQ(read_json(work() / "q/timeline.json")["blend_mode"], "quaternion");
  // With neither the file nor the command line choosing, the default is quaternion.
  EXPECT_TRUE(read_file(work() / "default/poses.csv") == read_file(work() / "q/poses.csv"));
}

TEST_F(CliTest, BlendModeOnTheCommandLineOverridesTheTaskFile) {
  // figure5.json asks for euler; from 20 s the bone is then the slerp of ori2 and ori3 instead.
  live_ok({"run", "-q", "--tasks", task_fixture("figure5.json"), "--fps", "10", "--blend-mode",
           "quaternion", "-o", "out"});
  const PoseTable poses = read_poses(work() / "out/poses.csv");
  const glm::dquat slerp = glm::slerp(xyz_degrees(0, 80, 0), xyz_degrees(30, 20, 0), 0.6);
  EXPECT_TRUE(same_rotation(poses.at(250, "RightForeArm").q, slerp));
  EXPECT_TRUE(same_rotation(poses.at(150, "RightForeArm").q, xyz_degrees(0, 80, 0)));
  EXPECT_EQ(read_json(work() / "out/timeline.json")["blend_mode"], "quaternion");
}

TEST_F(CliTest, PluginPathIsSearchedFirst) {
  // A copy of the pose plugin on --plugin-path is the one loaded; the build's copy, found later
  // on the search path, is then skipped as a duplicate, with a line saying so.
  const fs::path mine = work() / "mine";
  fs::create_directories(mine);
  fs::copy_file(plugin_dir() / "pose.so", mine / "pose.so");
  const fs::path copy = fs::canonical(mine / "pose.so");

  const ProcessResult listed = live_ok({"plugins", "--plugin-path", mine});
  EXPECT_TRUE(contains(listed.stdout_text, "file: " + copy.string())) << listed.stdout_text;
  EXPECT_TRUE(contains(listed.stdout_text, "MCM pose:")) << listed.stdout_text;
  EXPECT_TRUE(contains(listed.stdout_text, "already taken by " + copy.string()))
      << listed.stdout_text;

  const ProcessResult run =
      live_ok({"run", "-q", "--plugin-path", mine, "--tasks", task_fixture("pose_hold.json"),
               "--duration", "3", "-o", "out"});
  EXPECT_TRUE(contains(run.stderr_text, "warning: skipped plugin")) << run.stderr_text;
  EXPECT_TRUE(contains(run.stderr_text, "already taken by " + copy.string())) << run.stderr_text;
  const PoseTable poses = read_poses(work() / "out/poses.csv");
  EXPECT_TRUE(same_rotation(poses.at(75, "RightForeArm").q, xyz_degrees(30, 0, 0)));
}

TEST_F(CliTest, PluginPathSkipsWhatIsNotAPluginAndGoesOn) {
  write_file(work() / "junk/libjunk.so", "this is not a shared library\n");
  const ProcessResult run =
      live_ok({"run", "-q", "--plugin-path", work() / "junk", "--plugin-path", work() / "nowhere",
               "--tasks", task_fixture("pose_hold.json"), "--duration", "1", "-o", "out"});
  EXPECT_TRUE(contains(run.stderr_text, "skipped plugin " + (work() / "junk/libjunk.so").string() +
                                            ": cannot be loaded"))
      << run.stderr_text;
  EXPECT_TRUE(
      contains(run.stderr_text, (work() / "nowhere").string() + ": no such file or directory"))
      << run.stderr_text;
  EXPECT_TRUE(fs::is_regular_file(work() / "out/poses.csv"));
}

TEST_F(CliTest, PluginPathVariableIsSearchedToo) {
  fs::create_directories(work() / "from-env");
  fs::copy_file(plugin_dir() / "pose.so", work() / "from-env/pose.so");
  const ProcessResult listed =
      live({"plugins"}, {{"LIVE_PLUGIN_PATH", (work() / "from-env").string()}});
  EXPECT_EQ(listed.exit_code, 0);
  EXPECT_TRUE(
      contains(listed.stdout_text, "file: " + fs::canonical(work() / "from-env/pose.so").string()))
      << listed.stdout_text;
}

}  // namespace
}  // namespace live::test::cli
