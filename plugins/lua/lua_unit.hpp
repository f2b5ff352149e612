// The Lua 5.4 decision unit, without its plugin boilerplate: a sandboxed Lua state that loads
// order libraries (scripts calling live.order) and runs one order at a time, sending the tasks
// its script asks for to a live_task_sink. The plugin (lua_plugin.cpp) wraps it in the C ABI of
// live/decision.h; the tests drive it directly.
//
// What a script may do is in README.md. The bounds: an order (and the top level of a script
// being loaded) runs at most `instruction_limit` steps (Lua VM instructions, function calls and
// the worst case of the C library loops it starts) and may grow the state's memory by at most
// `order_memory_limit` bytes; the whole state never holds more than `memory_limit` bytes. A
// script error of any kind (syntax, runtime, a bound) becomes one diagnostic with the script's
// file and line and leaves the unit usable for the next order.
//
// Threads: one thread at a time, like every decision unit.
#ifndef LIVE_LUA_UNIT_HPP
#define LIVE_LUA_UNIT_HPP

#include <live/decision.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace live::lua {

struct LuaUnitSettings {
  size_t memory_limit = size_t{64} << 20;        // bytes the whole state may hold
  size_t order_memory_limit = size_t{32} << 20;  // bytes one order or one load may add
  uint64_t instruction_limit = 10'000'000;       // steps one order or one load may run
};

class LuaUnit {
 public:
  // Null when the Lua state cannot be made (no memory); `error` then says why. `host` must stay
  // valid for the unit's life; it is read during load_script() and handle_order() only.
  static std::unique_ptr<LuaUnit> create(const live_host* host, const LuaUnitSettings& settings,
                                         std::string& error);
  ~LuaUnit();
  LuaUnit(const LuaUnit&) = delete;
  LuaUnit& operator=(const LuaUnit&) = delete;

  // As live_decision_unit::load_script. Loading a file name again replaces the orders it
  // declared; a load that fails changes nothing. `diagnostics` may be null.
  live_status load_script(const char* file_name, const char* source, size_t length,
                          const live_diagnostic_sink* diagnostics);

  // As live_decision_unit::handle_order: `text` is the order as written (a script reads it as
  // o.text), `normalized` its normalised form, which the patterns match (and a script reads as
  // o.order). LIVE_ERROR_NOT_FOUND (and no diagnostic) when no pattern matches, or when none
  // matches and the order holds " and " or ", then" (the host splits it); LIVE_ERROR_FAILED with an
  // error diagnostic when a pattern matches but names an object the scene lacks (the diagnostic
  // then has no script place: it lists the scene's objects), or when the script fails.
  live_status handle_order(std::string_view text, std::string_view normalized, double now,
                           const live_task_sink* tasks, const live_diagnostic_sink* diagnostics);
  // The same for an order given once, normalised here.
  live_status handle_order(const char* order, double now, const live_task_sink* tasks,
                           const live_diagnostic_sink* diagnostics);

  // The declared patterns, in the order they are tried. Valid until the next load_script().
  uint32_t order_count() const;
  const char* get_order(uint32_t index) const;

  // The bytes the Lua state holds now.
  size_t memory_in_use() const;

  struct State;

 private:
  explicit LuaUnit(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace live::lua

#endif  // LIVE_LUA_UNIT_HPP
