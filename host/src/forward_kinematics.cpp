#include "live/host/forward_kinematics.hpp"

#include <cstring>

namespace live {

namespace {

// The rotation's 3x3 (glm::mat3_cast) and the position, written straight into the column-major
// output: going through a glm::mat4 and copying it costs a third of the job.
inline void write_matrix(const glm::quat& rotation, const glm::vec3& position, live_mat4& out) {
  const glm::mat3 r = glm::mat3_cast(rotation);
  float* m = out.m;
  m[0] = r[0][0];
  m[1] = r[0][1];
  m[2] = r[0][2];
  m[3] = 0.0f;
  m[4] = r[1][0];
  m[5] = r[1][1];
  m[6] = r[1][2];
  m[7] = 0.0f;
  m[8] = r[2][0];
  m[9] = r[2][1];
  m[10] = r[2][2];
  m[11] = 0.0f;
  m[12] = position.x;
  m[13] = position.y;
  m[14] = position.z;
  m[15] = 1.0f;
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
    world_positions[bone] =
        world_positions[parent] + world_rotations[parent] * to_glm(offsets[bone]);
    write_matrix(world_rotations[bone], world_positions[bone], world_matrices[bone]);
  }
  return true;
}

}  // namespace live
