// LocalToWorldJob: local rotations and offsets to world transforms.
#include <gtest/gtest.h>

#include "live/host/forward_kinematics.hpp"
#include "live/host/humanoid.hpp"
#include "live_test.hpp"

namespace live {
namespace {

struct Buffers {
  explicit Buffers(uint32_t n)
      : local(n, kIdentityQuat), world_rotations(n), world_positions(n), world_matrices(n) {}
  std::vector<live_quat> local;
  std::vector<glm::quat> world_rotations;
  std::vector<glm::vec3> world_positions;
  std::vector<live_mat4> world_matrices;

  LocalToWorldJob job(const Skeleton& skeleton, glm::vec3 root) {
    LocalToWorldJob job;
    job.skeleton = &skeleton;
    job.local_rotations = local;
    job.root_translation = root;
    job.world_rotations = world_rotations;
    job.world_positions = world_positions;
    job.world_matrices = world_matrices;
    return job;
  }
};

TEST(LocalToWorldJob, RestPoseSumsTheOffsets) {
  const auto humanoid = builtin_humanoid();
  Buffers buffers(humanoid->bone_count());
  ASSERT_TRUE(buffers.job(*humanoid, {1.0f, 0.95f, 2.0f}).run());
  const uint32_t head = *humanoid->find_bone("Head");
  EXPECT_NEAR(buffers.world_positions[head].x, 1.0f, 1e-6f);
  EXPECT_NEAR(buffers.world_positions[head].y, 0.95f + 0.10f + 0.15f + 0.20f + 0.10f, 1e-6f);
  EXPECT_NEAR(buffers.world_positions[head].z, 2.0f, 1e-6f);
  // The matrix carries the same translation in column 3.
  EXPECT_FLOAT_EQ(buffers.world_matrices[head].m[12], buffers.world_positions[head].x);
  EXPECT_FLOAT_EQ(buffers.world_matrices[head].m[13], buffers.world_positions[head].y);
  EXPECT_FLOAT_EQ(buffers.world_matrices[head].m[15], 1.0f);
}

TEST(LocalToWorldJob, AParentRotationCarriesItsChildren) {
  const auto humanoid = builtin_humanoid();
  Buffers buffers(humanoid->bone_count());
  const uint32_t arm = *humanoid->find_bone("RightArm");
  const uint32_t hand = *humanoid->find_bone("RightHand");
  // The right arm points along -X; 90 degrees about +Z turns it to point down (-Y).
  buffers.local[arm] = test::from_degrees(0, 0, 90);
  ASSERT_TRUE(buffers.job(*humanoid, {0.0f, 0.95f, 0.0f}).run());
  const glm::vec3 from_arm = buffers.world_positions[hand] - buffers.world_positions[arm];
  EXPECT_NEAR(from_arm.x, 0.0f, 1e-5f);
  EXPECT_NEAR(from_arm.y, -(0.28f + 0.25f), 1e-5f);
  EXPECT_NEAR(from_arm.z, 0.0f, 1e-5f);
  // The hand's world rotation is the arm's: nothing below it turned.
  const glm::quat r = buffers.world_rotations[hand];
  EXPECT_LT(test::angle_between(to_live(r), test::from_degrees(0, 0, 90)), 1e-5);
  // Its matrix rotates +X onto +Y (column 0).
  EXPECT_NEAR(buffers.world_matrices[hand].m[1], 1.0f, 1e-5f);
}

TEST(LocalToWorldJob, EveryMatrixIsItsBonesWorldRotationAndPosition) {
  // The matrices are written four bones at a time after the walk down the hierarchy, the last
  // (bone_count % 4) one by one: every one of them must be the bone's own transform.
  const auto humanoid = builtin_humanoid();
  const uint32_t n = humanoid->bone_count();
  ASSERT_NE(n % 4, 0u) << "the humanoid no longer exercises the one-by-one tail";
  Buffers buffers(n);
  for (uint32_t b = 0; b < n; ++b)
    buffers.local[b] = test::from_degrees(7.0 * b, -3.0 * b + 20, 11.0 * (b % 5));
  ASSERT_TRUE(buffers.job(*humanoid, {0.3f, 0.95f, -0.2f}).run());
  for (uint32_t b = 0; b < n; ++b) {
    SCOPED_TRACE("bone " + std::to_string(b));
    const glm::mat3 r = glm::mat3_cast(buffers.world_rotations[b]);
    const float* m = buffers.world_matrices[b].m;
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(m[4 * c + k], r[c][k]) << "column " << c << " row " << k;
      EXPECT_EQ(m[4 * c + 3], 0.0f);
    }
    EXPECT_EQ(m[12], buffers.world_positions[b].x);
    EXPECT_EQ(m[13], buffers.world_positions[b].y);
    EXPECT_EQ(m[14], buffers.world_positions[b].z);
    EXPECT_EQ(m[15], 1.0f);
  }
}

// The job walks several chains side by side (the skeleton's forward steps: a parent kept in
// registers while each bone is the child of the one before, reloaded where a chain starts) and
// places positions with the parents' matrices: with every bone turned, each world rotation and
// position equals a plain walk in double precision.
void expect_double_precision_walk(const Skeleton& skeleton) {
  const uint32_t n = skeleton.bone_count();
  Buffers buffers(n);
  for (uint32_t b = 0; b < n; ++b)
    buffers.local[b] = test::from_degrees(13.0 * b + 5, -9.0 * b + 40, 17.0 * (b % 7) - 30);
  const glm::vec3 root(0.3f, 0.95f, -0.2f);
  ASSERT_TRUE(buffers.job(skeleton, root).run());
  std::vector<glm::dquat> rotations(n);
  std::vector<glm::dvec3> positions(n);
  bool branched = false;
  for (uint32_t b = 0; b < n; ++b) {
    const live_quat& l = buffers.local[b];
    const glm::dquat local(l.w, l.x, l.y, l.z);
    const int32_t parent = skeleton.parents()[b];
    if (parent < 0) {
      rotations[b] = local;
      positions[b] = glm::dvec3(root);
      continue;
    }
    branched = branched || parent != static_cast<int32_t>(b) - 1;
    const live_vec3& o = skeleton.rest_offsets()[b];
    rotations[b] = rotations[parent] * local;
    positions[b] = positions[parent] + rotations[parent] * glm::dvec3(o.x, o.y, o.z);
  }
  ASSERT_TRUE(branched) << "the skeleton does not branch";
  for (uint32_t b = 0; b < n; ++b) {
    SCOPED_TRACE("bone " + std::to_string(b));
    const glm::quat& r = buffers.world_rotations[b];
    const glm::dquat& e = rotations[b];
    EXPECT_LT(test::angle_between(live_quat{r.x, r.y, r.z, r.w},
                                  live_quat{static_cast<float>(e.x), static_cast<float>(e.y),
                                            static_cast<float>(e.z), static_cast<float>(e.w)}),
              1e-5);
    EXPECT_NEAR(buffers.world_positions[b].x, positions[b].x, 1e-5);
    EXPECT_NEAR(buffers.world_positions[b].y, positions[b].y, 1e-5);
    EXPECT_NEAR(buffers.world_positions[b].z, positions[b].z, 1e-5);
  }
}

TEST(LocalToWorldJob, EqualsADoublePrecisionWalk) {
  // The humanoid, whose limbs branch from the spine.
  expect_double_precision_walk(*builtin_humanoid());
  // A bushy tree: chains of every length, parents anywhere earlier, more chains than lanes.
  SkeletonSettings tree;
  tree.bones.push_back({"b0", "", glm::vec3(0.0f), glm::quat(1, 0, 0, 0)});
  uint32_t state = 777;
  for (int b = 1; b < 70; ++b) {
    state = state * 1664525u + 1013904223u;
    const int parent = b % 4 != 0 ? b - 1 : static_cast<int>((state >> 8) % b);
    // Appended, not concatenated, which GCC 12 warns about wrongly (-Wrestrict).
    std::string name = "b", parent_name = "b";
    name += std::to_string(b);
    parent_name += std::to_string(parent);
    tree.bones.push_back({name, parent_name, glm::vec3(0.03f * (b % 5), 0.1f, -0.02f * (b % 3)),
                          glm::quat(1, 0, 0, 0)});
  }
  expect_double_precision_walk(*tree.create().value());
}

TEST(LocalToWorldJob, ValidateRefusesShortBuffers) {
  const auto humanoid = builtin_humanoid();
  Buffers buffers(humanoid->bone_count() - 1);
  LocalToWorldJob job = buffers.job(*humanoid, {});
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
  job.skeleton = nullptr;
  EXPECT_FALSE(job.validate());
}

}  // namespace
}  // namespace live
