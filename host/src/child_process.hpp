// Running a piece of the host in a forked child that reports back line by line, within a time
// limit: how the validator and the plugin scan keep a plugin's crash or hang out of the host.
#ifndef LIVE_HOST_SRC_CHILD_PROCESS_HPP
#define LIVE_HOST_SRC_CHILD_PROCESS_HPP

#include <functional>
#include <string>

namespace live {

struct ChildOutcome {
  std::string error;       // why no child could be started (then nothing else is set)
  bool timed_out = false;  // the child was killed at the deadline
  int status = 0;          // as waitpid() gives it
};

// Forks; the child runs `body` with the write end of a pipe, then leaves with _exit(0) (no
// atexit handlers, no static destructors: they are the parent's). The parent hands each line the
// child writes, without its '\n', to `on_line` until the pipe closes or `timeout_seconds` pass,
// when it kills the child; then it reaps the child. Main thread.
ChildOutcome run_in_child(const std::function<void(int write_fd)>& body, double timeout_seconds,
                          const std::function<void(const std::string& line)>& on_line);

}  // namespace live

#endif  // LIVE_HOST_SRC_CHILD_PROCESS_HPP
