// Runs a program on a pseudo-terminal, for what `live` shows only when standard error is a
// terminal (the progress bar). Pipes are run_process.hpp's job; this is its terminal twin.
#ifndef LIVE_TESTS_CLI_CLI_TERMINAL_HPP
#define LIVE_TESTS_CLI_CLI_TERMINAL_HPP

#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "run_process.hpp"

namespace live::test::cli {

// Runs argv[0] (a path) with standard input, output and error on a new pseudo-terminal, so that
// isatty() holds in the child; everything the terminal showed goes to stdout_text. Past the
// timeout the child is killed.
inline ProcessResult run_in_terminal(const std::vector<std::string>& argv, double timeout_seconds,
                                     const std::filesystem::path& working_dir) {
  ProcessResult result;
  for (const std::string& arg : argv)
    result.command += (result.command.empty() ? "" : " ") + arg;
  // Built before fork(): the child may only make async-signal-safe calls before exec().
  std::vector<char*> c_argv;
  for (const std::string& arg : argv)
    c_argv.push_back(const_cast<char*>(arg.c_str()));
  c_argv.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** entry = environ; entry != nullptr && *entry != nullptr; ++entry) {
    // The caller's plugin path must not change which plugins a test sees.
    if (std::strncmp(*entry, "LIVE_PLUGIN_PATH=", 17) != 0) env_strings.emplace_back(*entry);
  }
  std::vector<char*> c_env;
  for (const std::string& text : env_strings)
    c_env.push_back(const_cast<char*>(text.c_str()));
  c_env.push_back(nullptr);
  const std::string dir = working_dir.string();

  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) {
    result.exit_code = 127;
    result.stderr_text = std::string("forkpty: ") + std::strerror(errno);
    return result;
  }
  if (pid == 0) {
    if (!dir.empty() && ::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execve(c_argv[0], c_argv.data(), c_env.data());
    ::_exit(127);
  }

  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  // The master reports EIO rather than an end of file once the child's side has closed.
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      result.timed_out = true;
      break;
    }
    pollfd fd{master, POLLIN, 0};
    const int ready = ::poll(&fd, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    char chunk[4096];
    const ssize_t n = ::read(master, chunk, sizeof chunk);
    if (n > 0) {
      result.stdout_text.append(chunk, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  if (result.timed_out) ::kill(pid, SIGKILL);  // ours: we started it
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ::close(master);
  result.exit_code = detail::decode_status(status);
  return result;
}

}  // namespace live::test::cli

#endif  // LIVE_TESTS_CLI_CLI_TERMINAL_HPP
