// `live plugins --plugin-path <folder>`: the listing a user reads to learn what was loaded
// (plugins, their MCMs and declared parameters) and what was skipped, and why.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "run_process.hpp"
#include "test_plugins.hpp"

namespace {

namespace fs = std::filesystem;
using live::test::lines_of;
using live::test::ProcessResult;

// The lines of one section ("Loaded (7):" up to the next line without indentation).
std::vector<std::string> section(const std::vector<std::string>& lines, const std::string& title) {
  std::vector<std::string> body;
  bool inside = false;
  for (const std::string& line : lines) {
    if (!line.empty() && line[0] != ' ') {
      if (inside) break;
      inside = line.rfind(title, 0) == 0;
      continue;
    }
    if (inside) body.push_back(line);
  }
  return body;
}

// The first line equal to `line` (or, with `prefix`, starting with it), or lines.size().
size_t find_line(const std::vector<std::string>& lines, const std::string& line,
                 bool prefix = false) {
  for (size_t i = 0; i < lines.size(); ++i) {
    if (prefix ? lines[i].rfind(line, 0) == 0 : lines[i] == line) return i;
  }
  return lines.size();
}

class PluginsCommand : public testing::Test {
 protected:
  void SetUp() override {
    // LIVE_PLUGIN_PATH would add folders of the caller's choosing to the listing.
    result_ = live::test::run_process({live::test::live_binary().string(), "plugins",
                                       "--plugin-path", live::test::test_plugin_dir().string()},
                                      120, {}, {{"LIVE_PLUGIN_PATH", std::nullopt}});
    lines_ = lines_of(result_.stdout_text);
  }

  static fs::path canonical(const fs::path& path) { return fs::weakly_canonical(path); }

  ProcessResult result_;
  std::vector<std::string> lines_;
};

TEST_F(PluginsCommand, SucceedsAndListsTheFoldersSearchedInOrder) {
  ASSERT_EQ(result_.exit_code, 0) << result_.describe();
  const std::vector<std::string> searched = section(lines_, "Searched:");
  ASSERT_GE(searched.size(), 2u) << result_.describe();
  // --plugin-path first, then the folder beside the program, where the real plugins are.
  EXPECT_EQ(searched[0], "  " + canonical(live::test::test_plugin_dir()).string());
  EXPECT_EQ(searched[1], "  " + canonical(live::test::plugin_dir()).string());
}

TEST_F(PluginsCommand, ListsALoadedPluginWithItsMcmAndParameters) {
  ASSERT_EQ(result_.exit_code, 0) << result_.describe();
  const std::vector<std::string> loaded = section(lines_, "Loaded (");
  const std::vector<std::string> expected = {
      "  org.live.test.good-c 1.0.0 - Good C (LIVE tests)",
      "    file: " + canonical(live::test::test_plugin("good_c")).string(),
      "    MCM good_c: Holds the task's bones at a rotation about one axis.",
      "      angle_deg: number in [-180, 180] deg, default 0",
      "        The rotation about the axis, in degrees.",
      "      axis: one of x, y, z, default y",
      "        The axis of the bones' frames to rotate about.",
      "      mirror: boolean, default false",
      "        Rotates the other way.",
  };
  const size_t first = find_line(loaded, expected[0]);
  ASSERT_LT(first, loaded.size()) << result_.describe();
  ASSERT_LE(first + expected.size(), loaded.size()) << result_.describe();
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(loaded[first + i], expected[i]) << result_.describe();
  }
}

TEST_F(PluginsCommand, ListsEverySoundTestPluginAsLoaded) {
  ASSERT_EQ(result_.exit_code, 0) << result_.describe();
  const std::vector<std::string> loaded = section(lines_, "Loaded (");
  size_t plugins = 0;
  for (const std::string& line : loaded)
    plugins += line.rfind("    file: ", 0) == 0 ? 1 : 0;
  EXPECT_NE(find_line(lines_, "Loaded (" + std::to_string(plugins) + "):"), lines_.size())
      << "the count in the title is not the number of plugins listed\n"
      << result_.describe();
  for (const live::test::SoundPlugin& sound : live::test::sound_plugins()) {
    const std::string file = "    file: " + canonical(live::test::test_plugin(sound.name)).string();
    const size_t at = find_line(loaded, file);
    ASSERT_LT(at, loaded.size()) << sound.name << "\n" << result_.describe();
    ASSERT_GE(at, 1u);
    EXPECT_EQ(loaded[at - 1].rfind("  " + sound.plugin_id + " 1.0.0 - ", 0), 0u) << loaded[at - 1];
    ASSERT_LT(at + 1, loaded.size());
    EXPECT_EQ(loaded[at + 1].rfind("    MCM " + sound.mcm_id + ": ", 0), 0u) << loaded[at + 1];
  }
}

TEST_F(PluginsCommand, ListsEachSkippedFileWithItsReason) {
  ASSERT_EQ(result_.exit_code, 0) << result_.describe();
  const std::vector<std::string> skipped = section(lines_, "Skipped (");
  EXPECT_NE(find_line(lines_, "Skipped (" + std::to_string(skipped.size()) + "):"), lines_.size())
      << "the count in the title is not the number of files listed\n"
      << result_.describe();
  for (const live::test::BrokenPlugin& broken : live::test::broken_plugins()) {
    const std::string start =
        "  " + canonical(live::test::test_plugin(broken.name)).string() + ": ";
    size_t matches = 0;
    for (const std::string& line : skipped) {
      if (line.rfind(start, 0) != 0) continue;
      ++matches;
      const std::string reason = line.substr(start.size());
      if (broken.reason_is_prefix) {
        EXPECT_EQ(reason.rfind(broken.reason, 0), 0u) << line;
      } else {
        EXPECT_EQ(reason, broken.reason) << line;
      }
    }
    EXPECT_EQ(matches, 1u) << broken.name << "\n" << result_.describe();
  }
}

TEST_F(PluginsCommand, SkipsTheRealPoseBehindTheTestPluginThatTookItsIdFirst) {
  // --plugin-path is searched first, so the impostor claims "org.live.pose" before the real pose
  // plugin is tried: first come, first served, and the listing says so.
  ASSERT_EQ(result_.exit_code, 0) << result_.describe();
  const std::vector<std::string> skipped = section(lines_, "Skipped (");
  const std::string line = "  " + canonical(live::test::plugin_dir() / "pose.so").string() +
                           ": plugin id 'org.live.pose' is already taken by " +
                           canonical(live::test::test_plugin("duplicate_plugin_id")).string();
  EXPECT_NE(find_line(skipped, line), skipped.size()) << result_.describe();
}

TEST(PluginsCommandPaths, NotesAPluginPathThatDoesNotExist) {
  const ProcessResult result = live::test::run_process(
      {live::test::live_binary().string(), "plugins", "--plugin-path", "/no/such/plugin/folder"},
      120, {}, {{"LIVE_PLUGIN_PATH", std::nullopt}});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> skipped = section(lines_of(result.stdout_text), "Skipped (");
  EXPECT_NE(find_line(skipped, "  /no/such/plugin/folder: no such file or directory"),
            skipped.size())
      << result.describe();
}

TEST(PluginsCommandPaths, ListsTheRealPluginsByDefault) {
  const ProcessResult result =
      live::test::run_process({live::test::live_binary().string(), "plugins"}, 120, {},
                              {{"LIVE_PLUGIN_PATH", std::nullopt}});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stdout_text);
  EXPECT_NE(find_line(lines,
                      "    MCM pose: Holds the task's bones at a rotation, or slerps them "
                      "through keyed rotations."),
            lines.size())
      << result.describe();
  EXPECT_NE(find_line(lines, "Skipped (0):"), lines.size()) << result.describe();
  // The capture plugin also reads devices, through hidapi.
  const size_t devices = find_line(lines, "    devices: through hidapi ", true);
  ASSERT_NE(devices, lines.size()) << result.describe();
  EXPECT_NE(lines[devices].find("(`live devices` lists them)"), std::string::npos)
      << lines[devices];
  // Test plugins never land where `live` looks by itself.
  EXPECT_EQ(result.stdout_text.find(live::test::test_plugin_dir().string()), std::string::npos)
      << result.describe();
}

}  // namespace
