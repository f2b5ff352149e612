// The IK solvers' cost per task-frame: a 3-bone and a 10-bone chain solved to 1 mm, from a cold
// start (the chain straight, the goal 0.62 of its reach away, off every axis) and while tracking
// a goal that circles at 3 cm a frame (each frame starting from the last one's rotations, as the
// plugin does). Counters: `sweeps`, the CCD sweeps a frame used; `reached`, the share of frames
// that ended within 1 mm.
//
//   build/release/bin/bench_ik --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "../ik/ik_chains.hpp"
#include "ik_solver.hpp"

namespace {

using live::ik::ChainBase;
using live::ik::SolveGoal;
using live::ik::Solver;
using live::ik::SolveResult;
using live::ik::SolverKind;
using live::ik::SolveSettings;

constexpr double kPi = 3.14159265358979323846;

// Reach 1 m whatever the bone count.
Solver chain_of(int bones) {
  return Solver(live::test::ik::straight_chain(bones, 1.0 / bones));
}

void report(benchmark::State& state, double sweeps, double reached) {
  state.counters["sweeps"] = benchmark::Counter(sweeps, benchmark::Counter::kAvgIterations);
  state.counters["reached"] = benchmark::Counter(reached, benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
}

void BM_CcdColdStart(benchmark::State& state) {
  const int bones = static_cast<int>(state.range(0));
  Solver solver = chain_of(bones);
  std::vector<glm::dquat> rotations(bones);
  SolveSettings settings;
  settings.threshold = 0.001;
  settings.max_iterations = 100;  // enough for both chains to get within 1 mm from cold
  SolveGoal goal;
  goal.position = glm::dvec3(0.3, 0.5, 0.2);
  double sweeps = 0, reached = 0;
  for (auto _ : state) {
    std::fill(rotations.begin(), rotations.end(), glm::dquat(1, 0, 0, 0));
    const SolveResult result = solver.solve(ChainBase{}, goal, settings, rotations);
    benchmark::DoNotOptimize(rotations.data());
    sweeps += result.iterations;
    reached += result.reached ? 1 : 0;
  }
  if (reached < state.iterations()) state.SkipWithError("a cold solve missed the 1 mm threshold");
  report(state, sweeps, reached);
}
BENCHMARK(BM_CcdColdStart)->Arg(3)->Arg(10);

void BM_CcdTracking(benchmark::State& state) {
  const int bones = static_cast<int>(state.range(0));
  Solver solver = chain_of(bones);
  std::vector<glm::dquat> rotations(bones, glm::dquat(1, 0, 0, 0));
  SolveSettings settings;
  settings.threshold = 0.001;
  settings.max_iterations = 100;
  SolveGoal goal;
  goal.position = glm::dvec3(0.6, 0, 0.2);
  solver.solve(ChainBase{}, goal, settings, rotations);
  settings.max_iterations = 40;
  double sweeps = 0, reached = 0;
  int frame = 0;
  for (auto _ : state) {
    const double a = 2 * kPi * (frame++ % 120) / 120.0;  // 0.6 m radius, 120 frames a turn
    goal.position = glm::dvec3(0.6 * std::cos(a), 0.6 * std::sin(a), 0.2);
    const SolveResult result = solver.solve(ChainBase{}, goal, settings, rotations);
    benchmark::DoNotOptimize(rotations.data());
    sweeps += result.iterations;
    reached += result.reached ? 1 : 0;
  }
  report(state, sweeps, reached);
}
BENCHMARK(BM_CcdTracking)->Arg(3)->Arg(10);

// The analytic solver on the same goals, for comparison: an arm of 0.3 + 0.25 m.
void BM_TwoBone(benchmark::State& state) {
  live::ik::ChainSettings arm;
  arm.joints.resize(2);
  arm.joints[1].offset = glm::dvec3(0.3, 0, 0);
  arm.effector_offset = glm::dvec3(0.25, 0, 0);
  Solver solver(arm);
  std::vector<glm::dquat> rotations(2, glm::dquat(1, 0, 0, 0));
  SolveSettings settings;
  settings.solver = SolverKind::two_bone;
  SolveGoal goal;
  double sweeps = 0, reached = 0;
  int frame = 0;
  for (auto _ : state) {
    const double a = 2 * kPi * (frame++ % 120) / 120.0;
    goal.position = glm::dvec3(0.35 * std::cos(a), 0.35 * std::sin(a), 0.1);
    const SolveResult result = solver.solve(ChainBase{}, goal, settings, rotations);
    benchmark::DoNotOptimize(rotations.data());
    sweeps += result.iterations;
    reached += result.reached ? 1 : 0;
  }
  report(state, sweeps, reached);
}
BENCHMARK(BM_TwoBone);

}  // namespace
