// `live clip info` / `live clip dump`, models in scenes, `record` entries, and `live run --out`
// and `--bvh`: what a user does with the glTF and BVH files they have, through the real program.
#include "cli_test.hpp"

namespace live::test::cli {
namespace {

fs::path gltf_fixture(const std::string& name) {
  return data_dir() / "gltf" / name;
}
fs::path bvh_fixture(const std::string& name) {
  return data_dir() / "bvh" / name;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The angle between two rotations in radians, accurate near zero (not the acos of a dot).
double angle(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat r = glm::conjugate(glm::normalize(a)) * glm::normalize(b);
  return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::fabs(r.w));
}

// Quaternions travel through files as floats: about 1e-7 of precision per component.
constexpr double kFloatAngle = 1e-5;

TEST_F(CliTest, ClipInfoOfABvhFileListsItsSkeletonAndItsClip) {
  const ProcessResult result = live_ok({"clip", "info", bvh_fixture("makehuman_walk1.bvh")});
  // makehuman_walk1.bvh: 75 joints from ROOT Root; 14 frames at Frame Time 0.041667.
  EXPECT_TRUE(contains(result.stdout_text, "skeleton: 75 joints, root Root")) << result.describe();
  EXPECT_TRUE(contains(result.stdout_text, "makehuman_walk1: ")) << result.stdout_text;
  EXPECT_TRUE(contains(result.stdout_text, "LINEAR")) << result.stdout_text;
  // The groups guessed from MakeHuman's names include both arms.
  EXPECT_TRUE(contains(result.stdout_text, "left_arm (")) << result.stdout_text;
  EXPECT_TRUE(contains(result.stdout_text, "right_arm (")) << result.stdout_text;
}

TEST_F(CliTest, ClipInfoOfAGlbListsEveryAnimation) {
  const ProcessResult result = live_ok({"clip", "info", gltf_fixture("Fox.glb")});
  // Fox.glb: 24 joints; animations Survey, Walk and Run.
  EXPECT_TRUE(contains(result.stdout_text, "skeleton: 24 joints")) << result.stdout_text;
  for (const char* clip : {"  Survey: ", "  Walk: ", "  Run: "})
    EXPECT_TRUE(contains(result.stdout_text, clip)) << clip << "\n" << result.stdout_text;
  EXPECT_TRUE(contains(result.stdout_text, "clips: 3")) << result.stdout_text;
}

TEST_F(CliTest, ClipDumpWritesThePoseColumnsAtTheClipsOwnRate) {
  const ProcessResult result =
      live_ok({"clip", "dump", bvh_fixture("makehuman_walk1.bvh"), "--out", "walk/poses.csv"});
  EXPECT_TRUE(contains(result.stdout_text, "14 frames")) << result.stdout_text;
  const PoseTable poses = read_poses(work() / "walk/poses.csv");
  EXPECT_EQ(poses.header, kPoseHeader);
  ASSERT_EQ(poses.rows.size(), 14u * 75u);
  EXPECT_EQ(poses.last_frame(), 13);

  // Frame 1 of the file (its second MOTION line) starts "0 0 0 -2.046414 -5.144296 6.002036":
  // Root's position, then its Xrotation Yrotation Zrotation in degrees, R = Rx * Ry * Rz.
  const double d = glm::pi<double>() / 180.0;
  const glm::dquat expected = glm::angleAxis(-2.046414 * d, glm::dvec3(1, 0, 0)) *
                              glm::angleAxis(-5.144296 * d, glm::dvec3(0, 1, 0)) *
                              glm::angleAxis(6.002036 * d, glm::dvec3(0, 0, 1));
  const glm::dquat dumped = poses.at(1, "Root", "makehuman_walk1").q;
  EXPECT_LT(angle(expected, dumped), kFloatAngle) << "Root at frame 1 is not the file's rotation";
}

TEST_F(CliTest, ClipDumpOfANamedGltfClipAtAChosenRate) {
  live_ok({"clip", "dump", gltf_fixture("Fox.glb"), "--clip", "Walk", "--fps", "30", "--out",
           "fox.csv"});
  const PoseTable poses = read_poses(work() / "fox.csv");
  // Walk runs to 0.708 s: frames 0..21 at 30 fps; 24 joints each.
  EXPECT_EQ(poses.last_frame(), 21);
  EXPECT_EQ(poses.rows.size(), 22u * 24u);
}

TEST_F(CliTest, ClipCommandRefusesBadRequestsWithAReason) {
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string says;
  };
  const std::string fox = gltf_fixture("Fox.glb").string();
  const std::vector<Case> cases = {
      {{"clip"}, 2, "Usage: live clip"},
      {{"clip", "show", fox}, 2, "unknown action 'show'"},
      {{"clip", "info"}, 2, "expected a FILE"},
      {{"clip", "dump", fox}, 2, "expected --out"},
      {{"clip", "dump", fox, "--fps", "0", "--out", "x.csv"}, 2, "--fps"},
      {{"clip", "dump", fox, "--clip", "Dance", "--out", "x.csv"},
       1,
       "no clip named 'Dance'; it has: 'Survey' 'Walk' 'Run'"},
      {{"clip", "info", "missing.glb"}, 1, "missing.glb"},
      {{"clip", "info", "notes.txt"}, 1, "unknown model format"},
      {{"clip", "info", (data_dir() / "bad-gltf" / "unresolved_joint.gltf").string()},
       1,
       "skins[0].joints[0]"},
  };
  for (const Case& c : cases) {
    const ProcessResult result = live(c.args);
    EXPECT_EQ(result.exit_code, c.exit_code) << result.describe();
    EXPECT_TRUE(contains(result.stderr_text, c.says)) << c.says << "\n" << result.describe();
  }
  EXPECT_FALSE(fs::exists(work() / "x.csv"));
}

TEST_F(CliTest, ClipInfoOfAMalformedBvhNamesTheLineAndColumn) {
  // Line 6 holds a word where the second OFFSET number should be.
  write_file(work() / "broken.bvh",
             "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
             "  End Site\n  {\n    OFFSET 0 ten 0\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n"
             "0 0 0\n");
  const ProcessResult result = live({"clip", "info", "broken.bvh"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "broken.bvh:8:")) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "ten")) << result.describe();
}

TEST_F(CliTest, RunWritesTheWholeRunAsGlbAndBvh) {
  const ProcessResult result =
      live_ok({"run", "--tasks", "builtin:demo", "-q", "--duration", "2", "--fps", "10", "--out",
               "export/run.glb", "--bvh", "export/run.bvh", "-o", "out"});
  EXPECT_TRUE(contains(result.stdout_text, "export/run.glb")) << result.stdout_text;
  const std::string glb = read_file(work() / "export/run.glb");
  ASSERT_GE(glb.size(), 12u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  // What was written reads back: the humanoid's 21 bones and one clip of 21 frames (2 s at 10).
  const ProcessResult glb_info = live_ok({"clip", "info", "export/run.glb"});
  EXPECT_TRUE(contains(glb_info.stdout_text, "skeleton: 21 joints, root Hips"))
      << glb_info.stdout_text;
  EXPECT_TRUE(contains(glb_info.stdout_text, "  run: 2 s")) << glb_info.stdout_text;
  EXPECT_TRUE(contains(glb_info.stdout_text, "10 fps")) << glb_info.stdout_text;
  const ProcessResult bvh_info = live_ok({"clip", "info", "export/run.bvh"});
  EXPECT_TRUE(contains(bvh_info.stdout_text, "skeleton: 21 joints, root Hips"))
      << bvh_info.stdout_text;
  EXPECT_TRUE(contains(read_file(work() / "export/run.bvh"), "Frames: 21")) << "21 frames";

  // The exported run replays the run: frame 15 of the glb equals frame 15 of the run's poses.
  live_ok({"clip", "dump", "export/run.glb", "--out", "replay.csv"});
  const PoseTable run = read_poses(work() / "out/poses.csv");
  const PoseTable replay = read_poses(work() / "replay.csv");
  for (const char* bone : {"Hips", "RightForeArm", "LeftArm", "Head"}) {
    const glm::dquat a = run.at(15, bone).q, b = replay.at(15, bone, "run").q;
    EXPECT_LT(angle(a, b), kFloatAngle) << bone;
  }
}

TEST_F(CliTest, RunRefusesExportNamesOfTheWrongKindBeforeRunning) {
  for (const auto& [option, file] : {std::pair{"--out", "run.gltf"}, {"--bvh", "run.csv"}}) {
    const ProcessResult result = live({"run", option, file, "-o", "out"});
    EXPECT_EQ(result.exit_code, 2) << result.describe();
    EXPECT_TRUE(contains(result.stderr_text, option)) << result.describe();
  }
  EXPECT_FALSE(fs::exists(work() / "out"));
}

TEST_F(CliTest, AFailedExportLeavesNoFileBehind) {
  // A file where the export's folder should be: nothing can be written there.
  write_file(work() / "blocked", "a file, not a folder");
  const ProcessResult result = live({"run", "--tasks", "builtin:demo", "-q", "--duration", "1",
                                     "--out", "blocked/run.glb", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "blocked")) << result.describe();
  EXPECT_EQ(tree(work()), std::vector<std::string>{"blocked"});
}

TEST_F(CliTest, RecordEntriesStoreAndSaveClips) {
  write_file(work() / "tasks.json", R"({
    "tasks": [ { "id": "raise", "mcm": "pose", "bones": ["RightArm"], "start": 0, "end": 4,
                 "params": { "keys": [[0, 0, 0, 0], [1, 0, 0, 80]] } } ],
    "record": [ { "clip": "raise", "bones": ["right_arm"], "start": 1, "end": 3,
                  "save": "clips/raise.bvh" },
                { "clip": "all", "save": "clips/all.glb", "end": 2 } ] })");
  live_ok({"run", "-q", "--tasks", "tasks.json", "--fps", "10", "-o", "out"});
  // 1 s to 3 s at 10 fps: 21 frames; the clip's keys start at 0.
  const ProcessResult raise = live_ok({"clip", "info", "clips/raise.bvh"});
  EXPECT_TRUE(contains(raise.stdout_text, "  raise: 2 s")) << raise.stdout_text;
  EXPECT_TRUE(contains(read_file(work() / "clips/raise.bvh"), "Frames: 21"));
  const ProcessResult all = live_ok({"clip", "info", "clips/all.glb"});
  EXPECT_TRUE(contains(all.stdout_text, "  all: 2 s")) << all.stdout_text;

  // The saved clip is the run's pose: RightArm at 2 s (frame 10 of the clip, 20 of the run).
  live_ok({"clip", "dump", "clips/raise.bvh", "--out", "raise.csv"});
  const PoseTable run = read_poses(work() / "out/poses.csv");
  const PoseTable clip = read_poses(work() / "raise.csv");
  const glm::dquat a = run.at(20, "RightArm").q, b = clip.at(10, "RightArm", "raise").q;
  EXPECT_LT(angle(a, b), kFloatAngle);
}

TEST_F(CliTest, RecordEntryErrorsNameTheirPlace) {
  struct Case {
    std::string record;
    std::string says;
  };
  const std::vector<Case> cases = {
      {R"({"clip": "x", "bones": ["RightWing"]})", "tasks.json: record[0].bones[0]: "},
      {R"({"clip": "x", "start": 3, "end": 1})", "tasks.json: record[0].end: "},
      {R"({"clip": "x", "save": "x.fbx"})", "tasks.json: record[0].save: "},
      {R"({"bones": ["Hips"]})", "tasks.json: record[0]: "},
      {R"({"clip": "x", "character": "alice"})", "tasks.json: record[0].character: "},
  };
  for (const Case& c : cases) {
    write_file(work() / "tasks.json", R"({"tasks": [], "record": [)" + c.record + "]}");
    const ProcessResult result = live({"run", "--tasks", "tasks.json", "-o", "out"});
    EXPECT_EQ(result.exit_code, 1) << c.record << "\n" << result.describe();
    EXPECT_TRUE(contains(result.stderr_text, c.says)) << c.says << "\n" << result.describe();
  }
  EXPECT_FALSE(fs::exists(work() / "out"));
}

TEST_F(CliTest, ScenesLoadGltfModelsAndClipFiles) {
  write_file(work() / "scene.json",
             R"({ "characters": [
                  { "name": "fox", "model": ")" +
                 gltf_fixture("Fox.glb").string() + R"(", "position": [1, 0, 0] },
                  { "name": "walker", "clips": [")" +
                 bvh_fixture("makehuman_walk1.bvh").string() + R"("] } ] })");
  write_file(work() / "tasks.json", R"({ "tasks": [
      { "id": "head", "mcm": "pose", "character": "fox", "bones": ["b_Head_05"], "start": 0,
        "end": 1, "params": { "euler_deg": [0, 30, 0] } } ] })");
  live_ok(
      {"run", "-q", "--scene", "scene.json", "--tasks", "tasks.json", "--fps", "10", "-o", "out"});
  const PoseTable poses = read_poses(work() / "out/poses.csv");
  const glm::dquat head = poses.at(5, "b_Head_05", "fox").q;
  EXPECT_NEAR(glm::degrees(2.0 * std::acos(std::min(1.0, std::fabs(head.w)))), 30.0, 1e-3);
}

TEST_F(CliTest, ASceneWithABrokenModelNamesTheSceneTheFieldAndTheModel) {
  write_file(work() / "scene.json",
             R"({ "characters": [ { "name": "x", "model": ")" +
                 (data_dir() / "bad-gltf" / "unresolved_channel_target.gltf").string() +
                 R"(" } ] })");
  const ProcessResult result = live({"run", "--scene", "scene.json", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "scene.json: characters[0].model: "))
      << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "unresolved_channel_target.gltf")) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "animations[0].channels[0]")) << result.describe();
}

}  // namespace
}  // namespace live::test::cli
