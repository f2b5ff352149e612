// Chains of real characters for the solver tests: a line of bones of the built-in humanoid or of
// a model the host loads (glTF, BVH), with each joint's rest offset, rest rotation and the limit
// the host serves for it, and where the chain hangs in the rest pose.
#ifndef LIVE_TESTS_IK_IK_CHARACTERS_HPP
#define LIVE_TESTS_IK_IK_CHARACTERS_HPP

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ik_solver.hpp"
#include "live/host/character.hpp"

namespace live::test::ik {

// The host's limit in the solver's terms.
inline live::ik::JointLimit solver_limit(const JointLimit& limit) {
  live::ik::JointLimit out;
  out.kind = limit.kind == JointLimit::Kind::swing_twist ? live::ik::JointLimit::Kind::swing_twist
             : limit.kind == JointLimit::Kind::euler     ? live::ik::JointLimit::Kind::euler
                                                         : live::ik::JointLimit::Kind::none;
  out.twist_axis = glm::normalize(glm::dvec3(limit.twist_axis));
  out.swing_max = limit.swing_max;
  out.twist_min = limit.twist_min;
  out.twist_max = limit.twist_max;
  out.order = limit.order;
  out.euler_min = glm::dvec3(limit.euler_min);
  out.euler_max = glm::dvec3(limit.euler_max);
  return out;
}

inline glm::dquat dquat_of(const live_quat& q) {
  return glm::normalize(glm::dquat(q.w, q.x, q.y, q.z));
}

struct CharacterChain {
  std::vector<uint32_t> bones;
  live::ik::ChainSettings settings;
  live::ik::ChainBase base;      // at rest
  std::vector<glm::dquat> rest;  // the rest pose's local rotations
};

// The chain of `bones` (a parent-child line); the effector is the end bone's first child joint,
// or `effector_offset` when given (or when the end bone has no child).
inline CharacterChain character_chain(const Character& character,
                                      const std::vector<std::string>& bones,
                                      const glm::dvec3* effector_offset = nullptr) {
  const Skeleton& skeleton = *character.skeleton;
  CharacterChain chain;
  for (const std::string& name : bones) {
    const auto bone = skeleton.find_bone(name);
    if (!bone) throw std::invalid_argument("no bone " + name);
    if (!chain.bones.empty() &&
        skeleton.parents()[*bone] != static_cast<int32_t>(chain.bones.back()))
      throw std::invalid_argument(name + " is not a child of the bone before it");
    chain.bones.push_back(*bone);
    live::ik::ChainJoint joint;
    const live_vec3& o = skeleton.rest_offsets()[*bone];
    joint.offset = glm::dvec3(o.x, o.y, o.z);
    joint.rest_rotation = dquat_of(skeleton.rest_rotations()[*bone]);
    joint.limit = solver_limit(character.bone_properties[*bone].limit);
    chain.settings.joints.push_back(joint);
    chain.rest.push_back(joint.rest_rotation);
  }
  const uint32_t end = chain.bones.back();
  glm::dvec3 effector(0.0);
  bool found = false;
  for (uint32_t b = end + 1; b < skeleton.bone_count() && !found; ++b) {
    if (skeleton.parents()[b] == static_cast<int32_t>(end)) {
      const live_vec3& o = skeleton.rest_offsets()[b];
      effector = glm::dvec3(o.x, o.y, o.z);
      found = true;
    }
  }
  chain.settings.effector_offset = effector_offset != nullptr ? *effector_offset : effector;
  // Where the root joint is at rest, and its parent's rotation.
  const std::vector<glm::mat4> world = character.rest_world_matrices();
  const glm::mat4& root = world[chain.bones.front()];
  chain.base.position = glm::dvec3(root[3]);
  const int32_t parent = skeleton.parents()[chain.bones.front()];
  if (parent >= 0) {
    chain.base.parent_rotation =
        glm::normalize(glm::quat_cast(glm::dmat3(glm::mat3(world[static_cast<size_t>(parent)]))));
  }
  return chain;
}

// A pose of the chain drawn evenly from what its limits allow.
inline std::vector<glm::dquat> random_in_limit_pose(const live::ik::ChainSettings& chain,
                                                    std::mt19937& random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<glm::dquat> pose;
  for (const live::ik::ChainJoint& joint : chain.joints) {
    const live::ik::LimitParams limit(joint.limit);
    const double r1 = unit(random), r2 = unit(random), r3 = unit(random);
    pose.push_back(
        glm::normalize(joint.rest_rotation * limit.to_rotation(limit.sample(r1, r2, r3))));
  }
  return pose;
}

}  // namespace live::test::ik

#endif  // LIVE_TESTS_IK_IK_CHARACTERS_HPP
