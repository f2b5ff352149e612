#include "live/host/plugin_calls.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace live {
namespace {

constexpr int kSignals[] = {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL};

// What the handler writes: composed when a scope opens, since a handler may not allocate.
char g_call[2048];
volatile sig_atomic_t g_active = 0;
struct sigaction g_previous[sizeof kSignals / sizeof kSignals[0]];

void write_all(const char* text) {
  for (size_t left = std::strlen(text); left > 0;) {
    const ssize_t n = ::write(STDERR_FILENO, text, left);
    if (n <= 0) return;
    text += n;
    left -= static_cast<size_t>(n);
  }
}

void on_crash(int signal, siginfo_t* info, void*) {
  if (g_active) {
    write_all("error: the plugin crashed with ");
    write_all(signal_name(signal));
    write_all(" during ");
    write_all(g_call);
  }
  // Then what the signal did before (a sanitizer's report, or the default death). A fault
  // returned from happens again, under that action, with its own address; a signal that was
  // sent (abort() sends SIGABRT) is sent again.
  for (size_t i = 0; i < sizeof kSignals / sizeof kSignals[0]; ++i) {
    if (kSignals[i] == signal) ::sigaction(signal, &g_previous[i], nullptr);
  }
  if (info == nullptr || info->si_code <= 0) ::raise(signal);
}

}  // namespace

const char* signal_name(int signal) {
  switch (signal) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGABRT:
      return "SIGABRT";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGKILL:
      return "SIGKILL";
    default:
      return "a signal";
  }
}

PluginCallScope::PluginCallScope(const std::string& call, const std::string& file)
    : previous_(g_call), previous_active_(g_active != 0) {
  g_active = 0;
  std::snprintf(g_call, sizeof g_call, "%s (%s); `live plugin validate %s` names the fault\n",
                call.c_str(), file.c_str(), file.c_str());
  g_active = 1;
}

PluginCallScope::~PluginCallScope() {
  g_active = 0;
  std::snprintf(g_call, sizeof g_call, "%s", previous_.c_str());
  g_active = previous_active_ ? 1 : 0;
}

void report_plugin_crashes() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (size_t i = 0; i < sizeof kSignals / sizeof kSignals[0]; ++i) {
    struct sigaction action {};
    action.sa_sigaction = &on_crash;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_SIGINFO | SA_NODEFER;
    ::sigaction(kSignals[i], &action, &g_previous[i]);
  }
}

}  // namespace live
