#include "live/host/motion_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

namespace live {

namespace {

constexpr double kMaxReservedSeconds = 60.0;

// Figures rounded to a millionth of their unit: exact enough for any bound, short to read, and
// the same whichever way the same frames arrived (a run or its pose dump).
double rounded(double x) {
  return std::round(x * 1e6) / 1e6;
}

std::string format(const char* pattern, double a, double b = 0.0) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

}  // namespace

MotionRecorder::MotionRecorder(const Session& session, uint64_t expected_frames)
    : session_(session) {
  const uint64_t reserved = std::min<uint64_t>(
      expected_frames,
      static_cast<uint64_t>(std::ceil(kMaxReservedSeconds * session.settings().fps)) + 1);
  characters_.resize(session.character_count());
  for (uint32_t c = 0; c < session.character_count(); ++c) {
    MotionFrames& frames = characters_[c];
    frames.bone_count = session.scheduler(c).skeleton().bone_count();
    frames.local_rotations.reserve(reserved * frames.bone_count);
    frames.world_positions.reserve(reserved * frames.bone_count);
  }
}

void MotionRecorder::record() {
  for (uint32_t c = 0; c < session_.character_count(); ++c) {
    const Pose& pose = session_.scheduler(c).pose();
    MotionFrames& frames = characters_[c];
    frames.local_rotations.insert(frames.local_rotations.end(), pose.local_rotations.begin(),
                                  pose.local_rotations.end());
    for (uint32_t b = 0; b < frames.bone_count; ++b)
      frames.world_positions.push_back(pose.world_position(b));
  }
}

std::vector<MotionTask> motion_tasks(const std::vector<TaskTimeline>& tasks,
                                     std::span<const BoneTimeline* const> bones,
                                     const std::string& character, const Skeleton& skeleton,
                                     double last_time) {
  std::vector<MotionTask> out;
  for (const TaskTimeline& timeline : tasks) {
    if (timeline.character != character) continue;
    MotionTask task;
    task.id = timeline.id;
    task.mcm = timeline.mcm;
    task.planned_end = timeline.end;
    task.fade_in = timeline.fade_in;
    task.fade_out = timeline.fade_out;
    for (const StateInterval& state : timeline.states) {
      if (state.state == LIVE_TASK_START && !std::isfinite(task.start)) task.start = state.from;
      // A KILL on the last frame or after it is the run's end, not the task's.
      if (state.state == LIVE_TASK_KILL && state.from < last_time - 1e-9) task.end = state.from;
    }
    std::set<uint32_t> won;
    for (const BoneTimeline* bone : bones) {
      if (bone->character != character) continue;
      const std::optional<uint32_t> index = skeleton.find_bone(bone->bone);
      if (!index) continue;
      for (const WinnerInterval& interval : bone->winners)
        if (std::find(interval.tasks.begin(), interval.tasks.end(), task.id) !=
            interval.tasks.end())
          won.insert(*index);
    }
    task.bones.assign(won.begin(), won.end());
    task.figures = timeline.metrics;
    // Sorted by name: the order a JSON object of them keeps, so that a run and its files agree.
    std::sort(task.figures.begin(), task.figures.end());
    out.push_back(std::move(task));
  }
  return out;
}

Result<MotionReport> make_motion_report(const Scene& scene, double fps,
                                        std::span<const MotionFrames> frames,
                                        const std::vector<TaskTimeline>& tasks,
                                        std::span<const BoneTimeline* const> bones) {
  MotionReport report;
  report.fps = fps;
  for (size_t c = 0; c < scene.characters.size() && c < frames.size(); ++c) {
    const SceneCharacter& placed = scene.characters[c];
    const MotionFrames& character_frames = frames[c];
    if (character_frames.frame_count() == 0) continue;
    CharacterMotionReport entry;
    entry.name = placed.name;
    entry.character = placed.character;
    const double last_time = static_cast<double>(character_frames.frame_count() - 1) / fps;
    entry.tasks = motion_tasks(tasks, bones, placed.name, *placed.skeleton, last_time);
    MotionMetricsJob job;
    job.character = placed.character.get();
    job.rest_root_translation = placed.rest_root_translation;
    job.fps = fps;
    job.local_rotations = character_frames.local_rotations;
    job.world_positions = character_frames.world_positions;
    job.tasks = entry.tasks;
    job.output = &entry.metrics;
    if (character_frames.bone_count != placed.skeleton->bone_count() || !job.run())
      return Error{"the frames of character \"" + placed.name + "\" do not fit its skeleton of " +
                   std::to_string(placed.skeleton->bone_count()) + " bones"};
    report.characters.push_back(std::move(entry));
  }
  return report;
}

namespace {

using nlohmann::json;

struct Names {
  const CharacterMotionReport& report;
  const std::string& bone(uint32_t b) const { return report.character->skeleton->bone_name(b); }
  double time(uint64_t frame) const {
    return rounded(static_cast<double>(frame) / report.metrics.fps);
  }
  json boundary(const BoundaryRef& ref) const {
    if (ref.task < 0) return nullptr;
    return {{"task", report.tasks[ref.task].id},
            {"event", boundary_kind_name(ref.kind)},
            {"time_s", time(ref.frame)}};
  }
};

json contact_json(const Names& names, const FootContact& contact) {
  const FootJointMetrics& joint = names.report.metrics.foot_joints[contact.joint];
  return {{"foot", kFootGroups[joint.foot]},     {"kind", foot_joint_kind_name(joint.kind)},
          {"bone", names.bone(joint.bone)},      {"from_s", rounded(contact.from_s)},
          {"to_s", rounded(contact.to_s)},       {"frames", contact.frames},
          {"slide_m", rounded(contact.slide_m)}, {"path_m", rounded(contact.path_m)}};
}

json feet_json(const Names& names) {
  const CharacterMotionMetrics& m = names.report.metrics;
  json feet;
  feet["standing_reference"] = standing_reference_name(m.standing_reference);
  feet["joints"] = json::array();
  for (const FootJointMetrics& joint : m.foot_joints)
    feet["joints"].push_back({{"foot", kFootGroups[joint.foot]},
                              {"kind", foot_joint_kind_name(joint.kind)},
                              {"bone", names.bone(joint.bone)},
                              {"standing_height_m", rounded(joint.standing_height_m)},
                              {"lowest_relative_m", rounded(joint.lowest_relative_m)},
                              {"lowest_time_s", rounded(joint.lowest_time_s)}});
  feet["contacts"] = json::array();
  for (const FootContact& contact : m.contacts)
    feet["contacts"].push_back(contact_json(names, contact));
  for (auto [kind, statistics] : {std::pair{"toe", &m.toe_slide}, {"heel", &m.heel_slide}})
    feet["slide"][kind] = {{"contacts", statistics->contacts},
                           {"median_m", rounded(statistics->median_m)},
                           {"max_m", rounded(statistics->max_m)}};
  feet["worst_contact"] =
      m.worst_contact < 0 ? json(nullptr) : contact_json(names, m.contacts[m.worst_contact]);
  return feet;
}

json ground_json(const Names& names) {
  const CharacterMotionMetrics& m = names.report.metrics;
  json ground;
  if (m.deepest_joint < 0) {
    ground["deepest_foot_joint"] = nullptr;
  } else {
    const FootJointMetrics& joint = m.foot_joints[m.deepest_joint];
    ground["deepest_foot_joint"] = {{"bone", names.bone(joint.bone)},
                                    {"kind", foot_joint_kind_name(joint.kind)},
                                    {"below_standing_m", rounded(-joint.lowest_relative_m)},
                                    {"time_s", rounded(joint.lowest_time_s)}};
  }
  ground["lowest_solid"] = {{"bone", names.bone(m.lowest_solid_bone)},
                            {"height_m", rounded(m.lowest_solid_m)},
                            {"below_ground_m", rounded(std::max(0.0, -m.lowest_solid_m))},
                            {"time_s", names.time(m.lowest_solid_frame)}};
  return ground;
}

// The bone with the largest `figure(bone)`, which is negative for a bone without it; null when
// no bone has it.
template <class Figure>
const BoneMotion* largest(const std::vector<BoneMotion>& bones, Figure figure) {
  const BoneMotion* best = nullptr;
  for (const BoneMotion& bone : bones)
    if (figure(bone) >= 0.0 && (best == nullptr || figure(bone) > figure(*best))) best = &bone;
  return best;
}

double speed_of(const BoneMotion& bone) {
  return bone.max_speed_deg_s;
}
double jump_of(const BoneMotion& bone) {
  return bone.max_jump_deg_s;
}
double boundary_speed_of(const BoneMotion& bone) {
  return bone.boundary_speed.task < 0 ? -1.0 : bone.boundary_speed_deg_s;
}
double boundary_jump_of(const BoneMotion& bone) {
  return bone.boundary_jump.task < 0 ? -1.0 : bone.boundary_jump_deg_s;
}

json angular_json(const Names& names) {
  const CharacterMotionMetrics& m = names.report.metrics;
  json angular;
  const BoneMotion* fastest = largest(m.bones, speed_of);
  const BoneMotion* jumpiest = largest(m.bones, jump_of);
  angular["max"] = {{"bone", names.bone(fastest->bone)},
                    {"speed_deg_s", rounded(fastest->max_speed_deg_s)},
                    {"time_s", names.time(fastest->max_speed_frame)}};
  angular["max_jump"] = {{"bone", names.bone(jumpiest->bone)},
                         {"jump_deg_s", rounded(jumpiest->max_jump_deg_s)},
                         {"time_s", names.time(jumpiest->max_jump_frame)}};
  const BoneMotion* boundary_fastest = largest(m.bones, boundary_speed_of);
  const BoneMotion* boundary_jumpiest = largest(m.bones, boundary_jump_of);
  angular["at_boundaries"]["max"] = nullptr;
  angular["at_boundaries"]["max_jump"] = nullptr;
  if (boundary_fastest != nullptr) {
    json at = names.boundary(boundary_fastest->boundary_speed);
    at["bone"] = names.bone(boundary_fastest->bone);
    at["speed_deg_s"] = rounded(boundary_fastest->boundary_speed_deg_s);
    angular["at_boundaries"]["max"] = at;
  }
  if (boundary_jumpiest != nullptr) {
    json at = names.boundary(boundary_jumpiest->boundary_jump);
    at["bone"] = names.bone(boundary_jumpiest->bone);
    at["jump_deg_s"] = rounded(boundary_jumpiest->boundary_jump_deg_s);
    angular["at_boundaries"]["max_jump"] = at;
  }
  angular["bones"] = json::array();
  for (const BoneMotion& bone : m.bones) {
    json entry = {{"bone", names.bone(bone.bone)},
                  {"max_speed_deg_s", rounded(bone.max_speed_deg_s)},
                  {"max_speed_time_s", names.time(bone.max_speed_frame)},
                  {"max_jump_deg_s", rounded(bone.max_jump_deg_s)},
                  {"max_jump_time_s", names.time(bone.max_jump_frame)},
                  {"at_boundaries", nullptr}};
    if (bone.boundary_speed.task >= 0) {
      const json speed = names.boundary(bone.boundary_speed);
      const json jump = names.boundary(bone.boundary_jump);
      entry["at_boundaries"] = {{"speed_deg_s", rounded(bone.boundary_speed_deg_s)},
                                {"speed_task", speed["task"]},
                                {"speed_event", speed["event"]},
                                {"speed_time_s", speed["time_s"]},
                                {"jump_deg_s", rounded(bone.boundary_jump_deg_s)},
                                {"jump_task", jump["task"]},
                                {"jump_event", jump["event"]},
                                {"jump_time_s", jump["time_s"]}};
    }
    angular["bones"].push_back(std::move(entry));
  }
  return angular;
}

json character_json(const CharacterMotionReport& report) {
  const Names names{report};
  const CharacterMotionMetrics& m = report.metrics;
  json c;
  c["name"] = report.name;
  c["frames"] = m.frames;
  c["duration_s"] = names.time(m.frames - 1);
  c["feet"] = feet_json(names);
  c["ground"] = ground_json(names);
  c["joint_limits"] = json::array();
  for (const JointLimitViolation& v : m.limit_violations)
    c["joint_limits"].push_back({{"bone", names.bone(v.bone)},
                                 {"max_excess_deg", rounded(v.max_excess_deg)},
                                 {"frames", v.frames},
                                 {"worst_time_s", names.time(v.worst_frame)}});
  c["angular_speed"] = angular_json(names);
  c["tasks"] = json::array();
  for (const MotionTask& task : report.tasks) {
    json figures = json::object();
    for (const auto& [name, value] : task.figures)
      figures[name] = value;
    c["tasks"].push_back({{"id", task.id}, {"mcm", task.mcm}, {"figures", figures}});
  }
  return c;
}

}  // namespace

std::string motion_report_json(const MotionReport& report) {
  json root;
  root["schema"] = "live.motion-report/1";
  root["fps"] = report.fps;
  root["definitions"] = {{"contact_height_tolerance_m", kContactHeightTolerance},
                         {"contact_min_duration_s", kContactMinDuration},
                         {"limit_tolerance_deg", kLimitToleranceDeg},
                         {"boundary_window_frames", kBoundaryWindowFrames}};
  root["characters"] = json::array();
  for (const CharacterMotionReport& character : report.characters)
    root["characters"].push_back(character_json(character));
  return root.dump(2) + "\n";
}

namespace {

std::string centimetres(double metres) {
  return format("%.1f cm", metres * 100.0);
}

std::string feet_summary(const Names& names) {
  const CharacterMotionMetrics& m = names.report.metrics;
  if (m.foot_joints.empty()) return "    feet: no left_foot or right_foot group\n";
  std::string out =
      "    standing heights (from the " +
      std::string(m.standing_reference == StandingReference::first_frame ? "first frame"
                                                                         : "rest pose") +
      "):";
  for (size_t j = 0; j < m.foot_joints.size(); ++j)
    out += (j == 0 ? " " : ", ") + names.bone(m.foot_joints[j].bone) +
           format(" %.3f m", m.foot_joints[j].standing_height_m);
  out += "\n    foot slide per contact:";
  for (auto [kind, s] : {std::pair{"toe", &m.toe_slide}, {"heel", &m.heel_slide}})
    out += std::string(kind == std::string("toe") ? " " : "; ") + kind + " " +
           std::to_string(s->contacts) + " contacts" +
           (s->contacts == 0
                ? std::string()
                : ", median " + centimetres(s->median_m) + ", max " + centimetres(s->max_m));
  out += "\n";
  if (m.worst_contact >= 0) {
    const FootContact& worst = m.contacts[m.worst_contact];
    out += "    worst contact: " + names.bone(m.foot_joints[worst.joint].bone) +
           format(" %.2f-%.2f s", worst.from_s, worst.to_s) + ", slid " +
           centimetres(worst.slide_m) + " (path " + centimetres(worst.path_m) + ")\n";
  }
  const FootJointMetrics& deepest = m.foot_joints[m.deepest_joint];
  out += "    lowest foot joint: " + names.bone(deepest.bone) + " " +
         centimetres(std::fabs(deepest.lowest_relative_m)) +
         (deepest.lowest_relative_m < 0.0 ? " below" : " above") + " its standing height" +
         format(" at %.2f s\n", deepest.lowest_time_s);
  return out;
}

std::string angular_summary(const Names& names) {
  const CharacterMotionMetrics& m = names.report.metrics;
  const BoneMotion* fastest = largest(m.bones, speed_of);
  const BoneMotion* jumpiest = largest(m.bones, jump_of);
  std::string out =
      "    angular speed: max " + format("%.0f deg/s", fastest->max_speed_deg_s) + " (" +
      names.bone(fastest->bone) + format(" at %.2f s)", names.time(fastest->max_speed_frame)) +
      ", largest jump " + format("%.0f deg/s", jumpiest->max_jump_deg_s) + " (" +
      names.bone(jumpiest->bone) + format(" at %.2f s)\n", names.time(jumpiest->max_jump_frame));
  const BoneMotion* at_speed = largest(m.bones, boundary_speed_of);
  const BoneMotion* at_jump = largest(m.bones, boundary_jump_of);
  if (at_speed == nullptr) return out + "    at task boundaries: no boundary\n";
  auto where = [&](const BoneMotion& bone, const BoundaryRef& ref) {
    return " (" + names.bone(bone.bone) + ", " + names.report.tasks[ref.task].id + " " +
           boundary_kind_name(ref.kind) + format(" at %.2f s)", names.time(ref.frame));
  };
  return out + "    at task boundaries: max " +
         format("%.0f deg/s", at_speed->boundary_speed_deg_s) +
         where(*at_speed, at_speed->boundary_speed) + ", largest jump " +
         format("%.0f deg/s", at_jump->boundary_jump_deg_s) +
         where(*at_jump, at_jump->boundary_jump) + "\n";
}

}  // namespace

std::string motion_summary(const MotionReport& report) {
  std::string out = "Motion (a foot contact: a toe or heel joint within " +
                    format("%g cm of its standing height for %g s or more",
                           100.0 * kContactHeightTolerance, kContactMinDuration) +
                    "; metrics.json has every figure):\n";
  for (const CharacterMotionReport& character : report.characters) {
    const Names names{character};
    const CharacterMotionMetrics& m = character.metrics;
    out += "  " + character.name + ": " + std::to_string(m.frames) + " frames at " +
           format("%g fps\n", m.fps);
    out += feet_summary(names);
    out += "    lowest solid: " + names.bone(m.lowest_solid_bone) + " " +
           centimetres(std::fabs(m.lowest_solid_m)) +
           (m.lowest_solid_m < 0.0 ? " below" : " above") + " the ground" +
           format(" at %.2f s\n", names.time(m.lowest_solid_frame));
    if (m.limit_violations.empty()) {
      out += "    joint limits: none exceeded\n";
    } else {
      out += "    joint limits exceeded:";
      for (const JointLimitViolation& v : m.limit_violations)
        out += " " + names.bone(v.bone) + format(" %.1f deg on ", v.max_excess_deg) +
               std::to_string(v.frames) + (v.frames == 1 ? " frame" : " frames") +
               format(" (worst at %.2f s);", names.time(v.worst_frame));
      out.back() = '\n';
    }
    out += angular_summary(names);
    for (const MotionTask& task : character.tasks) {
      if (task.figures.empty()) continue;
      out += "    task " + task.id + ":";
      for (const auto& [name, value] : task.figures)
        out += " " + name + format(" = %.6g", value);
      out += "\n";
    }
  }
  return out;
}

}  // namespace live
