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

// write_matrix()'s rotation columns for four bones at once: the same operations in the same
// order (so the same floats), on four lanes. Independent of each other, unlike the walk down the
// hierarchy. The fourth column (the position) is left to the positions' pass.
inline void write_rotations4(const glm::quat* q, live_mat4* out) {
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
  }
}

static_assert(sizeof(live_quat) == 16 && offsetof(live_quat, x) == 0 &&
                  offsetof(live_quat, w) == 12,
              "multiply4 loads a live_quat as x, y, z, w");

// multiply() on one register: p * q as the sum of p's four components times q's components
// shuffled and signed. Only the broadcasts of p, a product and two additions wait for the
// parent's rotation; the shuffles of q (the local rotation) do not, and it takes a third of the
// scalar form's instructions, which is what limits the walk.
inline __m128 multiply4(__m128 p, const live_quat& local) {
  const __m128 q = _mm_loadu_ps(&local.x);
  const __m128 qb = _mm_xor_ps(_mm_shuffle_ps(q, q, _MM_SHUFFLE(0, 1, 2, 3)),
                               _mm_set_ps(-0.0f, 0.0f, -0.0f, 0.0f));  // (w, -z, y, -x)
  const __m128 qc = _mm_xor_ps(_mm_shuffle_ps(q, q, _MM_SHUFFLE(1, 0, 3, 2)),
                               _mm_set_ps(-0.0f, -0.0f, 0.0f, 0.0f));  // (z, w, -x, -y)
  const __m128 qd = _mm_xor_ps(_mm_shuffle_ps(q, q, _MM_SHUFFLE(2, 3, 0, 1)),
                               _mm_set_ps(-0.0f, 0.0f, 0.0f, -0.0f));  // (-y, x, w, -z)
  const __m128 a = _mm_mul_ps(_mm_shuffle_ps(p, p, _MM_SHUFFLE(3, 3, 3, 3)), q);
  const __m128 b = _mm_mul_ps(_mm_shuffle_ps(p, p, _MM_SHUFFLE(0, 0, 0, 0)), qb);
  const __m128 c = _mm_mul_ps(_mm_shuffle_ps(p, p, _MM_SHUFFLE(1, 1, 1, 1)), qc);
  const __m128 d = _mm_mul_ps(_mm_shuffle_ps(p, p, _MM_SHUFFLE(2, 2, 2, 2)), qd);
  return _mm_add_ps(_mm_add_ps(a, b), _mm_add_ps(c, d));
}

// A bone's position column, (x, y, z, 1): its parent's plus the parent's rotation columns times
// the bone's offset (their w is 0, so the 1 stays exact). Only the last addition waits for the
// parent's position.
inline __m128 position_column(const live_mat4& parent, __m128 parent_position,
                              const live_vec3& offset) {
  const __m128 turned =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_loadu_ps(parent.m), _mm_set1_ps(offset.x)),
                            _mm_mul_ps(_mm_loadu_ps(parent.m + 4), _mm_set1_ps(offset.y))),
                 _mm_mul_ps(_mm_loadu_ps(parent.m + 8), _mm_set1_ps(offset.z)));
  return _mm_add_ps(parent_position, turned);
}

inline void store_position(__m128 column, live_mat4& matrix, glm::vec3& position) {
  _mm_storeu_ps(matrix.m + 12, column);
  alignas(16) float v[4];
  _mm_store_ps(v, column);
  position = glm::vec3(v[0], v[1], v[2]);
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
  if (n == 0) return true;
#if defined(__SSE2__)
  // Three passes. The walk down the hierarchy for the rotations, where each bone waits for its
  // parent; then the matrices' rotation columns, where no bone waits for another, four at a
  // time; then the positions, each its parent's plus the parent's columns times its offset, where
  // a bone waits for its parent's position by one addition only. (Doing the matrices and
  // positions within the walk, to fill its waits, measured no faster; so did a walk of four
  // bones per register, structure-of-arrays, which runs out of registers.)
  //
  // The walk follows the skeleton's steps (ForwardStep): four chains side by side (a spine, the
  // limbs), each lane's rotation in a register while it goes down its chain, so that each
  // product waits for its own parent only and not for the bone before it in the array, as the
  // walk bone by bone did (a fifth of this job's time). While a bone is the child of the one
  // before, the positions' pass keeps its parent's position in a register too.
  world_rotations[0] = to_glm(local_rotations[0]);
  __m128 rotation[4] = {_mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps()};
  for (const ForwardStep& step : skeleton->forward_steps()) {
    for (int k = 0; k < 4; ++k) {
      const uint32_t bone = step.bones[k];
      if (bone == ForwardStep::kIdle) continue;
      if (step.parents[k] != ForwardStep::kContinue)
        rotation[k] = _mm_loadu_ps(&world_rotations[step.parents[k]].x);
      rotation[k] = multiply4(rotation[k], local_rotations[bone]);
      _mm_storeu_ps(&world_rotations[bone].x, rotation[k]);
    }
  }
  uint32_t bone = 0;
  for (; bone + 4 <= n; bone += 4)
    write_rotations4(&world_rotations[bone], &world_matrices[bone]);
  for (; bone < n; ++bone)
    write_matrix(world_rotations[bone], glm::vec3(0.0f), world_matrices[bone]);
  __m128 position = _mm_set_ps(1.0f, root_translation.z, root_translation.y, root_translation.x);
  store_position(position, world_matrices[0], world_positions[0]);
  for (uint32_t b = 1; b < n; ++b) {
    const uint32_t parent = static_cast<uint32_t>(parents[b]);
    if (parent != b - 1) position = _mm_loadu_ps(world_matrices[parent].m + 12);
    position = position_column(world_matrices[parent], position, offsets[b]);
    store_position(position, world_matrices[b], world_positions[b]);
  }
#else
  // The walk down the hierarchy, where each bone waits for its parent, then the matrices.
  world_rotations[0] = to_glm(local_rotations[0]);
  world_positions[0] = root_translation;
  for (uint32_t bone = 1; bone < n; ++bone) {
    const uint32_t parent = static_cast<uint32_t>(parents[bone]);
    world_rotations[bone] = multiply(world_rotations[parent], local_rotations[bone]);
    world_positions[bone] =
        world_positions[parent] + rotate(world_rotations[parent], offsets[bone]);
  }
  for (uint32_t bone = 0; bone < n; ++bone)
    write_matrix(world_rotations[bone], world_positions[bone], world_matrices[bone]);
#endif
  return true;
}

}  // namespace live
