// Reachable by construction: random in-limit poses of real characters' chains give goals
// (positions, and rotations) that the default solver must reach.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "ik_characters.hpp"
#include "live/host/humanoid.hpp"
#include "live/io/load.hpp"
#include "live_test.hpp"

namespace live::test::ik {
namespace {

using live::ik::SolveGoal;
using live::ik::Solver;
using live::ik::SolveResult;
using live::ik::SolverKind;
using live::ik::SolveSettings;

struct Tally {
  int reached = 0, total = 0;
  double worst = 0, iterations = 0;
};

glm::dquat end_world(const CharacterChain& c, const std::vector<glm::dquat>& locals) {
  glm::dquat w = c.base.parent_rotation;
  for (const auto& q : locals)
    w = w * q;
  return w;
}

Tally measure(const CharacterChain& chain, int count, const SolveSettings& settings, bool rotation,
              bool from_previous, uint32_t seed) {
  Solver solver(chain.settings);
  std::mt19937 random(seed);
  Tally tally;
  std::vector<glm::dquat> rotations = chain.rest;
  for (int i = 0; i < count; ++i) {
    const std::vector<glm::dquat> pose = random_in_limit_pose(chain.settings, random);
    SolveGoal goal;
    goal.position = solver.effector_position(chain.base, pose);
    goal.has_rotation = rotation;
    goal.rotation = end_world(chain, pose);
    if (!from_previous) rotations = chain.rest;
    const SolveResult result = solver.solve(chain.base, goal, settings, rotations);
    ++tally.total;
    tally.reached += result.reached ? 1 : 0;
    tally.worst = std::max(tally.worst, result.distance);
    tally.iterations += result.iterations;
  }
  return tally;
}

void report(const char* name, const CharacterChain& chain) {
  for (uint32_t cap : {100u, 150u, 200u}) {
    for (uint32_t rs : {8u}) {
      for (SolverKind kind : {SolverKind::dls}) {
        for (bool rotation : {false, true}) {
          for (bool previous : {false, true}) {
            SolveSettings settings;
            settings.solver = kind;
            settings.max_iterations = cap;
            settings.restarts = rs;
            const auto t0 = std::chrono::steady_clock::now();
            const Tally t = measure(chain, 300, settings, rotation, previous, 7);
            const double us =
                std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                    .count() /
                300;
            std::printf(
                "rs %u cap %u %-12s n=%zu %s rot=%d prev=%d: %d/%d worst %.4f it %.1f %.1f us\n",
                rs, cap, name, chain.settings.joints.size(),
                kind == SolverKind::dls ? "dls" : "ccd", rotation, previous, t.reached, t.total,
                t.worst, t.iterations / t.total, us);
          }
        }
      }
    }
  }
}

TEST(IkReachExperiment, Humanoid) {
  const auto humanoid = make_humanoid_character();
  report("arm2", character_chain(*humanoid, {"RightArm", "RightForeArm"}));
  report("arm3", character_chain(*humanoid, {"RightArm", "RightForeArm", "RightHand"}));
  const glm::dvec3 palm(-0.085, 0, 0);
  report("arm3palm", character_chain(*humanoid, {"RightArm", "RightForeArm", "RightHand"}, &palm));
  report("spine5", character_chain(
                       *humanoid, {"Spine", "Chest", "RightShoulder", "RightArm", "RightForeArm"}));
  report("hips7", character_chain(*humanoid,
                                  {"Hips", "Spine", "Chest", "RightShoulder", "RightArm",
                                   "RightForeArm", "RightHand"},
                                  &palm));
}

}  // namespace
}  // namespace live::test::ik
