// `live plugin validate FILE`: the plugin checked in a child process; exit 0 only if every check
// passes.
#include <iostream>

#include <boost/program_options.hpp>

#include "commands.hpp"
#include "live/host/files.hpp"
#include "live/host/validator.hpp"

namespace live::cli {

namespace po = boost::program_options;

int plugin_validate_command(const std::vector<std::string>& args) {
  std::string file;
  ValidatorSettings settings;
  std::vector<std::string> plugin_paths;
  bool verbose = false;
  po::options_description described("Usage: live plugin validate FILE [options]\n\nOptions");
  described.add_options()("help,h", "this help")("file", po::value(&file), "the plugin library")(
      "seed", po::value(&settings.seed)->default_value(1), "seed of the random bone subsets")(
      "timeout", po::value(&settings.timeout_seconds)->default_value(60.0),
      "seconds before a hanging plugin is stopped")(
      "plugin-path", po::value(&plugin_paths)->composing(),
      "a folder (or file) of plugins whose MCMs a decision unit's tasks may need, searched "
      "first; repeatable")("verbose,v", po::bool_switch(&verbose),
                           "list every check, not only the failures");
  po::positional_options_description positional;
  positional.add("file", 1);
  po::variables_map values;
  try {
    po::store(po::command_line_parser(args).options(described).positional(positional).run(),
              values);
    po::notify(values);
  } catch (const po::error& e) {
    std::cerr << "live plugin validate: " << e.what() << "\n";
    return kExitUsage;
  }
  if (values.count("help")) {
    std::cout << described << "\n";
    return kExitOk;
  }
  if (file.empty()) {
    std::cerr << "live plugin validate: expected a plugin file\n";
    return kExitUsage;
  }
  if (!(settings.timeout_seconds > 0)) {
    std::cerr << "live plugin validate: --timeout: expected a positive number of seconds\n";
    return kExitUsage;
  }
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    std::cerr << "error: " << file << ": no such file\n";
    return kExitFailure;
  }
  if (!std::filesystem::is_regular_file(file, error)) {
    std::cerr << "error: " << file << ": not a file; expected a plugin library\n";
    return kExitFailure;
  }

  settings.plugin_paths.assign(plugin_paths.begin(), plugin_paths.end());
  const ValidationReport report = validate_plugin(file, settings);
  std::cout << "Validating " << file << "\n";
  for (const ValidationCheck& check : report.checks) {
    if (check.passed && !verbose) continue;
    std::cout << "  " << (check.passed ? "PASS " : "FAIL ") << check.name;
    if (!check.passed) std::cout << ": " << check.message;
    std::cout << "\n";
  }
  if (!report.abort_reason.empty()) std::cout << "  ABORTED: " << report.abort_reason << "\n";
  const size_t checks = report.checks.size();
  std::cout << (report.passed() ? "PASSED" : "FAILED") << ": " << checks
            << (checks == 1 ? " check, " : " checks, ") << report.failed_count() << " failed\n";
  return report.passed() ? kExitOk : kExitFailure;
}

}  // namespace live::cli
