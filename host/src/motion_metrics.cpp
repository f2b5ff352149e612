#include "live/host/motion_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "live/host/euler.hpp"
#include "live/host/forward_kinematics.hpp"

namespace live {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr double kTiny = 1e-12;

glm::dquat to_dquat(const live_quat& q) {
  return glm::dquat(q.w, q.x, q.y, q.z);
}

// The angle of a rotation in [0, pi], whichever sign its quaternion has.
double rotation_angle(const glm::dquat& q) {
  return 2.0 * std::atan2(glm::length(glm::dvec3(q.x, q.y, q.z)), std::fabs(q.w));
}

// The angular velocity (radians per second, in the parent's frame) that turns `from` into `to`
// in `dt`: the rotation to * inverse(from) as axis times angle, over dt.
glm::dvec3 angular_velocity(const live_quat& from, const live_quat& to, double fps) {
  glm::dquat d = to_dquat(to) * glm::conjugate(to_dquat(from));
  if (d.w < 0.0) d = -d;
  const glm::dvec3 v(d.x, d.y, d.z);
  const double s = glm::length(v);
  if (s < kTiny) return glm::dvec3(0.0);
  return v / s * (2.0 * std::atan2(s, d.w) * fps);
}

// How far an angle stays outside [low, high] (0 inside), taking a + 2 pi m nearest the range; a
// range of a whole turn or more holds every angle.
double angle_outside(double a, double low, double high) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (high - low >= kTwoPi - 1e-9) return 0.0;
  double outside = 1e300;
  for (int m = -1; m <= 1; ++m) {
    const double candidate = a + m * kTwoPi;
    outside = std::min(outside, std::max({0.0, low - candidate, candidate - high}));
  }
  return outside;
}

// An Euler limit's excess (radians): delta's angles read in whichever of its two decompositions,
// (a, b, c) with the middle angle within [-pi/2, pi/2] or (a + pi, pi - b, c + pi), lies nearer
// the ranges (the least outside in sum), as the IK plugin reads them, so that an elbow bent past
// 90 degrees counts as bent rather than turned over; the largest of its three angles' excesses.
double euler_excess(const JointLimit& limit, const glm::dquat& delta) {
  const glm::dvec3 first =
      quat_to_euler(live_quat{static_cast<float>(delta.x), static_cast<float>(delta.y),
                              static_cast<float>(delta.z), static_cast<float>(delta.w)},
                    limit.order);
  int axes[3];
  sdk::euler_order_axes(limit.order, axes);
  glm::dvec3 second = first;
  second[axes[0]] += std::numbers::pi;
  second[axes[1]] = std::numbers::pi - second[axes[1]];
  second[axes[2]] += std::numbers::pi;
  double best_sum = 1e300, best_max = 0.0;
  for (const glm::dvec3& angles : {first, second}) {
    double sum = 0.0, largest = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double outside = angle_outside(angles[a], limit.euler_min[a], limit.euler_max[a]);
      sum += outside;
      largest = std::max(largest, outside);
    }
    if (sum < best_sum - 1e-12) {
      best_sum = sum;
      best_max = largest;
    }
  }
  return best_max;
}

// How far `local` takes the bone past its limit, in degrees (0 within it). The semantics of
// JointLimit: delta = inverse(rest) * local, a swing-twist about the twist axis or Euler angles.
double limit_excess_deg(const JointLimit& limit, const live_quat& rest, const live_quat& local) {
  const glm::dquat delta = glm::normalize(glm::conjugate(to_dquat(rest)) * to_dquat(local));
  double excess = 0.0;
  switch (limit.kind) {
    case JointLimit::Kind::none:
      return 0.0;
    case JointLimit::Kind::swing_twist: {
      const glm::dvec3 axis = glm::normalize(glm::dvec3(limit.twist_axis));
      const glm::dvec3 along = glm::dot(glm::dvec3(delta.x, delta.y, delta.z), axis) * axis;
      glm::dquat twist(delta.w, along.x, along.y, along.z);
      const double n = glm::length(twist);
      // A half-turn swing leaves no twist to find: none is the closest to any range.
      twist = n > kTiny ? twist / n : glm::dquat(1.0, 0.0, 0.0, 0.0);
      if (twist.w < 0.0) twist = -twist;
      const double twist_angle =
          2.0 * std::atan2(glm::dot(glm::dvec3(twist.x, twist.y, twist.z), axis), twist.w);
      const double swing_angle = rotation_angle(delta * glm::conjugate(twist));
      excess = std::max({swing_angle - limit.swing_max, limit.twist_min - twist_angle,
                         twist_angle - limit.twist_max});
      break;
    }
    case JointLimit::Kind::euler:
      excess = euler_excess(limit, delta);
      break;
  }
  return std::max(0.0, excess * kDegrees);
}

bool same_rotation(const live_quat& a, const live_quat& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}

double median_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// The frames of a job, read without copying.
struct Frames {
  const MotionMetricsJob& job;
  uint32_t bones;
  uint64_t count;

  const glm::vec3& position(uint64_t frame, uint32_t bone) const {
    return job.world_positions[frame * bones + bone];
  }
  const live_quat& rotation(uint64_t frame, uint32_t bone) const {
    return job.local_rotations[frame * bones + bone];
  }
  double time(uint64_t frame) const { return static_cast<double>(frame) / job.fps; }
  // Whether two frames hold the same rotations and the same root, bit for bit.
  bool same_pose(uint64_t a, uint64_t b) const {
    return position(a, 0) == position(b, 0) &&
           std::memcmp(&rotation(a, 0), &rotation(b, 0), bones * sizeof(live_quat)) == 0;
  }
};

// The joints' heights in the rest pose, where the character stands: its rest world matrices
// (model space) moved from the model's rest root to the job's.
std::vector<float> rest_heights(const MotionMetricsJob& job) {
  const Character& character = *job.character;
  const float lift = job.rest_root_translation.y - character.rest_root_translation.y;
  std::vector<float> heights;
  for (const glm::mat4& world : character.rest_world_matrices())
    heights.push_back(world[3].y + lift);
  return heights;
}

void measure_feet(const Frames& frames, CharacterMotionMetrics& out) {
  const Skeleton& skeleton = *frames.job.character->skeleton;
  for (uint32_t foot = 0; foot < 2; ++foot) {
    const BoneGroup* group = skeleton.find_group(kFootGroups[foot]);
    if (group == nullptr || group->bones.size() != 2) continue;
    // Ascending: the heel, then the toe under it (guess_foot_groups, build_character).
    out.foot_joints.push_back({foot, FootJointKind::heel, group->bones[0]});
    out.foot_joints.push_back({foot, FootJointKind::toe, group->bones[1]});
  }
  if (out.foot_joints.empty()) return;
  const std::vector<float> rest = rest_heights(frames.job);
  const bool first_frame_stands = std::all_of(
      out.foot_joints.begin(), out.foot_joints.end(), [&](const FootJointMetrics& joint) {
        return std::fabs(frames.position(0, joint.bone).y - rest[joint.bone]) <=
               kContactHeightTolerance;
      });
  out.standing_reference =
      first_frame_stands ? StandingReference::first_frame : StandingReference::rest_pose;
  for (FootJointMetrics& joint : out.foot_joints) {
    joint.standing_height_m =
        first_frame_stands ? frames.position(0, joint.bone).y : rest[joint.bone];
    joint.lowest_relative_m = frames.position(0, joint.bone).y - joint.standing_height_m;
    for (uint64_t f = 1; f < frames.count; ++f) {
      const double relative = frames.position(f, joint.bone).y - joint.standing_height_m;
      if (relative < joint.lowest_relative_m) {
        joint.lowest_relative_m = relative;
        joint.lowest_time_s = frames.time(f);
      }
    }
  }
  for (size_t j = 0; j < out.foot_joints.size(); ++j)
    if (out.deepest_joint < 0 ||
        out.foot_joints[j].lowest_relative_m < out.foot_joints[out.deepest_joint].lowest_relative_m)
      out.deepest_joint = static_cast<int32_t>(j);
}

void find_contacts(const Frames& frames, CharacterMotionMetrics& out) {
  // Half a microsecond of slack, so that 0.1 s made of frame times counts as 0.1 s.
  constexpr double kSlack = 5e-7;
  for (uint32_t j = 0; j < out.foot_joints.size(); ++j) {
    const FootJointMetrics& joint = out.foot_joints[j];
    auto planted = [&](uint64_t f) {
      return std::fabs(frames.position(f, joint.bone).y - joint.standing_height_m) <=
             kContactHeightTolerance;
    };
    for (uint64_t first = 0; first < frames.count;) {
      if (!planted(first)) {
        ++first;
        continue;
      }
      uint64_t last = first;
      while (last + 1 < frames.count && planted(last + 1))
        ++last;
      if (frames.time(last) - frames.time(first) >= kContactMinDuration - kSlack) {
        FootContact contact{j, frames.time(first), frames.time(last),
                            static_cast<uint32_t>(last - first + 1)};
        const glm::dvec3 origin(frames.position(first, joint.bone));
        glm::dvec3 previous = origin;
        for (uint64_t f = first + 1; f <= last; ++f) {
          const glm::dvec3 p(frames.position(f, joint.bone));
          contact.slide_m = std::max(contact.slide_m, std::hypot(p.x - origin.x, p.z - origin.z));
          contact.path_m += std::hypot(p.x - previous.x, p.z - previous.z);
          previous = p;
        }
        out.contacts.push_back(contact);
      }
      first = last + 1;
    }
  }
  std::vector<double> slides[2];  // heel, toe
  for (size_t c = 0; c < out.contacts.size(); ++c) {
    const FootContact& contact = out.contacts[c];
    const FootJointKind kind = out.foot_joints[contact.joint].kind;
    slides[kind == FootJointKind::toe].push_back(contact.slide_m);
    if (out.worst_contact < 0 || contact.slide_m > out.contacts[out.worst_contact].slide_m)
      out.worst_contact = static_cast<int32_t>(c);
  }
  for (auto [statistics, values] :
       {std::pair{&out.heel_slide, &slides[0]}, std::pair{&out.toe_slide, &slides[1]}}) {
    statistics->contacts = static_cast<uint32_t>(values->size());
    statistics->median_m = median_of(*values);
    statistics->max_m = values->empty() ? 0.0 : *std::max_element(values->begin(), values->end());
  }
}

// The lowest point of a bone's solid (live_bone_properties: a capsule along the twist axis, or a
// box of full extents) posed by its world rotation at its joint.
double lowest_point(const BoneProperties& properties, const glm::quat& rotation,
                    const glm::vec3& joint) {
  const glm::dquat r(rotation);
  const glm::dvec3 centre = glm::dvec3(joint) + r * glm::dvec3(properties.shape_center);
  const glm::dvec3 size(properties.shape_size);
  if (properties.shape == LIVE_SHAPE_BOX) {
    // The lowest corner: each half extent along the axis that points down the most.
    double y = centre.y;
    for (int axis = 0; axis < 3; ++axis) {
      glm::dvec3 unit(0.0);
      unit[axis] = 1.0;
      y -= 0.5 * size[axis] * std::fabs((r * unit).y);
    }
    return y;
  }
  const glm::dvec3 half_axis = r * glm::dvec3(properties.limit.twist_axis) * (0.5 * size.y);
  return centre.y - std::fabs(half_axis.y) - size.x;
}

void measure_solids(const Frames& frames, CharacterMotionMetrics& out) {
  const Character& character = *frames.job.character;
  const Skeleton& skeleton = *character.skeleton;
  std::vector<glm::quat> rotations(frames.bones);
  std::vector<glm::vec3> positions(frames.bones);
  std::vector<live_mat4> matrices(frames.bones);
  LocalToWorldJob fk;
  fk.skeleton = &skeleton;
  fk.world_rotations = rotations;
  fk.world_positions = positions;
  fk.world_matrices = matrices;
  bool first = true;
  for (uint64_t f = 0; f < frames.count; ++f) {
    // A frame that repeats the one before (a held pose) cannot go lower.
    if (f > 0 && frames.same_pose(f, f - 1)) continue;
    fk.local_rotations = frames.job.local_rotations.subspan(f * frames.bones, frames.bones);
    fk.root_translation = frames.position(f, 0);
    fk.run();
    for (uint32_t b = 0; b < frames.bones; ++b) {
      const double y =
          lowest_point(character.bone_properties[b], rotations[b], frames.position(f, b));
      if (first || y < out.lowest_solid_m) {
        out.lowest_solid_m = y;
        out.lowest_solid_bone = b;
        out.lowest_solid_frame = f;
        first = false;
      }
    }
  }
}

void measure_limits(const Frames& frames, CharacterMotionMetrics& out) {
  const Character& character = *frames.job.character;
  const auto rest = character.skeleton->rest_rotations();
  for (uint32_t b = 0; b < frames.bones; ++b) {
    const JointLimit& limit = character.bone_properties[b].limit;
    if (limit.kind == JointLimit::Kind::none) continue;
    JointLimitViolation violation{b};
    double excess = 0.0;
    for (uint64_t f = 0; f < frames.count; ++f) {
      // Most bones hold still most of the time: the same rotation, the same excess.
      if (f == 0 || !same_rotation(frames.rotation(f, b), frames.rotation(f - 1, b)))
        excess = limit_excess_deg(limit, rest[b], frames.rotation(f, b));
      if (excess > kLimitToleranceDeg) ++violation.frames;
      if (excess > violation.max_excess_deg) {
        violation.max_excess_deg = excess;
        violation.worst_frame = f;
      }
    }
    if (violation.frames > 0) out.limit_violations.push_back(violation);
  }
}

// The boundaries of a task: when it starts, when its fade-in ends, when its fade-out starts,
// when it ends or is killed (before its planned end); only those on or before the last frame.
void task_boundaries(const MotionTask& task, const Frames& frames,
                     std::vector<std::pair<BoundaryKind, uint64_t>>& out) {
  out.clear();
  const double last = frames.time(frames.count - 1);
  auto add = [&](BoundaryKind kind, double time) {
    if (!std::isfinite(time) || time < 0.0 || time > last + 0.5 / frames.job.fps) return;
    out.push_back({kind, static_cast<uint64_t>(std::llround(time * frames.job.fps))});
  };
  if (!std::isfinite(task.start)) return;
  add(BoundaryKind::start, task.start);
  if (task.fade_in > 0.0 && task.start + task.fade_in < task.end)
    add(BoundaryKind::fade_in_end, task.start + task.fade_in);
  if (!std::isfinite(task.end)) return;
  if (task.fade_out > 0.0) add(BoundaryKind::fade_out_start, task.end - task.fade_out);
  const bool killed = task.end < task.planned_end - 0.5 / frames.job.fps;
  add(killed ? BoundaryKind::kill : BoundaryKind::end, task.end);
}

void measure_angular_speeds(const Frames& frames, CharacterMotionMetrics& out) {
  // Per frame of one bone at a time: its angular velocity (degrees per second) and its jump.
  std::vector<double> speed(frames.count, 0.0), jump(frames.count, 0.0);
  std::vector<std::pair<BoundaryKind, uint64_t>> boundaries;
  for (uint32_t b = 0; b < frames.bones; ++b) {
    BoneMotion motion;
    motion.bone = b;
    glm::dvec3 previous(0.0);
    for (uint64_t f = 1; f < frames.count; ++f) {
      const live_quat& from = frames.rotation(f - 1, b);
      const live_quat& to = frames.rotation(f, b);
      const glm::dvec3 velocity = same_rotation(from, to)
                                      ? glm::dvec3(0.0)
                                      : angular_velocity(from, to, frames.job.fps) * kDegrees;
      speed[f] = glm::length(velocity);
      jump[f] = f >= 2 ? glm::length(velocity - previous) : 0.0;
      previous = velocity;
      if (speed[f] > motion.max_speed_deg_s) {
        motion.max_speed_deg_s = speed[f];
        motion.max_speed_frame = f;
      }
      if (jump[f] > motion.max_jump_deg_s) {
        motion.max_jump_deg_s = jump[f];
        motion.max_jump_frame = f;
      }
    }
    for (size_t t = 0; t < frames.job.tasks.size(); ++t) {
      const MotionTask& task = frames.job.tasks[t];
      if (!std::binary_search(task.bones.begin(), task.bones.end(), b)) continue;
      task_boundaries(task, frames, boundaries);
      for (const auto& [kind, at] : boundaries) {
        const BoundaryRef ref{static_cast<int32_t>(t), kind, at};
        const uint64_t begin = at > kBoundaryWindowFrames ? at - kBoundaryWindowFrames : 0;
        const uint64_t end = std::min<uint64_t>(at + kBoundaryWindowFrames, frames.count - 1);
        for (uint64_t f = begin; f <= end; ++f) {
          if (motion.boundary_speed.task < 0 || speed[f] > motion.boundary_speed_deg_s) {
            motion.boundary_speed_deg_s = speed[f];
            motion.boundary_speed = ref;
          }
          if (motion.boundary_jump.task < 0 || jump[f] > motion.boundary_jump_deg_s) {
            motion.boundary_jump_deg_s = jump[f];
            motion.boundary_jump = ref;
          }
        }
      }
    }
    out.bones.push_back(motion);
  }
}

}  // namespace

const char* foot_joint_kind_name(FootJointKind kind) {
  return kind == FootJointKind::heel ? "heel" : "toe";
}

const char* boundary_kind_name(BoundaryKind kind) {
  switch (kind) {
    case BoundaryKind::start:
      return "start";
    case BoundaryKind::fade_in_end:
      return "fade_in_end";
    case BoundaryKind::fade_out_start:
      return "fade_out_start";
    case BoundaryKind::end:
      return "end";
    case BoundaryKind::kill:
      return "kill";
  }
  return "?";
}

const char* standing_reference_name(StandingReference reference) {
  return reference == StandingReference::first_frame ? "first_frame" : "rest_pose";
}

bool MotionMetricsJob::validate() const {
  if (character == nullptr || character->skeleton == nullptr || output == nullptr) return false;
  const uint32_t n = character->skeleton->bone_count();
  if (n == 0 || character->bone_properties.size() != n) return false;
  if (!(fps > 0.0) || !std::isfinite(fps)) return false;
  if (local_rotations.empty() || local_rotations.size() % n != 0 ||
      world_positions.size() != local_rotations.size())
    return false;
  for (const MotionTask& task : tasks)
    for (uint32_t bone : task.bones)
      if (bone >= n) return false;
  return true;
}

bool MotionMetricsJob::run() const {
  if (!validate()) return false;
  const uint32_t n = character->skeleton->bone_count();
  const Frames frames{*this, n, local_rotations.size() / n};
  CharacterMotionMetrics& out = *output;
  out = CharacterMotionMetrics{};
  out.frames = frames.count;
  out.fps = fps;
  measure_feet(frames, out);
  find_contacts(frames, out);
  measure_solids(frames, out);
  measure_limits(frames, out);
  measure_angular_speeds(frames, out);
  for (size_t t = 0; t < tasks.size(); ++t)
    if (!tasks[t].figures.empty())
      out.task_figures.push_back({static_cast<uint32_t>(t), tasks[t].figures});
  return true;
}

}  // namespace live
