// The playback MCM's root modes (playback_root.hpp): in place (the clip's steps on the root as
// the blend left it) and warp (a root goal reached at the clip's end). The jobs alone, then the
// real plugin in a session on the built-in humanoid: an idle after a walk, sitting on seats of
// several heights, and the refusals of parameters that do not go together.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "live/host/session.hpp"
#include "live_test.hpp"
#include "playback_root.hpp"

namespace live {
namespace {

using playback::angle_difference;
using playback::InPlaceRoot;
using playback::RootWarp;
using playback::with_yaw;
using playback::yaw_of;
using playback::yaw_rotation;

constexpr double kPi = 3.14159265358979323846;
constexpr float kDegree = static_cast<float>(kPi / 180.0);

glm::quat about_x(float degrees) {
  return glm::angleAxis(degrees * kDegree, glm::vec3(1, 0, 0));
}

TEST(PlaybackRoot, TheYawIsTheTwistAboutUpAndTheTiltStaysWhenItIsReplaced) {
  for (float heading : {-170.0f, -90.0f, 0.0f, 30.0f, 179.0f}) {
    const glm::quat tilted = yaw_rotation(heading * kDegree) * about_x(20.0f);
    EXPECT_NEAR(yaw_of(tilted), heading * kDegree, 1e-5f) << heading;
    const glm::quat turned = with_yaw(tilted, 45.0f * kDegree);
    EXPECT_NEAR(yaw_of(turned), 45.0f * kDegree, 1e-5f) << heading;
    // The same tilt: the turned rotation is the tilted one turned about +Y.
    const glm::quat expected = yaw_rotation(45.0f * kDegree) * about_x(20.0f);
    EXPECT_GT(std::fabs(glm::dot(turned, expected)), 1.0f - 1e-6f) << heading;
  }
  EXPECT_NEAR(angle_difference(170.0f * kDegree, -170.0f * kDegree), -20.0f * kDegree, 1e-5f);
  EXPECT_NEAR(angle_difference(-170.0f * kDegree, 170.0f * kDegree), 20.0f * kDegree, 1e-5f);
}

// A clip that turns 1 degree a frame and steps 1 cm a frame along its heading (a curve in the
// clip's space), played in place on a root facing +X at (5, y, 2): the root takes the same
// curve from there, turned by the 90 degrees between the two headings, at the clip's height.
TEST(PlaybackRoot, InPlaceStepsGoFromWhereTheRootIsOnItsHeading) {
  InPlaceRoot root;
  glm::quat rotation = yaw_rotation(90.0f * kDegree);
  glm::vec3 translation(5.0f, 0.3f, 2.0f);
  glm::vec3 clip_position(0.0f, 0.9f, 0.0f);
  for (int frame = 0; frame < 30; ++frame) {
    const float clip_heading = static_cast<float>(frame) * kDegree;
    if (frame > 0) {
      const float before = static_cast<float>(frame - 1) * kDegree;
      clip_position += 0.01f * glm::vec3(std::sin(before), 0.0f, std::cos(before));
    }
    InPlaceRoot::Frame in;
    in.clip_rotation = yaw_rotation(clip_heading) * about_x(5.0f);
    in.clip_position = &clip_position;
    in.previous_rotation = rotation;
    in.previous_translation = translation;
    in.continues = frame > 0;
    const InPlaceRoot::Result out = root.step(in);
    rotation = out.rotation;
    translation = out.translation;
    EXPECT_NEAR(translation.y, 0.9f, 1e-6f) << "the clip's height";
  }
  EXPECT_NEAR(yaw_of(rotation), (90.0f + 29.0f) * kDegree, 1e-4f);
  // 29 steps of 1 cm, each along the root's heading of the frame before: 90, 91, ... 118.
  glm::vec3 expected(5.0f, 0.0f, 2.0f);
  for (int k = 0; k < 29; ++k) {
    const float h = (90.0f + static_cast<float>(k)) * kDegree;
    expected += 0.01f * glm::vec3(std::sin(h), 0.0f, std::cos(h));
  }
  EXPECT_NEAR(translation.x, expected.x, 1e-5f);
  EXPECT_NEAR(translation.z, expected.z, 1e-5f);
  // The tilt is the clip's: 5 degrees about the root's own X.
  const glm::quat tilt = glm::conjugate(yaw_rotation(yaw_of(rotation))) * rotation;
  EXPECT_GT(std::fabs(glm::dot(tilt, about_x(5.0f))), 1.0f - 1e-6f);
}

TEST(PlaybackRoot, AFrameThatDoesNotContinueTakesNoStep) {
  InPlaceRoot root;
  InPlaceRoot::Frame in;
  const glm::vec3 first(0.0f, 1.0f, 0.0f), later(3.0f, 1.0f, 3.0f);
  in.clip_position = &first;
  in.previous_translation = glm::vec3(1.0f, 0.0f, 1.0f);
  root.step(in);
  in.clip_position = &later;
  in.clip_rotation = yaw_rotation(1.0f);
  in.continues = false;  // after STANDBY: the clip moved 4 m while it was not shown
  const InPlaceRoot::Result out = root.step(in);
  EXPECT_EQ(out.translation.x, 1.0f);
  EXPECT_EQ(out.translation.z, 1.0f);
  EXPECT_NEAR(yaw_of(out.rotation), 0.0f, 1e-6f) << "the root's heading, not the clip's";
}

TEST(PlaybackRoot, AWarpSpreadsTheDifferenceSmoothlyAndEndsOnIt) {
  RootWarp warp;
  warp.offset = glm::vec3(0.3f, -0.1f, 0.2f);
  warp.yaw = 0.5f;
  warp.from = 1.0;
  warp.to = 3.0;
  EXPECT_EQ(warp.share(0.5), 0.0f);
  EXPECT_EQ(warp.share(1.0), 0.0f);
  EXPECT_NEAR(warp.share(2.0), 0.5f, 1e-6f);
  EXPECT_EQ(warp.share(3.0), 1.0f);
  EXPECT_EQ(warp.share(4.0), 1.0f);
  const glm::vec3 end = warp.translation(glm::vec3(1.0f, 1.0f, 1.0f), 3.0);
  EXPECT_EQ(end, glm::vec3(1.3f, 0.9f, 1.2f));
  EXPECT_NEAR(yaw_of(warp.rotation(glm::quat(1, 0, 0, 0), 3.0)), 0.5f, 1e-6f);
  // Smooth: no step in the share's rate at either end (a smoothstep).
  EXPECT_LT(warp.share(1.01), 1e-3f);
  EXPECT_GT(warp.share(2.99), 1.0f - 1e-3f);
}

// The real plugin in a session on the built-in humanoid.
class PlaybackRootSession : public ::testing::Test {
 protected:
  static constexpr double kFps = 60.0;

  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("playback").descriptor, nullptr);
  }

  // A closed two-second cycle that sways the hips 3 cm to the side and 5 degrees about +Y, and
  // bobs them 1 cm: an idle of the kind a capture gives.
  static Clip sway_clip() {
    Clip clip;
    clip.name = "sway";
    clip.source = "test";
    clip.frame_rate = 30.0f;
    clip.bone_names = {"Hips"};
    Track rotation, translation;
    rotation.target = TrackTarget::rotation;
    translation.target = TrackTarget::translation;
    for (int k = 0; k <= 60; ++k) {
      const float t = static_cast<float>(k) / 30.0f;
      const float phase = static_cast<float>(2.0 * kPi) * t / 2.0f;
      rotation.times.push_back(t);
      translation.times.push_back(t);
      const glm::quat q = yaw_rotation(5.0f * kDegree * std::sin(phase));
      rotation.values.insert(rotation.values.end(), {q.x, q.y, q.z, q.w});
      translation.values.insert(translation.values.end(),
                                {0.03f * std::sin(phase), 0.94f + 0.01f * std::cos(phase), 0.0f});
    }
    clip.tracks = {rotation, translation};
    return clip;
  }

  Session& start(Scene scene) {
    SessionSettings settings;
    settings.fps = kFps;
    session_ = std::make_unique<Session>(std::move(scene), plugins_, settings,
                                         [](live_log_level, const std::string&) {});
    return *session_;
  }

  TaskSpec playback(const std::string& id, const std::string& clip, live_priority priority) const {
    TaskSpec spec;
    spec.id = id;
    spec.mcm = "playback";
    spec.bones = {"all"};
    spec.priority = priority;
    spec.params = ParamSet::defaults(*plugins_.find_mcm("playback").descriptor);
    spec.params.find("clip")->text = clip;
    spec.params.find("root_motion")->number = 1;
    return spec;
  }

  void add(const TaskSpec& spec) {
    auto added = session_->add_task(spec);
    ASSERT_TRUE(added) << added.error().message;
  }

  const Pose& pose() const { return session_->scheduler(0).pose(); }
  float heading() const { return yaw_of(test_quat(pose().local_rotations[0])); }
  static glm::quat test_quat(const live_quat& q) { return glm::quat(q.w, q.x, q.y, q.z); }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
};

// The idle (base priority, in place) under a walk that goes 3 s towards +X: when the walk fades
// out, the idle keeps the root where the walk left it and facing where it faced; it sways there
// for 30 s without drifting.
TEST_F(PlaybackRootSession, AnIdleAfterAWalkStaysWhereTheWalkStoppedWithoutDrift) {
  Scene scene = default_scene();
  ASSERT_TRUE(scene.characters[0].character->library.add(sway_clip()));
  start(std::move(scene));
  TaskSpec walk = playback("walk", "walk", LIVE_PRIORITY_MEDIUM);
  walk.end = 3.0;
  walk.fade_out = 0.3;
  walk.params.find("cyclic")->number = 1;
  walk.params.find("heading_deg")->number = 90.0;
  add(walk);
  TaskSpec idle = playback("idle", "sway", LIVE_PRIORITY_BASE);
  idle.params.find("cyclic")->number = 1;
  idle.params.find("root_mode")->text = "in_place";
  add(idle);

  std::vector<glm::vec3> roots;
  std::vector<float> headings;
  while (session_->time() < 33.0 - 1e-9 || session_->frames_computed() == 0) {
    session_->step();
    roots.push_back(pose().root_translation);
    headings.push_back(heading());
  }
  const size_t stop = static_cast<size_t>(std::lround(3.0 * kFps));  // the walk's end
  ASSERT_GT(roots[stop].x, 2.0f) << "the walk went towards +X";
  // No jump: from the walk's fade-out on, the root never moves faster than the walk did.
  double fastest_walk = 0.0, fastest_after = 0.0;
  for (size_t f = 1; f < roots.size(); ++f) {
    const double step = glm::length(roots[f] - roots[f - 1]);
    (f < stop - 18 ? fastest_walk : fastest_after) =
        std::max(f < stop - 18 ? fastest_walk : fastest_after, step);
  }
  EXPECT_LE(fastest_after, fastest_walk * 1.05) << "per frame";
  // Where the walk stopped, facing where it faced: the sway around that point and heading.
  for (size_t f = stop; f < roots.size(); ++f) {
    const glm::vec2 off(roots[f].x - roots[stop].x, roots[f].z - roots[stop].z);
    ASSERT_LT(glm::length(off), 0.07f) << "frame " << f;
    // (The walk's hips turn 6 degrees either way, the sway 5: never near the clips' own 0.)
    ASSERT_LT(std::fabs(angle_difference(headings[f], 90.0f * kDegree)), 12.0f * kDegree)
        << "frame " << f;
  }
  // No drift: one frame and the same frame fourteen cycles (28 s) later, once the walk is gone.
  const size_t settled = stop + static_cast<size_t>(kFps);
  const size_t later = settled + static_cast<size_t>(28.0 * kFps);
  ASSERT_LT(later, roots.size());
  EXPECT_LT(glm::length(roots[later] - roots[settled]), 1e-3f);
  EXPECT_LT(std::fabs(angle_difference(headings[later], headings[settled])), 0.01f * kDegree);
  // ... and it does sway there.
  float swayed = 0.0f;
  for (size_t f = settled; f < settled + 120; ++f)
    swayed = std::max(swayed, glm::length(roots[f] - roots[settled]));
  EXPECT_GT(swayed, 0.02f);
}

// Warp: the sit clip, its root goal on a seat's top (0.35 to 0.55 m high) 1.5 m away, facing
// away from it: the hips end within 1 mm of the goal, on the goal's heading, and what the warp
// adds to the clip's own root path is smooth (a smoothstep of the difference over the clip).
TEST_F(PlaybackRootSession, AWarpedSitEndsOnItsGoalForSeatsOfAnyHeight) {
  const auto run = [&](const std::vector<double>& goal) {
    start(default_scene());
    TaskSpec sit = playback("sit", "sit", LIVE_PRIORITY_MEDIUM);
    sit.params.find("heading_deg")->number = 180.0;  // the clip steps back: it goes towards +Z
    if (!goal.empty()) {
      sit.params.find("root_goal")->numbers = goal;
      sit.params.find("root_goal_heading")->numbers = {-90.0};
    }
    add(sit);
    std::vector<glm::vec3> roots;
    while (session_->time() < 3.0 - 1e-9 || session_->frames_computed() == 0) {
      session_->step();
      roots.push_back(pose().root_translation);
    }
    return roots;
  };
  const std::vector<glm::vec3> own = run({});
  const float own_heading = heading();
  EXPECT_NEAR(own_heading, 0.0f, 1e-4f) << "the sit faces +Z, walking back towards -Z";
  for (float seat : {0.35f, 0.45f, 0.55f}) {
    SCOPED_TRACE(seat);
    const glm::vec3 goal(-1.2f, seat + 0.06f, 1.5f);
    const std::vector<glm::vec3> roots = run({goal.x, goal.y, goal.z});
    EXPECT_LT(glm::length(roots.back() - goal), 1e-3f)
        << roots.back().x << " " << roots.back().y << " " << roots.back().z;
    EXPECT_LT(std::fabs(angle_difference(heading(), -0.5f * static_cast<float>(kPi))),
              0.05f * kDegree);
    // The warp's share: its change of speed from frame to frame stays below what a smoothstep
    // of the whole difference over the 2 s clip gives at most (6 d / T^2, per frame squared).
    const float difference = glm::length(goal - own.back());
    const double bound = 6.0 * difference / (2.0 * kFps * 2.0 * kFps);
    double largest = 0.0;
    for (size_t f = 2; f < roots.size(); ++f) {
      const glm::vec3 added = roots[f] - own[f], before = roots[f - 1] - own[f - 1],
                      earlier = roots[f - 2] - own[f - 2];
      largest = std::max(largest, double(glm::length(added - 2.0f * before + earlier)));
    }
    EXPECT_LT(largest, 1.01 * bound) << "metres per frame per frame";
    EXPECT_GT(largest, 0.5 * bound) << "the warp did spread the difference";
  }
}

// The goal may be an object plus an offset in its frame: the chair's centre, lifted onto its top.
TEST_F(PlaybackRootSession, ARootGoalObjectIsItsCentrePlusTheOffset) {
  Session& session = start(default_scene());
  const SceneObject* chair = session.scene().find_object("chair");
  ASSERT_NE(chair, nullptr);
  TaskSpec sit = playback("sit", "sit", LIVE_PRIORITY_MEDIUM);
  sit.params.find("root_goal_object")->text = "chair";
  sit.params.find("root_goal_offset")->numbers = {0.0, 0.285, 0.0};
  add(sit);
  while (session.time() < 2.5)
    session.step();
  const glm::vec3 goal = chair->position + glm::vec3(0.0f, 0.285f, 0.0f);
  EXPECT_LT(glm::length(pose().root_translation - goal), 1e-3f);
}

TEST_F(PlaybackRootSession, ParametersThatDoNotGoTogetherAreRefusedByName) {
  start(default_scene());
  struct Case {
    const char* what;
    std::function<void(TaskSpec&)> change;
    std::string where, says;
  };
  const std::vector<Case> cases = {
      {"a goal on a cycle",
       [](TaskSpec& t) {
         t.params.find("root_goal")->numbers = {0, 0.5, 1};
         t.params.find("cyclic")->number = 1;
       },
       "params.root_goal", "cyclic clip"},
      {"a goal in place",
       [](TaskSpec& t) {
         t.params.find("root_goal")->numbers = {0, 0.5, 1};
         t.params.find("root_mode")->text = "in_place";
       },
       "params.root_goal", "root_mode anchored"},
      {"a goal without root motion",
       [](TaskSpec& t) {
         t.params.find("root_goal_object")->text = "chair";
         t.params.find("root_motion")->number = 0;
       },
       "params.root_goal_object", "root_motion true"},
      {"two goals",
       [](TaskSpec& t) {
         t.params.find("root_goal")->numbers = {0, 0.5, 1};
         t.params.find("root_goal_object")->text = "chair";
       },
       "params.root_goal_object", "either root_goal or root_goal_object"},
      {"a heading without a goal",
       [](TaskSpec& t) { t.params.find("root_goal_heading")->numbers = {90}; },
       "params.root_goal_heading", "belongs to a root goal"},
      {"an unknown object", [](TaskSpec& t) { t.params.find("root_goal_object")->text = "sofa"; },
       "params.root_goal_object", "found \"sofa\""},
      {"a goal without the root",
       [](TaskSpec& t) {
         t.params.find("root_goal")->numbers = {0, 0.5, 1};
         t.bones = {"legs"};
       },
       "params.root_goal", "root bone"},
  };
  for (const Case& c : cases) {
    TaskSpec sit = playback("sit", "sit", LIVE_PRIORITY_MEDIUM);
    c.change(sit);
    auto added = session_->add_task(sit);
    ASSERT_FALSE(added) << c.what;
    EXPECT_EQ(added.error().where, c.where) << c.what;
    EXPECT_NE(added.error().message.find(c.says), std::string::npos)
        << c.what << ": " << added.error().message;
  }
}

}  // namespace
}  // namespace live
