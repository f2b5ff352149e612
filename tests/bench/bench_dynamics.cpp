// The dynamics core's real-time factor: simulated seconds per wall second for the built-in
// humanoid (its bone properties as the host serves them) at 240 Hz substeps, with every bone
// active (a ragdoll falling and lying on the ground; and its first two seconds alone, the fall)
// and with only the two arms active (hanging from a kinematic body that sways). One iteration is
// one 60 Hz frame (4 substeps). Counter `realtime_x`: the real-time factor (of CPU time). A body
// that blows up or a non-finite rotation stops the benchmark with an error (the guard ctest
// checks).
//
//   build/release/bin/bench_dynamics --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "dynamics_simulation.hpp"
#include "live/host/session.hpp"

namespace {

using live::dynamics::CharacterBody;
using live::dynamics::KinematicPose;
using live::dynamics::Simulation;

CharacterBody humanoid_body() {
  live::PluginRegistry plugins;
  live::Session session(live::default_scene(), plugins, live::SessionSettings{});
  const live_host* host = session.host();
  const auto* character =
      static_cast<const live_host_character*>(host->get_extension(host, LIVE_HOST_CHARACTER_ID));
  const live_skeleton* skeleton = host->get_skeleton(host, 0);
  std::vector<live_bone_properties> properties(skeleton->bone_count);
  for (uint32_t b = 0; b < skeleton->bone_count; ++b)
    character->get_bone_properties(host, 0, b, &properties[b]);
  return live::dynamics::character_body(*skeleton, properties.data());
}

std::vector<glm::dquat> rest_pose(const CharacterBody& body) {
  std::vector<glm::dquat> pose;
  for (const auto& bone : body.bones)
    pose.push_back(bone.rest_rotation);
  return pose;
}

void run(benchmark::State& state, const std::vector<uint32_t>& active_bones) {
  const CharacterBody body = humanoid_body();
  Simulation simulation(body, live::dynamics::SimulationSettings{});
  std::vector<glm::dquat> pose = rest_pose(body);
  std::vector<uint8_t> active(body.bone_count(), 0);
  for (uint32_t b : active_bones)
    active[b] = 1;
  const glm::dvec3 root(0, 0.95, 0);
  simulation.set_active(active, KinematicPose{pose, root});
  const double dt = 1.0 / 60.0;
  uint64_t frame = 0;
  for (auto _ : state) {
    // The kinematic spine sways, so the hanging arms have something to follow.
    pose[1] =
        glm::angleAxis(0.2 * std::sin(0.05 * static_cast<double>(frame)), glm::dvec3(0, 0, 1));
    simulation.step(dt, KinematicPose{pose, root});
    ++frame;
    if (!simulation.failure().empty()) {
      state.SkipWithError(simulation.failure().c_str());
      break;
    }
  }
  for (uint32_t b = 0; b < body.bone_count(); ++b) {
    const glm::dquat q = simulation.local_rotation(b);
    if (!std::isfinite(q.x + q.y + q.z + q.w)) state.SkipWithError("a non-finite rotation");
  }
  state.counters["realtime_x"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * dt, benchmark::Counter::kIsRate);
}

void BM_HumanoidAllBonesActive(benchmark::State& state) {
  std::vector<uint32_t> all;
  for (uint32_t b = 0; b < 21; ++b)
    all.push_back(b);
  run(state, all);
}
BENCHMARK(BM_HumanoidAllBonesActive)->Unit(benchmark::kMicrosecond);

// The first two seconds only, again and again: the ragdoll falling from standing, landing and
// coming to rest, where every contact comes and goes and the solver works hardest (in
// BM_HumanoidAllBonesActive most of the time is the body lying still). Building the body is
// left out of the time.
void BM_HumanoidFallingAllBonesActive(benchmark::State& state) {
  const CharacterBody body = humanoid_body();
  const std::vector<glm::dquat> pose = rest_pose(body);
  const std::vector<uint8_t> active(body.bone_count(), 1);
  const glm::dvec3 root(0, 0.95, 0);
  const double dt = 1.0 / 60.0;
  const int frames = 120;
  for (auto _ : state) {
    state.PauseTiming();
    auto simulation = std::make_unique<Simulation>(body, live::dynamics::SimulationSettings{});
    simulation->set_active(active, KinematicPose{pose, root});
    state.ResumeTiming();
    for (int frame = 0; frame < frames; ++frame)
      simulation->step(dt, KinematicPose{pose, root});
    if (!simulation->failure().empty()) {
      state.SkipWithError(simulation->failure().c_str());
      break;
    }
  }
  state.counters["realtime_x"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * frames * dt, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HumanoidFallingAllBonesActive)->Unit(benchmark::kMillisecond);

void BM_HumanoidArmsActive(benchmark::State& state) {
  // humanoid_settings()' order: the left arm is 5 to 8, the right arm 9 to 12.
  run(state, {5, 6, 7, 8, 9, 10, 11, 12});
}
BENCHMARK(BM_HumanoidArmsActive)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
