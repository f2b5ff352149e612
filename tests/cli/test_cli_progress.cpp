// The progress bar: shown on long runs when standard error is a terminal, and never in a pipe or
// a log file, where "\r" redraws would only be noise.
#include <algorithm>
#include <cctype>

#include "cli_test.hpp"

namespace live::test::cli {
namespace {

// The percentages of the bars drawn in `text`, in order: each "\r[###      ] 20% " as
// ProgressBar redraws it on the same line.
std::vector<int> bar_percentages(const std::string& text) {
  std::vector<int> found;
  for (size_t at = text.find("\r["); at != std::string::npos; at = text.find("\r[", at + 1)) {
    size_t i = at + 2;
    while (i < text.size() && text[i] == '#') {
      ++i;
    }
    while (i < text.size() && text[i] == ' ') {
      ++i;
    }
    if (text.compare(i, 2, "] ") != 0) continue;
    i += 2;
    const size_t digits = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      ++i;
    }
    if (i == digits || text.compare(i, 2, "% ") != 0) continue;
    found.push_back(std::stoi(text.substr(digits, i - digits)));
  }
  return found;
}

TEST_F(CliTest, LongRunOnATerminalShowsAProgressBarUpTo100Percent) {
  const ProcessResult result =
      run_in_terminal({live_binary().string(), "run", "--tasks", "builtin:demo", "-q", "--duration",
                       "60", "-o", "out"},
                      kTimeoutSeconds, work());
  ASSERT_FALSE(result.timed_out);
  EXPECT_EQ(result.exit_code, 0) << result.stdout_text;
  const std::vector<int> percentages = bar_percentages(result.stdout_text);
  ASSERT_FALSE(percentages.empty()) << "no progress bar in:\n" << result.stdout_text.substr(0, 400);
  // It moves as the run goes, up to its end.
  EXPECT_GE(percentages.size(), 50u);
  EXPECT_TRUE(std::is_sorted(percentages.begin(), percentages.end()));
  EXPECT_EQ(percentages.back(), 100);
  // The bar is wiped before the final line, which then reads as on any terminal.
  const size_t end_of_bar = result.stdout_text.rfind("] 100% ");
  ASSERT_NE(end_of_bar, std::string::npos);
  const std::string after = result.stdout_text.substr(end_of_bar + 7);
  EXPECT_EQ(after.rfind("\r" + std::string(40, ' ') + "\rOutputs: out/poses.csv", 0), 0u) << after;
  EXPECT_TRUE(fs::is_regular_file(work() / "out/poses.csv"));
}

TEST_F(CliTest, ShortRunOnATerminalShowsNoProgressBar) {
  const ProcessResult result =
      run_in_terminal({live_binary().string(), "run", "--tasks", "builtin:demo", "-q", "--duration",
                       "5", "-o", "out"},
                      kTimeoutSeconds, work());
  ASSERT_FALSE(result.timed_out);
  EXPECT_EQ(result.exit_code, 0) << result.stdout_text;
  EXPECT_EQ(result.stdout_text.find('%'), std::string::npos) << result.stdout_text;
  EXPECT_NE(result.stdout_text.find("Outputs: "), std::string::npos) << result.stdout_text;
}

TEST_F(CliTest, LongRunWithStandardErrorInAPipeShowsNoProgressBar) {
  const ProcessResult result =
      live_ok({"run", "--tasks", "builtin:demo", "-q", "--duration", "60", "-o", "out"});
  EXPECT_EQ(result.stderr_text, "");
  EXPECT_EQ(result.stdout_text.find('%'), std::string::npos);
  EXPECT_EQ(result.stdout_text.find('\r'), std::string::npos);
}

}  // namespace
}  // namespace live::test::cli
