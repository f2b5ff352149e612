// A sound plugin whose start_task() never returns. The validator must stop it at its --timeout
// and name the check it was stuck in.
#include <chrono>
#include <thread>

#include "identity_mcm.hpp"

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {"org.live.test.hang-in-start",
                                                      "Hang in start", "LIVE tests", "1.0.0",
                                                      "Sleeps for ever in start_task()."};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "hang_in_start", "Hang in start", "LIVE tests", "1.0.0", "Never starts a task.");
    return kDescriptor;
  }
};

class HangingMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() { return Descriptor::descriptor(); }

  HangingMcm(const live::sdk::Host&, const live_character&) {}

  std::unique_ptr<live::sdk::Task> start(const live_task_info&, const live::sdk::Params&,
                                         const live_eval_context&, live::sdk::Error&) override {
    // Sleeping, not spinning: the test machine has two cores, and a hung plugin waiting for its
    // timeout should not slow the tests that run beside it.
    for (;;)
      std::this_thread::sleep_for(std::chrono::hours(1));
  }
};

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, HangingMcm);
