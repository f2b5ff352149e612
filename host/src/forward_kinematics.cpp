#include "live/host/forward_kinematics.hpp"

#include <cstring>

namespace live {

namespace {

inline void write_matrix(const glm::quat& rotation, const glm::vec3& position, live_mat4& out) {
  glm::mat4 m = glm::mat4_cast(rotation);
  m[3] = glm::vec4(position, 1.0f);
  static_assert(sizeof(glm::mat4) == sizeof(live_mat4), "both are 16 column-major floats");
  std::memcpy(out.m, &m[0][0], sizeof out.m);
}

}  // namespace

bool LocalToWorldJob::validate() const {
  if (skeleton == nullptr) return false;
  const size_t n = skeleton->bone_count();
  return local_rotations.size() >= n && world_rotations.size() >= n &&
         world_positions.size() >= n && world_matrices.size() >= n;
}

bool LocalToWorldJob::run() const {
  if (!validate()) return false;
  const uint32_t n = skeleton->bone_count();
  const std::span<const int32_t> parents = skeleton->parents();
  const std::span<const live_vec3> offsets = skeleton->rest_offsets();
  world_rotations[0] = to_glm(local_rotations[0]);
  world_positions[0] = root_translation;
  write_matrix(world_rotations[0], world_positions[0], world_matrices[0]);
  for (uint32_t bone = 1; bone < n; ++bone) {
    const uint32_t parent = static_cast<uint32_t>(parents[bone]);
    world_rotations[bone] = world_rotations[parent] * to_glm(local_rotations[bone]);
    world_positions[bone] = world_positions[parent] + world_rotations[parent] * to_glm(offsets[bone]);
    write_matrix(world_rotations[bone], world_positions[bone], world_matrices[bone]);
  }
  return true;
}

}  // namespace live
