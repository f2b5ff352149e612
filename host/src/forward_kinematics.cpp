#include "live/host/forward_kinematics.hpp"

#include <cstddef>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// glm's quaternion product and rotation, written out on scalars: on the walk each bone waits
// for its parent's product, and GCC's partial vectorisation of glm's operators (shuffling
// components in and out of vector registers) lengthens that wait. The sums are paired, so that
// each component waits for one product and two additions instead of three (a tenth of the
// benchmark's frame).
inline glm::quat multiply(const glm::quat& p, const live_quat& q) {
  return glm::quat((p.w * q.w - p.x * q.x) - (p.y * q.y + p.z * q.z),
                   (p.w * q.x + p.x * q.w) + (p.y * q.z - p.z * q.y),
                   (p.w * q.y + p.y * q.w) + (p.z * q.x - p.x * q.z),
                   (p.w * q.z + p.z * q.w) + (p.x * q.y - p.y * q.x));
}

inline glm::vec3 rotate(const glm::quat& q, const live_vec3& v) {
  // v + 2 w (q x v) + 2 q x (q x v), with q's vector part (x, y, z).
  const float ux = q.y * v.z - q.z * v.y, uy = q.z * v.x - q.x * v.z, uz = q.x * v.y - q.y * v.x;
  const float wx = q.y * uz - q.z * uy, wy = q.z * ux - q.x * uz, wz = q.x * uy - q.y * ux;
  return glm::vec3(v.x + 2.0f * (q.w * ux + wx), v.y + 2.0f * (q.w * uy + wy),
                   v.z + 2.0f * (q.w * uz + wz));
}

#if defined(__SSE2__)
static_assert(sizeof(glm::quat) == 16 && offsetof(glm::quat, x) == 0 &&
                  offsetof(glm::quat, w) == 12,
              "write_matrices4 loads a glm::quat as x, y, z, w");

// write_matrix() for four bones at once: the same operations in the same order (so the same
// floats), on four lanes. Independent of each other, unlike the walk down the hierarchy.
inline void write_matrices4(const glm::quat* q, const glm::vec3* p, live_mat4* out) {
  __m128 x = _mm_loadu_ps(&q[0].x), y = _mm_loadu_ps(&q[1].x);
  __m128 z = _mm_loadu_ps(&q[2].x), w = _mm_loadu_ps(&q[3].x);
  _MM_TRANSPOSE4_PS(x, y, z, w);  // now x = the four x, ...
  const __m128 one = _mm_set1_ps(1.0f), two = _mm_set1_ps(2.0f), zero = _mm_setzero_ps();
  const __m128 xx = _mm_mul_ps(x, x), yy = _mm_mul_ps(y, y), zz = _mm_mul_ps(z, z);
  const __m128 xz = _mm_mul_ps(x, z), xy = _mm_mul_ps(x, y), yz = _mm_mul_ps(y, z);
  const __m128 wx = _mm_mul_ps(w, x), wy = _mm_mul_ps(w, y), wz = _mm_mul_ps(w, z);
  // glm::mat3_cast's formulas.
  __m128 c00 = _mm_sub_ps(one, _mm_mul_ps(two, _mm_add_ps(yy, zz)));
  __m128 c01 = _mm_mul_ps(two, _mm_add_ps(xy, wz));
  __m128 c02 = _mm_mul_ps(two, _mm_sub_ps(xz, wy));
  __m128 c10 = _mm_mul_ps(two, _mm_sub_ps(xy, wz));
  __m128 c11 = _mm_sub_ps(one, _mm_mul_ps(two, _mm_add_ps(xx, zz)));
  __m128 c12 = _mm_mul_ps(two, _mm_add_ps(yz, wx));
  __m128 c20 = _mm_mul_ps(two, _mm_add_ps(xz, wy));
  __m128 c21 = _mm_mul_ps(two, _mm_sub_ps(yz, wx));
  __m128 c22 = _mm_sub_ps(one, _mm_mul_ps(two, _mm_add_ps(xx, yy)));
  __m128 z0 = zero, z1 = zero, z2 = zero;
  _MM_TRANSPOSE4_PS(c00, c01, c02, z0);  // c00 = bone 0's first column, ...
  _MM_TRANSPOSE4_PS(c10, c11, c12, z1);
  _MM_TRANSPOSE4_PS(c20, c21, c22, z2);
  const __m128 first[4] = {c00, c01, c02, z0};
  const __m128 second[4] = {c10, c11, c12, z1};
  const __m128 third[4] = {c20, c21, c22, z2};
  for (int i = 0; i < 4; ++i) {
    float* m = out[i].m;
    _mm_storeu_ps(m, first[i]);
    _mm_storeu_ps(m + 4, second[i]);
    _mm_storeu_ps(m + 8, third[i]);
    _mm_storeu_ps(m + 12, _mm_set_ps(1.0f, p[i].z, p[i].y, p[i].x));
  }
}
#endif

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
  // Two passes: the walk down the hierarchy, where each bone waits for its parent, then the
  // matrices, where no bone waits for another, four at a time.
  world_rotations[0] = to_glm(local_rotations[0]);
  world_positions[0] = root_translation;
  for (uint32_t bone = 1; bone < n; ++bone) {
    const uint32_t parent = static_cast<uint32_t>(parents[bone]);
    world_rotations[bone] = multiply(world_rotations[parent], local_rotations[bone]);
    world_positions[bone] =
        world_positions[parent] + rotate(world_rotations[parent], offsets[bone]);
  }
  uint32_t bone = 0;
#if defined(__SSE2__)
  for (; bone + 4 <= n; bone += 4) {
    write_matrices4(&world_rotations[bone], &world_positions[bone], &world_matrices[bone]);
  }
#endif
  for (; bone < n; ++bone)
    write_matrix(world_rotations[bone], world_positions[bone], world_matrices[bone]);
  return true;
}

}  // namespace live
