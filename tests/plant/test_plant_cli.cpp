// The plant MCM as a user runs it: `live run` with the keyed walk (the built-in humanoid's
// hand-keyed walk, baked to tests/data/plant/keyed_walk.glb, whose feet slide 9 cm (toes) and
// 52 cm (heels) per contact) under a plant task on the legs, measured by the run's own motion
// report (metrics.json: issue 17's contacts, slides, depths and angular speeds); bad parameters
// and characters refused with the parameter named.
#include "cli_test.hpp"

namespace live::test::cli {
namespace {

fs::path plant_fixture(const std::string& name) {
  return data_dir() / "plant" / name;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class PlantWalk : public CliTest {
 protected:
  // Runs the walk of `tasks` for 5.9 s at 60 fps; its poses and report go to `name`.csv and
  // `name`/.
  PoseTable run(const std::string& tasks, const std::string& name) {
    // Without the host's idle: the walk and the plant alone, so that what moves is theirs.
    live_ok({"run", "-q", "--no-idle", "--scene", plant_fixture("keyed_walk_scene.json").string(),
             "--tasks", plant_fixture(tasks).string(), "--duration", "5.9", "--fps", "60",
             "--dump-poses", name + ".csv", "-o", name});
    return read_poses(work() / (name + ".csv"));
  }
  nlohmann::json report(const std::string& name) {
    const nlohmann::json metrics = read_json(work() / name / "metrics.json");
    EXPECT_EQ(metrics["characters"].size(), 1u);
    return metrics["characters"][0];
  }
};

TEST_F(PlantWalk, HoldsTheFeetOfAWalkWhoseFeetSlide) {
  run("walk_alone.json", "alone");
  run("walk_planted.json", "planted");
  const nlohmann::json before = report("alone"), after = report("planted");
  const nlohmann::json& slide_before = before["feet"]["slide"];
  const nlohmann::json& slide = after["feet"]["slide"];
  // The walk on its own slides and goes into the ground...
  EXPECT_GT(slide_before["heel"]["median_m"].get<double>(), 0.4) << slide_before;
  EXPECT_GT(slide_before["toe"]["median_m"].get<double>(), 0.05) << slide_before;
  EXPECT_GT(before["ground"]["deepest_foot_joint"]["below_standing_m"].get<double>(), 0.04);
  // ...and under the plant task its feet stay put: issue 17's bounds, heels and toes apart.
  for (const char* kind : {"heel", "toe"}) {
    EXPECT_GE(slide[kind]["contacts"].get<int>(), 10) << kind << ": one a step: " << slide;
    EXPECT_LT(slide[kind]["median_m"].get<double>(), 0.01) << kind << ": " << slide;
    EXPECT_LT(slide[kind]["max_m"].get<double>(), 0.03) << kind << ": " << slide;
  }
  EXPECT_LT(after["ground"]["deepest_foot_joint"]["below_standing_m"].get<double>(), 0.01)
      << after["ground"];
  EXPECT_LT(after["angular_speed"]["max"]["speed_deg_s"].get<double>(), 720.0)
      << after["angular_speed"]["max"];
  // Locks and releases without a pop: a bone's angular velocity never changes by more than
  // 600 deg/s from one frame to the next (563 in the first step from standing, where the walk
  // blends in from the rest pose and a foot stops within a frame as it plants; under 300 in the
  // steps after), and the plant task's own start is gentler than that.
  EXPECT_LT(after["angular_speed"]["max_jump"]["jump_deg_s"].get<double>(), 600.0)
      << after["angular_speed"]["max_jump"];
  for (const nlohmann::json& bone : after["angular_speed"]["bones"]) {
    if (bone["max_jump_time_s"].get<double>() > 1.1) {
      EXPECT_LT(bone["max_jump_deg_s"].get<double>(), 300.0) << bone;
    }
  }
  EXPECT_LT(after["angular_speed"]["at_boundaries"]["max_jump"]["jump_deg_s"].get<double>(), 500.0)
      << after["angular_speed"]["at_boundaries"];
  // It says what it held, through live.host.task-metric/1.
  const nlohmann::json& tasks = after["tasks"];
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[1]["id"], "plant");
  EXPECT_GE(tasks[1]["figures"]["contacts"].get<double>(), 20.0);
  EXPECT_LT(tasks[1]["figures"]["lock_error_m"].get<double>(), 0.03);
}

TEST_F(PlantWalk, LeavesTheRootAndEveryBoneAboveTheLegsWhereTheWalkPutsThem) {
  const PoseTable alone = run("walk_alone.json", "alone");
  const PoseTable planted = run("walk_planted.json", "planted");
  ASSERT_EQ(alone.rows.size(), planted.rows.size());
  size_t compared = 0, changed = 0;
  for (const PoseRow& row : alone.rows) {
    const PoseRow& other = planted.at(row.frame, row.bone);
    const bool leg = row.bone.find("Leg") != std::string::npos ||
                     row.bone.find("Foot") != std::string::npos ||
                     row.bone.find("Toe") != std::string::npos;
    if (leg) {
      if (glm::length(other.p - row.p) > 0.01) ++changed;
      continue;
    }
    EXPECT_TRUE(same_rotation(other.q, row.q)) << row.bone << " frame " << row.frame;
    EXPECT_TRUE(same_position(other.p, row.p)) << row.bone << " frame " << row.frame;
    ++compared;
  }
  EXPECT_EQ(compared, 355u * 13u);  // 355 frames of the 13 bones outside the legs
  EXPECT_GT(changed, 355u);         // and the legs did move
}

TEST_F(PlantWalk, SaysHowManyContactsItHeldAndHowWell) {
  run("walk_planted.json", "planted");
  const std::string summary = read_file(work() / "planted" / "summary.txt");
  // "status: N contacts, largest lock error X mm", kept after the task ended.
  const size_t at = summary.find("status: ");
  ASSERT_NE(at, std::string::npos) << summary;
  const std::string status = summary.substr(at, summary.find('\n', at) - at);
  EXPECT_TRUE(matches(status, "status: # contacts, largest lock error #.# mm")) << status;
  EXPECT_GE(std::stoi(status.substr(8)), 20) << status;
}

struct BadPlant {
  std::string name;
  std::string bones;   // JSON
  std::string params;  // JSON
  std::string where;   // the parameter
  std::vector<std::string> says;
};

void PrintTo(const BadPlant& bad, std::ostream* out) {
  *out << bad.name;
}

class BadPlantParameters : public CliTest, public ::testing::WithParamInterface<BadPlant> {};

TEST_P(BadPlantParameters, AreRefusedWithOneMessageNamingTheParameter) {
  const BadPlant& bad = GetParam();
  const fs::path file = work() / "bad.json";
  write_file(file,
             "{ \"tasks\": [ { \"id\": \"plant\", \"mcm\": \"plant\", \"bones\": " + bad.bones +
                 ", \"start\": 0, \"end\": 1, \"priority\": \"high\", \"params\": " + bad.params +
                 " } ] }");
  const ProcessResult result =
      live({"run", "--tasks", file.string(), "--duration", "1", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stderr_text);
  ASSERT_EQ(lines.size(), 1u) << result.stderr_text;
  const std::string expected = "error: " + file.string() + ": tasks[0].params." + bad.where;
  EXPECT_EQ(lines.front().rfind(expected, 0), 0u)
      << "expected the message to start with\n  " << expected << "\nfound\n  " << lines.front();
  for (const std::string& part : bad.says)
    EXPECT_TRUE(contains(lines.front(), part))
        << "expected \"" << part << "\" in\n  " << lines.front();
  EXPECT_FALSE(fs::exists(work() / "out")) << "nothing may be written";
}

INSTANTIATE_TEST_SUITE_P(
    Plant, BadPlantParameters,
    ::testing::Values(
        BadPlant{"UnknownHeel",
                 "[\"legs\"]",
                 "{\"left_foot\": [\"LeftHeel\", \"LeftToe\"]}",
                 "left_foot: ",
                 {"the heel: expected a bone of the character, found \"LeftHeel\""}},
        BadPlant{"ToeNotUnderTheHeel",
                 "[\"legs\"]",
                 "{\"right_foot\": [\"RightToe\", \"RightFoot\"]}",
                 "right_foot: ",
                 {"the toe 'RightFoot' must be a child of the heel 'RightToe'"}},
        BadPlant{"NotAGroup",
                 "[\"legs\"]",
                 "{\"left_foot\": [\"arms\"]}",
                 "left_foot: ",
                 {"expected the group 'arms' to hold two bones [heel, toe], found 8"}},
        BadPlant{"HalfALeg",
                 "[\"LeftUpLeg\", \"LeftLeg\"]",
                 "{}",
                 "left_foot: ",
                 {"the task holds 'LeftLeg' but not 'LeftToe'", "hip, knee, ankle and toe"}},
        BadPlant{"OneFootTwice",
                 "[\"legs\"]",
                 "{\"right_foot\": [\"LeftFoot\", \"LeftToe\"]}",
                 "right_foot: ",
                 {"expected another foot than left_foot's bones"}},
        BadPlant{
            "ReleaseTimeZero", "[\"legs\"]", "{\"release_time\": 0}", "release_time", {"0.01"}},
        BadPlant{"NegativeContactSpeed",
                 "[\"legs\"]",
                 "{\"contact_speed\": -1}",
                 "contact_speed",
                 {"-1"}}),
    [](const auto& info) { return info.param.name; });

TEST_F(CliTest, PlantRefusesACharacterWithoutFeet) {
  const fs::path scene = work() / "tube.json";
  write_file(scene, "{ \"characters\": [ { \"name\": \"tube\", \"model\": \"" +
                        (data_dir() / "gltf" / "RiggedSimple.glb").string() + "\" } ] }");
  const fs::path tasks = work() / "plant.json";
  write_file(tasks,
             "{ \"tasks\": [ { \"id\": \"plant\", \"mcm\": \"plant\", \"bones\": [\"all\"], "
             "\"start\": 0, \"end\": 1, \"priority\": \"high\" } ] }");
  const ProcessResult result = live({"run", "--scene", scene.string(), "--tasks", tasks.string(),
                                     "--duration", "1", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text,
                       "params.left_foot: MCM 'plant' refused: the character has no group "
                       "'left_foot' ([heel, toe]) and no bones 'LeftFoot' and 'LeftToe'; name the "
                       "heel and toe bones"))
      << result.stderr_text;
}

}  // namespace
}  // namespace live::test::cli
