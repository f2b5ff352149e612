#include "live/host/blend.hpp"

#include <algorithm>

namespace live {

std::optional<BlendMode> parse_blend_mode(std::string_view name) {
  if (name == "quaternion") return BlendMode::quaternion;
  if (name == "euler") return BlendMode::euler;
  return std::nullopt;
}

const char* blend_mode_name(BlendMode mode) {
  return mode == BlendMode::euler ? "euler" : "quaternion";
}

BoneTaskMap BoneTaskMap::build(uint32_t bone_count,
                               std::span<const std::vector<uint32_t>> task_bones,
                               std::span<const uint8_t> priorities) {
  BoneTaskMap map;
  map.offsets.assign(bone_count + 1, 0);
  for (const std::vector<uint32_t>& bones : task_bones) {
    for (uint32_t bone : bones) ++map.offsets[bone + 1];
  }
  for (uint32_t b = 0; b < bone_count; ++b) map.offsets[b + 1] += map.offsets[b];
  map.entries.resize(map.offsets[bone_count]);
  std::vector<uint32_t> cursor(map.offsets.begin(), map.offsets.end() - 1);
  for (uint32_t task = 0; task < task_bones.size(); ++task) {
    for (uint32_t slot = 0; slot < task_bones[task].size(); ++slot) {
      map.entries[cursor[task_bones[task][slot]]++] = Entry{task, slot};
    }
  }
  // Ascending priority within each bone; among equals, the order the tasks were added.
  for (uint32_t b = 0; b < bone_count; ++b) {
    std::stable_sort(map.entries.begin() + map.offsets[b], map.entries.begin() + map.offsets[b + 1],
                     [&](const Entry& x, const Entry& y) {
                       return priorities[x.task] < priorities[y.task];
                     });
  }
  return map;
}

bool ResolveJob::validate() const {
  if (map == nullptr || map->offsets.empty()) return false;
  const size_t bones = map->offsets.size() - 1;
  if (floor_levels.size() < bones || task_drives.size() < tasks.size()) return false;
  for (const BoneTaskMap::Entry& entry : map->entries) {
    if (entry.task >= tasks.size()) return false;
  }
  return true;
}

bool ResolveJob::run() const {
  if (!validate()) return false;
  std::fill(task_drives.begin(), task_drives.begin() + tasks.size(), 0);
  const uint32_t bones = static_cast<uint32_t>(map->offsets.size() - 1);
  const BoneTaskMap::Entry* entries = map->entries.data();
  for (uint32_t b = 0; b < bones; ++b) {
    const uint32_t begin = map->offsets[b];
    const uint32_t end = map->offsets[b + 1];
    int floor = -1;
    // Entries ascend in priority, so the last fully faded-in one gives the floor.
    for (uint32_t i = end; i > begin; --i) {
      const TaskFrame& task = tasks[entries[i - 1].task];
      if (task.active && task.fade >= 1.0f) {
        floor = task.priority;
        break;
      }
    }
    floor_levels[b] = static_cast<int8_t>(floor);
    for (uint32_t i = begin; i < end; ++i) {
      const TaskFrame& task = tasks[entries[i].task];
      if (task.active && static_cast<int>(task.priority) >= floor) task_drives[entries[i].task] = 1;
    }
  }
  return true;
}

namespace {

inline live_quat negated(const live_quat& q) { return live_quat{-q.x, -q.y, -q.z, -q.w}; }

// The tasks of one priority level that drive one bone, gathered for blending.
struct Level {
  uint32_t count = 0;
  float fade = 0.0f;        // the level's coverage: its most faded-in task
  bool use_fades = false;   // every weight is zero: fall back to the fades as weights
  float weight_sum = 0.0f;
  uint32_t root_count = 0;
  float root_weight_sum = 0.0f;

  static float weight_of(const TaskFrame& task, bool use_fades) {
    return use_fades ? task.fade : task.weight * task.fade;
  }
};

// Scans the entries of one level starting at `e`; returns one past its last entry.
const BoneTaskMap::Entry* gather_level(const BoneTaskMap::Entry* e, const BoneTaskMap::Entry* end,
                                       std::span<const TaskFrame> tasks, int floor, Level& level) {
  const uint8_t priority = tasks[e->task].priority;
  const BoneTaskMap::Entry* first = e;
  float fade_sum = 0.0f;
  for (; e != end && tasks[e->task].priority == priority; ++e) {
    const TaskFrame& task = tasks[e->task];
    if (!task.active || static_cast<int>(priority) < floor || task.fade <= 0.0f) continue;
    ++level.count;
    level.fade = std::max(level.fade, task.fade);
    level.weight_sum += task.weight * task.fade;
    fade_sum += task.fade;
  }
  if (level.weight_sum <= 0.0f) {
    level.use_fades = true;
    level.weight_sum = fade_sum;
  }
  for (const BoneTaskMap::Entry* i = first; i != e; ++i) {
    const TaskFrame& task = tasks[i->task];
    if (!task.active || static_cast<int>(priority) < floor || task.fade <= 0.0f) continue;
    if (task.root_translation != nullptr) {
      ++level.root_count;
      level.root_weight_sum += Level::weight_of(task, level.use_fades);
    }
  }
  return e;
}

template <class Visit>
void for_each_contributor(const BoneTaskMap::Entry* begin, const BoneTaskMap::Entry* end,
                          std::span<const TaskFrame> tasks, int floor, Visit&& visit) {
  for (const BoneTaskMap::Entry* i = begin; i != end; ++i) {
    const TaskFrame& task = tasks[i->task];
    if (!task.active || static_cast<int>(task.priority) < floor || task.fade <= 0.0f) continue;
    visit(task, i->slot);
  }
}

// The weighted mean of the level's root translations.
glm::vec3 level_root(const BoneTaskMap::Entry* begin, const BoneTaskMap::Entry* end,
                     std::span<const TaskFrame> tasks, int floor, const Level& level) {
  glm::vec3 sum(0.0f);
  if (level.root_weight_sum <= 0.0f) return sum;
  for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t) {
    if (task.root_translation != nullptr) {
      sum += Level::weight_of(task, level.use_fades) * *task.root_translation;
    }
  });
  return sum / level.root_weight_sum;
}

live_quat level_quaternion(const BoneTaskMap::Entry* begin, const BoneTaskMap::Entry* end,
                           std::span<const TaskFrame> tasks, int floor, const Level& level) {
  if (level.count == 1) {
    live_quat only{};
    for_each_contributor(begin, end, tasks, floor,
                         [&](const TaskFrame& task, uint32_t slot) { only = task.rotations[slot]; });
    return only;
  }
  if (level.count == 2) {
    // Exact for two inputs: the slerp at the weight ratio.
    live_quat q[2]{};
    float w[2]{};
    uint32_t k = 0;
    for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t slot) {
      q[k] = task.rotations[slot];
      w[k] = Level::weight_of(task, level.use_fades);
      ++k;
    });
    return slerp(q[0], q[1], w[1] / (w[0] + w[1]));
  }
  // Several inputs: the normalised sum of the inputs aligned with the first one's hemisphere.
  live_quat reference{};
  live_quat sum{0.0f, 0.0f, 0.0f, 0.0f};
  bool first = true;
  for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t slot) {
    live_quat q = task.rotations[slot];
    if (first) {
      reference = q;
      first = false;
    } else if (dot(reference, q) < 0.0f) {
      q = negated(q);
    }
    const float w = Level::weight_of(task, level.use_fades);
    sum.x += w * q.x;
    sum.y += w * q.y;
    sum.z += w * q.z;
    sum.w += w * q.w;
  });
  return normalize(sum);
}

glm::dvec3 level_euler(const BoneTaskMap::Entry* begin, const BoneTaskMap::Entry* end,
                       std::span<const TaskFrame> tasks, int floor, const Level& level,
                       EulerOrder order) {
  glm::dvec3 sum(0.0);
  for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t slot) {
    sum += static_cast<double>(Level::weight_of(task, level.use_fades)) *
           quat_to_euler(task.rotations[slot], order);
  });
  return sum / static_cast<double>(level.weight_sum);
}

}  // namespace

bool BlendJob::validate() const {
  if (map == nullptr || map->offsets.empty()) return false;
  const size_t bones = map->offsets.size() - 1;
  if (rotations.size() < bones || rest_rotations.size() < bones || floor_levels.size() < bones) {
    return false;
  }
  if (root_translation == nullptr) return false;
  for (const BoneTaskMap::Entry& entry : map->entries) {
    if (entry.task >= tasks.size() || tasks[entry.task].rotations == nullptr) return false;
  }
  return true;
}

bool BlendJob::run() const {
  if (!validate()) return false;
  const uint32_t bones = static_cast<uint32_t>(map->offsets.size() - 1);
  const BoneTaskMap::Entry* entries = map->entries.data();
  *root_translation = rest_root_translation;
  for (uint32_t b = 0; b < bones; ++b) {
    const BoneTaskMap::Entry* e = entries + map->offsets[b];
    const BoneTaskMap::Entry* end = entries + map->offsets[b + 1];
    const int floor = floor_levels[b];
    live_quat result = rest_rotations[b];
    glm::vec3 root = rest_root_translation;
    // The euler mode keeps its running result as angles, so that a fade mixes angles as the
    // paper's formula does; `angles_valid` says whether `angles` matches `result`.
    glm::dvec3 angles(0.0);
    bool angles_valid = false;
    while (e != end) {
      Level level;
      const BoneTaskMap::Entry* level_end = gather_level(e, end, tasks, floor, level);
      if (level.count > 0) {
        if (mode == BlendMode::quaternion) {
          const live_quat q = level_quaternion(e, level_end, tasks, floor, level);
          result = level.fade >= 1.0f ? q : slerp(result, q, level.fade);
        } else if (level.count == 1 && level.fade >= 1.0f) {
          result = level_quaternion(e, level_end, tasks, floor, level);  // passed through
          angles_valid = false;
        } else {
          const glm::dvec3 level_angles = level_euler(e, level_end, tasks, floor, level, euler_order);
          if (!angles_valid) angles = quat_to_euler(result, euler_order);
          angles = glm::mix(angles, level_angles, static_cast<double>(level.fade));
          angles_valid = true;
          result = euler_to_quat(angles, euler_order);
        }
        if (b == 0 && level.root_count > 0) {
          root = glm::mix(root, level_root(e, level_end, tasks, floor, level), level.fade);
        }
      }
      e = level_end;
    }
    rotations[b] = result;
    if (b == 0) *root_translation = root;
  }
  return true;
}

}  // namespace live
