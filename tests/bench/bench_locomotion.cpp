// The locomotion MCM's cost per frame, against playback of the same walk: a session of ACCAD's
// Male1 (tests/data/locomotion) stepping with one task on all its bones, either a locomotion task
// walking to a goal 9 km away (so that it walks, plans and steers every frame) or a playback
// task playing the walk cyclically with root motion. Both steps include the host's blend and
// forward kinematics; their difference is the generator's own cost.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

#include "live/host/session.hpp"
#include "locomotion_test.hpp"

namespace {

using live::test::Standing;
using live::test::WalkSession;

void BM_LocomotionFrame(benchmark::State& state) {
  Standing standing;
  WalkSession run = live::test::stand_session(standing);
  if (!run.session) {
    state.SkipWithError("the scene did not load");
    return;
  }
  live::TaskSpec walk = live::test::walk_spec(
      *run.plugins,
      standing.position + 9000.0f * glm::vec2(std::sin(standing.yaw), std::cos(standing.yaw)));
  walk.end = 1e6;
  if (!run.session->add_task(walk)) {
    state.SkipWithError("the walk was refused");
    return;
  }
  for (int frame = 0; frame < 120; ++frame)  // into the loop: the start is behind
    run.session->step();
  for (auto _ : state)
    run.session->step();
  // Every measured frame walked: the task is still on its way.
  const live::Session::TaskMetrics* metrics = run.session->task_metrics("walk");
  bool walking = metrics != nullptr;
  for (const auto& [name, value] : metrics != nullptr ? *metrics : live::Session::TaskMetrics{})
    walking = walking && !(name == "arrived" && value != 0.0);
  if (!walking) {
    std::string why = "the walk was not walking all along:";
    for (const auto& [name, value] : metrics != nullptr ? *metrics : live::Session::TaskMetrics{})
      why += " " + name + " " + std::to_string(value);
    state.SkipWithError(why.c_str());
  }
}

void BM_PlaybackFrame(benchmark::State& state) {
  Standing standing;
  WalkSession run = live::test::stand_session(standing);
  if (!run.session) {
    state.SkipWithError("the scene did not load");
    return;
  }
  live::TaskSpec walk;
  walk.id = "walk";
  walk.mcm = "playback";
  walk.bones = {"all"};
  walk.start = live::test::kWalkStart;
  walk.end = 1e6;
  walk.priority = LIVE_PRIORITY_MEDIUM;
  walk.params = live::ParamSet::defaults(*run.plugins->find_mcm("playback").descriptor);
  walk.params.find("clip")->text = "Male1_B3_Walk";
  walk.params.find("cyclic")->number = 1;
  walk.params.find("root_motion")->number = 1;
  if (!run.session->add_task(walk)) {
    state.SkipWithError("the walk was refused");
    return;
  }
  for (int frame = 0; frame < 120; ++frame)
    run.session->step();
  for (auto _ : state)
    run.session->step();
}

// 3 minutes of walking at 60 fps at most, so that the walk never arrives.
BENCHMARK(BM_LocomotionFrame)->Unit(benchmark::kMicrosecond)->Iterations(10800);
BENCHMARK(BM_PlaybackFrame)->Unit(benchmark::kMicrosecond)->Iterations(10800);

}  // namespace
