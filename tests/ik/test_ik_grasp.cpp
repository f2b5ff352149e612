// The grasp: "grasp the red box" on the default scene, the humanoid standing where a walk to the
// box stops (0.4 to 0.5 m from its centre, facing it): the palm lies on the face that looks at
// the character, turned against it, and the hand's solid stays out of the box; the chest and the
// shoulder help when the arm alone falls short. Measured on the session's poses, frame by frame,
// by the order library of both languages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "live/host/humanoid.hpp"
#include "live/host/orders.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;

// The signed distance from a point to an axis-aligned box (negative inside).
double box_distance(const glm::dvec3& p, const glm::dvec3& centre, const glm::dvec3& half) {
  const glm::dvec3 q = glm::abs(p - centre) - half;
  const double outside = glm::length(glm::max(q, glm::dvec3(0.0)));
  const double inside = std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
  return outside + inside;
}

// The default scene with the humanoid moved to stand `distance` m in front of the red box (on
// the box's -Z side, facing +Z, towards it).
Scene scene_before_the_box(double distance) {
  Scene scene = default_scene();
  const SceneObject& box = *scene.find_object("red box");
  const glm::vec3 to(box.position.x, 0.0f, box.position.z - static_cast<float>(distance));
  SceneCharacter& character = scene.characters[0];
  character.rest_root_translation += to - character.position;
  character.position = to;
  return scene;
}

struct GraspFigures {
  double worst_palm_gap = 0;  // m, the palm's surface from the face's plane
  double worst_depth = 0;     // m, how far the hand's solid goes into the box
  double worst_depth_time = 0;
  double worst_palm_angle = 0;    // deg, the palm's normal from the face's inward normal
  double worst_outside_face = 0;  // m, the palm's point beyond the face's edges
  double chest_turn = 0;          // deg, how far the grasp moved the chest
  double reported_error = -1;     // the task's error_m metric at the end
  int frames = 0;
};

GraspFigures grasp(const PluginRegistry& plugins, const char* unit, double distance) {
  Session session(scene_before_the_box(distance), plugins, SessionSettings{60.0});
  auto created = DecisionUnit::create(session, plugins, unit);
  EXPECT_TRUE(created) << (created ? "" : created.error().message);
  if (!created) return {};
  auto outcome = created.value()->handle("grasp the red box", 0.0);
  EXPECT_TRUE(outcome) << (outcome ? "" : outcome.error().message);

  const SceneObject& box = *session.scene().find_object("red box");
  const glm::dvec3 centre(box.position), half = 0.5 * glm::dvec3(box.size);
  const std::shared_ptr<Character> humanoid = make_humanoid_character();
  const Skeleton& skeleton = *humanoid->skeleton;
  const uint32_t hand = *skeleton.find_bone("RightHand");
  const uint32_t chest = *skeleton.find_bone("Chest");
  const BoneProperties& solid = humanoid->bone_properties[hand];
  const glm::dvec3 axis = glm::normalize(glm::dvec3(solid.limit.twist_axis));
  const double radius = solid.shape_size.x, half_length = 0.5 * solid.shape_size.y;
  const glm::dvec3 palm_centre(-0.085, 0, 0), palm_normal(0, -1, 0);  // the order's effector

  GraspFigures figures;
  for (int frame = 0; frame <= 180; ++frame) {  // 3 s at 60 fps
    session.step();
    const double t = session.time();
    const Pose& pose = session.scheduler(0).pose();
    const glm::dmat4 m = glm::dmat4(glm::make_mat4(pose.world_matrices[hand].m));
    const glm::dquat r = glm::normalize(glm::quat_cast(glm::dmat3(m)));
    auto world = [&](const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); };
    // The solid, the whole time the grasp runs: never deeper than 1 cm.
    if (t >= 0.0) {
      const glm::dvec3 c(solid.shape_center.x, solid.shape_center.y, solid.shape_center.z);
      for (int s = 0; s <= 40; ++s) {
        const glm::dvec3 p = world(c + axis * (half_length * (2.0 * s / 40 - 1.0)));
        const double depth = radius - box_distance(p, centre, half);
        if (depth > figures.worst_depth) figures.worst_depth_time = t;
        figures.worst_depth = std::max(figures.worst_depth, depth);
      }
    }
    // Once faded in and until it fades out: the palm on the face.
    if (t < 0.6 || t > 2.45) continue;
    ++figures.frames;
    const glm::dvec3 palm = world(palm_centre) + radius * (r * palm_normal);
    const double face = centre.z - half.z;  // the face looking at the character (-Z)
    figures.worst_palm_gap = std::max(figures.worst_palm_gap, std::fabs(palm.z - face));
    const double beyond =
        std::max(std::fabs(palm.x - centre.x) - half.x, std::fabs(palm.y - centre.y) - half.y);
    figures.worst_outside_face = std::max(figures.worst_outside_face, beyond);
    const double cosine = glm::dot(r * palm_normal, glm::dvec3(0, 0, 1));
    figures.worst_palm_angle =
        std::max(figures.worst_palm_angle, std::acos(std::clamp(cosine, -1.0, 1.0)) * kDegrees);
    figures.chest_turn = std::max(
        figures.chest_turn,
        test::angle_between(pose.local_rotations[chest], live_quat{0, 0, 0, 1}) * kDegrees);
  }
  if (const Session::TaskMetrics* metrics = session.task_metrics("grasp")) {
    for (const auto& [name, value] : *metrics)
      if (name == "error_m") figures.reported_error = value;
  }
  return figures;
}

class IkGrasp : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { test::load_real_plugins(plugins_); }
  PluginRegistry plugins_;
};

TEST_P(IkGrasp, ThePalmLiesOnTheBoxFaceAndTheHandStaysOut) {
  for (double distance : {0.4, 0.45, 0.5}) {
    SCOPED_TRACE("standing " + std::to_string(distance) + " m from the box");
    const GraspFigures f = grasp(plugins_, GetParam(), distance);
    EXPECT_GT(f.frames, 60);
    EXPECT_LE(f.worst_palm_gap, 0.02);
    EXPECT_LE(f.worst_depth, 0.01);
    EXPECT_LE(f.worst_outside_face, 0.0);
    EXPECT_LE(f.worst_palm_angle, 5.0);
    EXPECT_GE(f.reported_error, 0.0);
    EXPECT_LE(f.reported_error, 0.01);
    std::printf(
        "%s %.2f m: gap %.4f depth %.4f at %.2f s angle %.2f outside %.4f chest %.2f error %.4f\n",
        GetParam(), distance, f.worst_palm_gap, f.worst_depth, f.worst_depth_time,
        f.worst_palm_angle, f.worst_outside_face, f.chest_turn, f.reported_error);
  }
}

// The nearest point of the segment [a, b] to p.
glm::dvec3 nearest_on_segment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return a + t * ab;
}

// A handle, a vertical bar (a capsule) in front of the humanoid at the origin: the palm goes onto
// its nearest side, turned against it, and the hand's solid stays out of it.
TEST_P(IkGrasp, ThePalmClosesOnAHandleWithoutGoingIntoIt) {
  Scene scene = default_scene();
  SceneObject handle;
  handle.name = "handle";
  handle.shape = LIVE_SHAPE_CAPSULE;
  handle.size = glm::vec3(0.02f, 0.3f, 0.0f);  // 2 cm thick, 30 cm of bar
  handle.position = glm::vec3(-0.15f, 1.1f, 0.4f);
  scene.objects.push_back(handle);
  Session session(std::move(scene), plugins_, SessionSettings{60.0});
  auto created = DecisionUnit::create(session, plugins_, GetParam());
  ASSERT_TRUE(created) << created.error().message;
  ASSERT_TRUE(created.value()->handle("grasp the handle", 0.0));
  const std::shared_ptr<Character> humanoid = make_humanoid_character();
  const uint32_t hand = *humanoid->skeleton->find_bone("RightHand");
  const BoneProperties& solid = humanoid->bone_properties[hand];
  const glm::dvec3 axis = glm::normalize(glm::dvec3(solid.limit.twist_axis));
  const glm::dvec3 centre(solid.shape_center.x, solid.shape_center.y, solid.shape_center.z);
  const double radius = solid.shape_size.x, half_length = 0.5 * solid.shape_size.y;
  const glm::dvec3 bar_a(-0.15, 0.95, 0.4), bar_b(-0.15, 1.25, 0.4);
  double worst_depth = 0, worst_gap = 0, worst_angle = 0;
  for (int frame = 0; frame <= 180; ++frame) {
    session.step();
    const double t = session.time();
    const glm::dmat4 m =
        glm::dmat4(glm::make_mat4(session.scheduler(0).pose().world_matrices[hand].m));
    const glm::dquat r = glm::normalize(glm::quat_cast(glm::dmat3(m)));
    for (int k = 0; k <= 40; ++k) {
      const glm::dvec3 p(m * glm::dvec4(centre + axis * (half_length * (2.0 * k / 40 - 1.0)), 1));
      const double gap = glm::length(p - nearest_on_segment(p, bar_a, bar_b)) - 0.02;
      worst_depth = std::max(worst_depth, radius - gap);
    }
    if (t < 0.6 || t > 2.45) continue;
    const glm::dvec3 palm_normal = r * glm::dvec3(0, -1, 0);
    const glm::dvec3 palm = glm::dvec3(m * glm::dvec4(-0.085, 0, 0, 1)) + radius * palm_normal;
    const glm::dvec3 on_axis = nearest_on_segment(palm, bar_a, bar_b);
    worst_gap = std::max(worst_gap, std::fabs(glm::length(palm - on_axis) - 0.02));
    const glm::dvec3 outwards = glm::normalize(palm - on_axis);
    worst_angle = std::max(
        worst_angle, std::acos(std::clamp(-glm::dot(palm_normal, outwards), -1.0, 1.0)) * kDegrees);
  }
  double reported_deg = -1;
  for (const auto& [name, value] : *session.task_metrics("grasp"))
    if (name == "rotation_error_deg") reported_deg = value;
  std::printf("%s handle: gap %.4f depth %.4f angle %.2f, reported %.2f deg\n", GetParam(),
              worst_gap, worst_depth, worst_angle, reported_deg);
  EXPECT_LE(worst_gap, 0.02);
  EXPECT_LE(worst_depth, 0.01);
  // The palm turned against the surface normal at its goal point within the solver's threshold;
  // the order's 5 mm position threshold lets the palm sit up to 5 mm round a 2 cm bar from that
  // point, where the bar's normal is up to 14 degrees away.
  EXPECT_GE(reported_deg, 0.0);
  EXPECT_LE(reported_deg, 2.0);
  EXPECT_LE(worst_angle, 15.0);
}

INSTANTIATE_TEST_SUITE_P(Orders, IkGrasp, ::testing::Values("livescript", "lua"));

}  // namespace
}  // namespace live
