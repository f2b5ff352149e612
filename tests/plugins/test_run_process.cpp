// The child-process helper that the program tests stand on: if it lost output, mixed the
// streams or missed a signal, every test built on it would prove nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "run_process.hpp"

namespace {

using live::test::ProcessResult;
using live::test::run_process;

TEST(RunProcess, CapturesBothStreamsApartAndTheExitCode) {
  const ProcessResult result =
      run_process({"/bin/sh", "-c", "echo to-stdout; echo to-stderr >&2; exit 3"});
  EXPECT_EQ(result.exit_code, 3) << result.describe();
  EXPECT_EQ(result.stdout_text, "to-stdout\n");
  EXPECT_EQ(result.stderr_text, "to-stderr\n");
  EXPECT_FALSE(result.timed_out);
  EXPECT_EQ(result.command, "/bin/sh -c echo to-stdout; echo to-stderr >&2; exit 3");
}

TEST(RunProcess, ReportsTheSignalThatEndedTheProcessAsANegativeCode) {
  const ProcessResult result = run_process({"/bin/sh", "-c", "echo before; kill -SEGV $$"});
  EXPECT_EQ(result.exit_code, -SIGSEGV) << result.describe();
  EXPECT_EQ(result.stdout_text, "before\n");
}

TEST(RunProcess, KillsAProcessThatOutlivesItsTimeout) {
  const auto begin = std::chrono::steady_clock::now();
  const ProcessResult result = run_process({"/bin/sh", "-c", "echo started; sleep 60"}, 0.5);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_TRUE(result.timed_out);
  EXPECT_EQ(result.exit_code, -SIGKILL) << result.describe();
  EXPECT_EQ(result.stdout_text, "started\n");
  EXPECT_GE(elapsed, 0.5);
  EXPECT_LT(elapsed, 10.0);
}

TEST(RunProcess, ReadsLargeOutputOnBothStreamsWithoutDeadlock) {
  // More than a pipe holds (64 KiB), on both streams at once: a helper that read one stream to
  // its end before the other would hang here.
  const ProcessResult result =
      run_process({"/bin/sh", "-c",
                   "i=0; while [ $i -lt 2000 ]; do "
                   "echo 'a line of stdout, long enough to fill the pipe quickly.........'; "
                   "echo 'a line of stderr, long enough to fill the pipe quickly.........' >&2; "
                   "i=$((i+1)); done"},
                  60);
  ASSERT_EQ(result.exit_code, 0) << result.command << "\n" << result.stderr_text.substr(0, 200);
  EXPECT_EQ(result.stdout_text.size(), 2000u * 64u);
  EXPECT_EQ(result.stderr_text.size(), 2000u * 64u);
}

TEST(RunProcess, RunsInTheGivenWorkingDirectory) {
  const std::filesystem::path dir =
      std::filesystem::canonical(std::filesystem::temp_directory_path());
  const ProcessResult result = run_process({"/bin/sh", "-c", "pwd -P"}, 30, dir);
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  EXPECT_EQ(result.stdout_text, dir.string() + "\n");
}

TEST(RunProcess, SetsAndRemovesEnvironmentVariables) {
  ::setenv("LIVE_RUN_PROCESS_TEST_REMOVED", "still here", 1);
  const ProcessResult result = run_process(
      {"/bin/sh", "-c",
       "echo \"${LIVE_RUN_PROCESS_TEST_SET-unset}:${LIVE_RUN_PROCESS_TEST_REMOVED-unset}\""},
      30, {},
      {{"LIVE_RUN_PROCESS_TEST_SET", "set"}, {"LIVE_RUN_PROCESS_TEST_REMOVED", std::nullopt}});
  ::unsetenv("LIVE_RUN_PROCESS_TEST_REMOVED");
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  EXPECT_EQ(result.stdout_text, "set:unset\n");
}

TEST(RunProcess, FindsProgramsOnThePath) {
  const ProcessResult result = run_process({"echo", "found"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  EXPECT_EQ(result.stdout_text, "found\n");
}

TEST(RunProcess, SaysWhyAProgramCannotStart) {
  const ProcessResult missing = run_process({"/no/such/program", "--flag"});
  EXPECT_EQ(missing.exit_code, 127);
  EXPECT_EQ(missing.stderr_text,
            "run_process: cannot execute /no/such/program: No such file or directory");

  const ProcessResult bad_dir = run_process({"echo", "x"}, 30, "/no/such/directory");
  EXPECT_EQ(bad_dir.exit_code, 127);
  EXPECT_EQ(bad_dir.stderr_text,
            "run_process: cannot enter /no/such/directory: No such file or directory");
  EXPECT_EQ(bad_dir.stdout_text, "");
}

}  // namespace
