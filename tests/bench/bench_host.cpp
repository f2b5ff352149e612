// The host's per-frame cost for characters of 64 bones with 4 pose tasks, two of them concurrent
// on the same bones (issue 2's benchmark).
//
//   BM_SessionStep/N  the whole frame for N characters: states, winners, the real pose plugin's
//                     evaluate through the C ABI, blending, forward kinematics;
//   BM_HostShare/N    the host's own share: ResolveJob + BlendJob + LocalToWorldJob only;
//   BM_Resolve, BM_Blend, BM_ForwardKinematics: each job alone, one character;
//   BM_Slerp*         the blending layer's slerp, and glm::slerp alone.
// "per_character" is the time per character-frame.
#include <benchmark/benchmark.h>

#include <random>

#include "bench_support.hpp"
#include "live/host/blend.hpp"
#include "live/host/forward_kinematics.hpp"
#include "live/host/plugins.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"
#include "skeleton64.hpp"

namespace live {
namespace {

using bench::kBones;
using bench::numbered;
using bench::skeleton64;

std::vector<std::string> bone_range(uint32_t first, uint32_t last) {
  std::vector<std::string> names;
  for (uint32_t b = first; b <= last; ++b)
    names.push_back(numbered("b", b));
  return names;
}

// The four tasks: a low base over every bone, two medium tasks blended on bones 16-63, a high
// task on bones 0-7. The base drives bones 8-15.
std::vector<TaskSpec> four_tasks(const PluginRegistry& plugins) {
  std::vector<TaskSpec> tasks = {test::pose_task(plugins, "base", bone_range(0, 63), 0, kOpenEnd,
                                                 LIVE_PRIORITY_LOW, {5, 0, 0}),
                                 test::pose_task(plugins, "walk", bone_range(16, 63), 0, kOpenEnd,
                                                 LIVE_PRIORITY_MEDIUM, {0, 30, 0}, 2),
                                 test::pose_task(plugins, "wave", bone_range(16, 63), 0, kOpenEnd,
                                                 LIVE_PRIORITY_MEDIUM, {20, 0, 10}, 3),
                                 test::pose_task(plugins, "look", bone_range(0, 7), 0, kOpenEnd,
                                                 LIVE_PRIORITY_HIGH, {0, 0, 15})};
  return tasks;
}

const PluginRegistry& plugins() {
  return bench::real_plugins();
}

Scene scene_of(int64_t characters) {
  Scene scene;
  scene.source = "benchmark";
  for (int64_t i = 0; i < characters; ++i) {
    SceneCharacter c;
    c.name = numbered("c", i);
    c.skeleton = skeleton64();
    c.position = glm::vec3(static_cast<float>(i), 0.0f, 0.0f);
    c.rest_root_translation = c.position + glm::vec3(0.0f, 1.0f, 0.0f);
    scene.characters.push_back(std::move(c));
  }
  return scene;
}

void per_character(benchmark::State& state, int64_t characters) {
  bench::time_per_item(state, "per_character", characters);
}

void BM_SessionStep(benchmark::State& state) {
  const int64_t characters = state.range(0);
  if (plugins().find_mcm("pose").descriptor == nullptr) {
    state.SkipWithError("the pose plugin was not found");
    return;
  }
  Session session(scene_of(characters), plugins(), SessionSettings{});
  for (int64_t c = 0; c < characters; ++c) {
    for (TaskSpec task : four_tasks(plugins())) {
      task.character = numbered("c", c);
      if (!session.add_task(task)) {
        state.SkipWithError("a task was refused");
        return;
      }
    }
  }
  session.step();  // the tasks start
  for (auto _ : state) {
    session.step();
    benchmark::DoNotOptimize(session.scheduler(0).pose().world_matrices.data());
  }
  // The benchmark measures the real thing only if the blend is what the tasks ask for.
  const glm::dvec3 head = test::to_degrees(session.scheduler(0).pose().local_rotations[2]);
  if (std::fabs(head.z - 15.0) > 1e-3) state.SkipWithError("the high task does not hold bone 2");
  per_character(state, characters);
}
BENCHMARK(BM_SessionStep)->Arg(1)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

// One character's buffers, as the scheduler lays them out, for the jobs alone.
struct JobWorld {
  std::vector<std::vector<uint32_t>> bones;
  std::vector<std::vector<live_quat>> buffers;
  std::vector<TaskFrame> frames;
  BoneTaskMap map;
  std::vector<int8_t> floors = std::vector<int8_t>(kBones);
  std::vector<uint8_t> drives;
  std::vector<live_quat> out = std::vector<live_quat>(kBones);
  glm::vec3 root{};
  std::vector<glm::quat> world_rotations = std::vector<glm::quat>(kBones);
  std::vector<glm::vec3> world_positions = std::vector<glm::vec3>(kBones);
  std::vector<live_mat4> world_matrices = std::vector<live_mat4>(kBones);
  BlendScratch scratch{kBones};

  JobWorld() {
    const std::pair<uint32_t, uint32_t> ranges[] = {{0, 63}, {16, 63}, {16, 63}, {0, 7}};
    const live_priority priorities[] = {LIVE_PRIORITY_LOW, LIVE_PRIORITY_MEDIUM,
                                        LIVE_PRIORITY_MEDIUM, LIVE_PRIORITY_HIGH};
    const float weights[] = {1, 2, 3, 1};
    std::mt19937 random(5);
    std::normal_distribution<float> normal;
    std::vector<uint8_t> p;
    for (int t = 0; t < 4; ++t) {
      std::vector<uint32_t> b;
      for (uint32_t i = ranges[t].first; i <= ranges[t].second; ++i)
        b.push_back(i);
      std::vector<live_quat> buffer;
      for (size_t i = 0; i < b.size(); ++i) {
        buffer.push_back(
            normalize(live_quat{normal(random), normal(random), normal(random), normal(random)}));
      }
      bones.push_back(std::move(b));
      buffers.push_back(std::move(buffer));
      TaskFrame frame;
      frame.priority = static_cast<uint8_t>(priorities[t]);
      frame.active = true;
      frame.weight = weights[t];
      frames.push_back(frame);
      p.push_back(frame.priority);
    }
    for (size_t t = 0; t < frames.size(); ++t) {
      frames[t].rotations = buffers[t].data();
      frames[t].root_translation = nullptr;
    }
    map = BoneTaskMap::build(kBones, bones, p);
    drives.assign(frames.size(), 0);
  }

  ResolveJob resolve() {
    ResolveJob job;
    job.map = &map;
    job.tasks = frames;
    job.floor_levels = floors;
    job.task_drives = drives;
    return job;
  }
  BlendJob blend() {
    BlendJob job;
    job.map = &map;
    job.tasks = frames;
    job.floor_levels = floors;
    job.rest_rotations = skeleton64()->rest_rotations();
    job.rotations = out;
    job.root_translation = &root;
    job.scratch = &scratch;
    return job;
  }
  LocalToWorldJob fk() {
    LocalToWorldJob job;
    job.skeleton = skeleton64().get();
    job.local_rotations = out;
    job.root_translation = root;
    job.world_rotations = world_rotations;
    job.world_positions = world_positions;
    job.world_matrices = world_matrices;
    return job;
  }
};

void BM_HostShare(benchmark::State& state) {
  const int64_t characters = state.range(0);
  std::vector<JobWorld> worlds(static_cast<size_t>(characters));
  for (auto _ : state) {
    for (JobWorld& world : worlds) {
      world.resolve().run();
      world.blend().run();
      world.fk().run();
    }
    benchmark::DoNotOptimize(worlds.back().world_matrices.data());
  }
  if (worlds[0].drives[0] != 1 || worlds[0].floors[0] != LIVE_PRIORITY_HIGH) {
    state.SkipWithError("the resolve did not give the expected winners");
  }
  per_character(state, characters);
}
BENCHMARK(BM_HostShare)->Arg(1)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_Resolve(benchmark::State& state) {
  JobWorld world;
  const ResolveJob job = world.resolve();
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(world.drives.data());
  }
}
BENCHMARK(BM_Resolve);

void BM_Blend(benchmark::State& state) {
  JobWorld world;
  world.resolve().run();
  const BlendJob job = world.blend();
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(world.out.data());
  }
}
BENCHMARK(BM_Blend);

void BM_ForwardKinematics(benchmark::State& state) {
  JobWorld world;
  const LocalToWorldJob job = world.fk();
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(world.world_matrices.data());
  }
}
BENCHMARK(BM_ForwardKinematics);

struct SlerpInputs {
  std::vector<live_quat> a, b;
  std::vector<float> t;
  SlerpInputs() {
    std::mt19937 random(9);
    std::normal_distribution<float> normal;
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    for (int i = 0; i < 1024; ++i) {
      a.push_back(
          normalize(live_quat{normal(random), normal(random), normal(random), normal(random)}));
      b.push_back(
          normalize(live_quat{normal(random), normal(random), normal(random), normal(random)}));
      t.push_back(uniform(random));
    }
  }
};

void BM_SlerpHost(benchmark::State& state) {
  const SlerpInputs in;
  for (auto _ : state) {
    for (size_t i = 0; i < in.a.size(); ++i)
      benchmark::DoNotOptimize(slerp(in.a[i], in.b[i], in.t[i]));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(in.a.size()));
}
BENCHMARK(BM_SlerpHost);

void BM_SlerpGlm(benchmark::State& state) {
  const SlerpInputs in;
  for (auto _ : state) {
    for (size_t i = 0; i < in.a.size(); ++i) {
      glm::quat qa = to_glm(in.a[i]), qb = to_glm(in.b[i]);
      benchmark::DoNotOptimize(glm::slerp(qa, qb, in.t[i]));
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(in.a.size()));
}
BENCHMARK(BM_SlerpGlm);

}  // namespace
}  // namespace live

BENCHMARK_MAIN();
