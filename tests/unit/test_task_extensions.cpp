// The host extensions about one task: "live.host.task-metric/1" (sdk/include/live/status.h),
// named figures a generator reports about its tasks, kept per task for the motion report; and
// "live.host.task-control/1" (sdk/include/live/control.h), a generator ending its own task.
#include <gtest/gtest.h>

#include <live/control.h>
#include <live/status.h>

#include <cmath>
#include <limits>
#include <memory>

#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

class TaskExtensionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("pose").descriptor, nullptr) << "the pose plugin was not loaded";
    session_ = std::make_unique<Session>(default_scene(), plugins_, SessionSettings{},
                                         [](live_log_level, const std::string&) {});
    for (const char* id : {"reach", "look"}) {
      auto added = session_->add_task(
          test::pose_task(plugins_, id, {"Head"}, 0, 2, LIVE_PRIORITY_LOW, {0, 10, 0}));
      ASSERT_TRUE(added) << added.error().message;
    }
    host_ = session_->host();
    metric_ = static_cast<const live_host_task_metric*>(
        host_->get_extension(host_, LIVE_HOST_TASK_METRIC_ID));
    ASSERT_NE(metric_, nullptr);
    ASSERT_NE(metric_->set_task_metric, nullptr);
  }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
  const live_host* host_ = nullptr;
  const live_host_task_metric* metric_ = nullptr;
};

TEST_F(TaskExtensionsTest, KeepsTheLastValueOfEachNamePerTaskInTheOrderFirstReported) {
  EXPECT_EQ(session_->task_metrics("reach"), nullptr);
  ASSERT_EQ(metric_->set_task_metric(host_, "reach", "error_m", 0.25), LIVE_OK);
  ASSERT_EQ(metric_->set_task_metric(host_, "reach", "aim_error_deg", 3.0), LIVE_OK);
  ASSERT_EQ(metric_->set_task_metric(host_, "reach", "error_m", 0.004), LIVE_OK);
  ASSERT_EQ(metric_->set_task_metric(host_, "look", "aim_error_deg", 0.5), LIVE_OK);

  const Session::TaskMetrics* reach = session_->task_metrics("reach");
  ASSERT_NE(reach, nullptr);
  ASSERT_EQ(reach->size(), 2u);
  EXPECT_EQ((*reach)[0].first, "error_m");
  EXPECT_DOUBLE_EQ((*reach)[0].second, 0.004);
  EXPECT_EQ((*reach)[1].first, "aim_error_deg");
  EXPECT_DOUBLE_EQ((*reach)[1].second, 3.0);
  const Session::TaskMetrics* look = session_->task_metrics("look");
  ASSERT_NE(look, nullptr);
  ASSERT_EQ(look->size(), 1u);
  EXPECT_DOUBLE_EQ((*look)[0].second, 0.5);
}

TEST_F(TaskExtensionsTest, RefusesUnknownTasksMalformedNamesAndValuesThatAreNotFinite) {
  EXPECT_EQ(metric_->set_task_metric(host_, "nobody", "error_m", 1.0), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(session_->task_metrics("nobody"), nullptr);
  for (const char* name : {"", "Error", "error m", "error-m", "é"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(metric_->set_task_metric(host_, "reach", name, 1.0), LIVE_ERROR_INVALID_ARGUMENT);
  }
  EXPECT_EQ(metric_->set_task_metric(host_, "reach", nullptr, 1.0), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(metric_->set_task_metric(host_, nullptr, "error_m", 1.0), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(metric_->set_task_metric(nullptr, "reach", "error_m", 1.0),
            LIVE_ERROR_INVALID_ARGUMENT);
  for (double value : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(metric_->set_task_metric(host_, "reach", "error_m", value),
              LIVE_ERROR_INVALID_ARGUMENT);
  }
  EXPECT_EQ(session_->task_metrics("reach"), nullptr) << "nothing refused was kept";
}

// A kill sent through the extension is a kill command at the frame being computed: the task fades
// out over its fade_out from there and ends, as after a script's kill.
TEST_F(TaskExtensionsTest, AKillFromTheGeneratorFadesTheTaskOutFromTheCurrentFrame) {
  const auto* control = static_cast<const live_host_task_control*>(
      host_->get_extension(host_, LIVE_HOST_TASK_CONTROL_ID));
  ASSERT_NE(control, nullptr);
  auto added = session_->add_task([&] {
    TaskSpec spec =
        test::pose_task(plugins_, "walk", {"LeftArm"}, 0, 10, LIVE_PRIORITY_LOW, {0, 0, 40});
    spec.fade_out = 0.5;
    return spec;
  }());
  ASSERT_TRUE(added) << added.error().message;
  const TaskRef walk = added.value();
  const Scheduler& scheduler = session_->scheduler(walk.character);
  const double fps = session_->settings().fps;
  while (session_->time() < 1.0 - 0.5 / fps)
    session_->step();
  ASSERT_EQ(scheduler.task_state(walk.task), LIVE_TASK_RUN);
  const double killed_at = session_->time();
  EXPECT_EQ(control->kill_task(host_, "walk"), LIVE_OK);
  EXPECT_EQ(control->kill_task(host_, "walk"), LIVE_OK) << "a second kill changes nothing";
  EXPECT_EQ(control->kill_task(host_, "nobody"), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(control->kill_task(host_, nullptr), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(control->kill_task(nullptr, "walk"), LIVE_ERROR_INVALID_ARGUMENT);

  // Still shown while it fades out, then ended, half a second after the kill.
  double ended_at = -1.0;
  while (session_->time() < 3.0) {
    session_->step();
    if (ended_at < 0 && scheduler.task_state(walk.task) == LIVE_TASK_KILL)
      ended_at = session_->time();
  }
  ASSERT_GE(ended_at, 0.0) << "the task never ended";
  EXPECT_NEAR(ended_at, killed_at + 0.5, 1.5 / fps);
}

}  // namespace
}  // namespace live
