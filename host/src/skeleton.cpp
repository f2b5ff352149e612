#include "live/host/skeleton.hpp"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <unordered_map>

namespace live {

Result<std::shared_ptr<const Skeleton>> SkeletonSettings::create() const {
  if (bones.empty()) return Error{"a skeleton needs at least one bone"};
  std::shared_ptr<Skeleton> skeleton(new Skeleton());
  std::unordered_map<std::string, uint32_t> index_of;
  for (uint32_t i = 0; i < bones.size(); ++i) {
    const BoneSettings& bone = bones[i];
    if (bone.name.empty()) return Error{"bone " + std::to_string(i) + " has no name"};
    if (index_of.count(bone.name) != 0) return Error{"two bones are named '" + bone.name + "'"};
    int32_t parent = -1;
    if (i == 0 && !bone.parent.empty()) {
      return Error{"the first bone, '" + bone.name + "', must be the root (no parent)"};
    }
    if (i > 0) {
      if (bone.parent.empty()) {
        return Error{"bone '" + bone.name + "' has no parent; only the first bone is a root"};
      }
      auto found = index_of.find(bone.parent);
      if (found == index_of.end()) {
        return Error{"bone '" + bone.name + "': its parent '" + bone.parent +
                     "' must be listed before it"};
      }
      parent = static_cast<int32_t>(found->second);
    }
    index_of.emplace(bone.name, i);
    skeleton->names_.push_back(bone.name);
    skeleton->parents_.push_back(parent);
    skeleton->rest_rotations_.push_back(to_live(glm::normalize(bone.rest_rotation)));
    skeleton->rest_offsets_.push_back(to_live(bone.offset));
  }

  auto add_group = [&](const std::string& name, std::vector<uint32_t> members) {
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());
    skeleton->groups_.push_back(BoneGroup{name, std::move(members)});
  };
  for (const BoneGroupSettings& group : groups) {
    if (group.name.empty()) return Error{"a bone group has no name"};
    if (index_of.count(group.name) != 0 || skeleton->find_group(group.name) != nullptr) {
      return Error{"group '" + group.name + "' has the name of a bone or of another group"};
    }
    size_t unknown = 0;
    auto members = skeleton->resolve(group.members, &unknown);
    if (!members) {
      return Error{"group '" + group.name + "': '" + group.members[unknown] +
                   "' is neither a bone nor a group defined before it"};
    }
    add_group(group.name, std::move(members.value()));
  }
  if (skeleton->find_group("all") == nullptr && index_of.count("all") == 0) {
    std::vector<uint32_t> all(skeleton->bone_count());
    for (uint32_t i = 0; i < all.size(); ++i)
      all[i] = i;
    add_group("all", std::move(all));
  }
  skeleton->build_c_view();
  skeleton->build_forward_steps();
  return std::shared_ptr<const Skeleton>(std::move(skeleton));
}

void Skeleton::build_forward_steps() {
  const uint32_t n = bone_count();
  // The chains: maximal runs of bones each the child of the one before (a spine, a limb). The
  // root is done apart, so bone 1 always starts one.
  struct Chain {
    uint32_t begin = 0, end = 0;
    uint32_t height = 0;  // the longest path down from its first bone, in bones
    bool taken = false;
  };
  std::vector<uint32_t> height(n, 1);
  for (uint32_t b = n; b-- > 1;) {
    const auto parent = static_cast<uint32_t>(parents_[b]);
    height[parent] = std::max(height[parent], height[b] + 1);
  }
  std::vector<Chain> chains;
  for (uint32_t b = 1; b < n; ++b) {
    if (b == 1 || parents_[b] != static_cast<int32_t>(b - 1)) {
      chains.push_back(Chain{b, b + 1, height[b]});
    } else {
      chains.back().end = b + 1;
    }
  }
  // Greedy lanes: a free lane takes, among the chains whose parent an earlier step computed, the
  // one with the longest way down (so the deepest paths start first).
  constexpr int64_t kNotYet = INT64_MAX;
  std::vector<int64_t> step_of(n, kNotYet);
  step_of[0] = -1;  // the root, before the walk
  struct Lane {
    int64_t chain = -1;
    uint32_t next = 0;
  } lanes[4];
  size_t waiting = chains.size();
  const auto busy = [&] {
    return std::any_of(std::begin(lanes), std::end(lanes),
                       [](const Lane& l) { return l.chain >= 0; });
  };
  // Each step gives a bone to at least one lane (the chain with the lowest first bone waits for
  // nothing), so this ends after at most n - 1 steps.
  for (int64_t s = 0; waiting > 0 || busy(); ++s) {
    ForwardStep step;
    std::fill(std::begin(step.bones), std::end(step.bones), ForwardStep::kIdle);
    std::fill(std::begin(step.parents), std::end(step.parents), ForwardStep::kContinue);
    for (int k = 0; k < 4; ++k) {
      Lane& lane = lanes[k];
      if (lane.chain < 0) {
        int64_t best = -1;
        for (size_t c = 0; c < chains.size(); ++c) {
          const Chain& chain = chains[c];
          const auto parent = static_cast<uint32_t>(parents_[chain.begin]);
          if (chain.taken || step_of[parent] >= s) continue;
          if (best < 0 || chain.height > chains[best].height) best = static_cast<int64_t>(c);
        }
        if (best >= 0) {
          chains[best].taken = true;
          --waiting;
          lane.chain = best;
          lane.next = chains[best].begin;
          step.parents[k] = static_cast<uint32_t>(parents_[lane.next]);
          step.starts_chain = true;
        }
      }
      if (lane.chain < 0) continue;
      const uint32_t bone = lane.next++;
      step.bones[k] = bone;
      step_of[bone] = s;
      if (lane.next == chains[lane.chain].end) lane.chain = -1;
    }
    forward_steps_.push_back(step);
  }
}

void Skeleton::build_c_view() {
  c_names_.clear();
  for (const std::string& name : names_)
    c_names_.push_back(name.c_str());
  c_groups_.clear();
  for (const BoneGroup& group : groups_) {
    c_groups_.push_back(live_bone_group{
        group.name.c_str(), static_cast<uint32_t>(group.bones.size()), group.bones.data()});
  }
  c_view_ = live_skeleton{bone_count(),         c_names_.data(),
                          parents_.data(),      rest_rotations_.data(),
                          rest_offsets_.data(), static_cast<uint32_t>(c_groups_.size()),
                          c_groups_.data()};
}

std::optional<uint32_t> Skeleton::find_bone(std::string_view name) const {
  for (uint32_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return i;
  }
  return std::nullopt;
}

const BoneGroup* Skeleton::find_group(std::string_view name) const {
  for (const BoneGroup& group : groups_) {
    if (group.name == name) return &group;
  }
  return nullptr;
}

Result<std::vector<uint32_t>> Skeleton::resolve(std::span<const std::string> bones_or_groups,
                                                size_t* unknown_index) const {
  std::vector<uint32_t> bones;
  for (size_t i = 0; i < bones_or_groups.size(); ++i) {
    const std::string& name = bones_or_groups[i];
    if (auto bone = find_bone(name)) {
      bones.push_back(*bone);
    } else if (const BoneGroup* group = find_group(name)) {
      bones.insert(bones.end(), group->bones.begin(), group->bones.end());
    } else {
      if (unknown_index != nullptr) *unknown_index = i;
      return Error{"'" + name + "' is neither a bone nor a group"};
    }
  }
  std::sort(bones.begin(), bones.end());
  bones.erase(std::unique(bones.begin(), bones.end()), bones.end());
  return bones;
}

}  // namespace live
