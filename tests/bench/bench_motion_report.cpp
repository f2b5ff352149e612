// What the motion report adds to `live run`, against what a frame of the run costs already:
//
//   BM_RunFrame          one frame of a run on the embedded scene as `live run` makes it
//                        (Session::step, the timeline, the pose CSV line of every bone), with a
//                        walk-like motion: pose tasks keyed on the legs and arms;
//   BM_MotionRecord      MotionRecorder::record(), what the report keeps of that frame;
//   BM_MotionReport/N    the report of N frames (1800: 30 s at 60 fps): the job and metrics.json.
// "per_frame" is the time per frame of the run.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "bench_support.hpp"
#include "live/host/motion_report.hpp"
#include "live/host/pose_csv.hpp"
#include "live/host/session.hpp"
#include "live/host/timeline.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr double kFps = 60.0;

const PluginRegistry& plugins() {
  return bench::real_plugins();
}

// Legs and arms swinging (keyed poses, 1 s a cycle, repeated over 60 s) and a wave with fades.
std::unique_ptr<Session> moving_session() {
  SessionSettings settings;
  settings.fps = kFps;
  auto session = std::make_unique<Session>(default_scene(), plugins(), settings);
  for (int cycle = 0; cycle < 60; ++cycle) {
    const std::string n = std::to_string(cycle);
    TaskSpec legs = test::pose_task(plugins(), "legs" + n, {"legs"}, cycle, cycle + 1,
                                    LIVE_PRIORITY_MEDIUM, {0, 0, 0});
    legs.params.find("keys")->numbers = {0, 0, 0, 0, 0.5, 20, 0, 0, 1, 0, 0, 0};
    TaskSpec arms = test::pose_task(plugins(), "arms" + n, {"arms"}, cycle, cycle + 1,
                                    LIVE_PRIORITY_LOW, {0, 0, 0});
    arms.params.find("keys")->numbers = {0, 0, 0, 0, 0.5, 0, 30, 0, 1, 0, 0, 0};
    for (const TaskSpec* spec : {&legs, &arms})
      if (!session->add_task(*spec)) return nullptr;
  }
  TaskSpec wave =
      test::pose_task(plugins(), "wave", {"RightForeArm"}, 2, 50, LIVE_PRIORITY_HIGH, {0, 60, 0});
  wave.fade_in = wave.fade_out = 0.5;
  if (!session->add_task(wave)) return nullptr;
  return session;
}

void per_frame(benchmark::State& state, int64_t frames) {
  bench::time_per_item(state, "per_frame", frames);
}

void BM_RunFrame(benchmark::State& state) {
  auto session = moving_session();
  if (session == nullptr) return state.SkipWithError("the tasks were refused");
  TimelineRecorder timeline(*session);
  PoseCsvWriter poses;
  if (!poses.open("/dev/null")) return state.SkipWithError("cannot write /dev/null");
  for (auto _ : state) {
    session->step();
    timeline.record();
    poses.write_frame(*session);
  }
  per_frame(state, 1);
}
BENCHMARK(BM_RunFrame)->Iterations(3600);

void BM_MotionRecord(benchmark::State& state) {
  auto session = moving_session();
  if (session == nullptr) return state.SkipWithError("the tasks were refused");
  MotionRecorder motion(*session, 3600);
  session->step();
  for (auto _ : state)
    motion.record();
  per_frame(state, 1);
}
BENCHMARK(BM_MotionRecord)->Iterations(3600);

void BM_MotionReport(benchmark::State& state) {
  const int64_t frames = state.range(0);
  auto session = moving_session();
  if (session == nullptr) return state.SkipWithError("the tasks were refused");
  TimelineRecorder timeline(*session);
  MotionRecorder motion(*session, static_cast<uint64_t>(frames));
  for (int64_t f = 0; f < frames; ++f) {
    session->step();
    timeline.record();
    motion.record();
  }
  timeline.finish(session->time());
  const std::vector<const BoneTimeline*> bones = timeline.driven_bones();
  size_t bytes = 0;
  for (auto _ : state) {
    auto report =
        make_motion_report(session->scene(), kFps, motion.characters(), timeline.tasks(), bones);
    if (!report) return state.SkipWithError(report.error().message.c_str());
    // A guard that the frames were measured: the swinging legs lift the feet and set them down.
    if (report.value().characters[0].metrics.contacts.size() < 2)
      return state.SkipWithError("the report found no foot contact");
    bytes = motion_report_json(report.value()).size();
    benchmark::DoNotOptimize(bytes);
  }
  per_frame(state, frames);
}
BENCHMARK(BM_MotionReport)->Arg(1800)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace live

BENCHMARK_MAIN();
