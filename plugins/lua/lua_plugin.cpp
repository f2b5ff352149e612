// The Lua decision unit as a LIVE plugin: the C ABI of live/decision.h over LuaUnit.
#include <live/live.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>

#include "lua_unit.hpp"

namespace {
namespace lua_plugin {

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.lua", "Lua", "LIVE", "1.0.0",
    "Order libraries in Lua 5.4, sandboxed: orders split into tasks by scripts."};

constexpr live_decision_descriptor kUnitDescriptor = {
    LIVE_ABI_VERSION_INIT,
    "lua",
    "Lua 5.4",
    "LIVE",
    "1.0.0",
    "Lua 5.4 scripts that declare orders (live.order) and ask for tasks (live.task), sandboxed: no "
    "files, processes or bytecode, bounded steps and memory per order.",
    "lua"};

bool initialised = false;

void set_error(live_error* error, const char* message) {
  if (error == nullptr) return;
  std::snprintf(error->message, sizeof error->message, "%s", message);
  error->param[0] = '\0';
}

struct Unit {
  live_decision_unit c_unit{};
  std::unique_ptr<live::lua::LuaUnit> lua;
};

live::lua::LuaUnit& lua_of(const live_decision_unit* unit) {
  return *static_cast<Unit*>(unit->unit_data)->lua;
}

void destroy(const live_decision_unit* unit) {
  if (unit != nullptr) delete static_cast<Unit*>(unit->unit_data);
}

const void* get_extension(const live_decision_unit*, const char*) {
  return nullptr;
}

live_status load_script(const live_decision_unit* unit, const char* file_name, const char* source,
                        size_t length, const live_diagnostic_sink* diagnostics) {
  if (unit == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  return lua_of(unit).load_script(file_name, source, length, diagnostics);
}

live_status handle_order(const live_decision_unit* unit, const char* order, double now,
                         const live_task_sink* tasks, const live_diagnostic_sink* diagnostics) {
  if (unit == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  return lua_of(unit).handle_order(order, now, tasks, diagnostics);
}

uint32_t order_count(const live_decision_unit* unit) {
  return unit == nullptr ? 0 : lua_of(unit).order_count();
}

const char* get_order(const live_decision_unit* unit, uint32_t index) {
  return unit == nullptr ? nullptr : lua_of(unit).get_order(index);
}

uint32_t factory_count(const live_decision_factory*) {
  return 1;
}

const live_decision_descriptor* factory_descriptor(const live_decision_factory*, uint32_t index) {
  return index == 0 ? &kUnitDescriptor : nullptr;
}

const live_decision_unit* factory_create(const live_decision_factory*, const live_host* host,
                                         const char* unit_id, live_error* error) {
  if (unit_id == nullptr || std::strcmp(unit_id, kUnitDescriptor.id) != 0) {
    const std::string message = std::string("this plugin has no decision unit '") +
                                (unit_id != nullptr ? unit_id : "(null)") + "' (it has: lua)";
    set_error(error, message.c_str());
    return nullptr;
  }
  try {
    auto unit = std::make_unique<Unit>();
    std::string why;
    unit->lua = live::lua::LuaUnit::create(host, live::lua::LuaUnitSettings{}, why);
    if (!unit->lua) {
      set_error(error, why.c_str());
      return nullptr;
    }
    unit->c_unit = live_decision_unit{&kUnitDescriptor, unit.get(),    &destroy,     &get_extension,
                                      &load_script,     &handle_order, &order_count, &get_order};
    return &unit.release()->c_unit;
  } catch (const std::exception& e) {
    set_error(error, e.what());
  } catch (...) {
    set_error(error, "unknown exception");
  }
  return nullptr;
}

constexpr live_decision_factory kFactory = {&factory_count, &factory_descriptor, &factory_create};

bool init(const char*) {
  initialised = true;
  return true;
}

void deinit() {
  initialised = false;
}

const void* get_factory(const char* factory_id) {
  if (!initialised || factory_id == nullptr) return nullptr;
  if (std::strcmp(factory_id, LIVE_DECISION_FACTORY_ID) == 0) return &kFactory;
  return nullptr;
}

}  // namespace lua_plugin
}  // namespace

LIVE_DEFINE_ENTRY = {LIVE_ABI_VERSION_INIT, &lua_plugin::kPluginDescriptor, &lua_plugin::init,
                     &lua_plugin::deinit, &lua_plugin::get_factory};
