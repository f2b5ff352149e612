// The skeleton: bones kept parent-before-child, their names, rest pose and named groups.
//
// Built from a SkeletonSettings (what an importer or the built-in humanoid describes) by
// SkeletonSettings::create(), which checks it and returns the runtime Skeleton or an error.
#ifndef LIVE_HOST_SKELETON_HPP
#define LIVE_HOST_SKELETON_HPP

#include <live/skeleton.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/math.hpp"
#include "live/host/result.hpp"

namespace live {

class Skeleton;

struct BoneSettings {
  std::string name;
  std::string parent;      // empty for the root, which must come first
  glm::vec3 offset{0.0f};  // from the parent's joint, in the parent's frame, metres
  glm::quat rest_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // local
};

struct BoneGroupSettings {
  std::string name;
  std::vector<std::string> members;  // bones, or groups defined earlier
};

struct SkeletonSettings {
  std::vector<BoneSettings> bones;        // parents before children
  std::vector<BoneGroupSettings> groups;  // "all" is added unless given

  Result<std::shared_ptr<const Skeleton>> create() const;
};

// One step of forward kinematics' walk over the bones after the root, four bones at a time
// (LocalToWorldJob): each of four lanes follows a chain of bones (each the child of the one
// before), and a lane that starts a chain takes its parent's rotation from what an earlier step
// computed. The lanes of a step are independent of each other, so the walk waits for the depth
// of the hierarchy rather than for each bone in turn.
struct ForwardStep {
  static constexpr uint32_t kIdle = UINT32_MAX;      // a lane with no bone in this step
  static constexpr uint32_t kContinue = UINT32_MAX;  // a lane that goes on down its chain
  uint32_t bones[4];                                 // each lane's bone, or kIdle
  uint32_t parents[4];        // a lane starting a chain here: its parent; else kContinue
  bool starts_chain = false;  // whether any lane starts a chain here
};

struct BoneGroup {
  std::string name;
  std::vector<uint32_t> bones;  // ascending
};

class Skeleton {
 public:
  uint32_t bone_count() const { return static_cast<uint32_t>(names_.size()); }
  const std::string& bone_name(uint32_t bone) const { return names_[bone]; }
  std::span<const int32_t> parents() const { return parents_; }
  std::span<const live_quat> rest_rotations() const { return rest_rotations_; }
  std::span<const live_vec3> rest_offsets() const { return rest_offsets_; }
  std::span<const BoneGroup> groups() const { return groups_; }
  // The walk of forward kinematics over bones 1.. (see ForwardStep); every bone after the root
  // is in exactly one lane of one step, after its parent's step.
  std::span<const ForwardStep> forward_steps() const { return forward_steps_; }

  std::optional<uint32_t> find_bone(std::string_view name) const;
  const BoneGroup* find_group(std::string_view name) const;

  // Bones named directly or through groups, ascending and unique. On an unknown name, the error
  // is set to the index of the first name that is neither a bone nor a group.
  Result<std::vector<uint32_t>> resolve(std::span<const std::string> bones_or_groups,
                                        size_t* unknown_index = nullptr) const;

  // The C view handed to plugins; it points into this skeleton.
  const live_skeleton& c_view() const { return c_view_; }

  Skeleton(const Skeleton&) = delete;
  Skeleton& operator=(const Skeleton&) = delete;

 private:
  friend struct SkeletonSettings;
  Skeleton() = default;
  void build_c_view();
  void build_forward_steps();

  std::vector<std::string> names_;
  std::vector<int32_t> parents_;
  std::vector<live_quat> rest_rotations_;
  std::vector<live_vec3> rest_offsets_;
  std::vector<BoneGroup> groups_;
  std::vector<ForwardStep> forward_steps_;
  std::vector<const char*> c_names_;
  std::vector<live_bone_group> c_groups_;
  live_skeleton c_view_{};
};

}  // namespace live

#endif  // LIVE_HOST_SKELETON_HPP
