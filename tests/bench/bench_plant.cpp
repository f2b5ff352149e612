// The plant MCM's cost per task-frame (in the bench_ik executable).
//
// BM_PlantLegs: the two leg planters of a plant task alone, on a walk-like motion under them
// (hips moving at 1.3 m/s, each leg swinging back and forth half a cycle apart, so that contacts
// start, hold, hand over and release): counters `solved` (the share of leg-frames that ran the IK)
// and `contacts` (new contacts per leg-frame).
// BM_SessionWalk / BM_SessionWalkPlanted: one frame of a whole session on the default scene, the
// built-in walk alone and with a plant task on the legs; their ratio is what planting costs.
//
//   build/release/bin/bench_ik --benchmark_filter=Plant\|Session --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>

#include "live/host/session.hpp"
#include "live_test.hpp"
#include "plant_leg.hpp"

namespace {

using live::ik::LegFrame;
using live::ik::LegPlanter;
using live::ik::LegSettings;
using live::ik::PlantSettings;

constexpr double kPi = 3.14159265358979323846;

glm::dquat rx(double radians) {
  return glm::angleAxis(radians, glm::dvec3(1, 0, 0));
}

LegSettings humanoid_leg() {
  LegSettings leg;
  leg.joints[1].offset = glm::dvec3(0, -0.42, 0);
  leg.joints[1].limit.kind = live::ik::JointLimit::Kind::euler;
  leg.joints[1].limit.euler_min = glm::dvec3(0, -0.09, -0.09);
  leg.joints[1].limit.euler_max = glm::dvec3(2.6, 0.09, 0.09);
  leg.joints[2].offset = glm::dvec3(0, -0.40, 0);
  leg.toe_offset = glm::dvec3(0, -0.06, 0.14);
  leg.heel_height = 0.08;
  leg.toe_height = 0.02;
  return leg;
}

// A leg of a walk at frame k: the thigh swinging +-25 degrees over a 1.1 s cycle, the knee bending
// in the swing, the hips 3 cm low and moving on.
// The hips ride over the stance leg (their height keeps its straight-ish leg's foot on the
// ground), so that the stance foot slides a little and the swing foot clears the ground.
void walk_frame(int k, double lag, LegFrame& frame) {
  const double t = k / 60.0, phase = 2 * kPi * t / 1.1 + lag;
  const double thigh = 0.28 * std::sin(phase);
  const double swing = std::max(0.0, std::cos(phase));
  frame.base.position = glm::dvec3(0.09, 0.08 + 0.81 * std::cos(thigh), 1.3 * t);
  frame.rotations = {rx(-thigh), rx(0.2 + 0.8 * swing * swing), rx(thigh)};
}

void BM_PlantLegs(benchmark::State& state) {
  LegPlanter left(PlantSettings{}, humanoid_leg()), right(PlantSettings{}, humanoid_leg());
  LegFrame frame;
  int k = 0;
  double solved = 0, contacts = 0, legs = 0;
  for (auto _ : state) {
    walk_frame(k, 0.0, frame);
    const auto a = left.step(k == 0 ? 0.0 : 1.0 / 60.0, frame);
    benchmark::DoNotOptimize(frame.rotations.data());
    walk_frame(k, kPi, frame);
    const auto b = right.step(k == 0 ? 0.0 : 1.0 / 60.0, frame);
    benchmark::DoNotOptimize(frame.rotations.data());
    solved += a.solved + b.solved;
    contacts += a.new_contacts + b.new_contacts;
    legs += 2;
    ++k;
  }
  // A run long enough for a step (Google Benchmark first tries a single iteration) must plant.
  if (k > 120 && contacts == 0) state.SkipWithError("no contact started: nothing was planted");
  state.counters["solved"] = solved / legs;
  state.counters["contacts"] = contacts / legs;
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantLegs);

live::TaskSpec walk_task(const live::PluginRegistry& plugins) {
  live::TaskSpec spec;
  spec.id = "walk";
  spec.mcm = "playback";
  spec.bones = {"lower_body", "arms"};
  spec.priority = LIVE_PRIORITY_MEDIUM;
  spec.params = live::ParamSet::defaults(*plugins.find_mcm("playback").descriptor);
  spec.params.find("clip")->text = "walk";
  spec.params.find("cyclic")->number = 1;
  spec.params.find("root_motion")->number = 1;
  return spec;
}

void session_walk(benchmark::State& state, bool planted) {
  live::PluginRegistry plugins;
  live::test::load_real_plugins(plugins);
  if (plugins.find_mcm("plant").descriptor == nullptr) {
    state.SkipWithError("the ik plugin (plant) was not found");
    return;
  }
  live::SessionSettings settings;
  settings.fps = 60;
  live::Session session(live::default_scene(), plugins, settings);
  if (!session.add_task(walk_task(plugins))) {
    state.SkipWithError("the walk task was refused");
    return;
  }
  if (planted) {
    live::TaskSpec plant;
    plant.id = "plant";
    plant.mcm = "plant";
    plant.bones = {"legs"};
    plant.priority = LIVE_PRIORITY_HIGH;
    plant.params = live::ParamSet::defaults(*plugins.find_mcm("plant").descriptor);
    if (!session.add_task(plant)) {
      state.SkipWithError("the plant task was refused");
      return;
    }
  }
  for (auto _ : state)
    session.step();
  state.SetItemsProcessed(state.iterations());
}

void BM_SessionWalk(benchmark::State& state) {
  session_walk(state, false);
}
void BM_SessionWalkPlanted(benchmark::State& state) {
  session_walk(state, true);
}
BENCHMARK(BM_SessionWalk);
BENCHMARK(BM_SessionWalkPlanted);

}  // namespace
