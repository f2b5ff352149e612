// Which plugin call the host is in, so that a plugin that kills the process (an abort(), a wild
// pointer) is named with the call it died in, instead of the process ending without a word.
// `live plugin validate` finds such faults in a child process; this is for the run itself.
#ifndef LIVE_HOST_PLUGIN_CALLS_HPP
#define LIVE_HOST_PLUGIN_CALLS_HPP

#include <string>

namespace live {

// "SIGSEGV", "SIGABRT", ... or "a signal".
const char* signal_name(int signal);

// Marks a call into a plugin for its lifetime ("handle_order of the decision unit 'lua'
// (/path/lua.so)"). Scopes nest; the innermost is reported. Main thread only.
class PluginCallScope {
 public:
  PluginCallScope(const std::string& call, const std::string& file);
  ~PluginCallScope();
  PluginCallScope(const PluginCallScope&) = delete;
  PluginCallScope& operator=(const PluginCallScope&) = delete;

 private:
  std::string previous_;
  bool previous_active_;
};

// Installs handlers of SIGSEGV, SIGABRT, SIGBUS, SIGFPE and SIGILL that, while a PluginCallScope
// is open, write "error: the plugin crashed with SIGABRT during <call>; ..." to standard error,
// then let the signal do what it did before (a sanitizer's report, a core dump). Once per process.
void report_plugin_crashes();

}  // namespace live

#endif  // LIVE_HOST_PLUGIN_CALLS_HPP
