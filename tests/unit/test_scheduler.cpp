// The scheduler with the real pose plugin loaded at run time: the state machine, the paper's
// Figure 5, co-operation, concurrency, STANDBY, kills in every state, open ends, fades without
// pops, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <span>

#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

class SchedulerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("pose").descriptor, nullptr) << "the pose plugin was not loaded";
  }

  Session& start(BlendMode mode = BlendMode::quaternion, double fps = 10.0) {
    SessionSettings settings;
    settings.fps = fps;
    settings.blend_mode = mode;
    session_ = std::make_unique<Session>(default_scene(), plugins_, settings);
    return *session_;
  }

  TaskSpec pose(std::string id, std::vector<std::string> bones, double start, double end,
                live_priority priority, glm::dvec3 degrees, double weight = 1.0) {
    return test::pose_task(plugins_, std::move(id), std::move(bones), start, end, priority, degrees,
                           weight);
  }

  TaskRef add(const TaskSpec& spec) {
    auto added = session_->add_task(spec);
    EXPECT_TRUE(added) << added.error().message;
    return added ? added.value() : TaskRef{};
  }

  uint32_t bone(const char* name) const {
    return *session_->scene().characters[0].skeleton->find_bone(name);
  }
  const live_quat& rotation(const char* name) const {
    return session_->scheduler(0).pose().local_rotations[bone(name)];
  }
  live_task_state state(TaskRef task) const {
    return session_->scheduler(task.character).task_state(task.task);
  }

  // Steps until `time` (inclusive), calling `each` after every frame.
  template <class Each>
  void run_until(double time, Each&& each) {
    while (session_->frames_computed() == 0 || session_->time() + 1e-9 < time) {
      session_->step();
      each();
    }
  }
  void run_until(double time) {
    run_until(time, [] {});
  }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
};

// Figure 5: task 1 (low, 2-30 s), task 2 (medium, 10-30 s, weight 2), task 3 (medium, 20-30 s,
// weight 3), all on one bone.
TEST_F(SchedulerTest, ReproducesFigure5OfThePaperExactly) {
  start(BlendMode::euler);
  const glm::dvec3 ori1(0, 40, 0), ori2(0, 80, 0), ori3(30, 20, 0);
  const TaskRef t1 = add(pose("task1", {"RightForeArm"}, 2, 30, LIVE_PRIORITY_LOW, ori1, 1));
  const TaskRef t2 = add(pose("task2", {"RightForeArm"}, 10, 30, LIVE_PRIORITY_MEDIUM, ori2, 2));
  const TaskRef t3 = add(pose("task3", {"RightForeArm"}, 20, 30, LIVE_PRIORITY_MEDIUM, ori3, 3));
  const glm::dvec3 both = (2.0 * ori2 + 3.0 * ori3) / 5.0;
  int checked = 0;
  run_until(32.0, [&] {
    const double t = session_->time();
    const glm::dvec3 got = test::to_degrees(rotation("RightForeArm"));
    glm::dvec3 expected(0.0);
    if (t >= 2 && t < 10) expected = ori1;
    if (t >= 10 && t < 20) expected = ori2;
    if (t >= 20 && t < 30) expected = both;
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(got[k], expected[k], 1e-4) << "t = " << t;
    if (t > 2.05 && t < 10) {
      EXPECT_EQ(state(t1), LIVE_TASK_RUN);
    }
    if (t > 10 && t < 30) {
      EXPECT_EQ(state(t1), LIVE_TASK_STANDBY) << "t = " << t;
    }
    if (t > 10.05 && t < 30) {
      EXPECT_EQ(state(t2), LIVE_TASK_RUN);
    }
    if (t > 20.05 && t < 30) {
      EXPECT_EQ(state(t3), LIVE_TASK_RUN);
    }
    if (t < 20) {
      EXPECT_EQ(state(t3), LIVE_TASK_WAIT);
    }
    if (t >= 30) {
      EXPECT_EQ(state(t1), LIVE_TASK_KILL);
      EXPECT_EQ(state(t2), LIVE_TASK_KILL);
      EXPECT_EQ(state(t3), LIVE_TASK_KILL);
    }
    ++checked;
  });
  EXPECT_EQ(checked, 321);
}

TEST_F(SchedulerTest, EveryStateChangeIsAnEventAtItsFrame) {
  start(BlendMode::euler);
  add(pose("task1", {"RightForeArm"}, 2, 30, LIVE_PRIORITY_LOW, {0, 40, 0}));
  add(pose("task2", {"RightForeArm"}, 10, 20, LIVE_PRIORITY_MEDIUM, {0, 80, 0}));
  std::vector<std::tuple<double, uint32_t, live_task_state, live_task_state>> events;
  run_until(31.0, [&] {
    for (const TaskEvent& e : session_->scheduler(0).events()) {
      events.emplace_back(e.time, e.task, e.from, e.to);
    }
  });
  using E = std::tuple<double, uint32_t, live_task_state, live_task_state>;
  const std::vector<E> expected = {
      E{2.0, 0, LIVE_TASK_WAIT, LIVE_TASK_START},   E{2.1, 0, LIVE_TASK_START, LIVE_TASK_RUN},
      E{10.0, 1, LIVE_TASK_WAIT, LIVE_TASK_START},  E{10.0, 0, LIVE_TASK_RUN, LIVE_TASK_STANDBY},
      E{10.1, 1, LIVE_TASK_START, LIVE_TASK_RUN},   E{20.0, 1, LIVE_TASK_RUN, LIVE_TASK_KILL},
      E{20.0, 0, LIVE_TASK_STANDBY, LIVE_TASK_RUN}, E{30.0, 0, LIVE_TASK_RUN, LIVE_TASK_KILL}};
  ASSERT_EQ(events.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(std::get<0>(events[i]), std::get<0>(expected[i]), 1e-9) << "event " << i;
    EXPECT_EQ(std::get<1>(events[i]), std::get<1>(expected[i])) << "event " << i;
    EXPECT_EQ(std::get<2>(events[i]), std::get<2>(expected[i])) << "event " << i;
    EXPECT_EQ(std::get<3>(events[i]), std::get<3>(expected[i])) << "event " << i;
  }
}

TEST_F(SchedulerTest, QuaternionModeSlerpsTwoConcurrentTasksAtTheirWeightRatio) {
  start(BlendMode::quaternion);
  add(pose("a", {"RightForeArm"}, 0, 10, LIVE_PRIORITY_MEDIUM, {0, 80, 0}, 2));
  add(pose("b", {"RightForeArm"}, 0, 10, LIVE_PRIORITY_MEDIUM, {30, 20, 0}, 3));
  run_until(5.0);
  const live_quat a = test::from_degrees(0, 80, 0), b = test::from_degrees(30, 20, 0);
  const glm::dquat expected =
      glm::slerp(glm::dquat(a.w, a.x, a.y, a.z), glm::dquat(b.w, b.x, b.y, b.z), 0.6);
  const live_quat e{static_cast<float>(expected.x), static_cast<float>(expected.y),
                    static_cast<float>(expected.z), static_cast<float>(expected.w)};
  EXPECT_LT(test::angle_between(rotation("RightForeArm"), e), 2e-6);
  // And not the Euler average, which differs here.
  EXPECT_GT(test::angle_between(rotation("RightForeArm"), test::from_degrees(18, 44, 0)), 0.01);
}

TEST_F(SchedulerTest, WeightsThatChangeOverTimeFollowEveryShape) {
  for (live_weight_shape shape :
       {LIVE_WEIGHT_RISE, LIVE_WEIGHT_EASE_IN, LIVE_WEIGHT_BELL, LIVE_WEIGHT_KEYS}) {
    start(BlendMode::quaternion);
    add(pose("steady", {"Head"}, 0, 10, LIVE_PRIORITY_LOW, {0, 0, 0}, 1));
    TaskSpec changing = pose("changing", {"Head"}, 0, 10, LIVE_PRIORITY_LOW, {0, 90, 0});
    changing.weight.shape = shape;
    changing.weight.value = 2.0;
    if (shape == LIVE_WEIGHT_KEYS) changing.weight.keys = {{0.0, 0.0}, {0.5, 4.0}, {1.0, 1.0}};
    add(changing);
    run_until(9.9, [&] {
      const double u = session_->time() / 10.0;
      const double w = changing.weight.evaluate(u);
      const live_quat expected = slerp(test::from_degrees(0, 0, 0), test::from_degrees(0, 90, 0),
                                       static_cast<float>(w / (1.0 + w)));
      ASSERT_LT(test::angle_between(rotation("Head"), expected), 1e-5)
          << weight_shape_name(shape) << " at u = " << u;
    });
  }
}

TEST_F(SchedulerTest, CooperatingTasksOnDifferentBonesPassThrough) {
  start(BlendMode::quaternion);
  add(pose("arm", {"left_arm"}, 0, 5, LIVE_PRIORITY_LOW, {0, 0, 60}));
  add(pose("head", {"Head"}, 0, 5, LIVE_PRIORITY_HIGH, {10, 20, 0}));
  run_until(2.0);
  for (const char* name : {"LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"}) {
    EXPECT_LT(test::angle_between(rotation(name), test::from_degrees(0, 0, 60)), 1e-6) << name;
  }
  EXPECT_LT(test::angle_between(rotation("Head"), test::from_degrees(10, 20, 0)), 1e-6);
  EXPECT_EQ(rotation("RightArm").w, 1.0f) << "a bone no task drives keeps its rest rotation";
}

TEST_F(SchedulerTest, StandbyKeepsTheTasksOwnTimeRunning) {
  start(BlendMode::quaternion);
  // A low task sweeping its keys over 0-10 s, hidden by a high task from 2 to 6 s.
  TaskSpec sweep = pose("sweep", {"Head"}, 0, 10, LIVE_PRIORITY_LOW, {0, 0, 0});
  sweep.params.find("keys")->numbers = {0, 0, 0, 0, 1, 0, 100, 0};
  const TaskRef low = add(sweep);
  const TaskRef high = add(pose("cover", {"Head"}, 2, 6, LIVE_PRIORITY_HIGH, {45, 0, 0}));
  run_until(4.0);
  EXPECT_EQ(state(low), LIVE_TASK_STANDBY);
  EXPECT_EQ(state(high), LIVE_TASK_RUN);
  EXPECT_LT(test::angle_between(rotation("Head"), test::from_degrees(45, 0, 0)), 1e-6);
  run_until(7.0);
  EXPECT_EQ(state(low), LIVE_TASK_RUN);
  EXPECT_EQ(state(high), LIVE_TASK_KILL);
  // Back to RUN where its own time says (u = 0.7), not where it stopped (u = 0.2).
  EXPECT_NEAR(test::to_degrees(rotation("Head")).y, 70.0, 1e-3);
}

TEST_F(SchedulerTest, KillInEveryState) {
  start(BlendMode::quaternion, 10.0);
  // WAIT: killed before its start, it never starts.
  TaskSpec waiting = pose("waiting", {"Head"}, 5, 10, LIVE_PRIORITY_LOW, {10, 0, 0});
  waiting.kill_at = 1.0;
  // START: killed on the frame after its start frame.
  TaskSpec starting = pose("starting", {"Neck"}, 1.0, 10, LIVE_PRIORITY_LOW, {10, 0, 0});
  starting.kill_at = 1.05;
  // RUN.
  TaskSpec running = pose("running", {"Spine"}, 0, 10, LIVE_PRIORITY_LOW, {10, 0, 0});
  running.kill_at = 2.0;
  // STANDBY: hidden by a higher task when killed.
  TaskSpec hidden = pose("hidden", {"Chest"}, 0, 10, LIVE_PRIORITY_LOW, {10, 0, 0});
  hidden.kill_at = 3.0;
  const TaskRef w = add(waiting);
  const TaskRef s = add(starting);
  const TaskRef r = add(running);
  const TaskRef h = add(hidden);
  add(pose("cover", {"Chest"}, 0, 10, LIVE_PRIORITY_HIGH, {0, 30, 0}));
  std::map<uint32_t, std::vector<live_task_state>> seen;
  run_until(6.0, [&] {
    for (const TaskEvent& e : session_->scheduler(0).events())
      seen[e.task].push_back(e.to);
  });
  EXPECT_EQ(seen[w.task], (std::vector<live_task_state>{LIVE_TASK_KILL}));
  EXPECT_EQ(seen[s.task], (std::vector<live_task_state>{LIVE_TASK_START, LIVE_TASK_KILL}));
  EXPECT_EQ(seen[r.task],
            (std::vector<live_task_state>{LIVE_TASK_START, LIVE_TASK_RUN, LIVE_TASK_KILL}));
  EXPECT_EQ(seen[h.task],
            (std::vector<live_task_state>{LIVE_TASK_START, LIVE_TASK_STANDBY, LIVE_TASK_KILL}));
  // A killed task no longer drives its bones: they are back at rest.
  EXPECT_EQ(rotation("Spine").w, 1.0f);
  EXPECT_EQ(rotation("Head").w, 1.0f);
  // Killing an ended task changes nothing.
  session_->kill(r, 6.0);
  session_->step();
  EXPECT_TRUE(session_->scheduler(0).events().empty());
}

TEST_F(SchedulerTest, AKilledTaskFadesOutOverItsFadeOut) {
  start(BlendMode::quaternion, 10.0);
  TaskSpec spec = pose("fading", {"Head"}, 0, 20, LIVE_PRIORITY_LOW, {0, 60, 0});
  spec.kill_at = 5.0;
  spec.fade_out = 2.0;
  const TaskRef task = add(spec);
  run_until(5.9);
  EXPECT_EQ(state(task), LIVE_TASK_RUN);
  const double halfway = test::to_degrees(rotation("Head")).y;
  EXPECT_GT(halfway, 1.0);
  EXPECT_LT(halfway, 59.0);
  run_until(7.0);
  EXPECT_EQ(state(task), LIVE_TASK_KILL);
  EXPECT_EQ(rotation("Head").w, 1.0f);
}

TEST_F(SchedulerTest, AnOpenEndedTaskRunsUntilTheSessionFinishes) {
  start(BlendMode::quaternion, 10.0);
  TaskSpec spec = pose("forever", {"Head"}, 1, kOpenEnd, LIVE_PRIORITY_LOW, {0, 30, 0});
  const TaskRef task = add(spec);
  run_until(100.0);
  EXPECT_EQ(state(task), LIVE_TASK_RUN);
  EXPECT_NEAR(test::to_degrees(rotation("Head")).y, 30.0, 1e-4);
  session_->finish();
  EXPECT_EQ(state(task), LIVE_TASK_KILL);
}

// The angular velocity of `bone` frame to frame, and the largest jump in it.
double largest_velocity_jump(const std::vector<live_quat>& rotations, double dt) {
  double previous = 0.0, largest = 0.0;
  for (size_t i = 1; i < rotations.size(); ++i) {
    const double velocity = test::angle_between(rotations[i - 1], rotations[i]) / dt;
    if (i > 1) largest = std::max(largest, std::fabs(velocity - previous));
    previous = velocity;
  }
  return largest;
}

TEST_F(SchedulerTest, WithFadesNoBonePopsAtAnyStartEndKillOrPreemption) {
  // On one bone: a low task that starts and ends, a medium task that pre-empts it, a high task
  // that is killed. With fades, the angular velocity stays continuous; without them, it jumps.
  auto scenario = [&](double fade) {
    const double fps = 60.0;
    start(BlendMode::quaternion, fps);
    TaskSpec base = pose("base", {"RightArm"}, 1, 15, LIVE_PRIORITY_LOW, {0, 0, 70});
    TaskSpec preempt = pose("preempt", {"RightArm"}, 4, 8, LIVE_PRIORITY_MEDIUM, {0, 60, 0});
    TaskSpec killed = pose("killed", {"RightArm"}, 9, 14, LIVE_PRIORITY_HIGH, {50, 0, 0});
    killed.kill_at = 11;
    for (TaskSpec* spec : {&base, &preempt, &killed}) {
      spec->fade_in = fade;
      spec->fade_out = fade;
      add(*spec);
    }
    std::vector<live_quat> rotations;
    run_until(16.0, [&] { rotations.push_back(rotation("RightArm")); });
    return largest_velocity_jump(rotations, 1.0 / fps);
  };
  // A smoothstep fade of 1 s over up to 90 degrees accelerates at most 6 * (pi/2) rad/s^2: at
  // 60 fps that is 0.16 rad/s per frame.
  const double with_fades = scenario(1.0);
  EXPECT_LT(with_fades, 0.2) << "rad/s per frame";
  const double without = scenario(0.0);
  EXPECT_GT(without, 30.0) << "a pop is an angle in one frame";
}

TEST_F(SchedulerTest, TheSameInputsGiveTheSameOutputBitForBit) {
  auto run = [&] {
    start(BlendMode::quaternion, 30.0);
    TaskSpec a = pose("a", {"arms"}, 0, 6, LIVE_PRIORITY_LOW, {10, 20, 30});
    a.weight.shape = LIVE_WEIGHT_BELL;
    TaskSpec b = pose("b", {"right_arm", "Head"}, 1, 5, LIVE_PRIORITY_LOW, {-30, 40, 5});
    b.fade_in = 0.7;
    b.fade_out = 0.3;
    add(a);
    add(b);
    std::vector<live_quat> all;
    run_until(6.0, [&] {
      const auto& pose = session_->scheduler(0).pose().local_rotations;
      all.insert(all.end(), pose.begin(), pose.end());
    });
    return all;
  };
  const std::vector<live_quat> first = run();
  const std::vector<live_quat> second = run();
  ASSERT_EQ(first.size(), second.size());
  EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(live_quat)), 0);
}

TEST_F(SchedulerTest, TheClockIsFrameOverFps) {
  start(BlendMode::quaternion, 30.0);
  for (int i = 0; i < 301; ++i)
    session_->step();
  EXPECT_EQ(session_->frame(), 300u);
  EXPECT_EQ(session_->time(), 10.0) << "exactly: computed, not accumulated";
}

TEST_F(SchedulerTest, AddTaskNamesTheRefusedField) {
  start();
  TaskSpec bad_bone = pose("x", {"Head", "Tail"}, 0, 1, LIVE_PRIORITY_LOW, {0, 0, 0});
  auto refused = session_->add_task(bad_bone);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().where, "bones[1]");
  EXPECT_EQ(refused.error().message, "expected a bone or group of 'humanoid', found \"Tail\"");

  TaskSpec misspelt = pose("x", {"RightForearm"}, 0, 1, LIVE_PRIORITY_LOW, {0, 0, 0});
  refused = session_->add_task(misspelt);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message,
            "expected a bone or group of 'humanoid', found \"RightForearm\"; did you mean "
            "'RightForeArm'?");

  TaskSpec backwards = pose("x", {"Head"}, 5, 2, LIVE_PRIORITY_LOW, {0, 0, 0});
  refused = session_->add_task(backwards);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().where, "end");

  TaskSpec keys_open = pose("x", {"Head"}, 0, kOpenEnd, LIVE_PRIORITY_LOW, {0, 0, 0});
  keys_open.params.find("keys")->numbers = {0, 0, 0, 0, 1, 0, 10, 0};
  refused = session_->add_task(keys_open);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().where, "params.keys") << refused.error().message;

  TaskSpec out_of_bounds = pose("x", {"Head"}, 0, 1, LIVE_PRIORITY_LOW, {0, 400, 0});
  refused = session_->add_task(out_of_bounds);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().where, "params.euler_deg");

  TaskSpec unknown = pose("x", {"Head"}, 0, 1, LIVE_PRIORITY_LOW, {0, 0, 0});
  unknown.mcm = "dance";
  refused = session_->add_task(unknown);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().where, "mcm");
  EXPECT_NE(refused.error().message.find("pose"), std::string::npos) << "lists what is loaded";
}

TEST_F(SchedulerTest, HostServicesShowThePreviousFramesPose) {
  Session& session = start(BlendMode::quaternion, 10.0);
  add(pose("p", {"Head"}, 0, 5, LIVE_PRIORITY_LOW, {0, 30, 0}));
  const live_host* host = session.host();
  live_pose_snapshot snapshot{};
  ASSERT_EQ(host->get_previous_pose(host, 0, &snapshot), LIVE_OK);
  ASSERT_EQ(snapshot.bone_count, 21u);
  EXPECT_EQ(snapshot.local_rotations[bone("Head")].w, 1.0f) << "before the first frame: rest";
  EXPECT_FLOAT_EQ(snapshot.root_translation.y, 0.95f);
  session.step();
  ASSERT_EQ(host->get_previous_pose(host, 0, &snapshot), LIVE_OK);
  EXPECT_NEAR(test::to_degrees(snapshot.local_rotations[bone("Head")]).y, 30.0, 1e-4);
  EXPECT_EQ(host->get_previous_pose(host, 5, &snapshot), LIVE_ERROR_NOT_FOUND);

  ASSERT_NE(host->get_skeleton(host, 0), nullptr);
  EXPECT_EQ(host->get_skeleton(host, 0)->bone_count, 21u);
  EXPECT_EQ(host->get_skeleton(host, 1), nullptr);
  live_scene_object box{};
  ASSERT_EQ(host->find_object(host, "red box", &box), LIVE_OK);
  EXPECT_STREQ(box.name, "red box");
  EXPECT_GT(box.color[0], 0.5f);
  EXPECT_EQ(host->find_object(host, "blue box", &box), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(host->object_count(host), 3u);
  live_clock clock{};
  host->get_clock(host, &clock);
  EXPECT_EQ(clock.fps, 10.0);
}

// live.host.underlying-pose/2: a task that tracks its underlying pose gets the blend of every
// other task on its bones, as if it did not exist, through the host extension.
TEST_F(SchedulerTest, UnderlyingPoseIsTheBlendOfTheOtherTasks) {
  start(BlendMode::euler);
  const TaskRef low =
      add(pose("low", {"RightForeArm", "RightHand"}, 0, 10, LIVE_PRIORITY_LOW, {0, 40, 0}));
  add(pose("medium", {"RightForeArm"}, 2, 10, LIVE_PRIORITY_MEDIUM, {0, 80, 0}, 2));
  add(pose("medium-2", {"RightForeArm"}, 4, 10, LIVE_PRIORITY_MEDIUM, {30, 20, 0}, 3));
  const TaskRef top =
      add(pose("top", {"RightForeArm", "RightHand"}, 1, 10, LIVE_PRIORITY_HIGH, {10, 0, 0}));
  const auto* extension = static_cast<const live_host_underlying_pose*>(
      session_->host()->get_extension(session_->host(), LIVE_HOST_UNDERLYING_POSE_ID));
  ASSERT_NE(extension, nullptr);
  live_quat rotations[2];
  EXPECT_EQ(extension->get(session_->host(), "top", rotations, 2, nullptr), LIVE_ERROR_NOT_FOUND)
      << "a task that does not track has no underlying pose";
  ASSERT_EQ(extension->track(session_->host(), "top"), LIVE_OK);
  EXPECT_EQ(extension->track(session_->host(), "nobody"), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension->get(session_->host(), "top", rotations, 3, nullptr),
            LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(extension->get(session_->host(), "top", nullptr, 2, nullptr),
            LIVE_ERROR_INVALID_ARGUMENT);

  int checked = 0;
  run_until(9.0, [&] {
    const double t = session_->time();
    ASSERT_EQ(extension->get(session_->host(), "top", rotations, 2, nullptr), LIVE_OK);
    // What the character shows: the high task wins both bones from 1 s on.
    if (t >= 1.0) {
      const glm::dvec3 shown = test::to_degrees(rotation("RightForeArm"));
      EXPECT_NEAR(shown.x, 10.0, 1e-4) << "t = " << t;
    }
    if (t < 1.5) return;
    // Under it, the other tasks' blend of this frame: the low task alone, then the medium
    // one, then the medium pair averaged by weight (the paper's Euler formula).
    glm::dvec3 expected(0, 40, 0);
    if (t >= 2.0) expected = glm::dvec3(0, 80, 0);
    if (t >= 4.0) expected = (2.0 * glm::dvec3(0, 80, 0) + 3.0 * glm::dvec3(30, 20, 0)) / 5.0;
    const glm::dvec3 under = test::to_degrees(rotations[0]);
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(under[k], expected[k], 1e-4) << "t = " << t;
    const glm::dvec3 hand = test::to_degrees(rotations[1]);
    EXPECT_NEAR(hand.y, 40.0, 1e-4) << "the hand's underlying pose is the low task's";
    // The low task is hidden by the high one on both its bones, but feeds the underlying pose
    // of the hand: it keeps running.
    EXPECT_EQ(state(low), LIVE_TASK_RUN) << "t = " << t;
    ++checked;
  });
  EXPECT_GT(checked, 70);
  EXPECT_EQ(state(top), LIVE_TASK_RUN);
}

// What a tracking task's generator sees inside its evaluate() (the test plugin follow_underlying
// reports it through live.host.task-metric/1).
class UnderlyingPoseTest : public SchedulerTest {
 protected:
  void SetUp() override {
    SchedulerTest::SetUp();
    plugins_.load_path(test::test_plugin_dir(), true);
    ASSERT_NE(plugins_.find_mcm("follow_underlying").descriptor, nullptr)
        << "the test plugin follow_underlying was not built";
  }

  TaskSpec follow(std::string id, std::vector<std::string> bones, live_priority priority,
                  double add_deg) {
    return test::follow_task(plugins_, std::move(id), std::move(bones), priority, add_deg);
  }

  TaskSpec walk() {
    TaskSpec spec;
    spec.id = "walk";
    spec.mcm = "playback";
    spec.bones = {"all"};
    spec.priority = LIVE_PRIORITY_MEDIUM;
    spec.params = ParamSet::defaults(*plugins_.find_mcm("playback").descriptor);
    spec.params.find("clip")->text = "walk";
    spec.params.find("cyclic")->number = 1;
    spec.params.find("root_motion")->number = 1;
    return spec;
  }

  double metric(const std::string& task, const std::string& name) const {
    const Session::TaskMetrics* metrics = session_->task_metrics(task);
    if (metrics == nullptr) return std::nan("");
    for (const auto& [key, value] : *metrics)
      if (key == name) return value;
    return std::nan("");
  }
};

// Same frame: a tracking task sees the other tasks' outputs of the frame it is evaluated in, and
// the world matrices of that pose. The walk moves every bone and the root at every frame, so the
// previous frame's pose would be off by a frame of motion.
TEST_F(UnderlyingPoseTest, ATrackingTaskSeesThisFramesOutputsOfTheOthersAndTheirWorldMatrices) {
  start(BlendMode::quaternion, 30.0);
  const TaskRef walking = add(walk());
  add(follow("follow", {"RightForeArm"}, LIVE_PRIORITY_HIGH, 0.0));
  const uint32_t forearm = bone("RightForeArm");
  const Scheduler& scheduler = session_->scheduler(0);
  const uint32_t slot = forearm;  // the walk drives every bone: its slots are the bone indices
  live_quat last_forearm{0, 0, 0, 1};
  glm::vec3 last_root(0.0f);
  double largest_lag_angle = 0.0, largest_lag_root = 0.0;
  int checked = 0;
  run_until(4.0, [&] {
    const live_quat walked = scheduler.task_frame(walking.task).rotations[slot];
    // The follower wrote what it saw (add_deg 0): this frame's walk, not the last.
    EXPECT_LT(test::angle_between(rotation("RightForeArm"), walked), 1e-5)
        << "t = " << session_->time();
    const glm::vec3 joint = scheduler.pose().world_position(forearm);
    EXPECT_NEAR(metric("follow", "joint_x_m"), joint.x, 1e-5) << "t = " << session_->time();
    EXPECT_NEAR(metric("follow", "joint_y_m"), joint.y, 1e-5) << "t = " << session_->time();
    EXPECT_NEAR(metric("follow", "joint_z_m"), joint.z, 1e-5) << "t = " << session_->time();
    EXPECT_NEAR(metric("follow", "root_z_m"), scheduler.pose().root_translation.z, 1e-5);
    if (session_->frame() > 0) {
      largest_lag_angle = std::max(largest_lag_angle, test::angle_between(walked, last_forearm));
      largest_lag_root = std::max(
          largest_lag_root, double(glm::length(scheduler.pose().root_translation - last_root)));
    }
    last_forearm = walked;
    last_root = scheduler.pose().root_translation;
    ++checked;
  });
  EXPECT_GT(checked, 100);
  // The checks above could tell one frame from the next: the walk moves that much in a frame.
  EXPECT_GT(largest_lag_angle, 0.01) << "the forearm turns a hundredth of a radian in a frame";
  EXPECT_GT(largest_lag_root, 0.02) << "the root moves 2 cm in a frame";
}

// Which outputs: the tracking tasks come after the others in ascending priority, and each sees
// the tracking tasks before it but none after it (not even their previous frame). `high` is
// added before `medium`, yet evaluated after it.
TEST_F(UnderlyingPoseTest, TrackingTasksSeeTheTrackingTasksOfLowerPriorityAndNoneAbove) {
  start(BlendMode::quaternion, 30.0);
  add(pose("keys", {"RightForeArm"}, 0, 10, LIVE_PRIORITY_LOW, {30, 0, 0}));
  const TaskRef high = add(follow("high", {"RightForeArm"}, LIVE_PRIORITY_HIGH, 5.0));
  const TaskRef medium = add(follow("medium", {"RightForeArm"}, LIVE_PRIORITY_MEDIUM, 10.0));
  int checked = 0;
  run_until(2.0, [&] {
    const double t = session_->time();
    // From the very first frame: the tasks track from their start.
    EXPECT_NEAR(metric("medium", "seen_x_deg"), 30.0, 1e-3) << "the low keys alone, t = " << t;
    EXPECT_NEAR(metric("high", "seen_x_deg"), 40.0, 1e-3) << "medium's output, t = " << t;
    EXPECT_NEAR(test::to_degrees(rotation("RightForeArm")).x, 45.0, 1e-3) << "t = " << t;
    ++checked;
  });
  EXPECT_GT(checked, 50);
  const std::span<const uint32_t> order = session_->scheduler(0).tracking_order();
  ASSERT_EQ(order.size(), 2u);
  EXPECT_EQ(order[0], medium.task);
  EXPECT_EQ(order[1], high.task);
  // The low keys feed both underlying poses: they stay in RUN though hidden.
  EXPECT_EQ(state(TaskRef{0, 0}), LIVE_TASK_RUN);
}

// Without a tracking task the same set-up puts the hidden low task in STANDBY, as before.
TEST_F(SchedulerTest, AHiddenTaskWaitsInStandbyWhenNoTaskTracksItsBones) {
  start(BlendMode::euler);
  const TaskRef low =
      add(pose("low", {"RightForeArm", "RightHand"}, 0, 10, LIVE_PRIORITY_LOW, {0, 40, 0}));
  add(pose("top", {"RightForeArm", "RightHand"}, 1, 10, LIVE_PRIORITY_HIGH, {10, 0, 0}));
  run_until(3.0);
  EXPECT_EQ(state(low), LIVE_TASK_STANDBY);
}

// The characters of one session share one set of task buffers (StepBuffers), and the session
// hints each next character's state into the cache while it steps one: neither may mix their
// poses. Four characters, each with its own tasks on the same bone, each get their own result.
TEST_F(SchedulerTest, CharactersOfOneSessionKeepTheirOwnPosesThroughTheSharedStepBuffers) {
  Scene scene = default_scene();
  for (int c = 1; c < 4; ++c) {
    SceneCharacter other = scene.characters[0];
    other.name = "other";
    other.name += std::to_string(c);
    other.position.x += static_cast<float>(c);
    other.rest_root_translation.x += static_cast<float>(c);
    scene.characters.push_back(std::move(other));
  }
  const std::string first = scene.characters[0].name;
  session_ = std::make_unique<Session>(std::move(scene), plugins_, SessionSettings{});
  const glm::dvec3 degrees[4] = {{0, 40, 0}, {30, 0, 0}, {0, 0, 50}, {-20, 10, 0}};
  for (int c = 0; c < 4; ++c) {
    TaskSpec spec =
        pose("arm", {"RightForeArm", "RightHand"}, 0, 10, LIVE_PRIORITY_LOW, degrees[c]);
    spec.character = c == 0 ? first : session_->scene().characters[c].name;
    add(spec);
    if (c % 2 == 1) {
      // A second task on some characters, so that their tasks' buffers start at other offsets.
      TaskSpec hand = pose("hand", {"RightHand"}, 0, 10, LIVE_PRIORITY_HIGH, {0, 0, 90});
      hand.character = spec.character;
      add(hand);
    }
  }
  run_until(1.0);
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE("character " + std::to_string(c));
    const Pose& pose = session_->scheduler(c).pose();
    const glm::dvec3 arm = test::to_degrees(pose.local_rotations[bone("RightForeArm")]);
    const glm::dvec3 hand = test::to_degrees(pose.local_rotations[bone("RightHand")]);
    const glm::dvec3 expected_hand = c % 2 == 1 ? glm::dvec3(0, 0, 90) : degrees[c];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(arm[k], degrees[c][k], 1e-4);
      EXPECT_NEAR(hand[k], expected_hand[k], 1e-4);
    }
  }
}

// live.mcm.full-pose/1 through the Scheduler directly, with a C generator broken on purpose: it
// writes nothing into its pose view, and claims (when asked to) that it writes every rotation.
// Where the host believes the claim, the bone shows what the shared task buffers held before;
// where it has no claim, the host filled the view with the current pose, so the bone keeps it.
struct SilentGenerator {
  bool claims_every_rotation = false;
};

bool silent_writes_every_rotation(const live_mcm* mcm, void*) {
  return static_cast<const SilentGenerator*>(mcm->mcm_data)->claims_every_rotation;
}

const void* silent_get_extension(const live_mcm*, const char* id) {
  static constexpr live_mcm_full_pose kFullPose{&silent_writes_every_rotation};
  return std::strcmp(id, LIVE_MCM_FULL_POSE_ID) == 0 ? &kFullPose : nullptr;
}

live_mcm silent_mcm(SilentGenerator& generator) {
  live_mcm mcm{};
  mcm.mcm_data = &generator;
  mcm.destroy = [](const live_mcm*) {};
  mcm.get_extension = &silent_get_extension;
  mcm.validate_task = [](const live_mcm*, const live_task_info*, const live_param_set*,
                         live_error*) -> live_status { return LIVE_OK; };
  mcm.start_task = [](const live_mcm*, const live_task_info*, const live_param_set*,
                      const live_eval_context*, void** task_data, live_error*) -> live_status {
    *task_data = nullptr;
    return LIVE_OK;
  };
  mcm.evaluate = [](const live_mcm*, void*, const live_eval_context*, live_pose_view*,
                    live_error*) -> live_status { return LIVE_OK; };
  mcm.standby = [](const live_mcm*, void*, const live_eval_context*) {};
  mcm.resume = [](const live_mcm*, void*, const live_eval_context*) {};
  mcm.end_task = [](const live_mcm*, void*, uint32_t, const live_eval_context*) {};
  return mcm;
}

// The first frame of a silent task on every bone of a three-bone chain whose rest pose is the
// identity, over task buffers that hold `marker` everywhere beforehand.
struct SilentRun {
  live_quat bone1;
  bool declared;
};
SilentRun run_silent(bool claims, const live_quat& marker) {
  SkeletonSettings settings;
  settings.bones = {{"a", "", {0, 0, 0}}, {"b", "a", {0, 1, 0}}, {"c", "b", {0, 1, 0}}};
  Scheduler::Settings scheduler_settings;
  scheduler_settings.skeleton = settings.create().value();
  scheduler_settings.step_buffers = std::make_shared<StepBuffers>();
  SilentGenerator generator{claims};
  const live_mcm mcm = silent_mcm(generator);
  Scheduler scheduler(scheduler_settings);
  TaskSpec spec;
  spec.id = "silent";
  spec.mcm = "silent";
  scheduler.add_task(spec, {0, 1, 2}, &mcm);
  std::vector<live_quat>& buffers = scheduler_settings.step_buffers->task_rotations;
  EXPECT_EQ(buffers.size(), 3u) << "the task's buffer lives in the shared buffers";
  std::fill(buffers.begin(), buffers.end(), marker);
  scheduler.step(0, 0.0, 0.1);
  EXPECT_EQ(scheduler.task_state(0), LIVE_TASK_START);
  return SilentRun{scheduler.pose().local_rotations[1], scheduler.task_writes_every_rotation(0)};
}

TEST(SchedulerFullPose, AGeneratorThatWritesEveryRotationIsNotGivenTheCurrentPoseFirst) {
  const live_quat marker{0.5f, 0.5f, 0.5f, 0.5f};
  const SilentRun run = run_silent(true, marker);
  EXPECT_TRUE(run.declared);
  // Not filled: the blend passed on what the buffer held, not the identity of the rest pose.
  EXPECT_EQ(run.bone1.x, marker.x);
  EXPECT_EQ(run.bone1.y, marker.y);
  EXPECT_EQ(run.bone1.z, marker.z);
  EXPECT_EQ(run.bone1.w, marker.w);
}

TEST(SchedulerFullPose, AGeneratorWithoutTheClaimIsGivenTheCurrentPoseFirst) {
  const live_quat marker{0.5f, 0.5f, 0.5f, 0.5f};
  const SilentRun run = run_silent(false, marker);
  EXPECT_FALSE(run.declared);
  // Filled with the current pose (the rest pose, the identity), which the silent task kept.
  EXPECT_EQ(run.bone1.x, 0.0f);
  EXPECT_EQ(run.bone1.y, 0.0f);
  EXPECT_EQ(run.bone1.z, 0.0f);
  EXPECT_EQ(run.bone1.w, 1.0f);
}

// The real plugins: playback writes every bone of its view and says so; pose does not say so.
TEST_F(SchedulerTest, PlaybackDeclaresThatItWritesEveryRotationAndPoseDoesNot) {
  ASSERT_NE(plugins_.find_mcm("playback").descriptor, nullptr)
      << "the playback plugin was not loaded";
  start();
  const TaskRef posed = add(pose("posed", {"RightForeArm"}, 0, 10, LIVE_PRIORITY_LOW, {0, 40, 0}));
  TaskSpec walk;
  walk.id = "walk";
  walk.mcm = "playback";
  walk.bones = {"legs"};
  walk.start = 0.0;
  walk.end = 10.0;
  walk.params = ParamSet::defaults(*plugins_.find_mcm("playback").descriptor);
  walk.params.find("clip")->text = "walk";
  const TaskRef played = add(walk);
  run_until(0.5);
  EXPECT_TRUE(session_->scheduler(0).task_writes_every_rotation(played.task));
  EXPECT_FALSE(session_->scheduler(0).task_writes_every_rotation(posed.task));
  EXPECT_EQ(state(played), LIVE_TASK_RUN);
}

}  // namespace
}  // namespace live
