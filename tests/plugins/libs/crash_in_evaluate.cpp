// A sound plugin whose evaluate() dies of SIGSEGV. The validator runs plugins in a child process
// so that this is reported (signal and check) instead of taking the host down.
#include <cstdint>

#include "identity_mcm.hpp"

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.test.crash-in-evaluate", "Crash in evaluate", "LIVE tests", "1.0.0",
    "Writes through a wild pointer in evaluate()."};

class CrashingTask final : public live::sdk::Task {
 public:
  live_status evaluate(const live_eval_context&, live_pose_view&, live::sdk::Error&) override {
    // Not through a null pointer: UBSan (the sanitize build) would catch that and abort instead,
    // and the compiler may turn a visible null store into a trap (SIGILL). A volatile address in
    // the never-mapped first page gives a real SIGSEGV in every build.
    volatile std::uintptr_t address = 16;
    *reinterpret_cast<volatile int*>(address) = 1;
    return LIVE_OK;
  }
};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor =
        live::sdk::mcm_descriptor("crash_in_evaluate", "Crash in evaluate", "LIVE tests", "1.0.0",
                                  "Crashes at its first frame.");
    return kDescriptor;
  }
};

using Mcm = live_test_plugin::IdentityMcm<Descriptor, CrashingTask>;

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, Mcm);
