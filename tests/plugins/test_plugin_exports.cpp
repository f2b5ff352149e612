// A plugin exports exactly one dynamic symbol, live_plugin_entry (entry.h): anything else it
// exported could clash with the host's symbols or another plugin's, and would become ABI that
// nobody promised. Checked with binutils' nm on the files as built.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "run_process.hpp"
#include "test_plugins.hpp"

namespace {

namespace fs = std::filesystem;

struct Symbol {
  std::string name;
  char type = '?';  // nm's letter: D data, R read-only data, T code, ...
};

// The symbols `file` defines in its dynamic symbol table.
std::vector<Symbol> exported_symbols(const fs::path& file) {
  const live::test::ProcessResult result =
      live::test::run_process({LIVE_NM, "-D", "--defined-only", file.string()}, 60);
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  std::vector<Symbol> symbols;
  std::istringstream in(result.stdout_text);
  for (std::string line; std::getline(in, line);) {
    // "0000000000011aa0 D live_plugin_entry"; nm prints no address for absolute symbols.
    std::istringstream fields(line);
    std::vector<std::string> parts;
    for (std::string part; fields >> part;)
      parts.push_back(part);
    if (parts.size() < 2) continue;
    const std::string& type = parts[parts.size() - 2];
    symbols.push_back({parts.back(), type.size() == 1 ? type[0] : '?'});
  }
  return symbols;
}

void expect_only_the_entry(const fs::path& file) {
  SCOPED_TRACE(file.string());
  const std::vector<Symbol> symbols = exported_symbols(file);
  std::string names;
  for (const Symbol& symbol : symbols)
    names += " " + symbol.name + "(" + symbol.type + ")";
  ASSERT_EQ(symbols.size(), 1u) << "exported:" << names;
  EXPECT_EQ(symbols[0].name, "live_plugin_entry");
  // A data symbol, as entry.h declares it, not a function.
  EXPECT_NE(std::string("DdRrBbGgSs").find(symbols[0].type), std::string::npos) << names;
}

TEST(PluginExports, EveryRealPluginExportsOnlyItsEntry) {
  const std::vector<fs::path> plugins = live::test::libraries_in(live::test::plugin_dir());
  ASSERT_FALSE(plugins.empty()) << "no plugin in " << live::test::plugin_dir();
  for (const fs::path& plugin : plugins)
    expect_only_the_entry(plugin);
}

TEST(PluginExports, APluginInPlainCBuiltWithTheSdkExportsOnlyItsEntry) {
  expect_only_the_entry(live::test::test_plugin("good_c"));
}

TEST(PluginExports, TheCheckSeesALibraryThatExportsSomethingElse) {
  // The library without an exported entry exports one other function: what the check above
  // reports when a plugin gets its exports wrong.
  const std::vector<Symbol> symbols = exported_symbols(live::test::test_plugin("no_entry"));
  ASSERT_EQ(symbols.size(), 1u);
  EXPECT_EQ(symbols[0].name, "live_test_not_an_entry");
  EXPECT_EQ(symbols[0].type, 'T');
}

}  // namespace
