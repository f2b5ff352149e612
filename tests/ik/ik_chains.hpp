// Chains for the IK tests and benchmark: straight lines of equal segments along +X from the
// origin, the effector one segment past the end bone's joint.
#ifndef LIVE_TESTS_IK_IK_CHAINS_HPP
#define LIVE_TESTS_IK_IK_CHAINS_HPP

#include <vector>

#include "ik_solver.hpp"

namespace live::test::ik {

// `bones` bones of `segment` metres each: joint k at (k * segment, 0, 0) at rest, the effector at
// (bones * segment, 0, 0). Reach: bones * segment.
inline live::ik::ChainSettings straight_chain(int bones, double segment) {
  live::ik::ChainSettings chain;
  chain.joints.resize(bones);
  for (int k = 1; k < bones; ++k)
    chain.joints[k].offset = glm::dvec3(segment, 0, 0);
  chain.effector_offset = glm::dvec3(segment, 0, 0);
  return chain;
}

inline std::vector<glm::dquat> identity_rotations(int bones) {
  return std::vector<glm::dquat>(bones, glm::dquat(1, 0, 0, 0));
}

}  // namespace live::test::ik

#endif  // LIVE_TESTS_IK_IK_CHAINS_HPP
