// Bad task and scene files, as the issue lists them. Each gets one message that names the file
// and the JSON path and says what was expected and what was found; the exit code is 1 (bad
// input, as `live --help` documents); and no output file or folder is left behind.
#include "cli_test.hpp"

namespace live::test::cli {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct BadFile {
  std::string name;     // the test's name
  std::string option;   // --tasks or --scene
  std::string fixture;  // under tests/data/tasks or tests/data/scenes
  std::string where;    // after "<file>: " (a JSON path), or after "<file>:" (line:column)
  std::vector<std::string> says;  // what the message must also say: expected, found
  std::string or_where = "";      // another acceptable place, when a line:column would do too
};

void PrintTo(const BadFile& bad, std::ostream* out) {
  *out << bad.option << " " << bad.fixture;
}

class BadInputFile : public CliTest, public ::testing::WithParamInterface<BadFile> {
 protected:
  fs::path file() const {
    return GetParam().option == "--tasks" ? task_fixture(GetParam().fixture)
                                          : scene_fixture(GetParam().fixture);
  }

  void expect_refused(const ProcessResult& result) const {
    const BadFile& bad = GetParam();
    EXPECT_EQ(result.exit_code, 1) << result.stderr_text;
    const std::vector<std::string> lines = lines_of(result.stderr_text);
    ASSERT_EQ(lines.size(), 1u) << "one message:\n" << result.stderr_text;
    const std::string& message = lines.front();
    auto prefix = [&](const std::string& where) {
      return "error: " + file().string() + (where.front() == ':' ? "" : ": ") + where;
    };
    const bool placed = message.rfind(prefix(bad.where), 0) == 0 ||
                        (!bad.or_where.empty() && message.rfind(prefix(bad.or_where), 0) == 0);
    EXPECT_TRUE(placed) << "expected the message to start with\n  " << prefix(bad.where)
                        << (bad.or_where.empty() ? "" : "\nor\n  " + prefix(bad.or_where))
                        << "\nfound\n  " << message;
    for (const std::string& part : bad.says) {
      EXPECT_TRUE(contains(message, part)) << "expected \"" << part << "\" in\n  " << message;
    }
    EXPECT_EQ(result.stdout_text, "") << "nothing ran, so nothing is reported as written";
  }
};

TEST_P(BadInputFile, IsRefusedAndLeavesNoOutputInANewNestedFolder) {
  const ProcessResult result =
      live({"run", GetParam().option, file(), "--duration", "1", "-o", "new/nested/out"});
  expect_refused(result);
  EXPECT_EQ(tree(work()), std::vector<std::string>{}) << "the working folder must stay empty";
}

TEST_P(BadInputFile, IsRefusedAndLeavesNoOutputAtTheDefaultOrDumpPaths) {
  const ProcessResult result =
      live({"run", GetParam().option, file(), "--duration", "1", "--dump-poses", "a/b/poses.csv",
            "--timeline", "c/d/timeline.json"});
  expect_refused(result);
  EXPECT_EQ(tree(work()), std::vector<std::string>{}) << "the working folder must stay empty";
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadInputFile,
    ::testing::Values(
        BadFile{"UnknownMcm",
                "--tasks",
                "bad_unknown_mcm.json",
                "tasks[1].mcm: ",
                {"expected one of the loaded MCMs (", "pose", "found \"walkk\""}},
        BadFile{"UnknownBone",
                "--tasks",
                "bad_unknown_bone.json",
                "tasks[1].bones[1]: ",
                {"expected a bone or group", "RightElbow"}},
        BadFile{"UnknownGroup",
                "--tasks",
                "bad_unknown_group.json",
                "tasks[0].bones[2]: ",
                {"expected a bone or group", "tentacles"}},
        BadFile{"UnknownCharacter",
                "--tasks",
                "bad_unknown_character.json",
                "tasks[0].character: ",
                {"expected a character of the scene (humanoid)", "robot"}},
        BadFile{"EndBeforeStart",
                "--tasks",
                "bad_end_before_start.json",
                "tasks[1].end: ",
                {"expected an end after the start (5)", "found 3"}},
        BadFile{"UnknownPriority",
                "--tasks",
                "bad_priority.json",
                "tasks[2].priority: ",
                {"expected base, low, medium or high", "found \"urgent\""}},
        BadFile{"UnknownWeightShape",
                "--tasks",
                "bad_weight_shape.json",
                "tasks[1].weight.shape: ",
                {"expected constant, rise, ease_in, bell or keys", "found \"sawtooth\""}},
        BadFile{"NegativeStart",
                "--tasks",
                "bad_negative_start.json",
                "tasks[0].start: ",
                {"expected a number in [0, ", "found -1"}},
        BadFile{"NegativeWeight",
                "--tasks",
                "bad_negative_weight.json",
                "tasks[1].weight.value: ",
                {"expected a number in [0, ", "found -2"}},
        BadFile{"NegativeFade",
                "--tasks",
                "bad_negative_fade.json",
                "tasks[0].fade_out: ",
                {"expected a number in [0, ", "found -0.5"}},
        // 1e999 overflows a double: the reader must refuse it like any other bad number.
        BadFile{"OverflowingNumber",
                "--tasks",
                "bad_overflow_number.json",
                "tasks[1].end: ",
                {"1e999"},
                ":4:77: "},
        BadFile{"ParamOutOfBounds",
                "--tasks",
                "bad_param_out_of_bounds.json",
                "tasks[0].params.euler_deg",
                {"expected a value in [-360, 360]", "found 400"}},
        BadFile{"ParamWrongType",
                "--tasks",
                "bad_param_wrong_type.json",
                "tasks[1].params.euler_deg: ",
                {"expected 3 numbers", "found \"ninety\""}},
        BadFile{"ParamUnknown",
                "--tasks",
                "bad_param_unknown.json",
                "tasks[0].params.angle: ",
                {"has no such parameter", "euler_deg, order, keys"}},
        BadFile{"ParamBadChoice",
                "--tasks",
                "bad_param_choice.json",
                "tasks[1].params.order: ",
                {"expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX", "XXY"}},
        BadFile{"ParamKeysOutOfOrder",
                "--tasks",
                "bad_param_keys_order.json",
                "tasks[0].params.keys",
                {"MCM 'pose' refused", "above the previous key's 0.5", "found 0.2"}},
        BadFile{"ParamKeysOnAnOpenTask",
                "--tasks",
                "bad_param_keys_open_end.json",
                "tasks[1].params.keys: ",
                {"MCM 'pose' refused", "needs an end"}},
        BadFile{"MalformedJson",
                "--tasks",
                "bad_malformed.json",
                ":4:5: ",
                {"malformed JSON", "unexpected '{'", "expected ']'"}},
        BadFile{"UnknownKey",
                "--tasks",
                "bad_unknown_key.json",
                "tasks[1].priorty: ",
                {"unknown key", "priority"}},
        BadFile{"DuplicateTaskId",
                "--tasks",
                "bad_duplicate_id.json",
                "tasks[2].id: ",
                {"expected an id no other task has", "found \"wave\""}},
        BadFile{"WeightShapeNeedsAnEnd",
                "--tasks",
                "bad_weight_needs_end.json",
                "tasks[1].weight.shape: ",
                {"\"bell\"", "needs an \"end\""}},
        BadFile{"UnknownBlendMode",
                "--tasks",
                "bad_blend_mode.json",
                "blend_mode: ",
                {"expected quaternion or euler", "found \"average\""}},
        BadFile{"TasksNotAnArray",
                "--tasks",
                "bad_tasks_not_array.json",
                "tasks: ",
                {"expected an array of tasks", "found an object"}},
        BadFile{"SceneUnknownKey",
                "--scene",
                "bad_unknown_key.json",
                "characters[0].postion: ",
                {"unknown key", "position"}},
        BadFile{"SceneVectorSize",
                "--scene",
                "bad_vector_size.json",
                "characters[1].position: ",
                {"expected an array of 3 numbers", "found an array of 2"}},
        BadFile{"SceneVectorValue",
                "--scene",
                "bad_vector_value.json",
                "objects[0].color[3]: ",
                {"expected a number in [0, 1]", "found 2"}},
        BadFile{"SceneDuplicateCharacter",
                "--scene",
                "bad_duplicate_character.json",
                "characters[1].name: ",
                {"expected a name no other character has", "\"alice\""}},
        BadFile{"SceneDuplicateObject",
                "--scene",
                "bad_duplicate_object.json",
                "objects[1].name: ",
                {"expected a name no other object has", "\"red box\""}},
        BadFile{"SceneUnknownShape",
                "--scene",
                "bad_shape.json",
                "objects[0].shape: ",
                {"expected box, sphere or capsule", "found \"cone\""}},
        BadFile{"SceneOverflowingNumber",
                "--scene",
                "bad_overflow_number.json",
                "objects[0].position[0]: ",
                {"1e999"},
                ":4:35: "},
        BadFile{"SceneMalformedJson",
                "--scene",
                "bad_malformed.json",
                ":4:3: ",
                {"malformed JSON", "unexpected ']'"}}),
    [](const ::testing::TestParamInfo<BadFile>& info) { return info.param.name; });

TEST_F(CliTest, MissingTaskFileIsNamed) {
  const fs::path missing = work() / "no-such-tasks.json";
  const ProcessResult result = live({"run", "--tasks", missing, "-o", "new/out"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.stderr_text, "error: " + missing.string() + ": no such file\n");
  EXPECT_EQ(tree(work()), std::vector<std::string>{});
}

TEST_F(CliTest, MissingSceneFileIsNamed) {
  const ProcessResult result = live({"run", "--scene", "no-such-scene.json", "-o", "new/out"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.stderr_text, "error: no-such-scene.json: no such file\n");
  EXPECT_EQ(tree(work()), std::vector<std::string>{});
}

TEST_F(CliTest, FolderGivenAsTaskFileIsRefused) {
  fs::create_directories(work() / "folder.json");
  const ProcessResult result = live({"run", "--tasks", "folder.json", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.stderr_text, "error: folder.json: not a regular file\n");
  EXPECT_EQ(tree(work()), std::vector<std::string>{"folder.json"});
}

// The outputs of an earlier run in the same folder survive a failed run, untouched, and no
// temporary file is left beside them.
TEST_F(CliTest, FailedRunKeepsTheOutputsOfAnEarlierOne) {
  live_ok({"run", "-q", "--tasks", task_fixture("pose_hold.json"), "--duration", "1", "-o", "out"});
  const std::vector<std::string> before = tree(work());
  const std::string poses = read_file(work() / "out/poses.csv");
  const ProcessResult failed =
      live({"run", "--tasks", task_fixture("bad_priority.json"), "-o", "out"});
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_EQ(tree(work()), before);
  EXPECT_TRUE(read_file(work() / "out/poses.csv") == poses);
}

// Outputs are placed only when all can be: here the output folder cannot be made (a file is in
// the way) after the folders for --dump-poses and --timeline were; those go again.
TEST_F(CliTest, OutputFolderThatCannotBeMadeLeavesNothingBehind) {
  write_file(work() / "blocker", "a file, not a folder\n");
  const ProcessResult result =
      live({"run", "--tasks", task_fixture("pose_hold.json"), "--duration", "1", "--dump-poses",
            "p1/p2/poses.csv", "--timeline", "t1/timeline.json", "-o", "blocker/out"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(contains(result.stderr_text, "error: blocker/out: cannot create the directory"))
      << result.stderr_text;
  EXPECT_EQ(tree(work()), std::vector<std::string>{"blocker"});
}

TEST_F(CliTest, DumpPathThatIsAFolderIsRefused) {
  fs::create_directories(work() / "poses.csv");
  const ProcessResult result = live({"run", "--tasks", task_fixture("pose_hold.json"), "--duration",
                                     "1", "--dump-poses", "poses.csv", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(contains(result.stderr_text, "poses.csv: is a directory, expected a file name"))
      << result.stderr_text;
  EXPECT_EQ(tree(work()), std::vector<std::string>{"poses.csv"});
}

}  // namespace
}  // namespace live::test::cli
