// ResolveJob and BlendJob on hand-made task frames: winners per bone, priorities, fades, weights,
// both blend modes, root translation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "live/host/blend.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr uint32_t kBones = 3;

// A small world of tasks over three bones, each with its own buffer.
struct Fixture {
  std::vector<std::vector<uint32_t>> bones;
  std::vector<std::vector<live_quat>> buffers;
  std::vector<glm::vec3> roots;
  std::vector<TaskFrame> frames;
  BoneTaskMap map;
  std::vector<int8_t> floors = std::vector<int8_t>(kBones, -2);
  std::vector<uint8_t> drives;
  std::vector<live_quat> rest = std::vector<live_quat>(kBones, kIdentityQuat);
  std::vector<live_quat> out = std::vector<live_quat>(kBones);
  glm::vec3 root{};
  BlendScratch scratch{kBones};
  bool without_runs = false;  // blend every bone one by one, as if the map had no runs

  // Adds a task holding all its bones at `rotation`.
  size_t add(std::vector<uint32_t> task_bones, live_priority priority, live_quat rotation,
             float weight = 1.0f, float fade = 1.0f) {
    buffers.emplace_back(task_bones.size(), rotation);
    bones.push_back(std::move(task_bones));
    roots.emplace_back(0.0f);
    TaskFrame frame;
    frame.priority = static_cast<uint8_t>(priority);
    frame.active = true;
    frame.weight = weight;
    frame.fade = fade;
    frames.push_back(frame);
    return frames.size() - 1;
  }

  void run(BlendMode mode = BlendMode::quaternion) {
    std::vector<uint8_t> priorities;
    for (size_t i = 0; i < frames.size(); ++i) {
      frames[i].rotations = buffers[i].data();
      frames[i].root_translation = !bones[i].empty() && bones[i][0] == 0 ? &roots[i] : nullptr;
      priorities.push_back(frames[i].priority);
    }
    map = BoneTaskMap::build(kBones, bones, priorities);
    if (without_runs) map.runs.clear();
    drives.assign(frames.size(), 7);
    ResolveJob resolve;
    resolve.map = &map;
    resolve.tasks = frames;
    resolve.floor_levels = floors;
    resolve.task_drives = drives;
    ASSERT_TRUE(resolve.run());
    BlendJob blend;
    blend.mode = mode;
    blend.map = &map;
    blend.tasks = frames;
    blend.floor_levels = floors;
    blend.rest_rotations = rest;
    blend.rest_root_translation = glm::vec3(0.0f, 0.95f, 0.0f);
    blend.rotations = out;
    blend.root_translation = &root;
    blend.scratch = &scratch;
    ASSERT_TRUE(blend.run());
  }
};

live_quat glm_slerp(const live_quat& a, const live_quat& b, double t) {
  glm::dquat qa(a.w, a.x, a.y, a.z), qb(b.w, b.x, b.y, b.z);
  if (glm::dot(qa, qb) < 0.0) qb = -qb;
  const glm::dquat r = glm::slerp(qa, qb, t);
  return live_quat{static_cast<float>(r.x), static_cast<float>(r.y), static_cast<float>(r.z),
                   static_cast<float>(r.w)};
}

TEST(BlendJob, ABoneNoTaskDrivesTakesItsRestRotation) {
  Fixture f;
  f.rest[2] = test::from_degrees(10, 0, 0);
  f.add({0}, LIVE_PRIORITY_LOW, test::from_degrees(0, 30, 0));
  f.run();
  EXPECT_EQ(f.out[1].w, 1.0f);
  EXPECT_LT(test::angle_between(f.out[2], f.rest[2]), 1e-7);
  EXPECT_EQ(f.floors[1], -1);
}

TEST(BlendJob, OneTaskPassesThroughExactly) {
  Fixture f;
  const live_quat q = test::from_degrees(12, -40, 7);
  f.add({1}, LIVE_PRIORITY_LOW, q, 0.3f);
  f.run();
  EXPECT_EQ(f.out[1].x, q.x);
  EXPECT_EQ(f.out[1].y, q.y);
  EXPECT_EQ(f.out[1].z, q.z);
  EXPECT_EQ(f.out[1].w, q.w);
  EXPECT_EQ(f.drives[0], 1);
}

TEST(ResolveJob, AFullyFadedInHigherPriorityHidesTheLowerOnes) {
  Fixture f;
  const size_t low = f.add({1, 2}, LIVE_PRIORITY_LOW, test::from_degrees(0, 30, 0));
  const size_t medium = f.add({1}, LIVE_PRIORITY_MEDIUM, test::from_degrees(0, 60, 0));
  const size_t high = f.add({2}, LIVE_PRIORITY_HIGH, test::from_degrees(0, 90, 0));
  f.run();
  EXPECT_EQ(f.floors[1], LIVE_PRIORITY_MEDIUM);
  EXPECT_EQ(f.floors[2], LIVE_PRIORITY_HIGH);
  EXPECT_EQ(f.drives[low], 0) << "hidden on every bone: STANDBY";
  EXPECT_EQ(f.drives[medium], 1);
  EXPECT_EQ(f.drives[high], 1);
  EXPECT_NEAR(test::to_degrees(f.out[1]).y, 60.0, 1e-4);
  EXPECT_NEAR(test::to_degrees(f.out[2]).y, 90.0, 1e-4);
}

TEST(ResolveJob, ATaskHiddenOnSomeBonesStillRuns) {
  Fixture f;
  const size_t low = f.add({1, 2}, LIVE_PRIORITY_LOW, test::from_degrees(0, 30, 0));
  f.add({1}, LIVE_PRIORITY_HIGH, test::from_degrees(0, 60, 0));
  f.run();
  EXPECT_EQ(f.drives[low], 1);
  EXPECT_NEAR(test::to_degrees(f.out[1]).y, 60.0, 1e-4);
  EXPECT_NEAR(test::to_degrees(f.out[2]).y, 30.0, 1e-4);
}

TEST(ResolveJob, AFadingInTaskDoesNotHideTheLowerOnes) {
  Fixture f;
  const size_t low = f.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 20, 0));
  f.add({1}, LIVE_PRIORITY_HIGH, test::from_degrees(0, 80, 0), 1.0f, 0.25f);
  f.run();
  EXPECT_EQ(f.floors[1], LIVE_PRIORITY_LOW);
  EXPECT_EQ(f.drives[low], 1);
  // The bone moves from the lower result towards the higher one by the fade.
  EXPECT_NEAR(test::to_degrees(f.out[1]).y, 20.0 + 0.25 * 60.0, 1e-3);
}

TEST(ResolveJob, InactiveTasksNeitherHideNorDrive) {
  Fixture f;
  const size_t low = f.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 20, 0));
  const size_t high = f.add({1}, LIVE_PRIORITY_HIGH, test::from_degrees(0, 80, 0));
  f.frames[high].active = false;
  f.run();
  EXPECT_EQ(f.drives[high], 0);
  EXPECT_EQ(f.drives[low], 1);
  EXPECT_NEAR(test::to_degrees(f.out[1]).y, 20.0, 1e-4);
}

TEST(BlendJob, TwoInputsGiveTheSlerpAtTheWeightRatio) {
  Fixture f;
  const live_quat a = test::from_degrees(10, 70, -20);
  const live_quat b = test::from_degrees(-35, 5, 60);
  f.add({1}, LIVE_PRIORITY_MEDIUM, a, 2.0f);
  f.add({1}, LIVE_PRIORITY_MEDIUM, b, 3.0f);
  f.run();
  EXPECT_LT(test::angle_between(f.out[1], glm_slerp(a, b, 3.0 / 5.0)), 2e-6);
}

TEST(BlendJob, InputsInOppositeHemispheresTakeTheShortArc) {
  Fixture f;
  // 10 and 350 degrees about Z: their quaternions have opposite signs of w.
  const live_quat a = test::from_degrees(0, 0, 10);
  const live_quat b = test::from_degrees(0, 0, 350);
  ASSERT_LT(a.w * b.w, 0.0f);
  f.add({1}, LIVE_PRIORITY_LOW, a);
  f.add({1}, LIVE_PRIORITY_LOW, b);
  f.run();
  EXPECT_LT(test::angle_between(f.out[1], kIdentityQuat), 1e-5) << "the mean of +10 and -10 is 0";
}

TEST(BlendJob, TheEulerModeReproducesThePapersWrapAround) {
  // 170 and -170 degrees about Z are 20 degrees apart; averaged as Euler angles they give 0, a
  // turn the wrong way round: the "wrong movements" the paper reports for concurrency.
  Fixture euler;
  euler.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 0, 170));
  euler.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 0, -170));
  euler.run(BlendMode::euler);
  EXPECT_LT(test::angle_between(euler.out[1], kIdentityQuat), 1e-5);
  // Averaged as quaternions they give 180, between the two.
  Fixture quaternion;
  quaternion.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 0, 170));
  quaternion.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 0, -170));
  quaternion.run(BlendMode::quaternion);
  EXPECT_NEAR(test::angle_between(quaternion.out[1], kIdentityQuat), glm::pi<double>(), 1e-5);
}

TEST(BlendJob, EulerModeIsThePapersFormula) {
  Fixture f;
  const glm::dvec3 ori2(0, 80, 0), ori3(30, 20, 0);
  f.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 40, 0));  // hidden: task 1 in STANDBY
  f.add({1}, LIVE_PRIORITY_MEDIUM, test::from_degrees(ori2.x, ori2.y, ori2.z), 2.0f);
  f.add({1}, LIVE_PRIORITY_MEDIUM, test::from_degrees(ori3.x, ori3.y, ori3.z), 3.0f);
  f.run(BlendMode::euler);
  const glm::dvec3 expected = (2.0 * ori2 + 3.0 * ori3) / 5.0;
  const glm::dvec3 got = test::to_degrees(f.out[1]);
  EXPECT_NEAR(got.x, expected.x, 1e-4);
  EXPECT_NEAR(got.y, expected.y, 1e-4);
  EXPECT_NEAR(got.z, expected.z, 1e-4);
  EXPECT_EQ(f.drives[0], 0);
}

TEST(BlendJob, ManyInputsAreTheNormalisedWeightedSumWhateverTheirOrder) {
  const live_quat q[3] = {test::from_degrees(10, 20, 30), test::from_degrees(-40, 15, 5),
                          test::from_degrees(25, -30, 60)};
  const float w[3] = {1.0f, 2.0f, 0.5f};
  glm::dquat sum(0, 0, 0, 0);
  for (int i = 0; i < 3; ++i) {
    glm::dquat g(q[i].w, q[i].x, q[i].y, q[i].z);
    if (glm::dot(g, glm::dquat(q[0].w, q[0].x, q[0].y, q[0].z)) < 0) g = -g;
    sum = sum + g * static_cast<double>(w[i]);
  }
  sum = glm::normalize(sum);
  const live_quat expected{static_cast<float>(sum.x), static_cast<float>(sum.y),
                           static_cast<float>(sum.z), static_cast<float>(sum.w)};
  for (int order : {0, 1, 2}) {
    Fixture f;
    for (int k = 0; k < 3; ++k) {
      const int i = (k + order) % 3;
      // Flip one input's sign: the same rotation from the other hemisphere.
      const live_quat input = i == 2 ? live_quat{-q[i].x, -q[i].y, -q[i].z, -q[i].w} : q[i];
      f.add({1}, LIVE_PRIORITY_HIGH, input, w[i]);
    }
    f.run();
    EXPECT_LT(test::angle_between(f.out[1], expected), 2e-6) << "order " << order;
  }
}

TEST(BoneTaskMap, RunsAreTheBonesOfThreeOrMoreTasksOfOnePriorityInStep) {
  const std::vector<std::vector<uint32_t>> all = {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}};
  const std::vector<uint8_t> medium = {1, 1, 1};
  const BoneTaskMap map = BoneTaskMap::build(kBones, all, medium);
  ASSERT_EQ(map.runs.size(), 1u);  // bone 0 is left out: it also averages the root
  EXPECT_EQ(map.runs[0].begin, 1u);
  EXPECT_EQ(map.runs[0].end, 3u);
  // Two tasks, or mixed priorities, or slots out of step: no run.
  EXPECT_TRUE(BoneTaskMap::build(kBones, std::vector<std::vector<uint32_t>>(2, {0, 1, 2}),
                                 std::vector<uint8_t>{1, 1})
                  .runs.empty());
  EXPECT_TRUE(BoneTaskMap::build(kBones, all, std::vector<uint8_t>{1, 2, 1}).runs.empty());
  const BoneTaskMap shifted = BoneTaskMap::build(
      kBones, std::vector<std::vector<uint32_t>>{{0, 1, 2}, {1, 2}, {1, 2}}, medium);
  // Bones 1 and 2 hold slots 1, 2 of task 0 and 0, 1 of the others: still in step.
  ASSERT_EQ(shifted.runs.size(), 1u);
  EXPECT_EQ(shifted.runs[0].begin, 1u);
  EXPECT_EQ(shifted.runs[0].end, 3u);
  const BoneTaskMap split =
      BoneTaskMap::build(kBones, std::vector<std::vector<uint32_t>>{{1, 2}, {1}, {1, 2}, {2}},
                         std::vector<uint8_t>{1, 1, 1, 1});
  // Bone 1: tasks 0, 1, 2; bone 2: tasks 0, 2, 3: two runs of one bone.
  ASSERT_EQ(split.runs.size(), 2u);
  EXPECT_EQ(split.runs[0].end, 2u);
  EXPECT_EQ(split.runs[1].begin, 2u);
}

TEST(BlendJob, ARunGivesWhatTheBoneByBoneBlendGives) {
  // Three and four same-priority tasks on every bone, inputs in both hemispheres, with and
  // without weights: blending whole runs gives the same floats as blending bone by bone, and
  // the normalised weighted sum.
  for (int tasks : {3, 4}) {
    for (bool zero_weights : {false, true}) {
      SCOPED_TRACE(std::to_string(tasks) + " tasks" + (zero_weights ? ", zero weights" : ""));
      Fixture with, without;
      without.without_runs = true;
      for (Fixture* f : {&with, &without}) {
        for (int t = 0; t < tasks; ++t) {
          const size_t i = f->add({0, 1, 2}, LIVE_PRIORITY_MEDIUM, kIdentityQuat,
                                  zero_weights ? 0.0f : 0.2f + 0.3f * t);
          for (uint32_t b = 0; b < kBones; ++b) {
            live_quat q = test::from_degrees(10.0 * t + 5 * b, -20.0 * b + 3 * t, 15.0 * t);
            if ((t + b) % 2 == 1) q = live_quat{-q.x, -q.y, -q.z, -q.w};
            f->buffers[i][b] = q;
          }
        }
        f->run();
      }
      ASSERT_FALSE(with.map.runs.empty());
      for (uint32_t b = 0; b < kBones; ++b) {
        EXPECT_EQ(with.out[b].x, without.out[b].x) << "bone " << b;
        EXPECT_EQ(with.out[b].y, without.out[b].y) << "bone " << b;
        EXPECT_EQ(with.out[b].z, without.out[b].z) << "bone " << b;
        EXPECT_EQ(with.out[b].w, without.out[b].w) << "bone " << b;
        EXPECT_EQ(with.floors[b], without.floors[b]) << "bone " << b;
        glm::dquat sum(0, 0, 0, 0);
        const live_quat& r = with.buffers[0][b];
        for (int t = 0; t < tasks; ++t) {
          const live_quat& q = with.buffers[t][b];
          glm::dquat g(q.w, q.x, q.y, q.z);
          if (glm::dot(g, glm::dquat(r.w, r.x, r.y, r.z)) < 0) g = -g;
          sum = sum + g * static_cast<double>(zero_weights ? 1.0f : with.frames[t].weight);
        }
        sum = glm::normalize(sum);
        EXPECT_LT(test::angle_between(
                      with.out[b], live_quat{static_cast<float>(sum.x), static_cast<float>(sum.y),
                                             static_cast<float>(sum.z), static_cast<float>(sum.w)}),
                  2e-6)
            << "bone " << b;
      }
      EXPECT_EQ(with.drives, without.drives);
    }
  }
}

TEST(BlendJob, ARunWithATaskFadingInIsBlendedBoneByBone) {
  // One of three tasks half faded in: not a run this frame; the fading task counts by its fade.
  Fixture f;
  f.add({0, 1, 2}, LIVE_PRIORITY_LOW, test::from_degrees(0, 0, 0));
  f.add({0, 1, 2}, LIVE_PRIORITY_LOW, test::from_degrees(0, 0, 0));
  f.add({0, 1, 2}, LIVE_PRIORITY_LOW, test::from_degrees(0, 90, 0), 1.0f, 0.5f);
  f.run();
  ASSERT_FALSE(f.map.runs.empty());
  // The sum of two identities and half of 90 degrees about Y: the angle whose tangent of the
  // half is 0.5 sin(45) / (2 + 0.5 cos(45)).
  const double half = std::atan2(0.5 * std::sin(M_PI / 4), 2.0 + 0.5 * std::cos(M_PI / 4));
  EXPECT_NEAR(test::to_degrees(f.out[1]).y, 2.0 * half * 180.0 / M_PI, 1e-3);
}

TEST(BlendJob, NormalisedSumsEqualNormalize) {
  // Seven sums: four through the four-wide path, three one by one, a zero one among them.
  BlendScratch scratch(7);
  std::vector<live_quat> out(7), expected(7);
  for (uint32_t i = 0; i < 7; ++i) {
    const live_quat q = i == 5 ? live_quat{0, 0, 0, 0}
                               : live_quat{0.1f * i - 0.3f, 1.5f - 0.2f * i, 0.7f, 0.25f * i};
    scratch.sum_bones[i] = 6 - i;
    scratch.sum[0][i] = q.x;
    scratch.sum[1][i] = q.y;
    scratch.sum[2][i] = q.z;
    scratch.sum[3][i] = q.w;
    expected[6 - i] = normalize(q);
  }
  normalize_sums(scratch, 7, out);
  for (uint32_t b = 0; b < 7; ++b) {
    EXPECT_EQ(out[b].x, expected[b].x) << b;
    EXPECT_EQ(out[b].y, expected[b].y) << b;
    EXPECT_EQ(out[b].z, expected[b].z) << b;
    EXPECT_EQ(out[b].w, expected[b].w) << b;
  }
  EXPECT_EQ(out[1].w, 1.0f);  // the zero sum: the identity
}

TEST(NormalizeRotations, KeepsUnitRotationsNormalisesOthersAndFindsTheUnusable) {
  const live_quat unit = normalize(live_quat{0.1f, 0.2f, 0.3f, 0.9f});
  std::vector<live_quat> rotations(9, unit);
  EXPECT_EQ(normalize_rotations(rotations), rotations.size());
  EXPECT_EQ(rotations[3].x, unit.x);  // untouched
  rotations[6] = live_quat{0.0f, 2.0f, 0.0f, 0.0f};
  EXPECT_EQ(normalize_rotations(rotations), rotations.size());
  EXPECT_EQ(rotations[6].y, 1.0f);
  rotations[7] = live_quat{0.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_EQ(normalize_rotations(rotations), 7u);
  rotations[7] = unit;
  rotations[2].z = std::nanf("");
  EXPECT_EQ(normalize_rotations(rotations), 2u);
  rotations[2] = live_quat{1e30f, 0.0f, 0.0f, 0.0f};  // its square overflows
  EXPECT_EQ(normalize_rotations(rotations), 2u);
}

TEST(BlendJob, ZeroWeightsShareEqually) {
  Fixture f;
  const live_quat a = test::from_degrees(0, 0, 0);
  const live_quat b = test::from_degrees(0, 60, 0);
  f.add({1}, LIVE_PRIORITY_LOW, a, 0.0f);
  f.add({1}, LIVE_PRIORITY_LOW, b, 0.0f);
  f.run();
  EXPECT_NEAR(test::to_degrees(f.out[1]).y, 30.0, 1e-3);
}

TEST(BlendJob, FadesWeighWithinALevel) {
  // Two equal-weight tasks, one half faded in: it counts for half.
  Fixture f;
  f.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 0, 0));
  f.add({1}, LIVE_PRIORITY_LOW, test::from_degrees(0, 90, 0), 1.0f, 0.5f);
  f.run();
  EXPECT_LT(test::angle_between(f.out[1], glm_slerp(test::from_degrees(0, 0, 0),
                                                    test::from_degrees(0, 90, 0), 0.5 / 1.5)),
            2e-6);
}

TEST(BlendJob, RootTranslationIsAveragedLinearlyWithTheSameWeights) {
  Fixture f;
  const size_t a = f.add({0, 1}, LIVE_PRIORITY_LOW, kIdentityQuat, 1.0f);
  const size_t b = f.add({0}, LIVE_PRIORITY_LOW, kIdentityQuat, 3.0f);
  f.roots[a] = glm::vec3(1.0f, 1.0f, 0.0f);
  f.roots[b] = glm::vec3(5.0f, 1.0f, 4.0f);
  f.run();
  EXPECT_NEAR(f.root.x, (1.0f + 15.0f) / 4.0f, 1e-6f);
  EXPECT_NEAR(f.root.z, 3.0f, 1e-6f);

  // A task fading in over the rest root moves it by the fade.
  Fixture g;
  const size_t c = g.add({0}, LIVE_PRIORITY_LOW, kIdentityQuat, 1.0f, 0.25f);
  g.roots[c] = glm::vec3(2.0f, 0.95f, 0.0f);
  g.run();
  EXPECT_NEAR(g.root.x, 0.5f, 1e-6f);
  EXPECT_NEAR(g.root.y, 0.95f, 1e-6f);
}

TEST(BlendJob, ValidateRefusesWhatItCannotRun) {
  Fixture f;
  f.add({1}, LIVE_PRIORITY_LOW, kIdentityQuat);
  f.run();
  BlendJob blend;
  EXPECT_FALSE(blend.validate());
  blend.map = &f.map;
  blend.tasks = f.frames;
  blend.floor_levels = f.floors;
  blend.rest_rotations = f.rest;
  blend.rotations = f.out;
  blend.root_translation = &f.root;
  EXPECT_FALSE(blend.validate()) << "no scratch";
  BlendScratch small(1);
  blend.scratch = &small;
  EXPECT_FALSE(blend.validate()) << "a scratch too small";
  blend.scratch = &f.scratch;
  EXPECT_TRUE(blend.validate());
  blend.rotations = std::span<live_quat>(f.out.data(), 1);  // too short
  EXPECT_FALSE(blend.validate());
  EXPECT_FALSE(blend.run());
  ResolveJob resolve;
  resolve.map = &f.map;
  resolve.tasks = f.frames;
  EXPECT_FALSE(resolve.validate()) << "no output spans";
}

TEST(BlendMode, NamesParse) {
  EXPECT_EQ(parse_blend_mode("euler"), BlendMode::euler);
  EXPECT_EQ(parse_blend_mode("quaternion"), BlendMode::quaternion);
  EXPECT_FALSE(parse_blend_mode("Euler"));
}

TEST(BlendJob, ALongRunGivesWhatTheBoneByBoneBlendGives) {
  // A run long enough for the four-at-a-time pass and its tail (bones 1 to 10: two blocks of four
  // and two left over), three and four tasks, inputs in both hemispheres and a bone whose inputs
  // are zero (a zero sum, which becomes the identity): the same floats as bone by bone.
  constexpr uint32_t kLong = 11;
  for (int tasks : {3, 4}) {
    SCOPED_TRACE(std::to_string(tasks) + " tasks");
    std::vector<std::vector<uint32_t>> bones(tasks);
    std::vector<std::vector<live_quat>> buffers(tasks);
    std::vector<uint8_t> priorities(tasks, LIVE_PRIORITY_MEDIUM);
    std::vector<TaskFrame> frames(tasks);
    std::vector<glm::vec3> roots(tasks, glm::vec3(0.0f));
    for (int t = 0; t < tasks; ++t) {
      for (uint32_t b = 0; b < kLong; ++b) {
        bones[t].push_back(b);
        live_quat q = test::from_degrees(10.0 * t + 7 * b, -13.0 * b + 3 * t, 15.0 * t - b);
        if ((t + b) % 3 == 1) q = live_quat{-q.x, -q.y, -q.z, -q.w};
        buffers[t].push_back(q);
      }
      frames[t].priority = LIVE_PRIORITY_MEDIUM;
      frames[t].active = true;
      frames[t].weight = 0.2f + 0.3f * t;
    }
    // Bone 6: zero inputs, so a zero sum.
    for (int t = 0; t < tasks; ++t) {
      buffers[t][6] = live_quat{0.0f, 0.0f, 0.0f, 0.0f};
      frames[t].rotations = buffers[t].data();
      frames[t].root_translation = &roots[t];
    }
    std::vector<live_quat> outputs[2];
    for (int runs = 0; runs < 2; ++runs) {
      BoneTaskMap map = BoneTaskMap::build(kLong, bones, priorities);
      ASSERT_EQ(map.runs.size(), 1u);
      ASSERT_EQ(map.runs[0].end - map.runs[0].begin, kLong - 1);
      if (runs == 0) map.runs.clear();
      std::vector<int8_t> floors(kLong);
      std::vector<uint8_t> drives(frames.size());
      ResolveJob resolve;
      resolve.map = &map;
      resolve.tasks = frames;
      resolve.floor_levels = floors;
      resolve.task_drives = drives;
      ASSERT_TRUE(resolve.run());
      std::vector<live_quat> rest(kLong, kIdentityQuat);
      outputs[runs].assign(kLong, live_quat{});
      BlendScratch scratch(kLong);
      glm::vec3 root{};
      BlendJob blend;
      blend.map = &map;
      blend.tasks = frames;
      blend.floor_levels = floors;
      blend.rest_rotations = rest;
      blend.rotations = outputs[runs];
      blend.root_translation = &root;
      blend.scratch = &scratch;
      ASSERT_TRUE(blend.run());
    }
    EXPECT_EQ(outputs[1][6].w, 1.0f);
    for (uint32_t b = 0; b < kLong; ++b) {
      EXPECT_EQ(outputs[1][b].x, outputs[0][b].x) << "bone " << b;
      EXPECT_EQ(outputs[1][b].y, outputs[0][b].y) << "bone " << b;
      EXPECT_EQ(outputs[1][b].z, outputs[0][b].z) << "bone " << b;
      EXPECT_EQ(outputs[1][b].w, outputs[0][b].w) << "bone " << b;
      EXPECT_NEAR(dot(outputs[1][b], outputs[1][b]), 1.0f, 1e-6f) << "bone " << b;
    }
  }
}

}  // namespace
}  // namespace live
