// The locomotion MCM refuses bad parameters before anything runs (or, for what needs the clips'
// motion, when the task starts), saying what it expected and what it found.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "locomotion_test.hpp"

namespace live::test {
namespace {

struct BadCase {
  const char* what;
  std::function<void(TaskSpec&)> spoil;
  const char* expected;  // in the message
};

TEST(LocomotionParams, BadParametersAreRefusedNamingTheParameter) {
  const BadCase cases[] = {
      {"an unknown object", [](TaskSpec& t) { t.params.find("goal_object")->text = "moon"; },
       "expected an object of the scene (\"red box\"), found \"moon\""},
      {"an unknown walk clip", [](TaskSpec& t) { t.params.find("walk_clip")->text = "run"; },
       "expected a clip of character \"male1\""},
      {"an unknown stop clip",
       [](TaskSpec& t) {
         t.params.find("stop_clips")->texts = {"Male1_B2_WalkToStand", "halt"};
       },
       "entry 1: expected a clip of character \"male1\""},
      {"three feet",
       [](TaskSpec& t) {
         t.params.find("feet")->texts = {"LeftFoot", "LeftToeBase", "RightFoot"};
       },
       "expected 4 bones (left heel, left toe, right heel, right toe), found 3"},
      {"an unknown foot",
       [](TaskSpec& t) {
         t.params.find("feet")->texts = {"LeftFoot", "LeftToeBase", "RightFoot", "Paw"};
       },
       "entry 3: expected a bone of character \"male1\", found \"Paw\""},
      {"a start clip that never walks",
       [](TaskSpec& t) { t.params.find("start_clip")->text = "Male1_A1_Stand"; },
       "start clip \"Male1_A1_Stand\" does not reach the walk's speed"},
  };
  for (const BadCase& bad : cases) {
    Standing standing;
    WalkSession run = stand_session(standing);
    ASSERT_TRUE(run.session);
    TaskSpec spec = walk_spec(*run.plugins, standing.position + glm::vec2(0.0f, 3.0f));
    bad.spoil(spec);
    auto added = run.session->add_task(spec);
    std::string message = added ? "" : added.error().message;
    if (added) {
      // Refusals that need the clips' motion come when the task starts.
      while (run.session->time() < kWalkStart + 0.1)
        run.session->step();
      message = run.session->scheduler(0).task_error(added.value().task);
      EXPECT_EQ(run.session->scheduler(0).task_state(added.value().task), LIVE_TASK_KILL)
          << bad.what;
    }
    EXPECT_NE(message.find(bad.expected), std::string::npos)
        << bad.what << ": expected \"" << bad.expected << "\" in: " << message;
  }
}

}  // namespace
}  // namespace live::test
