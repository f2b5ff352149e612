// The IK solvers' cost per task-frame: a 3-bone and a 10-bone chain solved to 1 mm, from a cold
// start (the chain straight, the goal 0.62 of its reach away, off every axis) and while tracking
// a goal that circles at 3 cm a frame (each frame starting from the last one's rotations, as the
// plugin does), by CCD (the solver of LIVE 1.0, unchanged on these unlimited chains) and by DLS
// (the default); the analytic two-bone solver; and DLS on the built-in humanoid's right arm,
// within its joint limits, towards random goals its limits allow. Counters: `sweeps`, the
// iterations a frame used; `reached`, the share of frames that ended within 1 mm.
//
// After the runs, the ratios of CCD's time to DLS's, measured in the same run, are printed.
//
//   build/release/bin/bench_ik --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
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
constexpr double kDeg = kPi / 180.0;

// Reach 1 m whatever the bone count.
Solver chain_of(int bones) {
  return Solver(live::test::ik::straight_chain(bones, 1.0 / bones));
}

void report(benchmark::State& state, double sweeps, double reached) {
  state.counters["sweeps"] = benchmark::Counter(sweeps, benchmark::Counter::kAvgIterations);
  state.counters["reached"] = benchmark::Counter(reached, benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
}

void cold_start(benchmark::State& state, SolverKind kind) {
  const int bones = static_cast<int>(state.range(0));
  Solver solver = chain_of(bones);
  std::vector<glm::dquat> rotations(bones);
  SolveSettings settings;
  settings.solver = kind;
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

void BM_CcdColdStart(benchmark::State& state) {
  cold_start(state, SolverKind::ccd);
}
BENCHMARK(BM_CcdColdStart)->Arg(3)->Arg(10);

void BM_DlsColdStart(benchmark::State& state) {
  cold_start(state, SolverKind::dls);
}
BENCHMARK(BM_DlsColdStart)->Arg(3)->Arg(10);

void tracking(benchmark::State& state, SolverKind kind) {
  const int bones = static_cast<int>(state.range(0));
  Solver solver = chain_of(bones);
  std::vector<glm::dquat> rotations(bones, glm::dquat(1, 0, 0, 0));
  SolveSettings settings;
  settings.solver = kind;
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
  if (reached < state.iterations()) state.SkipWithError("a tracking frame missed 1 mm");
  report(state, sweeps, reached);
}

void BM_CcdTracking(benchmark::State& state) {
  tracking(state, SolverKind::ccd);
}
BENCHMARK(BM_CcdTracking)->Arg(3)->Arg(10);

void BM_DlsTracking(benchmark::State& state) {
  tracking(state, SolverKind::dls);
}
BENCHMARK(BM_DlsTracking)->Arg(3)->Arg(10);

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
  if (reached < state.iterations()) state.SkipWithError("two_bone missed a goal in reach");
  report(state, sweeps, reached);
}
BENCHMARK(BM_TwoBone);

// The built-in humanoid's right arm (RightArm, RightForeArm, RightHand, the effector the palm)
// with its limits, written out here as host/src/humanoid.cpp gives them; from rest, towards
// goals drawn from poses within the limits (so each is reachable), with or without the hand's
// orientation.
void BM_DlsHumanoidArm(benchmark::State& state) {
  const bool oriented = state.range(0) != 0;
  live::ik::ChainSettings arm;
  arm.joints.resize(3);
  live::ik::JointLimit shoulder;
  shoulder.kind = live::ik::JointLimit::Kind::swing_twist;
  shoulder.twist_axis = glm::dvec3(-1, 0, 0);
  shoulder.swing_max = 110 * kDeg;
  shoulder.twist_min = -90 * kDeg;
  shoulder.twist_max = 90 * kDeg;
  live::ik::JointLimit elbow;
  elbow.kind = live::ik::JointLimit::Kind::euler;
  elbow.euler_min = glm::dvec3(-90, 0, -5) * kDeg;
  elbow.euler_max = glm::dvec3(90, 150, 5) * kDeg;
  live::ik::JointLimit wrist = shoulder;
  wrist.swing_max = 75 * kDeg;
  wrist.twist_min = -20 * kDeg;
  wrist.twist_max = 20 * kDeg;
  arm.joints[0].limit = shoulder;
  arm.joints[1].offset = glm::dvec3(-0.28, 0, 0);
  arm.joints[1].limit = elbow;
  arm.joints[2].offset = glm::dvec3(-0.25, 0, 0);
  arm.joints[2].limit = wrist;
  arm.effector_offset = glm::dvec3(-0.085, 0, 0);
  Solver solver(arm);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<SolveGoal> goals(64);
  for (SolveGoal& goal : goals) {
    std::vector<glm::dquat> pose;
    glm::dquat end(1, 0, 0, 0);
    for (const live::ik::ChainJoint& joint : arm.joints) {
      const live::ik::LimitParams limit(joint.limit);
      const double r1 = unit(random), r2 = unit(random), r3 = unit(random);
      pose.push_back(limit.to_rotation(limit.sample(r1, r2, r3)));
      end = end * pose.back();
    }
    goal.position = solver.effector_position(ChainBase{}, pose);
    goal.has_rotation = oriented;
    goal.rotation = end;
  }
  SolveSettings settings;
  std::vector<glm::dquat> rotations(3);
  double sweeps = 0, reached = 0;
  size_t next = 0;
  for (auto _ : state) {
    std::fill(rotations.begin(), rotations.end(), glm::dquat(1, 0, 0, 0));
    const SolveResult result =
        solver.solve(ChainBase{}, goals[next++ % goals.size()], settings, rotations);
    benchmark::DoNotOptimize(rotations.data());
    sweeps += result.iterations;
    reached += result.reached ? 1 : 0;
  }
  report(state, sweeps, reached);
}
BENCHMARK(BM_DlsHumanoidArm)->Arg(0)->Arg(1);

// Prints what it is given and keeps each run's CPU time per iteration, for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (!run.error_occurred && run.iterations > 0)
        cpu_[run.benchmark_name()] = run.GetAdjustedCPUTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const char* pairs[][3] = {{"BM_CcdColdStart/3", "BM_DlsColdStart/3", "cold start, 3 bones"},
                              {"BM_CcdColdStart/10", "BM_DlsColdStart/10", "cold start, 10 bones"},
                              {"BM_CcdTracking/3", "BM_DlsTracking/3", "tracking, 3 bones"},
                              {"BM_CcdTracking/10", "BM_DlsTracking/10", "tracking, 10 bones"}};
    std::printf("\nCCD time / DLS time, this run:\n");
    for (const auto& pair : pairs) {
      const auto ccd = cpu_.find(pair[0]), dls = cpu_.find(pair[1]);
      if (ccd == cpu_.end() || dls == cpu_.end() || dls->second <= 0) continue;
      std::printf("  %-22s %6.2fx\n", pair[2], ccd->second / dls->second);
    }
  }

 private:
  std::map<std::string, double> cpu_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
