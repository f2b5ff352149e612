// Runs a program as a child process and captures what it says, for tests that drive the real
// `live` program (or a tool such as nm) the way a shell would.
//
//   const live::test::ProcessResult result =
//       live::test::run_process({live::test::live_binary().string(), "plugins"});
//   EXPECT_EQ(result.exit_code, 0) << result.describe();
//
// Header-only, POSIX (fork and exec). The child gets /dev/null as its standard input and its own
// process group, so that a timeout also stops whatever it started (the validator's child, say).
#ifndef LIVE_TESTS_RUN_PROCESS_HPP
#define LIVE_TESTS_RUN_PROCESS_HPP

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace live::test {

struct ProcessResult {
  // The exit status, or -N when signal N ended the process (-SIGKILL after a timeout); 127 when
  // the program could not be started (stderr_text says why).
  int exit_code = -1;
  std::string stdout_text;
  std::string stderr_text;
  bool timed_out = false;
  std::string command;  // the arguments joined by spaces, for messages

  // Everything, for an assertion's message: `EXPECT_EQ(r.exit_code, 0) << r.describe();`
  std::string describe() const {
    std::string text = "command: " + command + "\nexit code: " + std::to_string(exit_code);
    if (timed_out) text += " (timed out)";
    text += "\n--- stdout ---\n" + stdout_text + "\n--- stderr ---\n" + stderr_text + "\n";
    return text;
  }
};

// Environment variables to set (a value) or to remove (nullopt), on top of the test's own.
using EnvironmentChanges = std::map<std::string, std::optional<std::string>>;

namespace detail {

// Reads what is available without blocking; returns false once the writer has closed its end.
inline bool drain(int fd, std::string& into) {
  char chunk[65536];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n > 0) {
      into.append(chunk, static_cast<size_t>(n));
    } else if (n == 0) {
      return false;
    } else if (errno == EINTR) {
      continue;
    } else {
      return errno == EAGAIN || errno == EWOULDBLOCK;
    }
  }
}

inline int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1;
}

// What the child reports through its error pipe when it cannot become the program.
struct StartFailure {
  int step;  // 0: chdir, 1: exec
  int error;
};

}  // namespace detail

// Runs argv[0] (looked up on PATH when it has no slash) with the arguments argv[1...], in
// `working_dir` (the test's own when empty), and waits for it for at most `timeout_seconds`;
// then kills it and its process group.
inline ProcessResult run_process(const std::vector<std::string>& argv, double timeout_seconds = 120,
                                 const std::filesystem::path& working_dir = {},
                                 const EnvironmentChanges& environment = {}) {
  ProcessResult result;
  for (const std::string& arg : argv) {
    if (!result.command.empty()) result.command += ' ';
    result.command += arg;
  }
  if (argv.empty()) {
    result.exit_code = 127;
    result.stderr_text = "run_process: no program was given";
    return result;
  }

  // Everything the child needs is built before fork(): between fork() and exec() the child may
  // only make async-signal-safe calls, and the test process may have other threads.
  std::vector<char*> c_argv;
  for (const std::string& arg : argv)
    c_argv.push_back(const_cast<char*>(arg.c_str()));
  c_argv.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** entry = environ; entry != nullptr && *entry != nullptr; ++entry) {
    const std::string text = *entry;
    if (environment.count(text.substr(0, text.find('='))) == 0) env_strings.push_back(text);
  }
  for (const auto& [name, value] : environment) {
    if (value) env_strings.push_back(name + "=" + *value);
  }
  std::vector<char*> c_env;
  for (const std::string& text : env_strings)
    c_env.push_back(const_cast<char*>(text.c_str()));
  c_env.push_back(nullptr);
  const std::string dir = working_dir.string();

  int out_pipe[2], err_pipe[2], start_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) {
    result.exit_code = 127;
    result.stderr_text = std::string("run_process: pipe: ") + std::strerror(errno);
    return result;
  }
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    result.exit_code = 127;
    result.stderr_text = std::string("run_process: pipe: ") + std::strerror(errno);
    return result;
  }
  // Closed by a successful exec (O_CLOEXEC), so reading it tells whether the program started.
  if (::pipe2(start_pipe, O_CLOEXEC) != 0) {
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]})
      ::close(fd);
    result.exit_code = 127;
    result.stderr_text = std::string("run_process: pipe: ") + std::strerror(errno);
    return result;
  }
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);

  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    sigset_t all;
    sigemptyset(&all);
    ::sigprocmask(SIG_SETMASK, &all, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(err_pipe[1], STDERR_FILENO);
    detail::StartFailure failure{0, 0};
    if (!dir.empty() && ::chdir(dir.c_str()) != 0) {
      failure = {0, errno};
    } else {
      ::execvpe(c_argv[0], c_argv.data(), c_env.data());
      failure = {1, errno};
    }
    [[maybe_unused]] const ssize_t written = ::write(start_pipe[1], &failure, sizeof failure);
    ::_exit(127);
  }
  if (null_fd >= 0) ::close(null_fd);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  ::close(start_pipe[1]);
  if (pid < 0) {
    for (int fd : {out_pipe[0], err_pipe[0], start_pipe[0]})
      ::close(fd);
    result.exit_code = 127;
    result.stderr_text = std::string("run_process: fork: ") + std::strerror(errno);
    return result;
  }
  // Also here, so that the group exists before any kill below, whoever runs first.
  ::setpgid(pid, pid);

  detail::StartFailure failure{};
  ssize_t got;
  do {
    got = ::read(start_pipe[0], &failure, sizeof failure);
  } while (got < 0 && errno == EINTR);
  ::close(start_pipe[0]);
  if (got == static_cast<ssize_t>(sizeof failure)) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    result.exit_code = 127;
    result.stderr_text = std::string("run_process: cannot ") +
                         (failure.step == 0 ? "enter " + dir : "execute " + argv[0]) + ": " +
                         std::strerror(failure.error);
    return result;
  }

  for (int fd : {out_pipe[0], err_pipe[0]})
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  bool out_open = true, err_open = true, exited = false;
  int status = 0;
  while (!exited) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      result.timed_out = true;
      break;
    }
    // Rounded up: a deadline 0.4 ms away is not one already passed.
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - now);
    if (out_open || err_open) {
      // Short slices: the child is also checked for having exited, in case something it started
      // keeps the pipes open after it.
      pollfd fds[2] = {{out_open ? out_pipe[0] : -1, POLLIN, 0},
                       {err_open ? err_pipe[0] : -1, POLLIN, 0}};
      const int ready = ::poll(fds, 2, static_cast<int>(std::min<long long>(left.count(), 50)));
      if (ready < 0 && errno != EINTR) break;
      if (out_open && (fds[0].revents & (POLLIN | POLLHUP | POLLERR))) {
        out_open = detail::drain(out_pipe[0], result.stdout_text);
      }
      if (err_open && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) {
        err_open = detail::drain(err_pipe[0], result.stderr_text);
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) exited = true;
    if (done < 0 && errno != EINTR) break;
  }
  if (!exited) {
    ::kill(-pid, SIGKILL);
    ::kill(pid, SIGKILL);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  // What the child wrote before it ended is in the pipes already.
  if (out_open) detail::drain(out_pipe[0], result.stdout_text);
  if (err_open) detail::drain(err_pipe[0], result.stderr_text);
  ::close(out_pipe[0]);
  ::close(err_pipe[0]);
  result.exit_code = detail::decode_status(status);
  return result;
}

// The lines of a program's output, without their line ends.
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

}  // namespace live::test

#endif  // LIVE_TESTS_RUN_PROCESS_HPP
