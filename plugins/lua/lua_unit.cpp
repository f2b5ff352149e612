// The Lua decision unit. Two rules shape this file:
//
// - Lua reports errors by longjmp (Debian's liblua5.4 is C). A longjmp that skips a C++
//   destructor is undefined, so every function Lua calls (the lua_CFunctions below, the hook, the
//   message handler) keeps only trivially destructible locals, and does its C++ work (which may
//   throw) inside `guarded()`, raising the Lua error only after the C++ work is over. The state
//   they work on lives in LuaUnit::State, on the heap. Every Lua call that may raise runs under
//   lua_pcall, so no error reaches Lua's panic handler.
// - A script is untrusted: it gets a fresh _ENV table holding only safe functions, the
//   allocator counts every byte, and a hook on instructions, calls and lines counts its steps.
//   Library loops that run in C without calling back into Lua are charged up front (patterns,
//   string.rep, table.move, ...), so no call escapes the step bound.
#include "lua_unit.hpp"

#include <live/scene.h>
#include <live/cpp/host.hpp>
#include <live/cpp/order_text.hpp>
#include <live/cpp/skeleton.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <lua.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lua_sandbox.hpp"

namespace live::lua {
namespace {

constexpr int kHookInterval = 1000;  // instructions between two count events
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegreesPerRadian = 180.0 / kPi;

constexpr const char* kTaskFields =
    "name, mcm, character, bones, start, end, after, priority, weight, fade_in, fade_out, params";

}  // namespace

struct LuaUnit::State {
  const live_host* host = nullptr;
  LuaUnitSettings settings;
  lua_State* L = nullptr;

  // Memory, counted by allocate(): what the state holds, and the most it may hold now.
  size_t in_use = 0;
  size_t ceiling = 0;
  size_t operation_base = 0;  // in_use when the operation began

  // Steps of the operation under way, counted by the hook and by charge().
  uint64_t steps = 0;
  bool exhausted = false;       // the step bound was reached: nothing may catch that
  bool memory_refused = false;  // a memory error was caught by a script's pcall and re-raised
  const char* activity = "the order";

  // The line the script was on at the last line event, for memory errors (which Lua raises
  // without calling the message handler).
  int hook_line = 0;
  const char* hook_source = nullptr;  // the chunk name of that line: compared, never read
  int hook_script = -1;

  // Where the message handler placed the error.
  int error_line = 0;
  int error_script = -1;

  struct Script {
    std::string name;
    std::string chunk_name;  // "=" + name: Lua then shows the name as it is
  };
  std::vector<Script> scripts;

  struct Order {
    std::string pattern;
    std::vector<PatternToken> tokens;
    int script = -1;
    int line = 0;
    int function_ref = LUA_NOREF;
  };
  std::vector<Order> orders;
  std::vector<Order> pending;  // declared by the script being loaded

  enum class Phase { idle, loading, ordering };
  Phase phase = Phase::idle;
  int loading_script = -1;
  const live_diagnostic_sink* diagnostics = nullptr;
  const live_task_sink* tasks = nullptr;
  double now = 0.0;
  int template_ref = LUA_NOREF;  // the sandbox globals each script's _ENV copies

  // live.task's scratch space. Its pointers refer to strings of the task table, which stays on
  // the Lua stack (with every table read from, anchored) until add_task() returns.
  struct ParamScratch {
    const char* id = nullptr;
    uint32_t type = LIVE_PARAM_FLOAT;
    double number = 0.0;
    const char* text = "";
    size_t first_number = 0, number_count = 0;
    size_t first_text = 0, text_count = 0;
  };
  std::vector<const char*> bones;
  std::vector<ParamScratch> params;
  std::vector<double> numbers;
  std::vector<const char*> texts;
  std::vector<live_param_value> values;
  std::vector<double> weight_keys;
  live_error sink_error{};

  // What the order being run binds: placeholder names and scene object names.
  std::vector<std::pair<std::string, std::string>> bindings;
  std::string order_text;    // normalised: what the patterns match
  std::string written_text;  // as written

  ~State() {
    if (L != nullptr) lua_close(L);
  }

  const live_host_scene* scene() const {
    if (host == nullptr || host->get_extension == nullptr) return nullptr;
    return static_cast<const live_host_scene*>(host->get_extension(host, LIVE_HOST_SCENE_ID));
  }

  int script_of_source(const char* source) const {
    if (source == nullptr) return -1;
    for (size_t i = 0; i < scripts.size(); ++i) {
      if (std::strcmp(scripts[i].chunk_name.c_str(), source) == 0) return static_cast<int>(i);
    }
    return -1;
  }

  const char* file_name(int script) const {
    return script >= 0 && script < static_cast<int>(scripts.size()) ? scripts[script].name.c_str()
                                                                    : "";
  }

  void report(uint32_t level, int script, int line, uint32_t column, const char* message) const {
    if (diagnostics == nullptr || diagnostics->report == nullptr) return;
    const live_diagnostic diagnostic{level, file_name(script),
                                     static_cast<uint32_t>(std::max(line, 0)), column, message};
    diagnostics->report(diagnostics, &diagnostic);
  }

  // Starts an operation: the step count from zero, the memory ceiling this far above now.
  void begin(Phase next, const char* what) {
    phase = next;
    activity = what;
    steps = 0;
    exhausted = false;
    memory_refused = false;
    hook_line = 0;
    hook_source = nullptr;
    hook_script = -1;
    error_line = 0;
    error_script = -1;
    operation_base = in_use;
    const size_t room = settings.order_memory_limit;
    ceiling = std::min(settings.memory_limit,
                       in_use + room < in_use ? settings.memory_limit : in_use + room);
  }

  void end() {
    phase = Phase::idle;
    diagnostics = nullptr;
    tasks = nullptr;
    ceiling = settings.memory_limit;
    // What a failed or finished operation left behind is garbage now; without finalizers
    // (scripts may not set __gc) a full collection runs no script code.
    lua_gc(L, LUA_GCCOLLECT);
  }
};

namespace {

using State = LuaUnit::State;

State& state_of(lua_State* L) {
  void* data = nullptr;
  lua_getallocf(L, &data);
  return *static_cast<State*>(data);
}

// Runs C++ work that may throw; raises a Lua error only once the work (and its objects) is gone.
template <class Work>
void guarded(lua_State* L, Work&& work) {
  bool done = false;
  try {
    work();
    done = true;
  } catch (...) {
  }
  if (!done) luaL_error(L, "out of memory");
}

template <class Vector, class Value>
void push(lua_State* L, Vector& vector, const Value& value) {
  guarded(L, [&] { vector.push_back(value); });
}

// ---- Bounds -------------------------------------------------------------------------------

void* allocate(void* data, void* block, size_t old_size, size_t new_size) {
  State& state = *static_cast<State*>(data);
  const size_t held = block != nullptr ? old_size : 0;  // without a block, old_size is a type
  if (new_size == 0) {
    std::free(block);
    state.in_use -= held;
    return nullptr;
  }
  if (new_size > held) {
    const size_t grown = state.in_use + (new_size - held);
    if (grown < state.in_use || grown > state.ceiling) return nullptr;
  }
  void* moved = std::realloc(block, new_size);
  if (moved == nullptr && new_size > held) return nullptr;
  // Lua takes a shrink to succeed; if realloc could not move the block, the old one serves.
  if (moved == nullptr) moved = block;
  state.in_use = state.in_use - held + new_size;
  return moved;
}

[[noreturn]] void raise_exhausted(lua_State* L, State& state) {
  state.exhausted = true;
  lua_pushfstring(L, "%s did not finish within %I steps (an endless loop?)", state.activity,
                  static_cast<lua_Integer>(state.settings.instruction_limit));
  lua_error(L);
  std::abort();  // lua_error does not return
}

int message_handler(lua_State* L);

void hook(lua_State* L, lua_Debug* debug) {
  State& state = state_of(L);
  if (debug->event == LUA_HOOKLINE) {
    state.hook_line = debug->currentline;
    if (lua_getinfo(L, "S", debug) != 0 && debug->source != state.hook_source) {
      state.hook_source = debug->source;
      state.hook_script = state.script_of_source(debug->source);
    }
    return;
  }
  if (state.phase == State::Phase::idle) return;
  if (debug->event != LUA_HOOKCOUNT && lua_getinfo(L, "f", debug) != 0) {
    // The message handler must run, past the bound too, or the error it explains is lost.
    const bool handler = lua_tocfunction(L, -1) == message_handler;
    lua_pop(L, 1);
    if (handler) return;
  }
  state.steps += debug->event == LUA_HOOKCOUNT ? kHookInterval : 1;
  if (state.exhausted || state.steps > state.settings.instruction_limit) raise_exhausted(L, state);
}

// Charges work a library function does in C before it starts it.
void charge(lua_State* L, double cost, const char* what) {
  State& state = state_of(L);
  const double left = static_cast<double>(state.settings.instruction_limit) -
                      static_cast<double>(std::min(state.steps, state.settings.instruction_limit));
  if (!(cost <= left)) {
    state.exhausted = true;
    lua_pushfstring(L, "%s may take up to %f steps, more than the %I %s has left", what, cost,
                    static_cast<lua_Integer>(left), state.activity);
    lua_error(L);
  }
  state.steps += static_cast<uint64_t>(cost);
}

int panic(lua_State* L) {
  // Unreachable by design: every call that may raise runs under lua_pcall.
  const char* message = lua_tostring(L, -1);
  std::fprintf(stderr, "lua decision unit: unprotected Lua error: %s\n",
               message != nullptr ? message : "(no message)");
  return 0;
}

// Turns an error into the message of a diagnostic, and notes its script and line: those of the
// "file:line: " prefix Lua puts on messages, else of the innermost Lua function running.
int message_handler(lua_State* L) {
  State& state = state_of(L);
  const char* message = lua_tostring(L, 1);
  if (message == nullptr) {
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) {
      message = lua_tostring(L, -1);
    } else {
      message = lua_pushfstring(L, "an error whose value is a %s, not a text", luaL_typename(L, 1));
    }
  }
  for (size_t i = 0; i < state.scripts.size(); ++i) {
    // Lua shows at most LUA_IDSIZE - 1 bytes of a chunk's name.
    const std::string& name = state.scripts[i].name;
    const size_t shown = std::min(name.size(), static_cast<size_t>(LUA_IDSIZE - 1));
    if (std::strncmp(message, name.c_str(), shown) != 0 || message[shown] != ':') continue;
    char* after = nullptr;
    const long line = std::strtol(message + shown + 1, &after, 10);
    if (after == message + shown + 1 || after[0] != ':' || after[1] != ' ') continue;
    state.error_line = static_cast<int>(line);
    state.error_script = static_cast<int>(i);
    lua_pushstring(L, after + 2);
    return 1;
  }
  lua_Debug debug;
  for (int level = 1; lua_getstack(L, level, &debug) != 0; ++level) {
    if (lua_getinfo(L, "Sl", &debug) == 0 || debug.currentline <= 0) continue;
    state.error_line = debug.currentline;
    state.error_script = state.script_of_source(debug.source);
    break;
  }
  lua_pushstring(L, message);
  return 1;
}

// The script and line of the innermost Lua function calling the running C function.
void caller_place(lua_State* L, int& script, int& line) {
  const State& state = state_of(L);
  script = -1;
  line = 0;
  lua_Debug debug;
  for (int level = 1; lua_getstack(L, level, &debug) != 0; ++level) {
    if (lua_getinfo(L, "Sl", &debug) == 0 || debug.currentline <= 0) continue;
    script = state.script_of_source(debug.source);
    line = debug.currentline;
    return;
  }
}

void report_here(lua_State* L, uint32_t level, const char* message) {
  int script = -1, line = 0;
  caller_place(L, script, line);
  state_of(L).report(level, script, line, 0, message);
}

// ---- The sandbox's own versions of base functions ------------------------------------------

// A script's pcall catches its own errors, never a bound: those end the operation.
int sandbox_pcall(lua_State* L) {
  luaL_checkany(L, 1);
  const int status = lua_pcall(L, lua_gettop(L) - 1, LUA_MULTRET, 0);
  State& state = state_of(L);
  if (status == LUA_ERRMEM) state.memory_refused = true;
  if (state.exhausted || state.memory_refused) return lua_error(L);
  luaL_checkstack(L, 1, "too many results");
  lua_pushboolean(L, status == LUA_OK);
  if (status != LUA_OK) {
    lua_insert(L, -2);
    return 2;
  }
  lua_insert(L, 1);
  return lua_gettop(L);
}

int sandbox_xpcall(lua_State* L) {
  const int count = lua_gettop(L);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushvalue(L, 1);  // the function and the handler change places: handler first
  lua_copy(L, 2, 1);
  lua_replace(L, 2);
  const int status = lua_pcall(L, count - 2, LUA_MULTRET, 1);
  State& state = state_of(L);
  if (status == LUA_ERRMEM) state.memory_refused = true;
  // The script's handler may have turned the error into anything: the bound says it again.
  if (state.exhausted) raise_exhausted(L, state);
  if (state.memory_refused) {
    lua_pushliteral(L, "not enough memory");
    return lua_error(L);
  }
  luaL_checkstack(L, 1, "too many results");
  lua_pushboolean(L, status == LUA_OK);
  lua_replace(L, 1);
  return lua_gettop(L);
}

// A finalizer would run whenever the collector runs, outside any order's bounds.
int sandbox_setmetatable(lua_State* L) {
  if (lua_type(L, 2) == LUA_TTABLE) {
    lua_pushliteral(L, "__gc");
    if (lua_rawget(L, 2) != LUA_TNIL) {
      return luaL_error(L,
                        "setmetatable: expected a metatable without __gc, found one with it "
                        "(finalizers would run outside the script's bounds)");
    }
    lua_pop(L, 1);
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

int sandbox_print(lua_State* L) {
  const int count = lua_gettop(L);
  luaL_Buffer buffer;
  luaL_buffinit(L, &buffer);
  for (int i = 1; i <= count; ++i) {
    if (i > 1) luaL_addchar(&buffer, '\t');
    luaL_tolstring(L, i, nullptr);
    luaL_addvalue(&buffer);
  }
  luaL_pushresult(&buffer);
  report_here(L, LIVE_LOG_INFO, lua_tostring(L, -1));
  return 0;
}

// Calls the library function in upvalue 1 with this call's arguments.
int call_original(lua_State* L) {
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// string.find, match, gmatch, gsub: the matcher backtracks in C, so its worst case is charged.
int guarded_pattern(lua_State* L, const char* what, bool may_be_plain) {
  size_t subject_length = 0, pattern_length = 0;
  luaL_checklstring(L, 1, &subject_length);
  const char* pattern = luaL_checklstring(L, 2, &pattern_length);
  const bool plain = may_be_plain && lua_toboolean(L, 4) != 0;
  charge(L, pattern_cost(subject_length, std::string_view(pattern, pattern_length), plain), what);
  return call_original(L);
}
int guarded_find(lua_State* L) {
  return guarded_pattern(L, "string.find", true);
}
int guarded_match(lua_State* L) {
  return guarded_pattern(L, "string.match", false);
}
int guarded_gmatch(lua_State* L) {
  return guarded_pattern(L, "string.gmatch", false);
}
int guarded_gsub(lua_State* L) {
  return guarded_pattern(L, "string.gsub", false);
}

// string.rep("", n) would loop n times in C without allocating anything; any other repetition
// is bounded by the memory it fills.
int guarded_rep(lua_State* L) {
  size_t length = 0, separator = 0;
  luaL_checklstring(L, 1, &length);
  const lua_Integer count = luaL_checkinteger(L, 2);
  luaL_optlstring(L, 3, "", &separator);
  if (count > 0 && length + separator == 0) {
    charge(L, static_cast<double>(count), "string.rep");
  }
  return call_original(L);
}

// table.move's loop runs over the range it is given, whatever the tables hold.
int guarded_move(lua_State* L) {
  const lua_Integer first = luaL_checkinteger(L, 2);
  const lua_Integer last = luaL_checkinteger(L, 3);
  if (last >= first) {
    charge(L, static_cast<double>(last) - static_cast<double>(first) + 1.0, "table.move");
  }
  return call_original(L);
}

// table.concat and table.sort take the length once (a __len may say anything): charged on it.
int guarded_concat(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const lua_Integer first = luaL_optinteger(L, 3, 1);
  const lua_Integer last = luaL_opt(L, luaL_checkinteger, 4, luaL_len(L, 1));
  if (last >= first) {
    charge(L, static_cast<double>(last) - static_cast<double>(first) + 1.0, "table.concat");
  }
  lua_settop(L, 2);
  lua_pushinteger(L, first);
  lua_pushinteger(L, last);
  return call_original(L);
}

int guarded_sort(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const double n = static_cast<double>(luaL_len(L, 1));
  if (n > 1) charge(L, n * std::log2(n) * 2.0, "table.sort");
  return call_original(L);
}

// table.insert and table.remove, as Lua's own but with the length read once and the shift
// charged: Lua's take the length again inside, where a __len could answer anything.
int sandbox_insert(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  // Wraps around as Lua's own does, rather than overflow.
  const lua_Integer end = static_cast<lua_Integer>(static_cast<lua_Unsigned>(luaL_len(L, 1)) + 1u);
  lua_Integer position = end;
  switch (lua_gettop(L)) {
    case 2:
      break;
    case 3: {
      position = luaL_checkinteger(L, 2);
      luaL_argcheck(L, static_cast<lua_Unsigned>(position) - 1u < static_cast<lua_Unsigned>(end), 2,
                    "position out of bounds");
      charge(L, static_cast<double>(end - position), "table.insert");
      for (lua_Integer i = end; i > position; --i) {
        lua_geti(L, 1, i - 1);
        lua_seti(L, 1, i);
      }
      break;
    }
    default:
      return luaL_error(L, "wrong number of arguments to 'insert'");
  }
  lua_seti(L, 1, position);
  return 0;
}

int sandbox_remove(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const lua_Integer size = luaL_len(L, 1);
  lua_Integer position = luaL_optinteger(L, 2, size);
  if (position != size) {
    luaL_argcheck(L, static_cast<lua_Unsigned>(position) - 1u <= static_cast<lua_Unsigned>(size), 2,
                  "position out of bounds");
  }
  lua_geti(L, 1, position);
  if (size > position) charge(L, static_cast<double>(size - position), "table.remove");
  for (; position < size; ++position) {
    lua_geti(L, 1, position + 1);
    lua_seti(L, 1, position);
  }
  lua_pushnil(L);
  lua_seti(L, 1, position);
  return 1;
}

// ---- Reading values -----------------------------------------------------------------------

const char* a_type(lua_State* L, int index) {
  switch (lua_type(L, index)) {
    case LUA_TNIL:
      return "nil";
    case LUA_TBOOLEAN:
      return "a boolean";
    case LUA_TNUMBER:
      return "a number";
    case LUA_TSTRING:
      return "a text";
    case LUA_TTABLE:
      return "a table";
    case LUA_TFUNCTION:
      return "a function";
    default:
      return luaL_typename(L, index);
  }
}

// The value at `index` as written in a message: "urgent" for a text, else its type.
const char* found(lua_State* L, int index) {
  if (lua_type(L, index) == LUA_TSTRING)
    return lua_pushfstring(L, "\"%s\"", lua_tostring(L, index));
  if (lua_type(L, index) == LUA_TNUMBER) return lua_pushfstring(L, "%s", lua_tostring(L, index));
  return a_type(L, index);
}

// Pins a table for the length of a live.task call, so that pointers to its strings stay valid.
void anchor(lua_State* L, int anchors, int index) {
  lua_pushvalue(L, index);
  lua_rawseti(L, anchors, static_cast<lua_Integer>(lua_rawlen(L, anchors)) + 1);
}

bool raw_field(lua_State* L, int table, const char* key) {
  lua_pushstring(L, key);
  return lua_rawget(L, table < 0 ? table - 1 : table) != LUA_TNIL;
}

// A table {x = , y = , z = } of three numbers and nothing in its array part: a position.
bool is_vector(lua_State* L, int table) {
  table = lua_absindex(L, table);
  if (lua_rawlen(L, table) != 0) return false;
  bool all = true;
  for (const char* key : {"x", "y", "z"}) {
    raw_field(L, table, key);
    all = all && lua_type(L, -1) == LUA_TNUMBER;
    lua_pop(L, 1);
  }
  return all;
}

void push_vector_numbers(lua_State* L, State& state, int table) {
  table = lua_absindex(L, table);
  for (const char* key : {"x", "y", "z"}) {
    raw_field(L, table, key);
    push(L, state.numbers, lua_tonumber(L, -1));
    lua_pop(L, 1);
  }
}

double checked_number(lua_State* L, int index, const char* field, bool allow_infinite) {
  if (lua_type(L, index) != LUA_TNUMBER) {
    luaL_error(L, "live.task: %s: expected a number, found %s", field, found(L, index));
  }
  const double value = lua_tonumber(L, index);
  if (std::isnan(value) || (!allow_infinite && std::isinf(value))) {
    luaL_error(L, "live.task: %s: expected a finite number, found %s", field,
               lua_tostring(L, index));
  }
  return value;
}

const char* checked_text(lua_State* L, int index, const char* field) {
  if (lua_type(L, index) != LUA_TSTRING) {
    luaL_error(L, "live.task: %s: expected a text, found %s", field, found(L, index));
  }
  return lua_tostring(L, index);
}

// A parameter value (at the top of the stack) into state.params. Lua types give the parameter
// type: boolean BOOL, number FLOAT, text STRING, table of numbers (or of {x, y, z} positions, or
// of equal-length number tables) a flattened FLOAT_ARRAY, table of texts STRING_LIST.
void read_param(lua_State* L, State& state, int anchors, const char* id) {
  State::ParamScratch param;
  param.id = id;
  const int value = lua_gettop(L);
  switch (lua_type(L, value)) {
    case LUA_TBOOLEAN:
      param.type = LIVE_PARAM_BOOL;
      param.number = lua_toboolean(L, value) ? 1.0 : 0.0;
      break;
    case LUA_TNUMBER:
      param.type = LIVE_PARAM_FLOAT;
      param.number = lua_tonumber(L, value);
      break;
    case LUA_TSTRING:
      param.type = LIVE_PARAM_STRING;
      param.text = lua_tostring(L, value);
      break;
    case LUA_TTABLE: {
      anchor(L, anchors, value);
      param.first_number = state.numbers.size();
      param.first_text = state.texts.size();
      if (is_vector(L, value)) {
        param.type = LIVE_PARAM_FLOAT_ARRAY;
        push_vector_numbers(L, state, value);
        param.number_count = 3;
        break;
      }
      const lua_Integer count = static_cast<lua_Integer>(lua_rawlen(L, value));
      if (count == 0) {
        lua_pushnil(L);
        if (lua_next(L, value) != 0) {
          luaL_error(L,
                     "live.task: params.%s: expected a list of numbers or texts, or a "
                     "position {x = , y = , z = }, found a table with other keys",
                     id);
        }
      }
      lua_rawgeti(L, value, 1);
      const int first_type = lua_type(L, -1);
      // An element that is a table sets the tuple: each must hold as many numbers.
      lua_Integer tuple = 0;
      if (first_type == LUA_TTABLE) {
        tuple = is_vector(L, -1) ? 3 : static_cast<lua_Integer>(lua_rawlen(L, -1));
      }
      lua_pop(L, 1);
      param.type = first_type == LUA_TSTRING ? LIVE_PARAM_STRING_LIST : LIVE_PARAM_FLOAT_ARRAY;
      if (count > 0 && first_type != LUA_TSTRING && first_type != LUA_TNUMBER &&
          first_type != LUA_TTABLE) {
        lua_rawgeti(L, value, 1);
        luaL_error(L,
                   "live.task: params.%s[1]: expected a number, a text or a table of numbers, "
                   "found %s",
                   id, found(L, -1));
      }
      for (lua_Integer i = 1; i <= count; ++i) {
        lua_rawgeti(L, value, i);
        const int element = lua_gettop(L);
        if (first_type == LUA_TSTRING) {
          if (lua_type(L, element) != LUA_TSTRING) {
            luaL_error(L, "live.task: params.%s[%I]: expected a text like entry 1, found %s", id, i,
                       found(L, element));
          }
          push(L, state.texts, lua_tostring(L, element));
        } else if (first_type == LUA_TNUMBER) {
          if (lua_type(L, element) != LUA_TNUMBER) {
            luaL_error(L, "live.task: params.%s[%I]: expected a number like entry 1, found %s", id,
                       i, found(L, element));
          }
          push(L, state.numbers, lua_tonumber(L, element));
        } else {
          if (lua_type(L, element) != LUA_TTABLE) {
            luaL_error(L,
                       "live.task: params.%s[%I]: expected a table of %I numbers like entry 1, "
                       "found %s",
                       id, i, tuple, found(L, element));
          }
          if (is_vector(L, element) && tuple == 3) {
            push_vector_numbers(L, state, element);
          } else {
            if (static_cast<lua_Integer>(lua_rawlen(L, element)) != tuple) {
              luaL_error(L, "live.task: params.%s[%I]: expected %I numbers like entry 1, found %I",
                         id, i, tuple, static_cast<lua_Integer>(lua_rawlen(L, element)));
            }
            for (lua_Integer k = 1; k <= tuple; ++k) {
              if (lua_rawgeti(L, element, k) != LUA_TNUMBER) {
                luaL_error(L, "live.task: params.%s[%I][%I]: expected a number, found %s", id, i, k,
                           found(L, -1));
              }
              push(L, state.numbers, lua_tonumber(L, -1));
              lua_pop(L, 1);
            }
          }
        }
        lua_settop(L, element - 1);
      }
      param.number_count = state.numbers.size() - param.first_number;
      param.text_count = state.texts.size() - param.first_text;
      break;
    }
    default:
      luaL_error(L,
                 "live.task: params.%s: expected a boolean, a number, a text or a table, "
                 "found %s",
                 id, a_type(L, value));
  }
  push(L, state.params, param);
}

void read_bones(lua_State* L, State& state, int anchors, int value) {
  if (lua_type(L, value) == LUA_TSTRING) {
    push(L, state.bones, lua_tostring(L, value));
    return;
  }
  if (lua_type(L, value) != LUA_TTABLE) {
    luaL_error(L, "live.task: bones: expected a table of bone or group names, found %s",
               found(L, value));
  }
  anchor(L, anchors, value);
  const lua_Integer count = static_cast<lua_Integer>(lua_rawlen(L, value));
  for (lua_Integer i = 1; i <= count; ++i) {
    if (lua_rawgeti(L, value, i) != LUA_TSTRING) {
      luaL_error(L, "live.task: bones[%I]: expected a bone or group name, found %s", i,
                 found(L, -1));
    }
    push(L, state.bones, lua_tostring(L, -1));
    lua_pop(L, 1);
  }
}

void read_weight(lua_State* L, State& state, int anchors, int value, live_weight_function& weight) {
  static constexpr const char* kShapes[] = {"constant", "rise", "ease_in", "bell", "keys"};
  auto shape_of = [&](int index) {
    const char* name = lua_tostring(L, index);
    for (uint32_t i = 0; i < 5; ++i) {
      if (std::strcmp(name, kShapes[i]) == 0) return i;
    }
    luaL_error(L,
               "live.task: weight.shape: expected constant, rise, ease_in, bell or keys, "
               "found \"%s\"",
               name);
    return 0u;
  };
  switch (lua_type(L, value)) {
    case LUA_TNUMBER:
      weight.shape = LIVE_WEIGHT_CONSTANT;
      weight.value = checked_number(L, value, "weight", false);
      return;
    case LUA_TSTRING:
      weight.shape = shape_of(value);
      return;
    case LUA_TTABLE:
      break;
    default:
      luaL_error(L, "live.task: weight: expected a number, a shape name or a table, found %s",
                 found(L, value));
  }
  anchor(L, anchors, value);
  lua_pushnil(L);
  while (lua_next(L, value) != 0) {
    const int field = lua_gettop(L);
    const char* key = lua_type(L, field - 1) == LUA_TSTRING ? lua_tostring(L, field - 1) : "";
    if (std::strcmp(key, "shape") == 0) {
      checked_text(L, field, "weight.shape");
      weight.shape = shape_of(field);
    } else if (std::strcmp(key, "value") == 0) {
      weight.value = checked_number(L, field, "weight.value", false);
    } else if (std::strcmp(key, "keys") == 0) {
      if (lua_type(L, field) != LUA_TTABLE) {
        luaL_error(L, "live.task: weight.keys: expected a table of {u, weight} pairs, found %s",
                   found(L, field));
      }
      const lua_Integer count = static_cast<lua_Integer>(lua_rawlen(L, field));
      for (lua_Integer i = 1; i <= count; ++i) {
        if (lua_rawgeti(L, field, i) != LUA_TTABLE || lua_rawlen(L, -1) != 2) {
          luaL_error(L, "live.task: weight.keys[%I]: expected a pair {u, weight}, found %s", i,
                     found(L, -1));
        }
        for (lua_Integer k = 1; k <= 2; ++k) {
          if (lua_rawgeti(L, -1 - (k - 1), k) != LUA_TNUMBER) {
            luaL_error(L, "live.task: weight.keys[%I][%I]: expected a number, found %s", i, k,
                       found(L, -1));
          }
          push(L, state.weight_keys, lua_tonumber(L, -1));
        }
        lua_settop(L, field);
      }
    } else {
      luaL_error(L, "live.task: weight: expected the fields shape, value and keys, found %s",
                 lua_type(L, field - 1) == LUA_TSTRING
                     ? lua_pushfstring(L, "'%s'", key)
                     : lua_pushfstring(L, "a %s key", luaL_typename(L, field - 1)));
    }
    lua_settop(L, field - 1);
  }
  if (weight.shape == LIVE_WEIGHT_KEYS && state.weight_keys.empty()) {
    luaL_error(L, "live.task: weight.keys: expected keys for the shape keys, found none");
  }
}

bool in_phase(lua_State* L, State::Phase phase, const char* what) {
  const State& state = state_of(L);
  if (state.phase == phase) return true;
  luaL_error(L,
             phase == State::Phase::ordering
                 ? "%s: may be called only while an order runs, not while the script loads"
                 : "%s: may be called only while the script loads, not while an order runs",
             what);
  return false;
}

// ---- The live module ----------------------------------------------------------------------

// live.order(pattern, function)
int live_order(lua_State* L) {
  State& state = state_of(L);
  in_phase(L, State::Phase::loading, "live.order");
  size_t length = 0;
  const char* pattern = luaL_checklstring(L, 1, &length);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  int script = -1, line = 0;
  caller_place(L, script, line);
  // The pattern's tokens, or what is wrong with it, made in C++; the error is raised after.
  bool bad = false;
  guarded(L, [&] {
    State::Order order;
    order.pattern = normalize_text(std::string_view(pattern, length));
    const std::string problem = parse_pattern(order.pattern, order.tokens);
    if (!problem.empty()) {
      order.pattern = problem;  // carried out to the Lua error below
      bad = true;
    }
    order.script = state.loading_script;
    order.line = line;
    state.pending.push_back(std::move(order));
  });
  if (bad) {
    lua_pushstring(L, state.pending.back().pattern.c_str());
    state.pending.pop_back();
    return luaL_error(L, "live.order: %s", lua_tostring(L, -1));
  }
  lua_pushvalue(L, 2);
  const int ref = luaL_ref(L, LUA_REGISTRYINDEX);
  state.pending.back().function_ref = ref;
  return 0;
}

// live.task{...}: asks the host for a task; returns its name.
int live_task(lua_State* L) {
  State& state = state_of(L);
  in_phase(L, State::Phase::ordering, "live.task");
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_settop(L, 1);
  lua_newtable(L);  // 2: the anchors
  const int anchors = 2;
  state.bones.clear();
  state.params.clear();
  state.numbers.clear();
  state.texts.clear();
  state.values.clear();
  state.weight_keys.clear();

  live_task_request request{};
  request.end = HUGE_VAL;
  request.priority = LIVE_PRIORITY_LOW;
  request.weight = live_weight_function{LIVE_WEIGHT_CONSTANT, 1.0, nullptr, 0};
  bool has_bones = false;
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    const int value = lua_gettop(L);
    if (lua_type(L, value - 1) != LUA_TSTRING) {
      luaL_error(L, "live.task: expected the fields %s, found a %s key", kTaskFields,
                 luaL_typename(L, value - 1));
    }
    const char* key = lua_tostring(L, value - 1);
    if (std::strcmp(key, "name") == 0) {
      request.id = checked_text(L, value, "name");
    } else if (std::strcmp(key, "mcm") == 0) {
      request.mcm = checked_text(L, value, "mcm");
    } else if (std::strcmp(key, "character") == 0) {
      request.character = checked_text(L, value, "character");
    } else if (std::strcmp(key, "bones") == 0) {
      read_bones(L, state, anchors, value);
      has_bones = true;
    } else if (std::strcmp(key, "start") == 0) {
      request.start = checked_number(L, value, "start", false);
    } else if (std::strcmp(key, "end") == 0) {
      if (lua_type(L, value) == LUA_TSTRING && std::strcmp(lua_tostring(L, value), "open") == 0) {
        request.end = HUGE_VAL;
      } else {
        request.end = checked_number(L, value, "end", true);
        if (request.end < 0 && std::isinf(request.end)) {
          luaL_error(L, "live.task: end: expected a number or \"open\", found -inf");
        }
      }
    } else if (std::strcmp(key, "after") == 0) {
      request.after = checked_text(L, value, "after");
    } else if (std::strcmp(key, "priority") == 0) {
      const char* name = checked_text(L, value, "priority");
      if (std::strcmp(name, "low") == 0) {
        request.priority = LIVE_PRIORITY_LOW;
      } else if (std::strcmp(name, "medium") == 0) {
        request.priority = LIVE_PRIORITY_MEDIUM;
      } else if (std::strcmp(name, "high") == 0) {
        request.priority = LIVE_PRIORITY_HIGH;
      } else {
        luaL_error(L, "live.task: priority: expected low, medium or high, found \"%s\"", name);
      }
    } else if (std::strcmp(key, "weight") == 0) {
      read_weight(L, state, anchors, value, request.weight);
    } else if (std::strcmp(key, "fade_in") == 0) {
      request.fade_in = checked_number(L, value, "fade_in", false);
    } else if (std::strcmp(key, "fade_out") == 0) {
      request.fade_out = checked_number(L, value, "fade_out", false);
    } else if (std::strcmp(key, "params") == 0) {
      if (lua_type(L, value) != LUA_TTABLE) {
        luaL_error(L, "live.task: params: expected a table of parameter values, found %s",
                   found(L, value));
      }
      anchor(L, anchors, value);
      lua_pushnil(L);
      while (lua_next(L, value) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING) {
          luaL_error(L, "live.task: params: expected parameter ids as keys, found a %s key",
                     luaL_typename(L, -2));
        }
        const int param_value = lua_gettop(L);
        read_param(L, state, anchors, lua_tostring(L, -2));
        lua_settop(L, param_value - 1);
      }
    } else {
      luaL_error(L, "live.task: expected the fields %s, found '%s'", kTaskFields, key);
    }
    lua_settop(L, value - 1);
  }
  if (request.mcm == nullptr) luaL_error(L, "live.task: mcm: expected an MCM id, found nil");
  if (!has_bones) luaL_error(L, "live.task: bones: expected bone or group names, found nil");

  // The C views, made once every scratch vector has stopped growing.
  guarded(L, [&] {
    for (const State::ParamScratch& param : state.params) {
      live_param_value value{};
      value.id = param.id;
      value.type = param.type;
      value.number = param.number;
      value.text = param.text;
      value.numbers = param.number_count > 0 ? state.numbers.data() + param.first_number : nullptr;
      value.number_count = static_cast<uint32_t>(param.number_count);
      value.texts = param.text_count > 0 ? state.texts.data() + param.first_text : nullptr;
      value.text_count = static_cast<uint32_t>(param.text_count);
      state.values.push_back(value);
    }
  });
  const live_param_set params{static_cast<uint32_t>(state.values.size()), state.values.data()};
  request.params = &params;
  request.bones = state.bones.data();
  request.bone_count = static_cast<uint32_t>(state.bones.size());
  if (!state.weight_keys.empty()) {
    request.weight.keys = state.weight_keys.data();
    request.weight.key_count = static_cast<uint32_t>(state.weight_keys.size() / 2);
  }
  if (state.tasks == nullptr || state.tasks->add_task == nullptr) {
    return luaL_error(L, "live.task: the host gave no task sink");
  }
  state.sink_error = live_error{};
  const live_status status = state.tasks->add_task(state.tasks, &request, &state.sink_error);
  if (status != LIVE_OK) {
    state.sink_error.message[LIVE_ERROR_MESSAGE_CAPACITY - 1] = '\0';
    state.sink_error.param[LIVE_ERROR_PARAM_CAPACITY - 1] = '\0';
    const char* message = state.sink_error.message[0] != '\0'
                              ? state.sink_error.message
                              : lua_pushfstring(L, "refused with status %d", status);
    if (state.sink_error.param[0] != '\0' &&
        std::strstr(message, state.sink_error.param) == nullptr) {
      return luaL_error(L, "live.task: params.%s: %s", state.sink_error.param, message);
    }
    return luaL_error(L, "live.task: %s", message);
  }
  if (request.id != nullptr) {
    lua_pushstring(L, request.id);
  } else {
    lua_pushnil(L);
  }
  return 1;
}

// live.kill(name, at): kills a task of this order (or any task id) at `at` seconds from now.
int live_kill(lua_State* L) {
  State& state = state_of(L);
  in_phase(L, State::Phase::ordering, "live.kill");
  const char* name = luaL_checkstring(L, 1);
  const double at = luaL_optnumber(L, 2, 0.0);
  if (!std::isfinite(at)) return luaL_error(L, "live.kill: at: expected a finite time");
  if (state.tasks == nullptr || state.tasks->kill_task == nullptr) {
    return luaL_error(L, "live.kill: the host gave no task sink");
  }
  state.sink_error = live_error{};
  if (state.tasks->kill_task(state.tasks, name, at, &state.sink_error) != LIVE_OK) {
    state.sink_error.message[LIVE_ERROR_MESSAGE_CAPACITY - 1] = '\0';
    return luaL_error(L, "live.kill('%s'): %s", name, state.sink_error.message);
  }
  return 0;
}

void set_number(lua_State* L, const char* key, double value) {
  lua_pushnumber(L, value);
  lua_setfield(L, -2, key);
}

void push_vec3(lua_State* L, const live_vec3& v) {
  lua_createtable(L, 0, 3);
  set_number(L, "x", v.x);
  set_number(L, "y", v.y);
  set_number(L, "z", v.z);
}

using live::sdk::shape_name;

void push_object(lua_State* L, const live_scene_object& object) {
  lua_createtable(L, 0, 6);
  lua_pushstring(L, object.name != nullptr ? object.name : "");
  lua_setfield(L, -2, "name");
  lua_pushstring(L, shape_name(object.shape));
  lua_setfield(L, -2, "shape");
  push_vec3(L, object.size);
  lua_setfield(L, -2, "size");
  push_vec3(L, object.position);
  lua_setfield(L, -2, "position");
  lua_createtable(L, 0, 4);
  set_number(L, "r", object.color[0]);
  set_number(L, "g", object.color[1]);
  set_number(L, "b", object.color[2]);
  set_number(L, "a", object.color[3]);
  lua_setfield(L, -2, "color");
  lua_createtable(L, 0, 4);
  set_number(L, "x", object.rotation.x);
  set_number(L, "y", object.rotation.y);
  set_number(L, "z", object.rotation.z);
  set_number(L, "w", object.rotation.w);
  lua_setfield(L, -2, "rotation");
}

// The scene object of this name (compared normalised, so "Red Box" is "red box").
bool find_scene_object(const live_host* host, const char* name, size_t length,
                       live_scene_object& out) {
  if (host == nullptr) return false;
  if (host->find_object != nullptr && name[length] == '\0' &&
      host->find_object(host, name, &out) == LIVE_OK) {
    return true;
  }
  if (host->object_count == nullptr || host->get_object == nullptr) return false;
  const uint32_t count = host->object_count(host);
  for (uint32_t i = 0; i < count; ++i) {
    live_scene_object object{};
    if (host->get_object(host, i, &object) != LIVE_OK || object.name == nullptr) continue;
    if (same_name(name, length, object.name, std::strlen(object.name))) {
      out = object;
      return true;
    }
  }
  return false;
}

// Pushes "stand, red box, chair": the scene's objects, for a message.
const char* push_object_names(lua_State* L, const live_host* host) {
  luaL_Buffer buffer;
  luaL_buffinit(L, &buffer);
  const uint32_t count =
      host != nullptr && host->object_count != nullptr ? host->object_count(host) : 0;
  for (uint32_t i = 0; i < count; ++i) {
    live_scene_object object{};
    if (host->get_object == nullptr || host->get_object(host, i, &object) != LIVE_OK) continue;
    if (i > 0) luaL_addstring(&buffer, ", ");
    luaL_addstring(&buffer, object.name != nullptr ? object.name : "");
  }
  if (count == 0) luaL_addstring(&buffer, "none");
  luaL_pushresult(&buffer);
  return lua_tostring(L, -1);
}

// live.object(name)
int live_object(lua_State* L) {
  const State& state = state_of(L);
  size_t length = 0;
  const char* name = luaL_checklstring(L, 1, &length);
  live_scene_object object{};
  if (!find_scene_object(state.host, name, length, object)) {
    return luaL_error(L, "live.object: expected an object of the scene (%s), found \"%s\"",
                      push_object_names(L, state.host), name);
  }
  push_object(L, object);
  return 1;
}

// live.objects(): the names of the scene's objects.
int live_objects(lua_State* L) {
  const State& state = state_of(L);
  const live_host* host = state.host;
  const uint32_t count =
      host != nullptr && host->object_count != nullptr ? host->object_count(host) : 0;
  lua_createtable(L, static_cast<int>(std::min<uint32_t>(count, 1024)), 0);
  lua_Integer index = 0;
  for (uint32_t i = 0; i < count; ++i) {
    live_scene_object object{};
    if (host->get_object == nullptr || host->get_object(host, i, &object) != LIVE_OK) continue;
    lua_pushstring(L, object.name != nullptr ? object.name : "");
    lua_rawseti(L, -2, ++index);
  }
  return 1;
}

const live_host_scene& scene_or_error(lua_State* L, const char* what) {
  const live_host_scene* scene = state_of(L).scene();
  if (scene == nullptr || scene->get_character == nullptr || scene->get_clip_summary == nullptr) {
    luaL_error(L, "%s: the host offers no scene extension (%s)", what, LIVE_HOST_SCENE_ID);
  }
  return *scene;
}

// The character an optional name argument at `index` names: its index; the first by default.
uint32_t character_index(lua_State* L, const live_host_scene& scene, int index, const char* what) {
  const State& state = state_of(L);
  if (lua_isnoneornil(L, index)) {
    if (scene.character_count == nullptr || scene.character_count(state.host) == 0) {
      luaL_error(L, "%s: the scene has no character", what);
    }
    return 0;
  }
  const char* name = luaL_checkstring(L, index);
  uint32_t found_index = 0;
  if (scene.find_character == nullptr ||
      scene.find_character(state.host, name, &found_index) != LIVE_OK) {
    luaL_error(L, "%s: expected a character of the scene, found \"%s\"", what, name);
  }
  return found_index;
}

// live.character([name])
int live_character(lua_State* L) {
  const State& state = state_of(L);
  const live_host_scene& scene = scene_or_error(L, "live.character");
  const uint32_t index = character_index(L, scene, 1, "live.character");
  live_scene_character character{};
  if (scene.get_character(state.host, index, &character) != LIVE_OK) {
    return luaL_error(L, "live.character: the host has no character %d", static_cast<int>(index));
  }
  lua_createtable(L, 0, 4);
  lua_pushstring(L, character.name != nullptr ? character.name : "");
  lua_setfield(L, -2, "name");
  push_vec3(L, character.position);
  lua_setfield(L, -2, "position");
  set_number(L, "heading", character.heading_deg);
  set_number(L, "root_height", character.root_height);
  return 1;
}

// live.clip(name [, character])
int live_clip(lua_State* L) {
  const State& state = state_of(L);
  const char* name = luaL_checkstring(L, 1);
  const live_host_scene& scene = scene_or_error(L, "live.clip");
  const uint32_t index = character_index(L, scene, 2, "live.clip");
  live_clip_summary clip{};
  if (scene.get_clip_summary(state.host, index, name, &clip) != LIVE_OK) {
    live_scene_character character{};
    scene.get_character(state.host, index, &character);
    return luaL_error(L, "live.clip: expected a clip of character '%s', found \"%s\"",
                      character.name != nullptr ? character.name : "", name);
  }
  lua_createtable(L, 0, 3);
  lua_pushstring(L, name);
  lua_setfield(L, -2, "name");
  set_number(L, "duration", clip.duration);
  push_vec3(L, clip.root_displacement);
  lua_setfield(L, -2, "root_displacement");
  return 1;
}

int live_message(lua_State* L, uint32_t level) {
  luaL_tolstring(L, 1, nullptr);
  report_here(L, level, lua_tostring(L, -1));
  return 0;
}
int live_info(lua_State* L) {
  return live_message(L, LIVE_LOG_INFO);
}
int live_warn(lua_State* L) {
  return live_message(L, LIVE_LOG_WARNING);
}
// live.error(message): stops the order, which fails with this message at this line.
int live_error_function(lua_State* L) {
  luaL_tolstring(L, 1, nullptr);
  luaL_where(L, 1);
  lua_insert(L, -2);
  lua_concat(L, 2);
  return lua_error(L);
}

// live.atan2(y, x): in degrees, as docs/orders.md computes it.
int live_atan2(lua_State* L) {
  const double y = luaL_checknumber(L, 1);
  const double x = luaL_checknumber(L, 2);
  lua_pushnumber(L, std::atan2(y, x) * kDegreesPerRadian);
  return 1;
}

// ---- Setting up the state -----------------------------------------------------------------

// Replaces field `name` of the table at the top with a C closure over its current value.
void wrap_field(lua_State* L, const char* name, lua_CFunction wrapper) {
  lua_getfield(L, -1, name);
  lua_pushcclosure(L, wrapper, 1);
  lua_setfield(L, -2, name);
}

void set_function(lua_State* L, const char* name, lua_CFunction function) {
  lua_pushcfunction(L, function);
  lua_setfield(L, -2, name);
}

// Opens the safe libraries, makes them safe, and keeps the sandbox's globals as a template.
int protected_setup(lua_State* L) {
  State& state = state_of(L);
  // Only these libraries are opened: io, os, package and debug do not exist in the state.
  luaL_requiref(L, LUA_GNAME, luaopen_base, 0);
  const int base = lua_gettop(L);
  luaL_requiref(L, LUA_STRLIBNAME, luaopen_string, 0);
  const int string = lua_gettop(L);
  luaL_requiref(L, LUA_TABLIBNAME, luaopen_table, 0);
  const int table = lua_gettop(L);
  luaL_requiref(L, LUA_MATHLIBNAME, luaopen_math, 0);
  const int math = lua_gettop(L);
  luaL_requiref(L, LUA_UTF8LIBNAME, luaopen_utf8, 0);
  const int utf8 = lua_gettop(L);

  // The string library serves every string's methods ("x"):rep(...) through the strings'
  // metatable, so it is changed in place: no dump (bytecode), patterns and rep charged.
  lua_pushvalue(L, string);
  lua_pushnil(L);
  lua_setfield(L, -2, "dump");
  wrap_field(L, "find", guarded_find);
  wrap_field(L, "match", guarded_match);
  wrap_field(L, "gmatch", guarded_gmatch);
  wrap_field(L, "gsub", guarded_gsub);
  wrap_field(L, "rep", guarded_rep);
  lua_pop(L, 1);
  // getmetatable("") answers false: the strings' metatable (and through it the string library
  // every script shares) is out of reach.
  lua_pushliteral(L, "");
  lua_getmetatable(L, -1);
  lua_pushboolean(L, 0);
  lua_setfield(L, -2, "__metatable");
  lua_pop(L, 2);

  lua_pushvalue(L, table);
  set_function(L, "insert", sandbox_insert);
  set_function(L, "remove", sandbox_remove);
  wrap_field(L, "move", guarded_move);
  wrap_field(L, "concat", guarded_concat);
  wrap_field(L, "sort", guarded_sort);
  lua_pop(L, 1);

  // The template: what each script's _ENV starts as (tables in it are copied per script).
  lua_newtable(L);
  const int globals = lua_gettop(L);
  for (const char* name :
       {"assert", "error", "ipairs", "next", "pairs", "select", "tonumber", "tostring", "type",
        "rawequal", "rawget", "rawlen", "rawset", "getmetatable", "_VERSION"}) {
    lua_getfield(L, base, name);
    lua_setfield(L, globals, name);
  }
  lua_getfield(L, base, "setmetatable");
  lua_pushcclosure(L, sandbox_setmetatable, 1);
  lua_setfield(L, globals, "setmetatable");
  set_function(L, "pcall", sandbox_pcall);
  set_function(L, "xpcall", sandbox_xpcall);
  set_function(L, "print", sandbox_print);
  lua_pushvalue(L, string);
  lua_setfield(L, globals, "string");
  lua_pushvalue(L, table);
  lua_setfield(L, globals, "table");
  lua_pushvalue(L, math);
  lua_setfield(L, globals, "math");
  lua_pushvalue(L, utf8);
  lua_setfield(L, globals, "utf8");

  static constexpr luaL_Reg kLive[] = {{"order", live_order},   {"task", live_task},
                                       {"kill", live_kill},     {"character", live_character},
                                       {"object", live_object}, {"objects", live_objects},
                                       {"clip", live_clip},     {"info", live_info},
                                       {"warn", live_warn},     {"error", live_error_function},
                                       {"atan2", live_atan2},   {nullptr, nullptr}};
  luaL_newlib(L, kLive);
  lua_setfield(L, globals, "live");
  lua_pushvalue(L, globals);
  state.template_ref = luaL_ref(L, LUA_REGISTRYINDEX);
  return 0;
}

// A fresh _ENV from the template: its own copies of the library tables, so that what one script
// changes in `string` or `live` no other script sees.
void push_environment(lua_State* L, const State& state) {
  lua_rawgeti(L, LUA_REGISTRYINDEX, state.template_ref);
  const int source = lua_gettop(L);
  lua_newtable(L);
  const int environment = lua_gettop(L);
  lua_pushnil(L);
  while (lua_next(L, source) != 0) {
    if (lua_type(L, -1) == LUA_TTABLE) {
      const int library = lua_gettop(L);
      lua_newtable(L);
      lua_pushnil(L);
      while (lua_next(L, library) != 0) {
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
      }
      lua_replace(L, library);
    }
    lua_pushvalue(L, -2);
    lua_insert(L, -2);
    lua_rawset(L, environment);
  }
  lua_pushvalue(L, environment);
  lua_setfield(L, environment, "_G");
  lua_remove(L, source);
}

// ---- Loading a script ---------------------------------------------------------------------

struct LoadJob {
  int load_status = LUA_OK;
  const char* chunk_name = nullptr;
  const char* source = nullptr;
  size_t length = 0;
  size_t delivered = 0;
  bool syntax_error = false;
};

// One byte at a time, so that the bytes read when a syntax error stops the lexer say where the
// error is (Lua's messages give the line only).
const char* read_one_byte(lua_State*, void* data, size_t* size) {
  LoadJob& job = *static_cast<LoadJob*>(data);
  if (job.delivered >= job.length) {
    *size = 0;
    return nullptr;
  }
  *size = 1;
  return job.source + job.delivered++;
}

int protected_load(lua_State* L) {
  LoadJob& job = *static_cast<LoadJob*>(lua_touserdata(L, 1));
  const State& state = state_of(L);
  // Text only: a precompiled chunk could break the VM's invariants.
  job.load_status = lua_load(L, read_one_byte, &job, job.chunk_name, "t");
  if (job.load_status == LUA_ERRMEM) return lua_error(L);
  if (job.load_status != LUA_OK) {
    job.syntax_error = true;
    return 1;  // the message
  }
  push_environment(L, state);
  if (lua_setupvalue(L, -2, 1) == nullptr) lua_pop(L, 1);
  lua_call(L, 0, 0);
  return 0;
}

// ---- Running an order ---------------------------------------------------------------------

struct OrderJob {
  const State::Order* order = nullptr;
};

int protected_order(lua_State* L) {
  const OrderJob& job = *static_cast<const OrderJob*>(lua_touserdata(L, 1));
  const State& state = state_of(L);
  lua_rawgeti(L, LUA_REGISTRYINDEX, job.order->function_ref);
  lua_createtable(L, 0, 4);
  lua_pushlstring(L, state.order_text.data(), state.order_text.size());
  lua_setfield(L, -2, "order");
  lua_pushlstring(L, state.written_text.data(), state.written_text.size());
  lua_setfield(L, -2, "text");
  lua_pushnumber(L, state.now);
  lua_setfield(L, -2, "now");
  for (const auto& [placeholder, object_name] : state.bindings) {
    live_scene_object object{};
    if (!find_scene_object(state.host, object_name.c_str(), object_name.size(), object)) {
      return luaL_error(L, "the object '%s' left the scene", object_name.c_str());
    }
    push_object(L, object);
    lua_setfield(L, -2, placeholder.c_str());
  }
  lua_call(L, 1, 0);
  return 0;
}

// ---- Matching an order against the patterns -----------------------------------------------

struct Match {
  bool full = false;    // every placeholder named an object of the scene
  std::string missing;  // else the first name the scene lacks ("teapot")
  std::vector<std::pair<std::string, std::string>> bindings;  // placeholder, object name
};

std::string joined(const std::vector<std::string>& words, size_t begin, size_t end) {
  std::string text;
  for (size_t i = begin; i < end; ++i) {
    if (i > begin) text += ' ';
    text += words[i];
  }
  return text;
}

// The scene's name of the object a placeholder's words name, "the " allowed before it.
std::optional<std::string> resolve_object(const live_host* host, const std::string& words) {
  live_scene_object object{};
  if (find_scene_object(host, words.c_str(), words.size(), object)) return std::string(object.name);
  if (words.rfind("the ", 0) == 0 &&
      find_scene_object(host, words.c_str() + 4, words.size() - 4, object)) {
    return std::string(object.name);
  }
  return std::nullopt;
}

// Tries the tokens from `token` against the words from `word`; with `objects`, a placeholder
// takes only words that name a scene object, else any words (the shape of the order).
bool match_tokens(const live_host* host, const std::vector<PatternToken>& tokens, size_t token,
                  const std::vector<std::string>& words, size_t word, bool objects,
                  std::vector<std::pair<std::string, std::string>>& bindings) {
  if (token == tokens.size()) return word == words.size();
  const PatternToken& t = tokens[token];
  if (!t.placeholder) {
    return word < words.size() && words[word] == t.text &&
           match_tokens(host, tokens, token + 1, words, word + 1, objects, bindings);
  }
  const size_t first_end = token + 1 == tokens.size() ? words.size() : word + 1;
  for (size_t end = first_end; end <= words.size() && end > word; ++end) {
    const std::string text = joined(words, word, end);
    std::string name = text;
    if (objects) {
      const std::optional<std::string> object = resolve_object(host, text);
      if (!object) continue;
      name = *object;
    }
    bindings.emplace_back(t.text, name);
    if (match_tokens(host, tokens, token + 1, words, end, objects, bindings)) return true;
    bindings.pop_back();
  }
  return false;
}

std::optional<Match> match_order(const live_host* host, const std::vector<PatternToken>& tokens,
                                 const std::vector<std::string>& words) {
  Match match;
  if (match_tokens(host, tokens, 0, words, 0, true, match.bindings)) {
    match.full = true;
    return match;
  }
  std::vector<std::pair<std::string, std::string>> shape;
  if (!match_tokens(host, tokens, 0, words, 0, false, shape)) return std::nullopt;
  for (const auto& binding : shape) {
    if (resolve_object(host, binding.second)) continue;
    match.missing =
        binding.second.rfind("the ", 0) == 0 ? binding.second.substr(4) : binding.second;
    match.bindings = shape;
    return match;
  }
  return std::nullopt;
}

std::string size_text(size_t bytes) {
  if (bytes % (size_t{1} << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// Which bound a memory error met: the operation's own, or the whole state's.
std::string memory_message(const State& s, const std::string& what) {
  if (s.ceiling < s.settings.memory_limit ||
      s.operation_base + s.settings.order_memory_limit == s.settings.memory_limit) {
    return what + " needs more than " + size_text(s.settings.order_memory_limit) + " of memory";
  }
  return what + " needs more memory than the " + size_text(s.settings.memory_limit) +
         " the unit may hold (its scripts kept " + std::to_string(s.operation_base >> 10) +
         " KiB before it began)";
}

}  // namespace

// ---- The unit -----------------------------------------------------------------------------

LuaUnit::LuaUnit(std::unique_ptr<State> state) : state_(std::move(state)) {}

LuaUnit::~LuaUnit() = default;

std::unique_ptr<LuaUnit> LuaUnit::create(const live_host* host, const LuaUnitSettings& settings,
                                         std::string& error) {
  auto state = std::make_unique<State>();
  state->host = host;
  state->settings = settings;
  state->ceiling = settings.memory_limit;
  state->L = lua_newstate(allocate, state.get());
  if (state->L == nullptr) {
    error = "the Lua state could not be made within " + size_text(settings.memory_limit);
    return nullptr;
  }
  lua_State* L = state->L;
  lua_atpanic(L, panic);
  lua_sethook(L, hook, LUA_MASKCOUNT | LUA_MASKCALL | LUA_MASKLINE, kHookInterval);
  lua_pushcfunction(L, protected_setup);
  if (lua_pcall(L, 0, 0, 0) != LUA_OK) {
    const char* message = lua_tostring(L, -1);
    error = std::string("the Lua libraries could not be opened: ") +
            (message != nullptr ? message : "out of memory");
    return nullptr;
  }
  return std::unique_ptr<LuaUnit>(new LuaUnit(std::move(state)));
}

size_t LuaUnit::memory_in_use() const {
  return state_->in_use;
}

uint32_t LuaUnit::order_count() const {
  return static_cast<uint32_t>(state_->orders.size());
}

const char* LuaUnit::get_order(uint32_t index) const {
  return index < state_->orders.size() ? state_->orders[index].pattern.c_str() : nullptr;
}

namespace {

live_status load_into(State& s, const char* file_name, const char* source, size_t length,
                      const live_diagnostic_sink* diagnostics) {
  lua_State* L = s.L;
  const std::string name = file_name != nullptr && file_name[0] != '\0' ? file_name : "<script>";
  // A byte-order mark is not Lua; columns on the first line count from after it.
  if (length >= 3 && std::memcmp(source, "\xEF\xBB\xBF", 3) == 0) {
    source += 3;
    length -= 3;
  }
  int script = -1;
  for (size_t i = 0; i < s.scripts.size(); ++i) {
    if (s.scripts[i].name == name) script = static_cast<int>(i);
  }
  const bool new_script = script < 0;
  if (new_script) {
    s.scripts.push_back(State::Script{name, "=" + name});
    script = static_cast<int>(s.scripts.size()) - 1;
  }
  s.diagnostics = diagnostics;
  s.begin(State::Phase::loading, "the script's top level");
  s.loading_script = script;
  s.pending.clear();

  auto fail = [&](uint32_t line, uint32_t column, const std::string& message) {
    s.report(LIVE_LOG_ERROR, script, static_cast<int>(line), column, message.c_str());
    for (const State::Order& order : s.pending)
      luaL_unref(L, LUA_REGISTRYINDEX, order.function_ref);
    s.pending.clear();
    s.end();
    if (new_script) s.scripts.pop_back();
    return LIVE_ERROR_FAILED;
  };

  if (length > 0 && source[0] == LUA_SIGNATURE[0]) {
    return fail(1, 1,
                "expected Lua source text, found a precompiled (binary) chunk; the unit "
                "loads scripts as text only");
  }

  LoadJob job;
  job.chunk_name = s.scripts[script].chunk_name.c_str();
  job.source = source;
  job.length = length;
  const int top = lua_gettop(L);
  lua_pushcfunction(L, message_handler);
  lua_pushcfunction(L, protected_load);
  lua_pushlightuserdata(L, &job);
  const int status = lua_pcall(L, 1, 1, top + 1);
  const std::string_view text(source, length);

  if (status == LUA_OK && job.syntax_error) {
    std::string message = lua_tostring(L, -1) != nullptr ? lua_tostring(L, -1) : "syntax error";
    lua_settop(L, top);
    // "name:12: unexpected symbol near 'x'": the line is the lexer's; the column is found from
    // what it had read.
    const std::string prefix = s.scripts[script].name.substr(0, LUA_IDSIZE - 1) + ":";
    if (message.rfind(prefix, 0) == 0) {
      const size_t colon = message.find(": ", prefix.size());
      if (colon != std::string::npos) message = message.substr(colon + 2);
    }
    const SourcePlace place = syntax_error_place(text, message, job.delivered);
    return fail(place.line, place.column, message);
  }
  if (status != LUA_OK || s.exhausted || s.memory_refused) {
    const char* raw = lua_tostring(L, -1);
    std::string message = raw != nullptr ? raw : "error";
    lua_settop(L, top);
    int line = s.error_line;
    if (status == LUA_ERRMEM || s.memory_refused || job.load_status == LUA_ERRMEM) {
      line = s.hook_line;
      message = memory_message(s, s.activity);
    } else if (status == LUA_ERRERR) {
      line = s.hook_line;
      message = "error while handling an error: " + message;
    }
    return fail(static_cast<uint32_t>(std::max(line, 0)), 0, message);
  }
  lua_settop(L, top);

  // The script's orders replace those it declared before.
  for (auto it = s.orders.begin(); it != s.orders.end();) {
    if (it->script == script) {
      luaL_unref(L, LUA_REGISTRYINDEX, it->function_ref);
      it = s.orders.erase(it);
    } else {
      ++it;
    }
  }
  for (State::Order& order : s.pending) {
    for (const State::Order& other : s.orders) {
      if (other.pattern == order.pattern) {
        const std::string message = "the pattern '" + order.pattern + "' is already declared at " +
                                    s.file_name(other.script) + ":" + std::to_string(other.line) +
                                    ", which is tried first: this one never runs";
        s.report(LIVE_LOG_WARNING, order.script, order.line, 0, message.c_str());
      }
    }
    s.orders.push_back(std::move(order));
  }
  if (s.pending.empty()) {
    s.report(LIVE_LOG_WARNING, script, 0, 0,
             "the script declares no order (live.order(pattern, function))");
  }
  s.pending.clear();
  s.end();
  return LIVE_OK;
}

live_status run_order(State& s, std::string_view text, std::string_view normalized, double now,
                      const live_task_sink* tasks, const live_diagnostic_sink* diagnostics) {
  lua_State* L = s.L;
  s.diagnostics = diagnostics;
  s.order_text = normalized;
  s.written_text = text;
  const std::vector<std::string> words = split_words(s.order_text);
  const State::Order* chosen = nullptr;
  for (const State::Order& candidate : s.orders) {
    const std::optional<Match> match = match_order(s.host, candidate.tokens, words);
    if (!match) continue;
    if (!match->full) {
      // "walk to the box and sit down" is two orders, which the host splits when no pattern
      // takes the whole.
      if (match->missing.find(" and ") != std::string::npos ||
          match->missing.find(", then ") != std::string::npos) {
        continue;
      }
      // The order's fault, not the script's: no script place, the scene's objects instead.
      const std::string message =
          live::sdk::unknown_object_message(match->missing, live::sdk::Host(s.host).object_names());
      s.report(LIVE_LOG_ERROR, -1, 0, 0, message.c_str());
      s.diagnostics = nullptr;
      return LIVE_ERROR_FAILED;
    }
    s.bindings = match->bindings;
    chosen = &candidate;
    break;
  }
  if (chosen == nullptr) {
    s.diagnostics = nullptr;
    return LIVE_ERROR_NOT_FOUND;
  }

  s.tasks = tasks;
  s.now = now;
  s.begin(State::Phase::ordering, "the order");
  OrderJob job;
  job.order = chosen;
  const int top = lua_gettop(L);
  lua_pushcfunction(L, message_handler);
  lua_pushcfunction(L, protected_order);
  lua_pushlightuserdata(L, &job);
  const int status = lua_pcall(L, 1, 0, top + 1);
  live_status result = LIVE_OK;
  if (status != LUA_OK || s.exhausted || s.memory_refused) {
    const char* raw = status != LUA_OK ? lua_tostring(L, -1) : nullptr;
    std::string message = raw != nullptr ? raw : "error";
    int line = s.error_line;
    int script = s.error_script;
    if (status == LUA_ERRMEM || s.memory_refused) {
      line = s.hook_line;
      script = s.hook_script;
      message = memory_message(s, "the order " + live::sdk::quote_for_message(s.order_text));
    } else if (status == LUA_ERRERR) {
      line = s.hook_line;
      script = s.hook_script;
      message = "error while handling an error: " + message;
    }
    if (script < 0) {
      script = chosen->script;
      if (line <= 0) line = chosen->line;
    }
    s.report(LIVE_LOG_ERROR, script, line, 0, message.c_str());
    result = LIVE_ERROR_FAILED;
  }
  lua_settop(L, top);
  s.bindings.clear();
  s.end();
  return result;
}

}  // namespace

// A C++ exception (no memory for a message, a vector) must not leave the unit mid-operation.
template <class Operation>
live_status without_exceptions(State& s, const live_diagnostic_sink* diagnostics,
                               Operation&& operation) {
  const char* what = "unknown exception";
  try {
    return operation();
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
  }
  lua_settop(s.L, 0);
  s.pending.clear();
  s.bindings.clear();
  s.diagnostics = diagnostics;
  const std::string message = std::string("internal error in the Lua unit: ") + what;
  s.report(LIVE_LOG_ERROR, -1, 0, 0, message.c_str());
  s.end();
  return LIVE_ERROR_INTERNAL;
}

live_status LuaUnit::load_script(const char* file_name, const char* source, size_t length,
                                 const live_diagnostic_sink* diagnostics) {
  if (source == nullptr && length > 0) return LIVE_ERROR_INVALID_ARGUMENT;
  if (source == nullptr) source = "";
  return without_exceptions(*state_, diagnostics, [&] {
    return load_into(*state_, file_name, source, length, diagnostics);
  });
}

live_status LuaUnit::handle_order(std::string_view text, std::string_view normalized, double now,
                                  const live_task_sink* tasks,
                                  const live_diagnostic_sink* diagnostics) {
  if (tasks == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  return without_exceptions(*state_, diagnostics, [&] {
    return run_order(*state_, text, normalized, now, tasks, diagnostics);
  });
}

live_status LuaUnit::handle_order(const char* order, double now, const live_task_sink* tasks,
                                  const live_diagnostic_sink* diagnostics) {
  if (order == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  return handle_order(order, normalize_text(order), now, tasks, diagnostics);
}

}  // namespace live::lua
