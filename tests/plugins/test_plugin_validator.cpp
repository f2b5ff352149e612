// `live plugin validate FILE`, run as a user runs it: the real program in a child process, on
// real libraries. Every real plugin and the good C plugin pass; each broken plugin fails with a
// line naming the check that caught it; a crash or a hang is reported, not suffered.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "run_process.hpp"
#include "test_plugins.hpp"

namespace {

namespace fs = std::filesystem;
using live::test::lines_of;
using live::test::ProcessResult;
using live::test::test_plugin;

// Generous: a validation takes well under a second in a Release build, a few under ASan.
constexpr double kProcessTimeout = 180;

ProcessResult run_live(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {live::test::live_binary().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return live::test::run_process(argv, kProcessTimeout);
}

// The sanitizers' own SIGSEGV handler, which the validator's child inherits from an instrumented
// `live`, reports the fault and then aborts: the child would die of SIGABRT, not of the SIGSEGV
// the plugin caused. Without it, a sanitized build reports what a user's build reports.
live::test::EnvironmentChanges default_segv_action() {
  live::test::EnvironmentChanges changes;
  for (const char* name : {"ASAN_OPTIONS", "UBSAN_OPTIONS"}) {
    const char* value = std::getenv(name);
    changes[name] =
        (value != nullptr && value[0] != '\0' ? std::string(value) + ":" : "") + "handle_segv=0";
  }
  return changes;
}

ProcessResult validate(const fs::path& file, const std::vector<std::string>& options = {},
                       const live::test::EnvironmentChanges& environment = {}) {
  std::vector<std::string> argv = {live::test::live_binary().string(), "plugin", "validate",
                                   file.string()};
  argv.insert(argv.end(), options.begin(), options.end());
  return live::test::run_process(argv, kProcessTimeout, {}, environment);
}

std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> found;
  for (const std::string& line : lines_of(text)) {
    if (line.rfind(prefix, 0) == 0) found.push_back(line);
  }
  return found;
}

bool has_line(const std::string& text, const std::string& line) {
  for (const std::string& candidate : lines_of(text)) {
    if (candidate == line) return true;
  }
  return false;
}

// The last line, "PASSED: 19 checks, 0 failed" or "FAILED: ...".
std::string summary_of(const ProcessResult& result) {
  const std::vector<std::string> lines = lines_of(result.stdout_text);
  return lines.empty() ? "" : lines.back();
}

void expect_passes(const fs::path& file) {
  SCOPED_TRACE(file.string());
  const ProcessResult result = validate(file, {"--verbose"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  EXPECT_TRUE(lines_starting(result.stdout_text, "  FAIL ").empty()) << result.describe();
  EXPECT_TRUE(lines_starting(result.stdout_text, "  ABORTED").empty()) << result.describe();
  const size_t passed = lines_starting(result.stdout_text, "  PASS ").size();
  EXPECT_GT(passed, 0u);
  EXPECT_EQ(summary_of(result), "PASSED: " + std::to_string(passed) + " checks, 0 failed")
      << result.describe();
}

TEST(PluginValidator, PassesEveryRealPlugin) {
  const std::vector<fs::path> plugins = live::test::libraries_in(live::test::plugin_dir());
  ASSERT_FALSE(plugins.empty()) << "no plugin in " << live::test::plugin_dir();
  for (const fs::path& plugin : plugins)
    expect_passes(plugin);
}

TEST(PluginValidator, PassesTheGoodPluginWrittenInPlainC) {
  expect_passes(test_plugin("good_c"));
  // The checks that matter most for a C author ran, and passed.
  const ProcessResult result = validate(test_plugin("good_c"), {"--verbose"});
  for (const char* check :
       {"init-deinit-twice", "unknown-factory-ids", "mcm-descriptors", "create-unknown-mcm",
        "good_c: defaults", "good_c: zero-bones", "good_c: random-bone-subsets",
        "good_c: parameter angle_deg", "good_c: parameter axis", "good_c: parameter mirror",
        "good_c: malformed-sets", "deinit"}) {
    EXPECT_TRUE(has_line(result.stdout_text, std::string("  PASS ") + check)) << check << "\n"
                                                                              << result.describe();
  }
}

// Playback (a required clip) and IK (a required chain of bones, and one of three goals) are run
// too, with their required values filled from the validator's scene by what each one names.
TEST(PluginValidator, RunsTheMcmsWithRequiredParametersOnValuesFromTheScene) {
  for (const char* name : {"playback", "ik"}) {
    const ProcessResult result =
        validate(live::test::plugin_dir() / (std::string(name) + ".so"), {"--verbose"});
    EXPECT_TRUE(has_line(result.stdout_text, std::string("  PASS ") + name + ": required-examples"))
        << result.describe();
  }
}

TEST(PluginValidator, PassesEachOfTwoPluginsThatOnlyClashWithEachOther) {
  // A duplicate id is a conflict between libraries, not a fault of either: each passes alone.
  expect_passes(test_plugin("duplicate_plugin_id"));
  expect_passes(test_plugin("duplicate_mcm_id"));
}

// A line the report must hold; with `prefix`, the rest of the line is the system's words.
struct ExpectedLine {
  std::string text;
  bool prefix = false;
};

struct FailingCase {
  std::string name;
  std::vector<ExpectedLine> lines;
};

void PrintTo(const FailingCase& failing, std::ostream* out) {
  *out << failing.name;
}

class PluginValidatorFails : public testing::TestWithParam<FailingCase> {};

TEST_P(PluginValidatorFails, WithALineNamingTheCheck) {
  const FailingCase& failing = GetParam();
  const ProcessResult result = validate(test_plugin(failing.name));
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_EQ(summary_of(result).rfind("FAILED: ", 0), 0u) << result.describe();
  EXPECT_TRUE(lines_starting(result.stdout_text, "  ABORTED").empty()) << result.describe();
  for (const ExpectedLine& expected : failing.lines) {
    const bool found = expected.prefix ? !lines_starting(result.stdout_text, expected.text).empty()
                                       : has_line(result.stdout_text, expected.text);
    EXPECT_TRUE(found) << "expected the line: " << expected.text << "\n" << result.describe();
  }
}

INSTANTIATE_TEST_SUITE_P(
    TestPlugins, PluginValidatorFails,
    testing::Values(
        FailingCase{"accepts_anything",
                    {{"  FAIL accepts_anything: parameter angle_deg: a value of the wrong type "
                      "for 'angle_deg' was accepted by validate_task"},
                     {"  FAIL accepts_anything: parameter axis: a value of the wrong type for "
                      "'axis' was accepted by validate_task"},
                     {"  FAIL accepts_anything: parameter mirror: a value of the wrong type for "
                      "'mirror' was accepted by validate_task"},
                     {"  FAIL accepts_anything: malformed-sets: a set missing its last value was "
                      "accepted"}}},
        FailingCase{"false_full_pose",
                    {{"  FAIL false_full_pose: defaults: frame 0, bone 1: the rotation is not a "
                      "finite unit quaternion (|q| = nan); the task declares "
                      "live.mcm.full-pose/1, so the host does not fill its view: it must write "
                      "every rotation"},
                     {"  FAIL false_full_pose: random-bone-subsets: subset 0 (", true}}},
        FailingCase{"nan_in_evaluate",
                    {{"  FAIL nan_in_evaluate: defaults: frame 0, bone 0: the rotation is not a "
                      "finite unit quaternion (|q| = nan)"},
                     {"  FAIL nan_in_evaluate: random-bone-subsets: subset 0 (", true}}},
        FailingCase{"abi_major_2",
                    {{"  FAIL entry: it was built for LIVE ABI 2.0, this host speaks ABI 1.x"}}},
        FailingCase{"no_entry", {{"  FAIL load: it has no live_plugin_entry symbol"}}},
        FailingCase{"not_a_library", {{"  FAIL load: cannot be loaded: ", true}}},
        FailingCase{"init_refuses",
                    {{"  FAIL init-deinit-twice: init() returned false on round 1"},
                     {"  FAIL init: init() returned false"}}},
        FailingCase{"bad_param_min_above_max",
                    {{"  FAIL mcm-descriptors: MCM 'bad_param_min_above_max': parameter 'speed': "
                      "its minimum is above its maximum"}}},
        FailingCase{"bad_param_default_out_of_bounds",
                    {{"  FAIL mcm-descriptors: MCM 'bad_param_default_out_of_bounds': parameter "
                      "'speed': its default is refused (expected a value in [0, 10] m/s, found "
                      "20)"}}},
        FailingCase{"bad_param_required_without_hint",
                    {{"  FAIL bad_param_required_without_hint: required-examples: a required "
                      "parameter has no hint (clip, object, bone) the validator could fill, so "
                      "evaluate() cannot be exercised; declare one"}}},
        FailingCase{"bad_param_choice_without_choices",
                    {{"  FAIL mcm-descriptors: MCM 'bad_param_choice_without_choices': parameter "
                      "'style': is a choice without choices"}}}),
    [](const testing::TestParamInfo<FailingCase>& info) { return info.param.name; });

TEST(PluginValidator, ReportsACrashWithItsSignalAndCheckAndSurvivesIt) {
  const ProcessResult result =
      validate(test_plugin("crash_in_evaluate"), {}, default_segv_action());
  // The program itself ends normally, with the failure code: the crash stayed in its child.
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(has_line(result.stdout_text,
                       "  ABORTED: the plugin crashed with SIGSEGV during the check "
                       "'crash_in_evaluate: defaults'"))
      << result.describe();
  EXPECT_EQ(summary_of(result).rfind("FAILED: ", 0), 0u) << result.describe();
  // The checks before the crash were still run and reported.
  EXPECT_NE(result.stdout_text.find("Validating "), std::string::npos);
}

TEST(PluginValidator, SurvivesACrashWhicheverHandlerTheChildInherits) {
  // In the test's own environment: under the sanitizers the child dies of their abort, yet the
  // crash stays in the child and the report still names the check.
  const ProcessResult result = validate(test_plugin("crash_in_evaluate"));
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  const std::vector<std::string> aborted = lines_starting(result.stdout_text, "  ABORTED: ");
  ASSERT_EQ(aborted.size(), 1u) << result.describe();
  EXPECT_EQ(aborted[0].rfind("  ABORTED: the plugin crashed with SIG", 0), 0u) << aborted[0];
  const std::string during = " during the check 'crash_in_evaluate: defaults'";
  ASSERT_GE(aborted[0].size(), during.size());
  EXPECT_EQ(aborted[0].substr(aborted[0].size() - during.size()), during) << aborted[0];
}

TEST(PluginValidator, StopsAHangingPluginAtItsTimeout) {
  const auto begin = std::chrono::steady_clock::now();
  const ProcessResult result = validate(test_plugin("hang_in_start"), {"--timeout", "3"});
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_FALSE(result.timed_out);
  EXPECT_TRUE(has_line(result.stdout_text,
                       "  ABORTED: the plugin did not finish within 3 s during the check "
                       "'hang_in_start: defaults'"))
      << result.describe();
  EXPECT_GE(elapsed, 3.0);
  EXPECT_LT(elapsed, 30.0);
}

// A check that never finished (the child crashed or hung in it) failed: the report should list
// it as failed, so that a reader of the check list, or of "N checks, M failed", sees it.
class PluginValidatorAborted : public testing::TestWithParam<FailingCase> {};

TEST_P(PluginValidatorAborted, ListsTheUnfinishedCheckAsFailed) {
  const FailingCase& aborted = GetParam();
  const ProcessResult result =
      validate(test_plugin(aborted.name), {"--timeout", "3"}, default_segv_action());
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  for (const ExpectedLine& expected : aborted.lines) {
    EXPECT_FALSE(lines_starting(result.stdout_text, expected.text).empty())
        << "expected a line starting: " << expected.text << "\n"
        << result.describe();
  }
  const std::string summary = summary_of(result);
  EXPECT_EQ(summary.rfind("FAILED: ", 0), 0u) << result.describe();
  EXPECT_EQ(summary.find(", 0 failed"), std::string::npos)
      << "the summary says nothing failed: " << summary;
}

INSTANTIATE_TEST_SUITE_P(
    TestPlugins, PluginValidatorAborted,
    testing::Values(FailingCase{"crash_in_evaluate",
                                {{"  FAIL crash_in_evaluate: defaults: ", true}}},
                    FailingCase{"hang_in_start", {{"  FAIL hang_in_start: defaults: ", true}}}),
    [](const testing::TestParamInfo<FailingCase>& info) { return info.param.name; });

TEST(PluginValidator, SaysClearlyThatAFileIsMissing) {
  const ProcessResult result = validate("/no/such/plugin.so");
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_EQ(result.stderr_text, "error: /no/such/plugin.so: no such file\n");
  EXPECT_EQ(result.stdout_text, "");
}

TEST(PluginValidator, IsAUsageErrorWithoutAFile) {
  const ProcessResult result = run_live({"plugin", "validate"});
  EXPECT_EQ(result.exit_code, 2) << result.describe();
  EXPECT_EQ(result.stderr_text, "live plugin validate: expected a plugin file\n");
  EXPECT_EQ(result.stdout_text, "");
}

TEST(PluginValidator, IsAUsageErrorWithABadTimeout) {
  for (const char* timeout : {"0", "-1", "soon"}) {
    const ProcessResult result = validate(test_plugin("good_c"), {"--timeout", timeout});
    EXPECT_EQ(result.exit_code, 2) << result.describe();
    EXPECT_EQ(result.stderr_text.rfind("live plugin validate: ", 0), 0u) << result.describe();
  }
}

TEST(LiveProgram, IsAUsageErrorWithoutArguments) {
  const ProcessResult bare = run_live({});
  EXPECT_EQ(bare.exit_code, 2) << bare.describe();
  EXPECT_EQ(bare.stderr_text.rfind("Usage: live <command>", 0), 0u) << bare.describe();

  const ProcessResult plugin = run_live({"plugin"});
  EXPECT_EQ(plugin.exit_code, 2) << plugin.describe();
  EXPECT_EQ(plugin.stderr_text, "live plugin: expected `live plugin validate FILE`\n");
}

}  // namespace
