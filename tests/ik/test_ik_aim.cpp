// Aiming: "look at <object>" turns the head's forward axis onto the object, the turn shared by
// the chest, the neck and the head within their limits; measured on the session's poses for
// objects in front and to the sides, with the aim error the task reports and what it logs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "live/host/orders.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegrees = 180.0 / kPi;

struct AimFigures {
  double worst_error_deg = 0;  // the head's axis from the line eyes-object, once faded in
  double reported_deg = -1;    // the task's aim_error_deg at the end
  std::vector<std::string> warnings;
  double head_share = 0, chest_share = 0;  // how far each turned, degrees
};

// The humanoid at the origin looking at a small ball `distance` m from its eyes, at an azimuth
// (degrees about +Y from +Z, positive towards +X) and an elevation.
AimFigures look(const PluginRegistry& plugins, const char* unit, double azimuth, double elevation) {
  Scene scene = default_scene();
  const glm::dvec3 eyes_at_rest(0.0, 1.65, 0.05);
  const double a = azimuth / kDegrees, e = elevation / kDegrees;
  const glm::dvec3 at = eyes_at_rest + 2.0 * glm::dvec3(std::sin(a) * std::cos(e), std::sin(e),
                                                        std::cos(a) * std::cos(e));
  SceneObject ball;
  ball.name = "ball";
  ball.shape = LIVE_SHAPE_SPHERE;
  ball.size = glm::vec3(0.05f);
  ball.position = glm::vec3(at);
  scene.objects.push_back(ball);
  AimFigures figures;
  Session session(std::move(scene), plugins, SessionSettings{30.0},
                  [&](live_log_level level, const std::string& text) {
                    if (level >= LIVE_LOG_WARNING) figures.warnings.push_back(text);
                  });
  auto created = DecisionUnit::create(session, plugins, unit);
  EXPECT_TRUE(created) << (created ? "" : created.error().message);
  if (!created) return figures;
  auto outcome = created.value()->handle("look at the ball", 0.0);
  EXPECT_TRUE(outcome) << (outcome ? "" : outcome.error().message);
  const Skeleton& skeleton = *session.scene().characters[0].skeleton;
  const uint32_t head = *skeleton.find_bone("Head"), chest = *skeleton.find_bone("Chest");
  for (int frame = 0; frame <= 75; ++frame) {  // until 2.5 s; the look fades out from 2.5 s
    session.step();
    if (session.time() < 0.6) continue;  // faded in at 0.5 s
    const Pose& pose = session.scheduler(0).pose();
    const glm::dmat4 m = glm::dmat4(glm::make_mat4(pose.world_matrices[head].m));
    const glm::dvec3 eyes(m * glm::dvec4(0.0, 0.1, 0.05, 1.0));  // the order's effector
    const glm::dvec3 forward = glm::normalize(glm::dvec3(m * glm::dvec4(0.0, 0.0, 1.0, 0.0)));
    const double cosine = glm::dot(forward, glm::normalize(at - eyes));
    figures.worst_error_deg =
        std::max(figures.worst_error_deg, std::acos(std::clamp(cosine, -1.0, 1.0)) * kDegrees);
    const live_quat identity{0, 0, 0, 1};
    figures.head_share = test::angle_between(pose.local_rotations[head], identity) * kDegrees;
    figures.chest_share = test::angle_between(pose.local_rotations[chest], identity) * kDegrees;
  }
  if (const Session::TaskMetrics* metrics = session.task_metrics("look")) {
    for (const auto& [name, value] : *metrics)
      if (name == "aim_error_deg") figures.reported_deg = value;
  }
  return figures;
}

class IkAim : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { test::load_real_plugins(plugins_); }
  PluginRegistry plugins_;
};

TEST_P(IkAim, TheHeadAimsWithin1DegreeAtObjectsInFrontAndToTheSidesWithoutAWarning) {
  for (double azimuth : {-80.0, -45.0, -20.0, 0.0, 20.0, 45.0, 80.0}) {
    for (double elevation : {-25.0, 0.0, 25.0}) {
      SCOPED_TRACE("azimuth " + std::to_string(azimuth) + ", elevation " +
                   std::to_string(elevation));
      const AimFigures f = look(plugins_, GetParam(), azimuth, elevation);
      EXPECT_LE(f.worst_error_deg, 1.0);
      EXPECT_GE(f.reported_deg, 0.0);
      EXPECT_LE(f.reported_deg, 1.0);
      EXPECT_TRUE(f.warnings.empty()) << f.warnings.front();
      // The turn is shared: the head turns most, the chest least, and the chest does turn.
      if (std::fabs(azimuth) >= 45.0) {
        EXPECT_GT(f.chest_share, 1.0);
        EXPECT_GT(f.head_share, f.chest_share);
      }
    }
  }
}

TEST(IkAimLimits, AnAimTheJointsStopShortSaysSoInDegreesNotOutOfReach) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  Scene scene = default_scene();
  SceneObject ball;
  ball.name = "ball";
  ball.shape = LIVE_SHAPE_SPHERE;
  ball.size = glm::vec3(0.05f);
  ball.position = glm::vec3(0.0f, 1.6f, -2.0f);  // behind the head, which alone cannot turn to it
  scene.objects.push_back(ball);
  std::vector<std::string> warnings;
  Session session(std::move(scene), plugins, SessionSettings{30.0},
                  [&](live_log_level level, const std::string& text) {
                    if (level >= LIVE_LOG_WARNING) warnings.push_back(text);
                  });
  TaskSpec spec;
  spec.id = "look";
  spec.mcm = "ik";
  spec.bones = {"Head"};
  spec.end = 2;
  spec.params = ParamSet::defaults(*plugins.find_mcm("ik").descriptor);
  spec.params.find("chain")->texts = {"Head"};
  spec.params.find("goal_object")->text = "ball";
  spec.params.find("aim_axis")->numbers = {0, 0, 1};
  ASSERT_TRUE(session.add_task(spec));
  for (int frame = 0; frame < 45; ++frame)
    session.step();
  session.finish();
  double reported = -1;
  for (const auto& [name, value] : *session.task_metrics("look"))
    if (name == "aim_error_deg") reported = value;
  // The head's swing stops at 40 degrees and its twist at 60: far from the half turn wanted.
  EXPECT_GT(reported, 60.0);
  EXPECT_LT(reported, 180.0);
  ASSERT_GE(warnings.size(), 2u);  // when it happened, and when the task ended
  EXPECT_LE(warnings.size(), 4u);  // not every frame
  for (const std::string& warning : warnings) {
    EXPECT_EQ(warning.find("out of reach"), std::string::npos) << warning;
    EXPECT_NE(warning.find(" deg "), std::string::npos) << warning;
  }
  EXPECT_NE(session.task_status("look")->find("deg off"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Orders, IkAim, ::testing::Values("livescript", "lua"));

}  // namespace
}  // namespace live
