#include <iostream>

#include "commands.hpp"
#include "live/io/load.hpp"

namespace live::cli {

void load_plugins(PluginRegistry& registry, const std::vector<std::string>& plugin_paths,
                  bool report_skipped) {
  std::vector<std::filesystem::path> explicit_paths(plugin_paths.begin(), plugin_paths.end());
  const auto search_path = plugin_search_path(explicit_paths, current_program_path());
  registry.load_search_path(search_path, explicit_paths.size());
  if (!report_skipped) return;
  for (const SkippedPlugin& skipped : registry.skipped()) {
    std::cerr << "warning: skipped plugin " << skipped.file.string() << ": " << skipped.reason
              << "\n";
  }
}

Result<Scene> load_scene_file(const std::string& file) {
  if (file.empty()) return default_scene();
  SceneLoaders loaders;
  loaders.character = [](const std::string& model) { return io::load_character(model); };
  loaders.clips = [](const std::filesystem::path& clips) { return io::load_clips(clips); };
  return load_scene(file, loaders);
}

std::string decision_help(const PluginRegistry& registry) {
  std::vector<std::string> units;
  for (const LoadedPlugin& plugin : registry.loaded())
    for (const live_decision_descriptor* unit : plugin.decision_units)
      units.emplace_back(unit->id);
  std::string list;
  for (size_t i = 0; i < units.size(); ++i) {
    if (i > 0) list += i + 1 == units.size() ? " or " : ", ";
    list += units[i];
  }
  return "the decision unit that runs the orders, by id: any unit of the loaded plugins (" +
         (units.empty() ? std::string("none is loaded") : "here " + list) + ")";
}

}  // namespace live::cli
