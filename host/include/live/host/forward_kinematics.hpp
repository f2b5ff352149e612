// Forward kinematics: local rotations to world transforms, one pass over parent-before-child
// bones. A job in the ozz-animation manner: plain inputs, caller-owned outputs, validate() then
// run().
#ifndef LIVE_HOST_FORWARD_KINEMATICS_HPP
#define LIVE_HOST_FORWARD_KINEMATICS_HPP

#include <span>

#include "live/host/math.hpp"
#include "live/host/skeleton.hpp"

namespace live {

struct LocalToWorldJob {
  const Skeleton* skeleton = nullptr;
  std::span<const live_quat> local_rotations;  // [bone_count]
  glm::vec3 root_translation{0.0f};            // world position of bone 0

  std::span<glm::quat> world_rotations;  // [bone_count], out
  std::span<glm::vec3> world_positions;  // [bone_count], out: each bone's joint in the world
  std::span<live_mat4> world_matrices;   // [bone_count], out: bone frame to world

  bool validate() const;
  bool run() const;  // false when validate() fails
};

}  // namespace live

#endif  // LIVE_HOST_FORWARD_KINEMATICS_HPP
