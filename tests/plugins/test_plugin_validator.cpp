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

// A decision unit is run, not only described: created, given scripts and orders as the host
// gives them, its tasks checked against the MCMs the host loads.
TEST(PluginValidator, RunsEveryDecisionUnitThroughEachCall) {
  for (const char* unit : {"livescript", "lua"}) {
    const ProcessResult result =
        validate(live::test::plugin_dir() / (std::string(unit) + ".so"), {"--verbose"});
    EXPECT_EQ(result.exit_code, 0) << result.describe();
    const std::string id = unit;
    for (const std::string& check :
         {id + ": create",
          id + ": load_script (scripts/orders." + (id == "lua" ? "lua" : "live") + ")",
          id + ": order_count/get_order", id + ": load_script (empty)", id + ": load_script (bad)",
          id + ": handle_order (known: \"walk to red box\")",
          id + ": handle_order (known: \"sit down\")", id + ": handle_order (unknown)",
          id + ": handle_order (empty)", id + ": handle_order (100 KB)",
          id + ": handle_order (100 KB object name)",
          id + ": handle_order (known, after the failures)", id + ": destroy"}) {
      EXPECT_TRUE(has_line(result.stdout_text, "  PASS " + check)) << check << "\n"
                                                                   << result.describe();
    }
  }
}

TEST(PluginValidator, PassesADecisionUnitInPlainCAndAPluginOfferingBothKinds) {
  expect_passes(test_plugin("good_unit_c"));
  // The unit's task needs the plugin's own MCM: the validator runs it as the host would.
  expect_passes(test_plugin("mcm_and_unit"));
  const ProcessResult result = validate(test_plugin("mcm_and_unit"), {"--verbose"});
  EXPECT_TRUE(
      has_line(result.stdout_text, "  PASS still_unit: handle_order (known: \"hold Head still\")"))
      << result.describe();
  EXPECT_TRUE(has_line(result.stdout_text, "  PASS still: defaults")) << result.describe();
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
                      "'style': is a choice without choices"}}},
        // Decision units broken in each way decision.h forbids.
        FailingCase{"unit_create_null_silently",
                    {{"  FAIL unit_create_null_silently: create: create(\"unit_create_null_"
                      "silently\") returned NULL without a reason (live_error.message is "
                      "empty)"}}},
        FailingCase{"unit_order_count_lies",
                    {{"  FAIL unit_order_count_lies: order_count/get_order: order_count() is 5 "
                      "but get_order(0) is NULL: `live orders` would list 0 of them"}}},
        FailingCase{"unit_fails_silently",
                    {{"  FAIL unit_fails_silently: handle_order (unknown): handle_order returned "
                      "LIVE_ERROR_FAILED for an order no unit knows without an error "
                      "diagnostic, so the host can give no reason"},
                     {"  FAIL unit_fails_silently: handle_order (empty): ", true}}},
        FailingCase{"unit_ignores_refusals",
                    {{"  FAIL unit_ignores_refusals: handle_order (known: \"nod\"): the host "
                      "refused a task of the order \"nod\" (task 'nod'.mcm: expected one of "
                      "the loaded MCMs (",
                      true}}},
        FailingCase{"unit_accepts_any_script",
                    {{"  FAIL unit_accepts_any_script: load_script (bad): load_script accepted a "
                      "script of control bytes, open brackets and invalid UTF-8; refuse a "
                      "script that is not of the unit's language, with an error diagnostic"}}},
        FailingCase{"unit_echoes_orders",
                    {{"  FAIL unit_echoes_orders: handle_order (100 KB): a diagnostic of 102410 "
                      "bytes for an order of 102410 bytes echoes the order; quote a part of it "
                      "(live::sdk::quote_for_message)"}}},
        FailingCase{"unit_retired_factory",
                    {{"  FAIL offers-a-factory: get_factory() returns NULL for "
                      "live.mcm-factory/1, live.decision-factory/2 and live.device-factory/1; "
                      "it offers live.decision-factory/1, which this host no longer takes: "
                      "rebuild it against this SDK"}}}),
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

// The case: a unit that aborts in handle_order passed every check and then killed
// `live run` without a word. The validator now calls it, in its child, and names the call.
TEST(PluginValidator, NamesTheCallAUnitAbortedOrHungIn) {
  const ProcessResult aborted = validate(test_plugin("unit_abort_in_order"));
  EXPECT_EQ(aborted.exit_code, 1) << aborted.describe();
  EXPECT_TRUE(has_line(aborted.stdout_text,
                       "  ABORTED: the plugin crashed with SIGABRT during the check "
                       "'unit_abort_in_order: handle_order (known: \"nod\")'"))
      << aborted.describe();
  const ProcessResult hung = validate(test_plugin("unit_hang_in_order"), {"--timeout", "3"});
  EXPECT_EQ(hung.exit_code, 1) << hung.describe();
  EXPECT_TRUE(has_line(hung.stdout_text,
                       "  ABORTED: the plugin did not finish within 3 s during the check "
                       "'unit_hang_in_order: handle_order (unknown)'"))
      << hung.describe();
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
    testing::Values(
        FailingCase{"crash_in_evaluate", {{"  FAIL crash_in_evaluate: defaults: ", true}}},
        FailingCase{"hang_in_start", {{"  FAIL hang_in_start: defaults: ", true}}},
        FailingCase{"unit_abort_in_order",
                    {{"  FAIL unit_abort_in_order: handle_order (known: \"nod\"): ", true}}},
        FailingCase{"unit_hang_in_order",
                    {{"  FAIL unit_hang_in_order: handle_order (unknown): ", true}}}),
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
