// `live` as a user first meets it: help, version, and what a mistyped command line gets back.
#include <cctype>

#include "cli_test.hpp"

namespace live::test::cli {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(CliTest, HelpListsTheCommandsAndTheExitCodes) {
  const ProcessResult result = live_ok({"--help"});
  EXPECT_TRUE(contains(result.stdout_text, "Usage: live <command>")) << result.stdout_text;
  for (const char* command : {"run", "plugins", "plugin validate"}) {
    EXPECT_TRUE(contains(result.stdout_text, std::string("\n  ") + command + " ")) << command;
  }
  EXPECT_TRUE(contains(result.stdout_text, "2 usage error")) << result.stdout_text;
  EXPECT_EQ(result.stderr_text, "");
  // The short form prints the same text.
  EXPECT_EQ(live_ok({"-h"}).stdout_text, result.stdout_text);
}

TEST_F(CliTest, RunHelpListsEveryOptionAndRunsNothing) {
  const ProcessResult result = live_ok({"run", "--help"});
  for (const char* option : {"--scene", "--tasks", "--duration", "--fps", "--blend-mode",
                             "--output", "--dump-poses", "--timeline", "--plugin-path"}) {
    EXPECT_TRUE(contains(result.stdout_text, option)) << option << " missing from:\n"
                                                      << result.stdout_text;
  }
  EXPECT_TRUE(contains(result.stdout_text, "quaternion or euler")) << result.stdout_text;
  EXPECT_EQ(result.stderr_text, "");
  EXPECT_EQ(tree(work()), std::vector<std::string>{}) << "--help must not write outputs";
}

TEST_F(CliTest, VersionNamesTheProgramAndThePluginAbi) {
  const ProcessResult result = live_ok({"--version"});
  EXPECT_TRUE(matches(result.stdout_text, "live #.#.# (plugin ABI 1.#)\n")) << result.stdout_text;
  EXPECT_EQ(result.stderr_text, "");
}

TEST_F(CliTest, NoCommandIsAUsageErrorThatShowsTheUsage) {
  const ProcessResult result = live({});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(contains(result.stderr_text, "Usage: live <command>")) << result.stderr_text;
}

TEST_F(CliTest, UnknownCommandIsAUsageErrorNamingIt) {
  const ProcessResult result = live({"frobnicate"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(contains(result.stderr_text, "'frobnicate'")) << result.stderr_text;
  EXPECT_TRUE(contains(result.stderr_text, "live --help")) << result.stderr_text;
  EXPECT_EQ(result.stdout_text, "");
}

TEST_F(CliTest, UnknownOptionIsAUsageErrorNamingIt) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--frobnicate"}, std::vector<std::string>{"run", "--frobnicate"},
        std::vector<std::string>{"plugins", "--frobnicate"},
        std::vector<std::string>{"plugin", "validate", "--frobnicate"}}) {
    const ProcessResult result = live(args);
    EXPECT_EQ(result.exit_code, 2) << args.front();
    EXPECT_TRUE(contains(result.stderr_text, "--frobnicate")) << result.stderr_text;
    EXPECT_EQ(result.stdout_text, "");
  }
  EXPECT_EQ(tree(work()), std::vector<std::string>{});
}

TEST_F(CliTest, PluginWithoutValidateOrWithoutAFileIsAUsageError) {
  const ProcessResult no_subcommand = live({"plugin"});
  EXPECT_EQ(no_subcommand.exit_code, 2);
  EXPECT_TRUE(contains(no_subcommand.stderr_text, "live plugin validate FILE"))
      << no_subcommand.stderr_text;
  const ProcessResult no_file = live({"plugin", "validate"});
  EXPECT_EQ(no_file.exit_code, 2);
  EXPECT_TRUE(contains(no_file.stderr_text, "expected a plugin file")) << no_file.stderr_text;
}

// `live run tasks.json` (forgetting --tasks) is an easy mistake; running the embedded demo
// instead, as if nothing were wrong, hides it.
TEST_F(CliTest, StrayArgumentToRunIsAUsageErrorNamingIt) {
  write_file(work() / "mine.json", read_file(task_fixture("pose_hold.json")));
  const ProcessResult result = live({"run", "mine.json", "-o", "out"});
  EXPECT_EQ(result.exit_code, 2) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "mine.json")) << result.stderr_text;
  EXPECT_FALSE(fs::exists(work() / "out"));
}

struct BadValue {
  std::vector<std::string> args;
  std::string option;  // the message names it
  std::string value;   // and what was given
};

void PrintTo(const BadValue& bad, std::ostream* out) {
  for (const std::string& arg : bad.args) {
    *out << arg << " ";
  }
}

class BadCommandLineValue : public CliTest, public ::testing::WithParamInterface<BadValue> {};

TEST_P(BadCommandLineValue, IsAUsageErrorNamingOptionAndValueAndWritesNothing) {
  std::vector<std::string> args = {"run", "-o", "new/nested/out"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  const ProcessResult result = live(args);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(contains(result.stderr_text, GetParam().option)) << result.stderr_text;
  EXPECT_TRUE(contains(result.stderr_text, GetParam().value)) << result.stderr_text;
  EXPECT_LE(lines_of(result.stderr_text).size(), 2u) << "one message, not a flood:\n"
                                                     << result.stderr_text;
  EXPECT_EQ(result.stdout_text, "");
  EXPECT_EQ(tree(work()), std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadCommandLineValue,
    ::testing::Values(BadValue{{"--fps", "0"}, "--fps", "found 0"},
                      BadValue{{"--fps", "abc"}, "--fps", "abc"},
                      BadValue{{"--fps=-5"}, "--fps", "-5"},
                      BadValue{{"--fps", "nan"}, "--fps", "nan"},
                      BadValue{{"--fps", "5000"}, "--fps", "5000"},
                      BadValue{{"--duration", "-1"}, "--duration", "-1"},
                      BadValue{{"--duration=-1"}, "--duration", "-1"},
                      BadValue{{"--duration", "0"}, "--duration", "found 0"},
                      BadValue{{"--duration", "1e999"}, "--duration", "1e999"},
                      BadValue{{"--blend-mode", "foo"}, "--blend-mode", "'foo'"},
                      BadValue{{"--fps", "30", "--fps", "60"}, "--fps", "more than once"},
                      BadValue{{"--fps"}, "--fps", "missing"}),
    [](const ::testing::TestParamInfo<BadValue>& info) {
      // "--fps=-5" -> "fps_5_2": letters and digits only, the index keeps names unique.
      std::string name;
      for (const std::string& arg : info.param.args) {
        for (char c : arg) {
          if (std::isalnum(static_cast<unsigned char>(c))) {
            name += c;
          } else if (!name.empty() && name.back() != '_') {
            name += '_';
          }
        }
        if (!name.empty() && name.back() != '_') name += '_';
      }
      return name + std::to_string(info.index);
    });

}  // namespace
}  // namespace live::test::cli
