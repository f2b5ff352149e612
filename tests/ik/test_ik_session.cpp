// The ik MCM in a session: the issue's own test (random right-arm poses within the humanoid's
// limits, posed with the pose MCM, their hand positions given to an ik task from the rest pose),
// chains named by their ends, the pole as a point and as an object, a glTF character.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live/io/load.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr double kPi = 3.14159265358979323846;

class IkSession : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("ik").descriptor, nullptr);
  }

  TaskSpec ik_task(std::vector<std::string> bones, std::vector<std::string> chain,
                   glm::dvec3 goal) const {
    TaskSpec spec;
    spec.id = "reach";
    spec.mcm = "ik";
    spec.bones = std::move(bones);
    spec.end = 10;
    spec.params = ParamSet::defaults(*plugins_.find_mcm("ik").descriptor);
    spec.params.find("chain")->texts = std::move(chain);
    spec.params.find("goal")->numbers = {goal.x, goal.y, goal.z};
    return spec;
  }

  // The task's error_m after `frames` frames.
  static double error_after(Session& session, int frames) {
    for (int frame = 0; frame < frames; ++frame)
      session.step();
    const Session::TaskMetrics* metrics = session.task_metrics("reach");
    if (metrics == nullptr) return 1e9;
    for (const auto& [name, value] : *metrics)
      if (name == "error_m") return value;
    return 1e9;
  }

  PluginRegistry plugins_;
};

// Random right-arm poses within the humanoid's limits (the shoulder's swing up to 80 degrees,
// the elbow folding 10 to 140), as the issue made them, and the hand positions they give.
std::vector<glm::dvec3> issue_goals(const PluginRegistry& plugins, int count) {
  std::mt19937 random(18);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<glm::dvec3> goals;
  for (int i = 0; i < count; ++i) {
    const double swing = 80.0 * std::sqrt(unit(random)) * kPi / 180.0;
    const double around = 2.0 * kPi * unit(random), twist = (unit(random) - 0.5) * kPi / 2.0;
    // The arm lies along -X: its swing is about an axis across X, its twist about X.
    const glm::dquat shoulder =
        glm::angleAxis(swing, glm::dvec3(0.0, std::cos(around), std::sin(around))) *
        glm::angleAxis(twist, glm::dvec3(-1.0, 0.0, 0.0));
    const glm::dvec3 shoulder_deg = test::to_degrees(
        live_quat{float(shoulder.x), float(shoulder.y), float(shoulder.z), float(shoulder.w)});
    const glm::dvec3 elbow_deg(90.0 * (unit(random) - 0.5), 10.0 + 130.0 * unit(random), 0.0);
    Session session(default_scene(), plugins, SessionSettings{});
    for (const auto& [bone, degrees] :
         {std::pair{"RightArm", shoulder_deg}, std::pair{"RightForeArm", elbow_deg}}) {
      auto added = session.add_task(
          test::pose_task(plugins, bone, {bone}, 0, 10, LIVE_PRIORITY_LOW, degrees));
      EXPECT_TRUE(added) << added.error().message;
    }
    session.step();
    goals.push_back(glm::dvec3(session.scheduler(0).pose().world_position(
        *session.scene().characters[0].skeleton->find_bone("RightHand"))));
  }
  return goals;
}

TEST_F(IkSession, TheIssuesArmGoalsAreAllReachedFromTheRestPose) {
  const std::vector<glm::dvec3> goals = issue_goals(plugins_, 20);
  for (const char* solver : {"dls", "two_bone", "ccd"}) {
    int reached = 0;
    double worst = 0;
    for (const glm::dvec3& goal : goals) {
      // The misses are counted here; their warnings are the CLI tests' concern.
      Session session(default_scene(), plugins_, SessionSettings{},
                      [](live_log_level, const std::string&) {});
      TaskSpec spec = ik_task({"right_arm"}, {"RightArm", "RightForeArm", "RightHand"}, goal);
      spec.params.find("solver")->text = solver;
      ASSERT_TRUE(session.add_task(spec));
      const double error = error_after(session, 1);  // the first frame, from the rest pose
      reached += error <= 0.001 ? 1 : 0;
      worst = std::max(worst, error);
    }
    std::printf("%-8s reached %d of 20 from the rest pose, worst %.4f m\n", solver, reached, worst);
    if (std::string(solver) == "dls") {
      EXPECT_EQ(reached, 20) << "worst " << worst << " m";  // the default
    } else {
      // Better than the issue found them (two_bone 11, CCD 9), though not the default.
      EXPECT_GE(reached, std::string(solver) == "ccd" ? 12 : 18) << solver << ", worst " << worst;
    }
  }
}

TEST_F(IkSession, AChainNamedByItsEndsIsTheLineBetweenThem) {
  const glm::dvec3 goal(-0.25, 1.25, 0.45);
  Session session(default_scene(), plugins_, SessionSettings{});
  ASSERT_TRUE(session.add_task(ik_task({"right_arm"}, {"RightShoulder", "RightHand"}, goal)));
  EXPECT_LE(error_after(session, 3), 0.001);
  // The whole line moved: the shoulder, the arm and the forearm each turned.
  const Pose& pose = session.scheduler(0).pose();
  const Skeleton& skeleton = *session.scene().characters[0].skeleton;
  for (const char* bone : {"RightShoulder", "RightArm", "RightForeArm"}) {
    EXPECT_GT(
        test::angle_between(pose.local_rotations[*skeleton.find_bone(bone)], live_quat{0, 0, 0, 1}),
        0.01)
        << bone;
  }
}

TEST_F(IkSession, TheElbowGoesTowardsThePolePointOrObject) {
  const glm::dvec3 goal(-0.35, 1.2, 0.3);
  Scene scene = default_scene();
  SceneObject marker;
  marker.name = "marker";
  marker.position = glm::vec3(-0.3f, 1.9f, -0.3f);  // above and behind the shoulder
  scene.objects.push_back(marker);
  for (int kind = 0; kind < 3; ++kind) {
    Session session(scene, plugins_, SessionSettings{});
    TaskSpec spec = ik_task({"right_arm"}, {"RightArm", "RightForeArm", "RightHand"}, goal);
    spec.params.find("solver")->text = "two_bone";
    glm::dvec3 pole(-0.3, 0.4, 0.3);                    // below the arm
    if (kind == 1) pole = glm::dvec3(-0.4, 1.3, -0.5);  // behind it
    if (kind == 2) {
      spec.params.find("pole_object")->text = "marker";
      pole = glm::dvec3(marker.position);
    } else {
      spec.params.find("pole")->numbers = {pole.x, pole.y, pole.z};
    }
    ASSERT_TRUE(session.add_task(spec));
    EXPECT_LE(error_after(session, 2), 0.001) << kind;
    const Pose& pose = session.scheduler(0).pose();
    const Skeleton& skeleton = *session.scene().characters[0].skeleton;
    const glm::dvec3 shoulder(pose.world_position(*skeleton.find_bone("RightArm")));
    const glm::dvec3 elbow(pose.world_position(*skeleton.find_bone("RightForeArm")));
    // The elbow is off the shoulder-goal line on the pole's side: within some 35 degrees of the
    // pole's plane (the elbow's hinge and the shoulder's twist limits choose the plane they
    // allow nearest it).
    const glm::dvec3 line = glm::normalize(goal - shoulder);
    const auto across = [&](const glm::dvec3& p) {
      const glm::dvec3 d = p - shoulder;
      return d - line * glm::dot(d, line);
    };
    const double side = glm::dot(glm::normalize(across(elbow)), glm::normalize(across(pole)));
    EXPECT_GT(side, 0.8) << kind;
  }
}

TEST_F(IkSession, AGltfCharactersArmReachesAGoalWithinItsLimits) {
  io::LoadCharacterOptions options;
  options.description = test::data_dir() / "ik" / "RiggedFigure.character.json";
  auto figure =
      io::load_character((test::data_dir() / "gltf" / "RiggedFigure.glb").string(), options);
  ASSERT_TRUE(figure) << figure.error().message;
  Scene scene;
  SceneCharacter character;
  character.name = "figure";
  character.model = "RiggedFigure.glb";
  character.character = figure.value();
  character.skeleton = figure.value()->skeleton;
  character.rest_root_translation = figure.value()->rest_root_translation;
  scene.characters.push_back(character);
  Session session(std::move(scene), plugins_, SessionSettings{});
  // Where the rest pose puts the right hand joint, moved 8 cm: a goal in reach.
  const uint32_t hand = *figure.value()->skeleton->find_bone("arm_joint_R_3");
  const glm::dvec3 rest_hand(figure.value()->rest_world_matrices()[hand][3]);
  const glm::dvec3 goal = rest_hand + glm::dvec3(0.05, 0.05, 0.04);
  ASSERT_TRUE(session.add_task(ik_task({"arm_joint_R_1", "arm_joint_R_2", "arm_joint_R_3"},
                                       {"arm_joint_R_1", "arm_joint_R_3"}, goal)));
  EXPECT_LE(error_after(session, 2), 0.001);
  EXPECT_LE(glm::length(glm::dvec3(session.scheduler(0).pose().world_position(hand)) - goal),
            0.001 + 1e-5);
}

}  // namespace
}  // namespace live
