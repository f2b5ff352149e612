// A plugin whose one MCM declares a parameter that cannot be satisfied, built once per fault so
// that each library has exactly one reason to be refused:
//
//   BAD_PARAM_MIN_ABOVE_MAX            a number whose minimum is above its maximum;
//   BAD_PARAM_DEFAULT_OUT_OF_BOUNDS    a number whose default lies outside its bounds;
//   BAD_PARAM_CHOICE_WITHOUT_CHOICES   a choice with nothing to choose from;
//   BAD_PARAM_REQUIRED_WITHOUT_HINT    a required text that says nothing of what it names, so
//                                      the validator cannot fill it to run evaluate().
//
// BAD_PARAM_NAME (a string) names the build: it is the MCM's id and part of the plugin's.
#include "identity_mcm.hpp"

#ifndef BAD_PARAM_NAME
#error "BAD_PARAM_NAME must name the build"
#endif

namespace {

constexpr live_param_info kParams[] = {
#if defined(BAD_PARAM_MIN_ABOVE_MAX)
    live::sdk::param::number("speed", "Speed", "How fast.", 10, 0, 5, "m/s"),
#elif defined(BAD_PARAM_DEFAULT_OUT_OF_BOUNDS)
    live::sdk::param::number("speed", "Speed", "How fast.", 0, 10, 20, "m/s"),
#elif defined(BAD_PARAM_CHOICE_WITHOUT_CHOICES)
    live::sdk::param::choice("style", "Style", "How it looks.", nullptr, 0, "calm"),
#elif defined(BAD_PARAM_REQUIRED_WITHOUT_HINT)
    live::sdk::param::required(live::sdk::param::text("label", "Label", "A label.", "")),
#else
#error "define one of the BAD_PARAM_* faults listed above"
#endif
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.test." BAD_PARAM_NAME, "Bad parameter", "LIVE tests", "1.0.0",
    "Declares a parameter that no value can satisfy."};

struct Descriptor {
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor =
        live::sdk::mcm_descriptor(BAD_PARAM_NAME, "Bad parameter", "LIVE tests", "1.0.0",
                                  "Holds its bones at rest.", kParams);
    return kDescriptor;
  }
};

using Mcm = live_test_plugin::IdentityMcm<Descriptor>;

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, Mcm);
