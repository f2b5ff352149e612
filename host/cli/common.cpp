#include <iostream>

#include "commands.hpp"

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

}  // namespace live::cli
