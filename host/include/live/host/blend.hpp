// The blending layer: which tasks win each bone, and how their outputs combine.
//
// Per bone, each frame (docs/DESIGN.md, "Blending"): the tasks that drive the bone are grouped by
// priority; a level whose tasks are fully faded in hides every level below it; within a level,
// one task passes through and several are averaged by weight; a level that is fading in moves the
// bone from the result below it towards its own result by its fade.
//
// Two jobs, in the ozz-animation manner (plain inputs, caller-owned outputs, validate() then
// run()): ResolveJob decides before any generator runs which tasks drive at least one bone (the
// others are in STANDBY and are not evaluated); BlendJob combines the generators' outputs.
#ifndef LIVE_HOST_BLEND_HPP
#define LIVE_HOST_BLEND_HPP

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "live/host/euler.hpp"
#include "live/host/math.hpp"

namespace live {

enum class BlendMode {
  quaternion,  // sign-aligned, normalised averages of unit quaternions; slerp for two inputs
  euler        // the paper's formula on Euler angles: ori = sum(w_i ori_i) / sum(w_i)
};

std::optional<BlendMode> parse_blend_mode(std::string_view name);
const char* blend_mode_name(BlendMode mode);

// One task as the jobs see it in one frame.
struct TaskFrame {
  uint8_t priority = 0;                         // its blend_level() (task.hpp): higher wins
  bool active = false;                          // started and not ended: it may drive its bones
  float fade = 1.0f;                            // coverage in [0, 1] from its fade-in and fade-out
  float weight = 1.0f;                          // its weight function at this frame
  const live_quat* rotations = nullptr;         // its pose buffer, one entry per task bone
  const glm::vec3* root_translation = nullptr;  // set when the task drives bone 0
};

// For each bone, the tasks that drive it and where the bone sits in each task's buffer, in
// ascending priority. Built when the task set changes, read every frame.
struct BoneTaskMap {
  struct Entry {
    uint32_t task;  // index into the TaskFrame span
    uint32_t slot;  // index of the bone in that task's buffer
  };
  std::vector<uint32_t>
      offsets;  // [bone_count + 1]: entries of bone b are [offsets[b], offsets[b+1])
  std::vector<Entry> entries;
  uint32_t task_count = 0;  // the tasks it was built for: entries refer to [0, task_count)

  // Runs of consecutive bones, from bone 1 on (bone 0 also averages the root), that the same
  // three or more tasks of one priority drive, in the same order, each holding the run's bones
  // at consecutive slots: the tasks and first slots are the entries of bone `begin`. When all of
  // them are fully faded in, BlendJob blends a whole run in one pass over its bones.
  struct Run {
    uint32_t begin = 0, end = 0;  // bones [begin, end)
  };
  std::vector<Run> runs;

  // `task_bones[t]` lists the bones of task t (ascending); `priorities[t]` its blend level.
  static BoneTaskMap build(uint32_t bone_count, std::span<const std::vector<uint32_t>> task_bones,
                           std::span<const uint8_t> priorities);
};

// Which tasks drive at least one bone this frame.
struct ResolveJob {
  const BoneTaskMap* map = nullptr;
  std::span<const TaskFrame> tasks;

  // Out, per bone: the highest priority held by a fully faded-in active task, or -1. Levels below
  // it are hidden.
  std::span<int8_t> floor_levels;
  // Out, per task: 1 when the task drives at least one bone (RUN), 0 when it is hidden on every
  // bone (STANDBY) or inactive.
  std::span<uint8_t> task_drives;

  bool validate() const;
  bool run() const;
};

// Caller-owned working memory of a BlendJob, for up to `bone_count` bones. The bones contested
// by exactly two tasks (the common case of concurrency) are gathered here and slerped together,
// in a loop the compiler vectorises; the bones contested by three or more fully faded-in tasks
// keep their weighted sums here, normalised together four at a time.
struct BlendScratch {
  explicit BlendScratch(uint32_t bone_count = 0) { resize(bone_count); }
  void resize(uint32_t bone_count);
  uint32_t capacity() const { return static_cast<uint32_t>(bones.size()); }

  std::vector<uint32_t> bones;
  std::vector<float> from[4];               // x, y, z, w of the first input
  std::vector<float> to[4];                 // of the second
  std::vector<float> t;                     // the second's share of the weight
  std::vector<float> from_share, to_share;  // the slerp's coefficients
  std::vector<uint32_t> sum_bones;
  std::vector<float> sum[4];  // x, y, z, w of each sign-aligned weighted sum
};

struct BlendJob {
  BlendMode mode = BlendMode::quaternion;
  EulerOrder euler_order = EulerOrder::XYZ;  // of the euler mode
  const BoneTaskMap* map = nullptr;
  std::span<const TaskFrame> tasks;
  std::span<const int8_t> floor_levels;       // from ResolveJob
  std::span<const live_quat> rest_rotations;  // a bone no task drives takes its rest rotation
  glm::vec3 rest_root_translation{0.0f};

  BlendScratch* scratch = nullptr;  // working memory, capacity >= bone_count

  std::span<live_quat> rotations;         // out, [bone_count]
  glm::vec3* root_translation = nullptr;  // out

  bool validate() const;
  bool run() const;

 private:
  // Blends a run of the map when all its tasks are fully faded in (four bones at a time straight
  // into `rotations`, the last four overlapping the four before when the length is not a multiple
  // of four; a run shorter than four puts its sums in the scratch at sum_count, which moves on);
  // false, doing nothing, otherwise.
  bool blend_run(const BoneTaskMap::Run& run, uint32_t& sum_count) const;
};

// The slerps of `count` pairs gathered in `scratch`, written to rotations[scratch.bones[i]].
// Eberly's polynomial form ("A Fast and Accurate Algorithm for Computing SLERP", 2011): no
// branch and no trigonometry, so that it runs four pairs at a time; within 1e-6 rad of a
// double-precision slerp.
void slerp_pairs(BlendScratch& scratch, uint32_t count, std::span<live_quat> rotations);

// The `count` sums gathered in `scratch`, normalised (a zero sum gives the identity, as
// normalize() does) and written to rotations[scratch.sum_bones[i]]; the same values as
// normalize(), four at a time.
void normalize_sums(BlendScratch& scratch, uint32_t count, std::span<live_quat> rotations);

// A generator's output made ready to blend: a rotation already of unit length to float rounding
// (|q|^2 within 1e-6 of 1, as any normalised quaternion is) is kept as it is, any other is
// normalised. Returns the index of the first rotation that is not finite or too short to have a
// direction (|q|^2 < 1e-12), or rotations.size() when every one is usable. The common case, all
// already unit, is one check per rotation in a loop the compiler vectorises.
size_t normalize_rotations(std::span<live_quat> rotations);

}  // namespace live

#endif  // LIVE_HOST_BLEND_HPP
