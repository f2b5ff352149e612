// `live orders`: the orders a decision unit understands, from its own scripts and any given.
#include <iostream>

#include <boost/program_options.hpp>

#include "commands.hpp"
#include "live/host/orders.hpp"
#include "live/host/plugin_calls.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"

namespace live::cli {

namespace po = boost::program_options;

int orders_command(const std::vector<std::string>& args) {
  report_plugin_crashes();
  std::string decision = "livescript";
  std::vector<std::string> scripts, plugin_paths;
  // --help names the loaded decision units, so the description is made again once they are.
  const auto describe = [&](const std::string& decision_text) {
    po::options_description described("Usage: live orders [options]\n\nOptions");
    described.add_options()("help,h", "this help")(
        "decision", po::value(&decision)->default_value("livescript"), decision_text.c_str())(
        "script", po::value(&scripts)->composing(),
        "an order library of the unit's language, loaded after its own; repeatable")(
        "plugin-path", po::value(&plugin_paths)->composing(),
        "a folder (or file) of plugins, searched first; repeatable");
    return described;
  };
  const po::options_description described =
      describe("the decision unit whose orders to list, by id (--help lists the loaded ones)");
  po::variables_map values;
  try {
    po::store(po::command_line_parser(args).options(described).run(), values);
    po::notify(values);
  } catch (const po::error& e) {
    std::cerr << "live orders: " << e.what() << "\nTry `live orders --help`.\n";
    return kExitUsage;
  }
  if (values.count("help")) {
    PluginRegistry plugins;
    load_plugins(plugins, plugin_paths, false);
    std::cout << describe(decision_help(plugins)) << "\n";
    return kExitOk;
  }
  PluginRegistry plugins;
  load_plugins(plugins, plugin_paths, true);
  Session session(default_scene(), plugins, SessionSettings{});
  auto unit = DecisionUnit::create(session, plugins, decision);
  if (!unit) {
    std::cerr << "error: --decision: " << unit.error().message << "\n";
    return kExitFailure;
  }
  for (const std::string& script : scripts) {
    if (Status loaded = unit.value()->load_script_file(script); !loaded) {
      std::cerr << "error: " << loaded.error().message << "\n";
      return kExitFailure;
    }
  }
  const live_decision_descriptor& descriptor = unit.value()->descriptor();
  std::cout << "Orders of the " << descriptor.id << " decision unit ("
            << (descriptor.name != nullptr ? descriptor.name : descriptor.id) << "):\n";
  const std::vector<std::string> orders = unit.value()->orders();
  for (const std::string& order : orders)
    std::cout << "  " << order << "\n";
  // A unit whose list has holes would show fewer orders than it says, silently.
  const live_decision_unit& c_unit = unit.value()->c_unit();
  const uint32_t said = c_unit.order_count != nullptr ? c_unit.order_count(&c_unit) : 0;
  if (said != orders.size()) {
    std::cerr << "warning: the " << descriptor.id << " unit says it knows " << said
              << " orders but get_order() gives " << orders.size()
              << "; `live plugin validate` names the fault\n";
  }
  std::cout << "An order made of several (\"go to the chair and sit down\") runs them in turn.\n";
  return kExitOk;
}

}  // namespace live::cli
