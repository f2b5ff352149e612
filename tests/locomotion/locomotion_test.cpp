#include "locomotion_test.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include "live/io/load.hpp"
#include "live_test.hpp"

namespace live::test {
namespace {

// A foot joint is in contact within this height of its lowest over the walk, for this long.
constexpr float kContactHeight = 0.02f;
constexpr double kContactTime = 0.1;

uint32_t bone(const Skeleton& skeleton, const std::string& name) {
  for (uint32_t b = 0; b < skeleton.bone_count(); ++b)
    if (skeleton.bone_name(b) == name) return b;
  ADD_FAILURE() << "no bone " << name;
  return 0;
}

float facing_of(const Pose& pose, uint32_t left_hip, uint32_t right_hip) {
  const glm::vec3 left = pose.world_position(left_hip) - pose.world_position(right_hip);
  return std::atan2(-left.z, left.x);
}

// Per contact (a run of frames where the joint stays within kContactHeight of its lowest, for
// at least kContactTime), the largest horizontal distance from where it began.
void slides(const std::vector<glm::vec3>& track, double dt, std::vector<float>& out) {
  float lowest = HUGE_VALF;
  for (const glm::vec3& p : track)
    lowest = std::min(lowest, p.y);
  size_t i = 0;
  while (i < track.size()) {
    if (track[i].y >= lowest + kContactHeight) {
      ++i;
      continue;
    }
    size_t k = i;
    float slide = 0.0f;
    while (k < track.size() && track[k].y < lowest + kContactHeight) {
      slide = std::max(slide, std::hypot(track[k].x - track[i].x, track[k].z - track[i].z));
      ++k;
    }
    if ((k - i) * dt >= kContactTime) out.push_back(slide);
    i = k;
  }
}

}  // namespace

WalkSession stand_session(Standing& standing) {
  WalkSession out;
  out.plugins = std::make_unique<PluginRegistry>();
  load_real_plugins(*out.plugins);
  SceneLoaders loaders;
  loaders.character = [](const std::string& model) { return io::load_character(model); };
  loaders.clips = [](const std::filesystem::path& file) { return io::load_clips(file); };
  auto scene = load_scene(data_dir() / "locomotion/accad_male1.scene.json", loaders);
  EXPECT_TRUE(scene) << scene.error().message;
  if (!scene) return out;
  SessionSettings settings;
  settings.fps = 60.0;
  std::vector<std::string>* log = &out.log;
  out.session = std::make_unique<Session>(
      std::move(scene.value()), *out.plugins, settings,
      [log](live_log_level, const std::string& line) { log->push_back(line); });
  TaskSpec stand;
  stand.id = "stand";
  stand.mcm = "playback";
  stand.bones = {"all"};
  stand.start = 0.0;
  stand.end = HUGE_VAL;
  stand.priority = LIVE_PRIORITY_LOW;
  stand.params = ParamSet::defaults(*out.plugins->find_mcm("playback").descriptor);
  stand.params.find("clip")->text = "Male1_A1_Stand";
  auto added = out.session->add_task(stand);
  EXPECT_TRUE(added) << added.error().message;
  while (out.session->frames_computed() < static_cast<uint64_t>(kWalkStart * settings.fps))
    out.session->step();
  const Skeleton& skeleton = *out.session->scene().characters[0].skeleton;
  const Pose& pose = out.session->scheduler(0).pose();
  const glm::vec3 hips = pose.world_position(0);
  standing.position = glm::vec2(hips.x, hips.z);
  standing.yaw = facing_of(pose, bone(skeleton, "LeftUpLeg"), bone(skeleton, "RightUpLeg"));
  return out;
}

TaskSpec walk_spec(const PluginRegistry& plugins, const glm::vec2& goal) {
  TaskSpec walk;
  walk.id = "walk";
  walk.mcm = "locomotion";
  walk.bones = {"all"};
  walk.start = kWalkStart;
  walk.end = kWalkBound;
  walk.priority = LIVE_PRIORITY_MEDIUM;
  walk.fade_in = 0.3;
  walk.fade_out = kWalkFadeOut;
  walk.params = ParamSet::defaults(*plugins.find_mcm("locomotion").descriptor);
  walk.params.find("goal")->numbers = {goal.x, 0.0, goal.y};
  walk.params.find("start_clip")->text = "Male1_B1_StandToWalk";
  walk.params.find("walk_clip")->text = "Male1_B3_Walk";
  walk.params.find("stop_clips")->texts = {"Male1_B2_WalkToStand", "Male1_B3_Walk"};
  return walk;
}

WalkFigures walk_to(const glm::vec2& goal, Standing* standing_out,
                    const std::function<void(TaskSpec&)>& adjust) {
  WalkFigures figures;
  Standing standing;
  WalkSession run = stand_session(standing);
  if (!run.session) return figures;
  if (standing_out != nullptr) *standing_out = standing;
  Session& session = *run.session;
  TaskSpec spec = walk_spec(*run.plugins, goal);
  if (adjust) adjust(spec);
  auto walk = session.add_task(spec);
  EXPECT_TRUE(walk) << walk.error().message;
  if (!walk) return figures;

  const Skeleton& skeleton = *session.scene().characters[0].skeleton;
  const uint32_t left_hip = bone(skeleton, "LeftUpLeg"), right_hip = bone(skeleton, "RightUpLeg");
  const uint32_t feet[4] = {bone(skeleton, "LeftFoot"), bone(skeleton, "LeftToeBase"),
                            bone(skeleton, "RightFoot"), bone(skeleton, "RightToeBase")};
  const uint32_t hands[2] = {bone(skeleton, "LeftHand"), bone(skeleton, "RightHand")};
  const uint32_t shoulders[2] = {bone(skeleton, "LeftArm"), bone(skeleton, "RightArm")};
  std::vector<glm::vec3> tracks[4];
  std::vector<live_quat> previous = session.scheduler(0).pose().local_rotations;
  const double dt = session.dt();
  while (session.time() < kWalkBound + 1.0) {
    session.step();
    const Pose& pose = session.scheduler(0).pose();
    for (size_t b = 0; b < previous.size(); ++b) {
      const glm::quat a(previous[b].w, previous[b].x, previous[b].y, previous[b].z);
      const glm::quat c(pose.local_rotations[b].w, pose.local_rotations[b].x,
                        pose.local_rotations[b].y, pose.local_rotations[b].z);
      const float dot = std::min(1.0f, std::abs(glm::dot(a, c)));
      figures.max_angular_speed =
          std::max(figures.max_angular_speed, static_cast<float>(2.0f * std::acos(dot) / dt));
    }
    previous = pose.local_rotations;
    bool raised = true;
    for (uint32_t side = 0; side < 2; ++side)
      raised = raised && std::abs(pose.world_position(hands[side]).y -
                                  pose.world_position(shoulders[side]).y) < 0.08f;
    figures.tpose_frames += raised ? 1 : 0;
    const Session::TaskMetrics* metrics = session.task_metrics("walk");
    const bool arrived_now =
        metrics != nullptr && std::any_of(metrics->begin(), metrics->end(), [](const auto& m) {
          return m.first == "arrived" && m.second == 1.0;
        });
    if (!figures.arrived) {
      for (uint32_t j = 0; j < 4; ++j)
        tracks[j].push_back(pose.world_position(feet[j]));
    }
    if (arrived_now && !figures.arrived) {
      figures.arrived = true;
      figures.arrival_time = session.time();
      const glm::vec3 hips = pose.world_position(0);
      figures.stop_error = glm::length(glm::vec2(hips.x, hips.z) - goal);
      figures.facing = facing_of(pose, left_hip, right_hip);
      for (const auto& [name, value] : *metrics) {
        if (name == "stop_error_m") figures.metric_stop_error = value;
        if (name == "facing_error_deg") figures.metric_facing_error = value;
      }
    }
    if (session.scheduler(0).task_state(walk.value().task) == LIVE_TASK_KILL) {
      figures.ended_time = session.time();
      break;
    }
  }
  std::vector<float> all;
  for (const auto& track : tracks)
    slides(track, dt, all);
  std::sort(all.begin(), all.end());
  figures.contacts = static_cast<uint32_t>(all.size());
  if (!all.empty()) {
    figures.median_slide = all[all.size() / 2];
    figures.worst_slide = all.back();
  }
  return figures;
}

}  // namespace live::test
