// What a script reads and what its live.task asks for, field by field: Lua values become
// parameter types (boolean BOOL, number FLOAT, text STRING, lists FLOAT_ARRAY or STRING_LIST),
// the scene reaches the script as the host serves it, messages keep their lines.
#include <cmath>

#include "lua_sandbox.hpp"
#include "lua_test.hpp"

namespace live::test::lua {
namespace {

using LuaValuesTest = LuaTest;

TEST_F(LuaValuesTest, LuaValuesBecomeTheParameterTypesTheyLookLike) {
  ASSERT_EQ(load(R"(
live.order("all kinds", function()
  live.task{mcm = "pose", bones = "all", params = {
    yes = true, no = false, speed = 2.5, count = 20, clip = "walk",
    list = {1, 2.5, 3}, path = {{1, 2, 3}, {4, 5, 6}}, points = {{x = 1, y = 2, z = 3}},
    at = {x = 0.5, y = 1, z = -2}, chain = {"right_arm", "head"}, empty = {},
  }}
end)
)"),
            LIVE_OK);
  ASSERT_EQ(order("all kinds"), LIVE_OK);
  ASSERT_EQ(capture_->tasks.size(), 1u);
  const CapturedTask& task = capture_->tasks[0];
  ASSERT_EQ(task.params.size(), 11u);
  auto param = [&](const char* id) {
    const CapturedParam* p = task.param(id);
    EXPECT_NE(p, nullptr) << id;
    return p != nullptr ? *p : CapturedParam{};
  };
  EXPECT_EQ(param("yes").type, static_cast<uint32_t>(LIVE_PARAM_BOOL));
  EXPECT_EQ(param("yes").number, 1.0);
  EXPECT_EQ(param("no").type, static_cast<uint32_t>(LIVE_PARAM_BOOL));
  EXPECT_EQ(param("no").number, 0.0);
  EXPECT_EQ(param("speed").type, static_cast<uint32_t>(LIVE_PARAM_FLOAT));
  EXPECT_EQ(param("speed").number, 2.5);
  // A Lua integer is a number like any other: the host converts FLOAT to a declared INT.
  EXPECT_EQ(param("count").type, static_cast<uint32_t>(LIVE_PARAM_FLOAT));
  EXPECT_EQ(param("count").number, 20.0);
  EXPECT_EQ(param("clip").type, static_cast<uint32_t>(LIVE_PARAM_STRING));
  EXPECT_EQ(param("clip").text, "walk");
  EXPECT_EQ(param("list").type, static_cast<uint32_t>(LIVE_PARAM_FLOAT_ARRAY));
  EXPECT_EQ(param("list").numbers, (std::vector<double>{1, 2.5, 3}));
  EXPECT_EQ(param("path").type, static_cast<uint32_t>(LIVE_PARAM_FLOAT_ARRAY));
  EXPECT_EQ(param("path").numbers, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(param("points").numbers, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(param("at").type, static_cast<uint32_t>(LIVE_PARAM_FLOAT_ARRAY));
  EXPECT_EQ(param("at").numbers, (std::vector<double>{0.5, 1, -2}));
  EXPECT_EQ(param("chain").type, static_cast<uint32_t>(LIVE_PARAM_STRING_LIST));
  EXPECT_EQ(param("chain").texts, (std::vector<std::string>{"right_arm", "head"}));
  EXPECT_EQ(param("empty").type, static_cast<uint32_t>(LIVE_PARAM_FLOAT_ARRAY));
  EXPECT_TRUE(param("empty").numbers.empty());
}

TEST_F(LuaValuesTest, TaskFieldsAndTheirDefaults) {
  ASSERT_EQ(load(R"(
live.order("two", function()
  local first = live.task{mcm = "pose", bones = {"legs", "arms"}}
  live.info(tostring(first))
  local name = live.task{name = "second", mcm = "playback", character = "humanoid",
    bones = "all", start = 1.5, ["end"] = 4, after = "first", priority = "high",
    weight = {shape = "keys", keys = {{0, 0}, {0.5, 1}, {1, 0.25}}},
    fade_in = 0.2, fade_out = 0.7}
  live.info(name)
  live.task{mcm = "pose", bones = "all", ["end"] = "open", weight = 0.5, priority = "medium"}
  live.task{mcm = "pose", bones = "all", ["end"] = math.huge, weight = "bell"}
end)
)"),
            LIVE_OK);
  ASSERT_EQ(order("two"), LIVE_OK);
  ASSERT_EQ(capture_->tasks.size(), 4u);
  const CapturedTask& first = capture_->tasks[0];
  EXPECT_FALSE(first.has_id);
  EXPECT_EQ(first.mcm, "pose");
  EXPECT_FALSE(first.has_character);
  EXPECT_EQ(first.bones, (std::vector<std::string>{"legs", "arms"}));
  EXPECT_EQ(first.start, 0.0);
  EXPECT_EQ(first.end, HUGE_VAL);
  EXPECT_FALSE(first.has_after);
  EXPECT_EQ(first.priority, static_cast<uint32_t>(LIVE_PRIORITY_LOW));
  EXPECT_EQ(first.weight_shape, static_cast<uint32_t>(LIVE_WEIGHT_CONSTANT));
  EXPECT_EQ(first.weight_value, 1.0);
  EXPECT_EQ(first.fade_in, 0.0);
  EXPECT_EQ(first.fade_out, 0.0);
  EXPECT_TRUE(first.params.empty());
  const CapturedTask& second = capture_->tasks[1];
  EXPECT_EQ(second.id, "second");
  EXPECT_EQ(second.mcm, "playback");
  EXPECT_EQ(second.character, "humanoid");
  EXPECT_EQ(second.bones, std::vector<std::string>{"all"});
  EXPECT_EQ(second.start, 1.5);
  EXPECT_EQ(second.end, 4.0);
  EXPECT_EQ(second.after, "first");
  EXPECT_EQ(second.priority, static_cast<uint32_t>(LIVE_PRIORITY_HIGH));
  EXPECT_EQ(second.weight_shape, static_cast<uint32_t>(LIVE_WEIGHT_KEYS));
  EXPECT_EQ(second.weight_keys, (std::vector<double>{0, 0, 0.5, 1, 1, 0.25}));
  EXPECT_EQ(second.fade_in, 0.2);
  EXPECT_EQ(second.fade_out, 0.7);
  EXPECT_EQ(capture_->tasks[2].end, HUGE_VAL);
  EXPECT_EQ(capture_->tasks[2].weight_value, 0.5);
  EXPECT_EQ(capture_->tasks[2].priority, static_cast<uint32_t>(LIVE_PRIORITY_MEDIUM));
  EXPECT_EQ(capture_->tasks[3].end, HUGE_VAL);
  EXPECT_EQ(capture_->tasks[3].weight_shape, static_cast<uint32_t>(LIVE_WEIGHT_BELL));
  // live.task answers the task's name, nil without one.
  ASSERT_EQ(capture_->diagnostics.size(), 2u);
  EXPECT_EQ(capture_->diagnostics[0].message, "nil");
  EXPECT_EQ(capture_->diagnostics[1].message, "second");
}

TEST_F(LuaValuesTest, TheOrderSeesItsObjectsAsTheSceneHasThem) {
  ASSERT_EQ(load(R"(
live.order("put <object> on <target>", function(o)
  local b, c = o.object, o.target
  live.info(string.format("%s %s %.17g %.17g %.17g %.17g %.17g %.17g %s %.2f %s %.1f",
    o.order, b.name, b.position.x, b.position.y, b.position.z, b.size.x, b.size.y, b.size.z,
    b.shape, b.color.r, c.name, o.now))
end)
)"),
            LIVE_OK);
  // With and without "the", in any case and spacing.
  for (const char* text : {"put the red box on the chair", "Put  Red Box on chair."}) {
    SCOPED_TRACE(text);
    ASSERT_EQ(order(text, 2.5), LIVE_OK);
    ASSERT_EQ(capture_->diagnostics.size(), 1u);
    const SceneObject& box = *session_->scene().find_object("red box");
    char expected[512];
    std::snprintf(expected, sizeof expected,
                  "%s red box %.17g %.17g %.17g %.17g %.17g %.17g box "
                  "%.2f chair 2.5",
                  live::lua::normalize_text(text).c_str(), double(box.position.x),
                  double(box.position.y), double(box.position.z), double(box.size.x),
                  double(box.size.y), double(box.size.z), double(box.color.r));
    EXPECT_EQ(capture_->diagnostics[0].message, expected);
  }
}

// The pattern matches the normalised form; the script can read what was written too.
TEST_F(LuaValuesTest, TheOrderIsReadAsWrittenBesideItsNormalisedForm) {
  ASSERT_EQ(load("live.order('say <object>', function(o)\n"
                 "  live.info(o.text .. '|' .. o.order .. '|' .. o.object.name)\nend)\n"),
            LIVE_OK);
  const std::string written = "Say  the RED Box!";
  ASSERT_EQ(unit_->handle_order(written, "say the red box", 0.0, capture_->task_sink(),
                                capture_->diagnostic_sink()),
            LIVE_OK);
  ASSERT_EQ(capture_->diagnostics.size(), 1u);
  EXPECT_EQ(capture_->diagnostics[0].message, "Say  the RED Box!|say the red box|red box");
}

TEST_F(LuaValuesTest, TheCharacterAndClipsAreTheHostsNumbers) {
  ASSERT_EQ(load(R"(
live.order("show", function()
  local c = live.character()
  local walk = live.clip("walk")
  local d = walk.root_displacement
  live.info(string.format("%s %.17g %.17g %.17g %.17g %.17g", c.name, c.position.x, c.position.z,
    c.heading, c.root_height, walk.duration))
  live.info(string.format("%.17g %.17g %.17g", d.x, d.y, d.z))
end)
)"),
            LIVE_OK);
  ASSERT_EQ(order("show"), LIVE_OK);
  live_scene_character c{};
  ASSERT_EQ(scene().get_character(session_->host(), 0, &c), LIVE_OK);
  live_clip_summary walk{};
  ASSERT_EQ(scene().get_clip_summary(session_->host(), 0, "walk", &walk), LIVE_OK);
  char first[256], second[256];
  std::snprintf(first, sizeof first, "%s %.17g %.17g %.17g %.17g %.17g", c.name,
                double(c.position.x), double(c.position.z), c.heading_deg, c.root_height,
                walk.duration);
  std::snprintf(second, sizeof second, "%.17g %.17g %.17g", double(walk.root_displacement.x),
                double(walk.root_displacement.y), double(walk.root_displacement.z));
  ASSERT_EQ(capture_->diagnostics.size(), 2u);
  EXPECT_EQ(capture_->diagnostics[0].message, first);
  EXPECT_EQ(capture_->diagnostics[1].message, second);
  EXPECT_GT(walk.duration, 0.0);  // the host does serve a real clip
}

TEST_F(LuaValuesTest, Atan2IsInDegreesAsTheContractComputesIt) {
  ASSERT_EQ(load("live.order('show', function() live.info(string.format('%.17g %.17g', "
                 "live.atan2(1, 0), live.atan2(-0.3, -1.2))) end)\n"),
            LIVE_OK);
  ASSERT_EQ(order("show"), LIVE_OK);
  // atan2 in radians times 180 / pi, the one formula both languages use.
  const double degrees = 180.0 / 3.14159265358979323846;
  char expected[128];
  std::snprintf(expected, sizeof expected, "%.17g %.17g", std::atan2(1.0, 0.0) * degrees,
                std::atan2(-0.3, -1.2) * degrees);
  ASSERT_EQ(capture_->diagnostics.size(), 1u);
  EXPECT_EQ(capture_->diagnostics[0].message, expected);
}

TEST_F(LuaValuesTest, MessagesKeepTheirLevelAndLine) {
  ASSERT_EQ(load("live.order('talk', function()\n  live.info('one')\n  live.warn('two')\n"
                 "  print('three', 3, true)\nend)\n"),
            LIVE_OK);
  ASSERT_EQ(order("talk"), LIVE_OK);
  ASSERT_EQ(capture_->diagnostics.size(), 3u);
  const std::vector<CapturedDiagnostic>& d = capture_->diagnostics;
  EXPECT_EQ(d[0].level, static_cast<uint32_t>(LIVE_LOG_INFO));
  EXPECT_EQ(d[0].line, 2u);
  EXPECT_EQ(d[0].message, "one");
  EXPECT_EQ(d[1].level, static_cast<uint32_t>(LIVE_LOG_WARNING));
  EXPECT_EQ(d[1].line, 3u);
  EXPECT_EQ(d[2].level, static_cast<uint32_t>(LIVE_LOG_INFO));
  EXPECT_EQ(d[2].line, 4u);
  EXPECT_EQ(d[2].message, "three\t3\ttrue");
  EXPECT_EQ(d[2].file, "test.lua");
}

TEST_F(LuaValuesTest, KillSendsTheNameAndTime) {
  ASSERT_EQ(load("live.order('stop', function() live.kill('walk', 1.25) live.kill('wave') end)\n"),
            LIVE_OK);
  ASSERT_EQ(order("stop"), LIVE_OK);
  ASSERT_EQ(capture_->kills.size(), 2u);
  EXPECT_EQ(capture_->kills[0], (std::pair<std::string, double>{"walk", 1.25}));
  EXPECT_EQ(capture_->kills[1], (std::pair<std::string, double>{"wave", 0.0}));
}

TEST_F(LuaValuesTest, PatternsAreTriedInDeclaredOrderAcrossScripts) {
  ASSERT_EQ(load("live.order('wave', function() live.info('a') end)\n"
                 "live.order('wave <object>', function() live.info('b') end)\n",
                 "a.lua"),
            LIVE_OK);
  ASSERT_EQ(load("live.order('wave at <object>', function() live.info('c') end)\n", "b.lua"),
            LIVE_OK);
  ASSERT_EQ(unit_->order_count(), 3u);
  EXPECT_STREQ(unit_->get_order(2), "wave at <object>");
  // "wave at the chair": "wave <object>" comes first but "at the chair" is no object, so it is
  // only a shape, and a pattern with a missing object is an error: declared order decides.
  EXPECT_EQ(order("wave at the chair"), LIVE_ERROR_FAILED);
  ASSERT_EQ(order("wave the chair"), LIVE_OK);
  ASSERT_EQ(capture_->diagnostics.size(), 1u);
  EXPECT_EQ(capture_->diagnostics[0].message, "b");
}

TEST_F(LuaValuesTest, TextHelpers) {
  using namespace live::lua;
  EXPECT_EQ(normalize_text("  Walk to the  Red\tBox. "), "walk to the red box");
  EXPECT_EQ(normalize_text("Wave!"), "wave");
  EXPECT_TRUE(same_name("Red  Box ", 9, "red box", 7));
  EXPECT_FALSE(same_name("red box", 7, "red boxes", 9));
  std::vector<PatternToken> tokens;
  EXPECT_EQ(parse_pattern("walk to <object>", tokens), "");
  ASSERT_EQ(tokens.size(), 3u);
  EXPECT_TRUE(tokens[2].placeholder);
  EXPECT_EQ(tokens[2].text, "object");
  EXPECT_NE(parse_pattern("walk to <9lives>", tokens), "");
  // Worst cases of the matcher: an unanchored pattern with one quantifier tries every start and
  // may scan the rest from each: (n + 1)^2 for n = 10; anchored without quantifier, the
  // pattern's length + 1; a plain find, (n + 1)(m + 1).
  EXPECT_EQ(pattern_cost(10, "%d+", false), 121.0);
  EXPECT_EQ(pattern_cost(10, "^abc", false), 5.0);
  EXPECT_EQ(pattern_cost(10, "a.b", true), 44.0);
  EXPECT_EQ(pattern_cost(10, "[%a-]+", false), 121.0);  // '-' in a set is no quantifier
  EXPECT_EQ(pattern_cost(9, "^(.-)%s*$", false), 100.0);
}

}  // namespace
}  // namespace live::test::lua
