// The Lua decision unit as a LIVE plugin: LuaUnit as a live::sdk::DecisionUnit. LuaUnit speaks
// the C sinks itself (a Lua error is a longjmp, which must not cross C++ frames that own
// objects), so the layer hands it the C side of its Tasks and Diagnostics.
#include <live/cpp/plugin.hpp>

#include <memory>
#include <stdexcept>
#include <string>

#include "lua_unit.hpp"

namespace {
namespace lua_plugin {

using live::sdk::Diagnostics;
using live::sdk::Outcome;

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.lua", "Lua", "LIVE", "1.0.0",
    "Order libraries in Lua 5.4, sandboxed: orders split into tasks by scripts."};

class LuaDecisionUnit final : public live::sdk::DecisionUnit {
 public:
  static const live_decision_descriptor& descriptor() {
    static constexpr live_decision_descriptor kDescriptor = live::sdk::decision_descriptor(
        "lua", "Lua 5.4", "LIVE", "1.0.0",
        "Lua 5.4 scripts that declare orders (live.order) and ask for tasks (live.task), "
        "sandboxed: no files, processes or bytecode, bounded steps and memory per order.",
        "lua");
    return kDescriptor;
  }

  // Throws when the Lua state cannot be made: the layer gives the host the reason.
  explicit LuaDecisionUnit(const live::sdk::Host& host) {
    std::string why;
    lua_ = live::lua::LuaUnit::create(host.c_host(), live::lua::LuaUnitSettings{}, why);
    if (!lua_) throw std::runtime_error(why);
  }

  Outcome load_script(const live::sdk::Script& script, Diagnostics& diagnostics) override {
    const std::string name(script.name);
    return Outcome::of(lua_->load_script(name.c_str(), script.text.data(), script.text.size(),
                                         diagnostics.c_sink()));
  }

  Outcome handle_order(const live::sdk::Order& order, live::sdk::Tasks& tasks,
                       Diagnostics& diagnostics) override {
    return Outcome::of(lua_->handle_order(order.text, order.normalized, order.now, tasks.c_sink(),
                                          diagnostics.c_sink()));
  }

  std::vector<std::string> orders() const override {
    std::vector<std::string> patterns;
    for (uint32_t i = 0; i < lua_->order_count(); ++i)
      patterns.emplace_back(lua_->get_order(i));
    return patterns;
  }

 private:
  std::unique_ptr<live::lua::LuaUnit> lua_;
};

}  // namespace lua_plugin
}  // namespace

LIVE_SDK_PLUGIN(lua_plugin::kPluginDescriptor, lua_plugin::LuaDecisionUnit);
