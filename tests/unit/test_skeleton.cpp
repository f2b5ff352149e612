// Skeletons: built from settings with checks, and the built-in humanoid's names and groups.
#include <gtest/gtest.h>

#include "live/host/humanoid.hpp"
#include "live/host/skeleton.hpp"

namespace live {
namespace {

SkeletonSettings chain(std::initializer_list<const char*> names) {
  SkeletonSettings settings;
  const char* parent = "";
  for (const char* name : names) {
    settings.bones.push_back({name, parent, glm::vec3(0.0f, 1.0f, 0.0f), glm::quat(1, 0, 0, 0)});
    parent = name;
  }
  return settings;
}

TEST(Skeleton, KeepsParentsBeforeChildren) {
  auto skeleton = chain({"a", "b", "c"}).create();
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  const auto parents = skeleton.value()->parents();
  ASSERT_EQ(parents.size(), 3u);
  EXPECT_EQ(parents[0], -1);
  EXPECT_EQ(parents[1], 0);
  EXPECT_EQ(parents[2], 1);
}

TEST(Skeleton, RefusesAChildBeforeItsParent) {
  SkeletonSettings settings = chain({"a"});
  settings.bones.push_back({"c", "b", {}, {1, 0, 0, 0}});
  settings.bones.push_back({"b", "a", {}, {1, 0, 0, 0}});
  auto skeleton = settings.create();
  ASSERT_FALSE(skeleton);
  EXPECT_EQ(skeleton.error().message, "bone 'c': its parent 'b' must be listed before it");
}

TEST(Skeleton, RefusesDuplicateNamesAndSecondRoots) {
  SkeletonSettings duplicate = chain({"a", "b"});
  duplicate.bones.push_back({"b", "a", {}, {1, 0, 0, 0}});
  auto a = duplicate.create();
  ASSERT_FALSE(a);
  EXPECT_EQ(a.error().message, "two bones are named 'b'");

  SkeletonSettings two_roots = chain({"a"});
  two_roots.bones.push_back({"z", "", {}, {1, 0, 0, 0}});
  auto b = two_roots.create();
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().message, "bone 'z' has no parent; only the first bone is a root");

  EXPECT_FALSE(SkeletonSettings{}.create());
}

TEST(Skeleton, GroupsResolveThroughEarlierGroups) {
  SkeletonSettings settings = chain({"a", "b", "c", "d"});
  settings.groups = {{"top", {"c", "d"}}, {"most", {"top", "b"}}};
  auto skeleton = settings.create();
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  const BoneGroup* most = skeleton.value()->find_group("most");
  ASSERT_NE(most, nullptr);
  EXPECT_EQ(most->bones, (std::vector<uint32_t>{1, 2, 3}));
  // "all" is added when not given.
  ASSERT_NE(skeleton.value()->find_group("all"), nullptr);
  EXPECT_EQ(skeleton.value()->find_group("all")->bones.size(), 4u);

  settings.groups.push_back({"bad", {"nope"}});
  auto refused = settings.create();
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message,
            "group 'bad': 'nope' is neither a bone nor a group defined before it");
}

TEST(Skeleton, ResolveSortsAndDeduplicatesAndNamesTheUnknown) {
  auto skeleton = chain({"a", "b", "c"}).create();
  ASSERT_TRUE(skeleton);
  const std::vector<std::string> names{"c", "a", "all"};
  auto bones = skeleton.value()->resolve(names);
  ASSERT_TRUE(bones);
  EXPECT_EQ(bones.value(), (std::vector<uint32_t>{0, 1, 2}));
  size_t unknown = 99;
  const std::vector<std::string> bad{"a", "tail"};
  EXPECT_FALSE(skeleton.value()->resolve(bad, &unknown));
  EXPECT_EQ(unknown, 1u);
}

TEST(Skeleton, CViewPointsIntoTheSkeleton) {
  auto skeleton = chain({"root", "tip"}).create();
  ASSERT_TRUE(skeleton);
  const live_skeleton& c = skeleton.value()->c_view();
  ASSERT_EQ(c.bone_count, 2u);
  EXPECT_STREQ(c.bone_names[1], "tip");
  EXPECT_EQ(c.parents[1], 0);
  EXPECT_FLOAT_EQ(c.rest_offsets[1].y, 1.0f);
  ASSERT_EQ(c.group_count, 1u);
  EXPECT_STREQ(c.groups[0].name, "all");
}

TEST(Humanoid, HasTheNamedBonesAndGroups) {
  const auto humanoid = builtin_humanoid();
  for (const char* name :
       {"Hips",      "Spine",       "Chest",    "Neck",          "Head",     "LeftShoulder",
        "LeftArm",   "LeftForeArm", "LeftHand", "RightShoulder", "RightArm", "RightForeArm",
        "RightHand", "LeftUpLeg",   "LeftLeg",  "LeftFoot",      "LeftToe",  "RightUpLeg",
        "RightLeg",  "RightFoot",   "RightToe"}) {
    EXPECT_TRUE(humanoid->find_bone(name).has_value()) << name;
  }
  EXPECT_EQ(humanoid->bone_count(), 21u);
  EXPECT_EQ(humanoid->bone_name(0), "Hips");
  for (const char* group : {"left_arm", "right_arm", "arms", "left_leg", "right_leg", "legs",
                            "spine", "head", "upper_body", "lower_body", "all"}) {
    EXPECT_NE(humanoid->find_group(group), nullptr) << group;
  }
  EXPECT_EQ(humanoid->find_group("arms")->bones.size(), 8u);
  EXPECT_EQ(humanoid->find_group("legs")->bones.size(), 8u);
  EXPECT_EQ(humanoid->find_group("all")->bones.size(), 21u);
  // upper and lower body share no bone and cover all of it.
  EXPECT_EQ(humanoid->find_group("upper_body")->bones.size() +
                humanoid->find_group("lower_body")->bones.size(),
            21u);
}

TEST(Humanoid, LeftIsPlusXAndTheArmsAreLevel) {
  const auto humanoid = builtin_humanoid();
  const uint32_t hand = *humanoid->find_bone("LeftHand");
  float x = 0.0f, y = 0.0f;
  for (int32_t b = static_cast<int32_t>(hand); b >= 0; b = humanoid->parents()[b]) {
    x += humanoid->rest_offsets()[b].x;
    y += humanoid->rest_offsets()[b].y;
  }
  EXPECT_GT(x, 0.5f);  // facing +Z, the left hand reaches out along +X
  EXPECT_NEAR(y, 0.10f + 0.15f + 0.17f, 1e-6f);
}

// What LocalToWorldJob relies on in the steps of forward kinematics: every bone after the root
// in exactly one lane of one step, a lane that goes on down its chain holding the child of the
// bone it had in the step before, and a lane that starts a chain naming the bone's parent,
// computed in an earlier step.
void expect_sound_forward_steps(const Skeleton& skeleton) {
  const uint32_t n = skeleton.bone_count();
  const std::span<const ForwardStep> steps = skeleton.forward_steps();
  std::vector<int> step_of(n, -1);
  step_of[0] = -1;
  std::vector<int> seen(n, 0);
  for (size_t s = 0; s < steps.size(); ++s) {
    const ForwardStep& step = steps[s];
    bool starts = false;
    for (int k = 0; k < 4; ++k) {
      const uint32_t bone = step.bones[k];
      if (bone == ForwardStep::kIdle) continue;
      ASSERT_GT(bone, 0u);
      ASSERT_LT(bone, n);
      ++seen[bone];
      step_of[bone] = static_cast<int>(s);
      const auto parent = static_cast<uint32_t>(skeleton.parents()[bone]);
      if (step.parents[k] == ForwardStep::kContinue) {
        ASSERT_GT(s, 0u) << "bone " << bone;
        EXPECT_EQ(steps[s - 1].bones[k], parent) << "bone " << bone << " continues its lane";
      } else {
        starts = true;
        EXPECT_EQ(step.parents[k], parent) << "bone " << bone;
        EXPECT_TRUE(parent == 0 || (step_of[parent] >= 0 && step_of[parent] < static_cast<int>(s)))
            << "bone " << bone << "'s parent is computed in an earlier step";
      }
    }
    EXPECT_EQ(step.starts_chain, starts) << "step " << s;
  }
  for (uint32_t b = 1; b < n; ++b)
    EXPECT_EQ(seen[b], 1) << "bone " << b;
}

TEST(Skeleton, ForwardStepsCoverEveryBoneAfterItsParent) {
  expect_sound_forward_steps(*builtin_humanoid());
  expect_sound_forward_steps(*chain({"a", "b", "c", "d", "e", "f"}).create().value());
  expect_sound_forward_steps(*chain({"root"}).create().value());
  // A bushy tree: each bone's parent is some earlier bone (a fixed pseudo-random choice).
  SkeletonSettings tree;
  tree.bones.push_back({"b0", "", glm::vec3(0.0f), glm::quat(1, 0, 0, 0)});
  uint32_t state = 12345;
  for (int b = 1; b < 80; ++b) {
    state = state * 1664525u + 1013904223u;
    const int parent = b % 3 == 0 ? b - 1 : static_cast<int>((state >> 8) % b);
    // Appended, not concatenated, which GCC 12 warns about wrongly (-Wrestrict).
    std::string name = "b", parent_name = "b";
    name += std::to_string(b);
    parent_name += std::to_string(parent);
    tree.bones.push_back(
        {name, parent_name, glm::vec3(0.01f * b, 0.1f, -0.02f * b), glm::quat(1, 0, 0, 0)});
  }
  const auto bushy = tree.create().value();
  expect_sound_forward_steps(*bushy);
  // Four lanes: a tree of 79 bones takes fewer steps than bones.
  EXPECT_LT(bushy->forward_steps().size(), 40u);
}

}  // namespace
}  // namespace live
