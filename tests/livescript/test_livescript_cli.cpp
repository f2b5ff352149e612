// The livescript plugin as a user meets it: `live plugin validate livescript.so`, and `live run`
// with orders and extra scripts of tests/livescript/data/, good and bad.
#include "cli_test.hpp"

namespace live::test::cli {
namespace {

fs::path livescript_fixture(const std::string& name) {
  return fs::path(LIVE_SOURCE_DIR) / "tests/livescript/data" / name;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(CliTest, LivescriptPluginPassesTheValidator) {
  const ProcessResult result =
      live({"plugin", "validate", (plugin_dir() / "livescript.so").string(), "--verbose"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stdout_text);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("PASSED: ", 0), 0u) << result.stdout_text;
  EXPECT_FALSE(contains(result.stdout_text, "  FAIL ")) << result.stdout_text;
  EXPECT_TRUE(contains(result.stdout_text, "decision-descriptors")) << result.stdout_text;
}

TEST_F(CliTest, LivescriptRunsAnOrderOfAnExtraScript) {
  live_ok({"run", "-q", "--decision", "livescript", "--script",
           livescript_fixture("extra_orders.live").string(), "--order", "nod", "--order", "wave",
           "--timeline", "timeline.json", "-o", "out"});
  const nlohmann::json timeline = nlohmann::json::parse(read_file(work() / "timeline.json"));
  std::vector<std::string> ids;
  for (const nlohmann::json& task : timeline["tasks"])
    ids.push_back(task["id"]);
  // The host's idle (added before the first order), the nod (extra_orders.live), then the
  // shipped library's wave.
  EXPECT_EQ(ids, (std::vector<std::string>{"idle", "nod", "wave"})) << timeline.dump();
}

TEST_F(CliTest, LivescriptRefusesAScriptWithASyntaxErrorNamingItsLineAndColumn) {
  const fs::path script = livescript_fixture("bad_syntax.live");
  const ProcessResult result = live({"run", "--decision", "livescript", "--script", script.string(),
                                     "--order", "nod", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  // Line 5 is "  task nod: playback bones head end PAUSE - \"s\" ...": the '-' at column 43.
  EXPECT_TRUE(contains(
      result.stderr_text,
      script.string() + ":5:43: expected two numbers around '-', found a number and a text"))
      << result.stderr_text;
  EXPECT_FALSE(fs::exists(work() / "out"));
}

TEST_F(CliTest, LivescriptFailsAnOrderWhoseClipIsMissingAtTheLineThatAsks) {
  const fs::path script = livescript_fixture("extra_orders.live");
  const ProcessResult result = live({"run", "--decision", "livescript", "--script", script.string(),
                                     "--order", "jump", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  // Line 9 is "  let h = clip(\"jump\").duration": the clip's name at column 16.
  EXPECT_TRUE(contains(result.stderr_text,
                       script.string() +
                           ":9:16: expected a clip of the first character's library, found "
                           "\"jump\""))
      << result.stderr_text;
}

}  // namespace
}  // namespace live::test::cli
