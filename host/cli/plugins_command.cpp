// `live plugins`: what was found on the plugin path, what each plugin offers (MCMs and their
// declared parameters, decision units), and what was skipped and why.
#include <live/cpp/params.hpp>

#include <iostream>

#include <boost/program_options.hpp>

#include "commands.hpp"

namespace live::cli {

namespace po = boost::program_options;

namespace {

std::string describe_param(const live_param_info& info) {
  std::string text;
  switch (info.type) {
    case LIVE_PARAM_BOOL:
      text = std::string("boolean, default ") + (info.default_value != 0 ? "true" : "false");
      break;
    case LIVE_PARAM_INT:
    case LIVE_PARAM_FLOAT:
      text = std::string(info.type == LIVE_PARAM_INT ? "integer" : "number") + " in " +
             sdk::describe_bounds(info) + ", default " + sdk::format_number(info.default_value);
      break;
    case LIVE_PARAM_CHOICE:
      text = "one of " + sdk::describe_choices(info) + ", default " +
             (info.default_text != nullptr ? info.default_text : "");
      break;
    case LIVE_PARAM_STRING:
      text = std::string("text, default \"") +
             (info.default_text != nullptr ? info.default_text : "") + "\"";
      break;
    case LIVE_PARAM_FLOAT_ARRAY: {
      text = sdk::describe_array_shape(info) + " in " + sdk::describe_bounds(info);
      if (info.default_number_count > 0) {
        text += ", default [";
        for (uint32_t i = 0; i < info.default_number_count; ++i) {
          text += (i > 0 ? ", " : "") + sdk::format_number(info.default_numbers[i]);
        }
        text += "]";
      }
      break;
    }
    case LIVE_PARAM_STRING_LIST:
      text = std::to_string(info.min_count) + " to " + std::to_string(info.max_count) + " texts";
      break;
    default:
      text = "unknown type";
  }
  if (info.flags & LIVE_PARAM_FLAG_REQUIRED) text += ", required";
  return text;
}

}  // namespace

int plugins_command(const std::vector<std::string>& args) {
  std::vector<std::string> plugin_paths;
  po::options_description described("Usage: live plugins [options]\n\nOptions");
  described.add_options()("help,h", "this help")(
      "plugin-path", po::value(&plugin_paths)->composing(),
      "a folder (or file) of plugins, searched first; repeatable")(
      "rescan",
      "scan every library again in a child process, ignoring the verdicts cached from earlier "
      "starts (in $XDG_CACHE_HOME/live/plugin-scan.tsv)");
  po::variables_map values;
  try {
    const po::parsed_options parsed = po::command_line_parser(args).options(described).run();
    // Program_options keeps stray words aside silently; a word here is a mistake worth naming.
    const std::vector<std::string> stray =
        po::collect_unrecognized(parsed.options, po::include_positional);
    if (!stray.empty()) {
      std::cerr << "live plugins: unexpected argument '" << stray.front() << "'"
                << "\n";
      return kExitUsage;
    }
    po::store(parsed, values);
    po::notify(values);
  } catch (const po::error& e) {
    std::cerr << "live plugins: " << e.what() << "\n";
    return kExitUsage;
  }
  if (values.count("help")) {
    std::cout << described << "\n";
    return kExitOk;
  }
  PluginScanSettings scan;
  scan.rescan = values.count("rescan") > 0;
  PluginRegistry registry(scan);
  load_plugins(registry, plugin_paths, false);

  std::cout << "Searched:\n";
  for (const auto& path : registry.searched())
    std::cout << "  " << path.string() << "\n";
  std::cout << "Loaded (" << registry.loaded().size() << "):\n";
  for (const LoadedPlugin& plugin : registry.loaded()) {
    const live_plugin_descriptor& d = *plugin.descriptor;
    std::cout << "  " << d.id << " " << d.version << " - " << d.name;
    if (d.vendor != nullptr && d.vendor[0] != '\0') std::cout << " (" << d.vendor << ")";
    std::cout << "\n    file: " << plugin.file.string() << "\n";
    for (const live_mcm_descriptor* mcm : plugin.mcms) {
      std::cout << "    MCM " << mcm->id << ": " << (mcm->description ? mcm->description : "")
                << "\n";
      for (uint32_t i = 0; i < mcm->param_count; ++i) {
        const live_param_info& info = mcm->params[i];
        std::cout << "      " << info.id << ": " << describe_param(info) << "\n";
        if (info.description != nullptr && info.description[0] != '\0') {
          std::cout << "        " << info.description << "\n";
        }
      }
    }
    for (const live_decision_descriptor* unit : plugin.decision_units) {
      std::cout << "    decision unit " << unit->id << ": "
                << (unit->description ? unit->description : "") << "\n";
    }
    if (plugin.device_factory != nullptr) {
      const char* backend = plugin.device_factory->backend;
      std::cout << "    devices: through "
                << (backend != nullptr && backend[0] != '\0' ? backend : "an unnamed layer")
                << " (`live devices` lists them)\n";
    }
  }
  std::cout << "Skipped (" << registry.skipped().size() << "):\n";
  for (const SkippedPlugin& skipped : registry.skipped()) {
    std::cout << "  " << skipped.file.string() << ": " << skipped.reason << "\n";
  }
  return kExitOk;
}

}  // namespace live::cli
