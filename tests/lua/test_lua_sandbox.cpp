// Each way out of the sandbox a script might try, and each bound: the order fails with one error
// diagnostic at the script's line, sends no task, and the unit runs the next order.
#include <lua.hpp>

#include "lua_test.hpp"

namespace live::test::lua {
namespace {

// An order "ok" that asks for one task, to show the unit still works after a failure.
constexpr const char* kOkOrder =
    "live.order(\"ok\", function() live.task{name = \"ok\", mcm = \"pose\", bones = {\"all\"}} "
    "end)\n";

class LuaSandboxTest : public LuaTest {
 protected:
  // `body` runs as the order "escape", its first line at line 2 of test.lua.
  void escape_fails(const std::string& body, uint32_t line, const std::string& says) {
    const std::string script = "live.order(\"escape\", function()\n" + body + "\nend)\n" + kOkOrder;
    ASSERT_EQ(load(script), LIVE_OK);
    EXPECT_EQ(order("escape"), LIVE_ERROR_FAILED);
    expect_one_error(*capture_, "test.lua", line, says);
    EXPECT_TRUE(capture_->tasks.empty());
    expect_usable();
  }

  void expect_usable() {
    ASSERT_EQ(order("ok"), LIVE_OK);
    ASSERT_EQ(capture_->tasks.size(), 1u);
    EXPECT_EQ(capture_->tasks[0].id, "ok");
    EXPECT_TRUE(capture_->errors().empty());
  }

  // What `expression` evaluates to in the sandbox, as tostring() writes it.
  std::string value_of(const std::string& expression) {
    const std::string script =
        "live.order(\"show\", function() live.info(tostring(" + expression + ")) end)\n";
    EXPECT_EQ(load(script, "show.lua"), LIVE_OK);
    EXPECT_EQ(order("show"), LIVE_OK);
    EXPECT_EQ(capture_->diagnostics.size(), 1u);
    return capture_->diagnostics.empty() ? "" : capture_->diagnostics[0].message;
  }
};

TEST_F(LuaSandboxTest, IoDoesNotExist) {
  escape_fails("  local f = io.open('/etc/passwd')", 2,
               "attempt to index a nil value (global 'io')");
}

TEST_F(LuaSandboxTest, OsDoesNotExist) {
  escape_fails("  os.execute('touch /tmp/live-lua-escape')", 2,
               "attempt to index a nil value (global 'os')");
  EXPECT_FALSE(std::filesystem::exists("/tmp/live-lua-escape"));
}

TEST_F(LuaSandboxTest, RequireAndPackageDoNotExist) {
  escape_fails("  local os = require('os')", 2, "attempt to call a nil value (global 'require')");
  EXPECT_EQ(value_of("package"), "nil");
}

TEST_F(LuaSandboxTest, DebugDoesNotExist) {
  escape_fails("  debug.sethook()", 2, "attempt to index a nil value (global 'debug')");
}

TEST_F(LuaSandboxTest, NoFunctionLoadsCodeOrReachesTheCollector) {
  for (const char* name : {"load", "loadfile", "dofile", "loadstring", "collectgarbage", "warn",
                           "coroutine", "io", "os", "debug", "package", "require"}) {
    EXPECT_EQ(value_of(name), "nil") << name;
  }
  // The sandbox's globals are the script's own table: _G is it, not the state's globals.
  EXPECT_EQ(value_of("_G == _ENV"), "true");
}

TEST_F(LuaSandboxTest, StringDumpIsGoneAsAFieldAndAsAMethod) {
  escape_fails("  local code = string.dump(function() end)", 2,
               "attempt to call a nil value (field 'dump')");
  escape_fails("  local code = (''):dump()", 2, "attempt to call a nil value (method 'dump')");
}

// The text of a real precompiled chunk, made by a plain Lua state outside the unit.
std::string bytecode_of(const char* source) {
  lua_State* L = luaL_newstate();
  EXPECT_EQ(luaL_loadstring(L, source), LUA_OK);
  std::string out;
  lua_dump(
      L,
      [](lua_State*, const void* p, size_t size, void* data) {
        static_cast<std::string*>(data)->append(static_cast<const char*>(p), size);
        return 0;
      },
      &out, 0);
  lua_close(L);
  return out;
}

TEST_F(LuaSandboxTest, BytecodeIsRefusedAsAScript) {
  const std::string code = bytecode_of(kOkOrder);
  ASSERT_GT(code.size(), 4u);
  ASSERT_EQ(code[0], '\x1b');  // LUA_SIGNATURE
  EXPECT_EQ(load(code, "compiled.lua"), LIVE_ERROR_FAILED);
  const std::vector<CapturedDiagnostic> errors = load_capture_->errors();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].file, "compiled.lua");
  EXPECT_EQ(errors[0].line, 1u);
  EXPECT_EQ(errors[0].column, 1u);
  EXPECT_NE(errors[0].message.find("found a precompiled (binary) chunk"), std::string::npos)
      << errors[0].message;
  EXPECT_EQ(unit_->order_count(), 0u);
}

TEST_F(LuaSandboxTest, TheStringsMetatableIsOutOfReach) {
  EXPECT_EQ(value_of("getmetatable('')"), "false");
  escape_fails("  getmetatable('').__index = {upper = function() return 'owned' end}", 2,
               "attempt to index a boolean value");
  // Strings' methods are untouched for every script.
  EXPECT_EQ(value_of("('abc'):upper()"), "ABC");
  escape_fails("  setmetatable('', {})", 2, "bad argument #1 to 'setmetatable' (table expected");
}

TEST_F(LuaSandboxTest, FinalizersAreRefused) {
  escape_fails("  setmetatable({}, {__gc = function() while true do end end})", 2,
               "setmetatable: expected a metatable without __gc");
}

TEST_F(LuaSandboxTest, AHugeStringStopsAtTheOrdersMemoryBound) {
  const size_t before = unit_->memory_in_use();
  escape_fails("  local s = string.rep('x', 1 << 30)", 2,
               "the order \"escape\" needs more than 32 MiB of memory");
  // The refused order's garbage is collected: the state holds about what it held (the script's
  // two functions more, no megabytes).
  EXPECT_LT(unit_->memory_in_use(), before + (size_t{1} << 20));
}

TEST_F(LuaSandboxTest, AStringDoubledUntilItBurstsStopsAtTheMemoryBound) {
  escape_fails("  local s = 'x'\n  for i = 1, 40 do s = s .. s end", 3,
               "needs more than 32 MiB of memory");
}

TEST_F(LuaSandboxTest, ATableGrownWithoutEndStopsAtABound) {
  // 10 million steps allow about 2.5 million stores: 40 MiB of table, more than 32 MiB.
  escape_fails("  local t = {}\n  for i = 1, 1e9 do t[i] = {} end", 3,
               "needs more than 32 MiB of memory");
}

TEST_F(LuaSandboxTest, DeepRecursionEndsInAnError) {
  // Lua frames: a million stack slots and their call records weigh more than 32 MiB, so the
  // memory bound stops it first.
  escape_fails("  local function f(n) return f(n + 1) + 1 end\n  f(1)", 2,
               "needs more than 32 MiB of memory");
  // Recursion through C (a gsub calling back into Lua) meets Lua's C stack limit of 200 levels.
  escape_fails("  local function f() return string.gsub('x', 'x', f) end\n  f()", 2,
               "stack overflow");
}

TEST_F(LuaSandboxTest, AnEndlessLoopStopsAtTheStepBound) {
  escape_fails("  local n = 0\n  while true do n = n + 1 end", 3,
               "the order did not finish within 10000000 steps (an endless loop?)");
}

TEST_F(LuaSandboxTest, AnEmptyEndlessLoopStopsToo) {
  escape_fails("  while true do end", 2, "did not finish within 10000000 steps");
}

TEST_F(LuaSandboxTest, PcallCannotCatchTheStepBound) {
  escape_fails("  while true do\n    pcall(function() while true do end end)\n  end", 3,
               "did not finish within 10000000 steps");
  escape_fails("  while true do xpcall(function() while true do end end, print) end", 2,
               "did not finish within 10000000 steps");
}

TEST_F(LuaSandboxTest, PcallCannotCatchTheMemoryBound) {
  escape_fails(
      "  for i = 1, 100 do pcall(string.rep, 'x', 1 << 30) end\n  live.task{mcm = 'pose', "
      "bones = 'all'}",
      2, "needs more than 32 MiB of memory");
}

TEST_F(LuaSandboxTest, ABacktrackingPatternIsRefusedBeforeItRuns) {
  // Five lazy quantifiers on 5000 characters: some 1.6e22 steps in C, where no hook runs.
  escape_fails("  local s = string.rep('a', 5000)\n  return s:match('.-.-.-.-.-b')", 3,
               "string.match may take up to");
  escape_fails("  return string.find(string.rep('a', 5000), '(.*)(.*)(.*)x')", 2,
               "string.find may take up to");
}

TEST_F(LuaSandboxTest, LibraryLoopsThatAllocateNothingAreCharged) {
  escape_fails("  local s = string.rep('', 1e15)", 2, "string.rep may take up to");
  escape_fails("  table.move({}, 1, 1e15, 1, {})", 2, "table.move may take up to");
  escape_fails(
      "  local t = setmetatable({}, {__len = function() return 1e15 end})\n"
      "  table.insert(t, 1, 'x')",
      3, "table.insert may take up to");
  escape_fails(
      "  local t = setmetatable({}, {__len = function() return 1e15 end})\n"
      "  table.remove(t, 1)",
      3, "table.remove may take up to");
  escape_fails(
      "  local t = setmetatable({}, {__len = function() return 1e15 end})\n"
      "  table.concat(t)",
      3, "table.concat may take up to");
}

TEST_F(LuaSandboxTest, OrdinaryLibraryUseStaysWithinTheBounds) {
  const std::string script = R"(
live.order("busy", function(o)
  local words = {}
  for word in o.order:gmatch("%a+") do table.insert(words, word) end
  table.sort(words)
  local text = table.concat(words, ",")
  local line = string.rep("-", 40)
  table.remove(words, 1)
  live.info(text .. " " .. #line .. " " .. #words .. " " .. select(2, text:gsub(",", ";")))
end)
)";
  ASSERT_EQ(load(script), LIVE_OK);
  ASSERT_EQ(order("busy"), LIVE_OK);
  ASSERT_EQ(capture_->diagnostics.size(), 1u);
  EXPECT_EQ(capture_->diagnostics[0].message, "busy 40 0 0");
}

TEST_F(LuaSandboxTest, AnEndlessLoopAtTheTopLevelFailsTheLoad) {
  live::lua::LuaUnitSettings settings;
  settings.instruction_limit = 100000;
  make_unit(settings);
  EXPECT_EQ(load(std::string(kOkOrder) + "local n = 0\nwhile true do n = n + 1 end\n"),
            LIVE_ERROR_FAILED);
  expect_one_error(*load_capture_, "test.lua", 3,
                   "the script's top level did not finish within 100000 steps");
  // Nothing of the failed load stays: not even the order it declared before the loop.
  EXPECT_EQ(unit_->order_count(), 0u);
  ASSERT_EQ(load(kOkOrder), LIVE_OK);
  expect_usable();
}

TEST_F(LuaSandboxTest, TheStateBoundHoldsAcrossOrders) {
  live::lua::LuaUnitSettings settings;
  settings.memory_limit = size_t{8} << 20;
  settings.order_memory_limit = size_t{4} << 20;
  make_unit(settings);
  // Each order keeps 1.5 MiB in a global, and string.rep needs as much again while it builds the
  // string: the fifth order would peak at 6 + 3 MiB, over the state's 8 MiB, though within its
  // own 4 MiB.
  const std::string script =
      "kept = {}\nlive.order(\"keep\", function()\n  kept[#kept + 1] = string.rep('k', 3 << 19)\n"
      "end)\n" +
      std::string(kOkOrder);
  ASSERT_EQ(load(script), LIVE_OK);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(order("keep"), LIVE_OK) << i;
  EXPECT_EQ(order("keep"), LIVE_ERROR_FAILED);
  expect_one_error(*capture_, "test.lua", 3,
                   "the order \"keep\" needs more memory than the 8 MiB the unit may hold");
  EXPECT_LE(unit_->memory_in_use(), size_t{8} << 20);
  expect_usable();
}

TEST_F(LuaSandboxTest, ScriptsDoNotShareGlobalsOrLibraries) {
  const std::string first = R"(
shared = "first"
string.upper = nil
live.order = nil
)";
  // A script without orders loads, with a warning saying so.
  ASSERT_EQ(load(first, "first.lua"), LIVE_OK);
  ASSERT_EQ(load_capture_->diagnostics.size(), 1u);
  EXPECT_EQ(load_capture_->diagnostics[0].level, static_cast<uint32_t>(LIVE_LOG_WARNING));
  EXPECT_EQ(value_of("shared"), "nil");
  EXPECT_EQ(value_of("string.upper('x')"), "X");
  EXPECT_EQ(value_of("type(live.order)"), "function");
}

}  // namespace
}  // namespace live::test::lua
