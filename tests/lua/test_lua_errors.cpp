// Bad scripts and bad orders: every syntax error with its line and column and what Lua expected;
// every runtime error at the script's line; bad live.task fields named; a missing object or clip
// named. Each leaves the unit as it was.
#include "lua_sandbox.hpp"
#include "lua_test.hpp"

namespace live::test::lua {
namespace {

class LuaErrorsTest : public LuaTest {
 protected:
  void expect_syntax_error(const std::string& source, uint32_t line, uint32_t column,
                           const std::string& says) {
    SCOPED_TRACE(source);
    EXPECT_EQ(load(source, "bad.lua"), LIVE_ERROR_FAILED);
    const std::vector<CapturedDiagnostic> errors = load_capture_->errors();
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].file, "bad.lua");
    EXPECT_EQ(errors[0].line, line);
    EXPECT_EQ(errors[0].column, column);
    EXPECT_EQ(errors[0].message, says);
    EXPECT_EQ(unit_->order_count(), 0u);
  }

  // `body` runs as the order "bad", its first line at line 2.
  void order_fails(const std::string& body, uint32_t line, const std::string& says) {
    SCOPED_TRACE(body);
    ASSERT_EQ(load("live.order(\"bad\", function(o)\n" + body + "\nend)\n"), LIVE_OK);
    EXPECT_EQ(order("bad"), LIVE_ERROR_FAILED);
    expect_one_error(*capture_, "test.lua", line, says);
    EXPECT_TRUE(capture_->tasks.empty());
  }
};

TEST_F(LuaErrorsTest, ASyntaxErrorGivesLineColumnAndWhatWasExpected) {
  // Columns count from 1; the token Lua names is where the error is.
  expect_syntax_error("x = = 1\n", 1, 5, "unexpected symbol near '='");
  expect_syntax_error("local a = 1\nlocal b = 2 +\nlocal c = 3\n", 3, 1,
                      "unexpected symbol near 'local'");
  expect_syntax_error("live.order(\"wave\" function() end)\n", 1, 19,
                      "')' expected near 'function'");
  expect_syntax_error("if x then\n  y = 1\n", 2, 8,
                      "'end' expected (to close 'if' at line 1) near <eof>");
  expect_syntax_error("local s = \"abc\nlocal t = 1\n", 1, 11, "unfinished string near '\"abc'");
  expect_syntax_error("local n = 3x\n", 1, 11, "malformed number near '3x'");
  expect_syntax_error("for i = 1 do end\n", 1, 11, "',' expected near 'do'");
}

TEST_F(LuaErrorsTest, ColumnsCountCodePointsAndLinesCountEveryKindOfBreak) {
  // "é" is two bytes, one column; "\r\n" is one line break.
  expect_syntax_error("local s = 'é' + + 1\r\n", 1, 17, "unexpected symbol near '+'");
  // At the end of the text, the place is just past its last token.
  expect_syntax_error("local s = 'é' x\r\n", 1, 16, "syntax error near <eof>");
  expect_syntax_error("a = 1\r\nb = 2\r\nc = = 3\r\n", 3, 5, "unexpected symbol near '='");
}

TEST_F(LuaErrorsTest, PlaceOfOffsetCountsAsLuasLexer) {
  using live::lua::place_of_offset;
  const std::string text = "ab\r\ncd\n\ref\rg";
  EXPECT_EQ(place_of_offset(text, 0).line, 1u);
  EXPECT_EQ(place_of_offset(text, 4).line, 2u);  // 'c'
  EXPECT_EQ(place_of_offset(text, 4).column, 1u);
  EXPECT_EQ(place_of_offset(text, 8).line, 3u);   // 'e', after "\n\r" (one break)
  EXPECT_EQ(place_of_offset(text, 11).line, 4u);  // 'g', after a lone "\r"
  EXPECT_EQ(place_of_offset(text, 11).column, 1u);
}

TEST_F(LuaErrorsTest, ARuntimeErrorAtTheTopLevelFailsTheLoadAtItsLine) {
  EXPECT_EQ(load("live.order('wave', function() end)\nlocal x = nil\nlocal y = x + 1\n"),
            LIVE_ERROR_FAILED);
  expect_one_error(*load_capture_, "test.lua", 3,
                   "attempt to perform arithmetic on a nil value (local 'x')");
  EXPECT_EQ(unit_->order_count(), 0u);
}

TEST_F(LuaErrorsTest, ARuntimeErrorInAnOrderIsAtItsLine) {
  order_fails("  local t = nil\n  t.x = 1", 3, "attempt to index a nil value (local 't')");
  order_fails("  error('the box is too heavy')", 2, "the box is too heavy");
  order_fails("  error({})", 2, "an error whose value is a table, not a text");
  order_fails("  live.error('cannot grasp ' .. o.order)", 2, "cannot grasp bad");
  // The message is the script's own, without the file and line (the diagnostic has them).
  EXPECT_EQ(capture_->errors()[0].message, "cannot grasp bad");
}

TEST_F(LuaErrorsTest, AnErrorInAFunctionCalledFromAnOrderIsAtThatFunctionsLine) {
  ASSERT_EQ(load("local function helper()\n  return nil .. 'x'\nend\n"
                 "live.order('bad', function() helper() end)\n"),
            LIVE_OK);
  EXPECT_EQ(order("bad"), LIVE_ERROR_FAILED);
  expect_one_error(*capture_, "test.lua", 2, "attempt to concatenate a nil value");
}

TEST_F(LuaErrorsTest, ALongFileNameKeepsItsPlace) {
  const std::string name = std::string(80, 'd') + "/orders.lua";
  ASSERT_EQ(load("live.order('bad', function()\n  local t = nil\n  return t.x\nend)\n", name),
            LIVE_OK);
  EXPECT_EQ(order("bad"), LIVE_ERROR_FAILED);
  expect_one_error(*capture_, name, 3, "attempt to index a nil value (local 't')");
}

TEST_F(LuaErrorsTest, BadTaskFieldsAreNamed) {
  order_fails("  live.task{nmae = 'walk', mcm = 'playback', bones = {'all'}}", 2,
              "live.task: expected the fields name, mcm, character, bones, start, end, after, "
              "priority, weight, fade_in, fade_out, params, found 'nmae'");
  order_fails("  live.task{bones = {'all'}}", 2, "live.task: mcm: expected an MCM id, found nil");
  order_fails("  live.task{mcm = 'pose'}", 2, "live.task: bones: expected bone or group names");
  order_fails("  live.task{mcm = 'pose', bones = {'legs', 3}}", 2,
              "live.task: bones[2]: expected a bone or group name, found 3");
  order_fails("  live.task{mcm = 'pose', bones = 'all', priority = 'urgent'}", 2,
              "live.task: priority: expected low, medium or high, found \"urgent\"");
  order_fails("  live.task{mcm = 'pose', bones = 'all', start = '0'}", 2,
              "live.task: start: expected a number, found \"0\"");
  order_fails("  live.task{mcm = 'pose', bones = 'all', start = 0/0}", 2,
              "live.task: start: expected a finite number");
  order_fails("  live.task{mcm = 'pose', bones = 'all', weight = 'square'}", 2,
              "live.task: weight.shape: expected constant, rise, ease_in, bell or keys, found "
              "\"square\"");
  order_fails("  live.task{mcm = 'pose', bones = 'all', params = {keys = {1, 'two'}}}", 2,
              "live.task: params.keys[2]: expected a number like entry 1, found \"two\"");
  order_fails("  live.task{mcm = 'pose', bones = 'all', params = {path = {{1, 2, 3}, {4, 5}}}}", 2,
              "live.task: params.path[2]: expected 3 numbers like entry 1, found 2");
  order_fails("  live.task{mcm = 'pose', bones = 'all', params = {f = print}}", 2,
              "live.task: params.f: expected a boolean, a number, a text or a table, found a "
              "function");
  order_fails("  live.task{mcm = 'pose', bones = 'all', params = {goal = {x = 1, y = 2}}}", 2,
              "live.task: params.goal: expected a list of numbers or texts, or a position");
  order_fails("  live.task('walk')", 2, "bad argument #1 to 'task' (table expected, got string)");
}

TEST_F(LuaErrorsTest, ATaskTheHostRefusesFailsAtTheLineThatAskedWithTheHostsWords) {
  ASSERT_EQ(load("live.order('bad', function()\n  live.task{mcm = 'pose', bones = 'all'}\nend)\n"),
            LIVE_OK);
  capture_ = std::make_unique<Capture>();
  capture_->refusal = "task 'pose': params.speed: expected a value in [-10, 10], found 99";
  EXPECT_EQ(unit_->handle_order("bad", 0.0, capture_->task_sink(), capture_->diagnostic_sink()),
            LIVE_ERROR_FAILED);
  expect_one_error(*capture_, "test.lua", 2,
                   "live.task: task 'pose': params.speed: expected a value in [-10, 10], found 99");
}

TEST_F(LuaErrorsTest, TheLiveFunctionsRunOnlyWhereTheyMeanSomething) {
  EXPECT_EQ(load("live.task{mcm = 'pose', bones = 'all'}\n"), LIVE_ERROR_FAILED);
  expect_one_error(*load_capture_, "test.lua", 1,
                   "live.task: may be called only while an order runs, not while the script "
                   "loads");
  order_fails("  live.order('later', function() end)", 2,
              "live.order: may be called only while the script loads, not while an order runs");
}

TEST_F(LuaErrorsTest, BadPatternsAreRefusedAtTheirLine) {
  EXPECT_EQ(load("live.order('wave', function() end)\nlive.order('walk to<object>', print)\n"),
            LIVE_ERROR_FAILED);
  expect_one_error(*load_capture_, "test.lua", 2,
                   "live.order: expected a placeholder such as <object> as a whole word, found "
                   "'to<object>'");
  EXPECT_EQ(load("live.order('put <a> on <a>', print)\n"), LIVE_ERROR_FAILED);
  expect_one_error(*load_capture_, "test.lua", 1, "expected each placeholder once");
  EXPECT_EQ(load("live.order('  ', print)\n"), LIVE_ERROR_FAILED);
  expect_one_error(*load_capture_, "test.lua", 1, "found an empty text");
  EXPECT_EQ(load("live.order(42)\n"), LIVE_ERROR_FAILED);
  expect_one_error(*load_capture_, "test.lua", 1,
                   "bad argument #2 to 'order' (function expected, got no value)");
  EXPECT_EQ(unit_->order_count(), 0u);
}

// The order is at fault, not the script: no script place, the scene's objects and the closest.
TEST_F(LuaErrorsTest, AnOrderNamingAMissingObjectNamesTheScenesObjects) {
  ASSERT_EQ(load("live.order('wave', print)\nlive.order('walk to <object>', print)\n"), LIVE_OK);
  EXPECT_EQ(order("walk to the teapot"), LIVE_ERROR_FAILED);
  expect_one_error(*capture_, "", 0,
                   "expected an object of the scene (stand, red box, chair), found \"teapot\"");
  EXPECT_EQ(order("walk to the red bx"), LIVE_ERROR_FAILED);
  expect_one_error(*capture_, "", 0,
                   "expected an object of the scene (stand, red box, chair), found \"red bx\": "
                   "did you mean \"red box\"?");
}

TEST_F(LuaErrorsTest, AnOrderNoPatternTakesIsNotFoundWithoutDiagnostic) {
  ASSERT_EQ(load("live.order('wave', print)\nlive.order('walk to <object>', print)\n"), LIVE_OK);
  EXPECT_EQ(order("dance"), LIVE_ERROR_NOT_FOUND);
  EXPECT_TRUE(capture_->diagnostics.empty());
  // Two orders in one: the host splits it, so the unit does not call "chair and wave" missing.
  EXPECT_EQ(order("walk to the chair and wave"), LIVE_ERROR_NOT_FOUND);
  EXPECT_TRUE(capture_->diagnostics.empty());
  EXPECT_EQ(order("walk to the chair, then wave"), LIVE_ERROR_NOT_FOUND);
  EXPECT_TRUE(capture_->diagnostics.empty());
}

TEST_F(LuaErrorsTest, AMissingClipObjectOrCharacterIsNamed) {
  order_fails("  local c = live.clip('fly')", 2,
              "live.clip: expected a clip of character 'humanoid', found \"fly\"");
  order_fails("  local b = live.object('teapot')", 2,
              "live.object: expected an object of the scene (stand, red box, chair), found "
              "\"teapot\"");
  order_fails("  local c = live.character('bob')", 2,
              "live.character: expected a character of the scene, found \"bob\"");
}

TEST_F(LuaErrorsTest, AFailedReloadKeepsTheOrdersThatWereThere) {
  ASSERT_EQ(load("live.order('wave', print)\nlive.order('sit down', print)\n", "lib.lua"), LIVE_OK);
  EXPECT_EQ(load("live.order('dance', print)\nthis is not lua\n", "lib.lua"), LIVE_ERROR_FAILED);
  ASSERT_EQ(unit_->order_count(), 2u);
  EXPECT_STREQ(unit_->get_order(0), "wave");
  EXPECT_STREQ(unit_->get_order(1), "sit down");
  // A good reload replaces them.
  ASSERT_EQ(load("live.order('Dance  Now', print)\n", "lib.lua"), LIVE_OK);
  ASSERT_EQ(unit_->order_count(), 1u);
  EXPECT_STREQ(unit_->get_order(0), "dance now");
  EXPECT_EQ(unit_->get_order(1), nullptr);
}

TEST_F(LuaErrorsTest, APatternDeclaredTwiceWarnsThatTheSecondNeverRuns) {
  ASSERT_EQ(load("live.order('wave', print)\n", "a.lua"), LIVE_OK);
  ASSERT_EQ(load("\nlive.order('wave', print)\n", "b.lua"), LIVE_OK);
  ASSERT_EQ(load_capture_->diagnostics.size(), 1u);
  const CapturedDiagnostic& warning = load_capture_->diagnostics[0];
  EXPECT_EQ(warning.level, static_cast<uint32_t>(LIVE_LOG_WARNING));
  EXPECT_EQ(warning.file, "b.lua");
  EXPECT_EQ(warning.line, 2u);
  EXPECT_EQ(warning.message,
            "the pattern 'wave' is already declared at a.lua:1, which is tried first: this one "
            "never runs");
}

}  // namespace
}  // namespace live::test::lua
