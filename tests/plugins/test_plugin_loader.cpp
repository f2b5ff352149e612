// The plugin loader (live::PluginRegistry) against real libraries: each broken one is skipped
// with one reason that names what is wrong, the good ones beside it still load, the first of two
// libraries claiming an id wins, and the result does not depend on the file system's order.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "live/host/plugins.hpp"
#include "test_plugins.hpp"

namespace {

namespace fs = std::filesystem;
using live::LoadedPlugin;
using live::PluginRegistry;
using live::SkippedPlugin;
using live::test::test_plugin;

std::vector<const SkippedPlugin*> skips_of(const PluginRegistry& registry, const fs::path& file) {
  std::vector<const SkippedPlugin*> found;
  for (const SkippedPlugin& skipped : registry.skipped()) {
    if (skipped.file == file) found.push_back(&skipped);
  }
  return found;
}

const LoadedPlugin* loaded_from(const PluginRegistry& registry, const fs::path& file) {
  for (const LoadedPlugin& plugin : registry.loaded()) {
    if (plugin.file == file) return &plugin;
  }
  return nullptr;
}

// Where the loader found a library: its folders are canonical (weakly_canonical), so the test's
// paths are made so too.
fs::path as_loaded(const fs::path& path) {
  return fs::weakly_canonical(path);
}

fs::path real_pose_plugin() {
  return as_loaded(live::test::plugin_dir() / "pose.so");
}

class PluginLoaderBroken : public testing::TestWithParam<live::test::BrokenPlugin> {};

TEST_P(PluginLoaderBroken, IsSkippedWithOneReasonNamingTheFault) {
  const live::test::BrokenPlugin& broken = GetParam();
  PluginRegistry registry;
  registry.load_path(live::test::test_plugin_dir(), true);
  const fs::path file = as_loaded(test_plugin(broken.name));
  ASSERT_TRUE(fs::exists(file)) << file;

  const std::vector<const SkippedPlugin*> skips = skips_of(registry, file);
  ASSERT_EQ(skips.size(), 1u) << "expected one reason for " << file;
  if (broken.reason_is_prefix) {
    EXPECT_EQ(skips[0]->reason.rfind(broken.reason, 0), 0u) << skips[0]->reason;
    EXPECT_GT(skips[0]->reason.size(), broken.reason.size()) << "the system's reason is missing";
  } else {
    EXPECT_EQ(skips[0]->reason, broken.reason);
  }
  EXPECT_EQ(loaded_from(registry, file), nullptr);
}

INSTANTIATE_TEST_SUITE_P(TestPlugins, PluginLoaderBroken,
                         testing::ValuesIn(live::test::broken_plugins()),
                         [](const testing::TestParamInfo<live::test::BrokenPlugin>& info) {
                           return info.param.name;
                         });

TEST(PluginLoader, SaysWhatIsWrongWithAFileThatIsNotALibrary) {
  PluginRegistry registry;
  EXPECT_FALSE(registry.load_file(test_plugin("not_a_library")));
  ASSERT_EQ(registry.skipped().size(), 1u);
  // dlopen's own words, passed on: the user learns it is not an ELF file at all.
  EXPECT_NE(registry.skipped()[0].reason.find("invalid ELF header"), std::string::npos)
      << registry.skipped()[0].reason;
}

TEST(PluginLoader, GivesTheSystemsReasonWithoutBoostsWrapping) {
  // Boost.DLL wraps dlerror()'s text in its own words and an unrelated errno text ("Bad file
  // descriptor"): noise that sends a plugin author looking for a problem that is not there.
  PluginRegistry registry;
  EXPECT_FALSE(registry.load_file(test_plugin("not_a_library")));
  ASSERT_EQ(registry.skipped().size(), 1u);
  const std::string& reason = registry.skipped()[0].reason;
  EXPECT_EQ(reason.find("Bad file descriptor"), std::string::npos) << reason;
  EXPECT_EQ(reason.find("boost::"), std::string::npos) << reason;
}

TEST(PluginLoader, GoesOnAndLoadsTheSoundPluginsOfTheSameFolder) {
  PluginRegistry registry;
  registry.load_path(live::test::test_plugin_dir(), true);
  for (const live::test::SoundPlugin& sound : live::test::sound_plugins()) {
    SCOPED_TRACE(sound.name);
    const LoadedPlugin* plugin = loaded_from(registry, as_loaded(test_plugin(sound.name)));
    ASSERT_NE(plugin, nullptr);
    EXPECT_EQ(plugin->descriptor->id, sound.plugin_id);
    EXPECT_NE(plugin->mcm_factory, nullptr);
    EXPECT_EQ(plugin->decision_factory, nullptr);
    ASSERT_EQ(plugin->mcms.size(), 1u);
    EXPECT_EQ(plugin->mcms[0]->id, sound.mcm_id);
    EXPECT_TRUE(skips_of(registry, plugin->file).empty());
  }
}

// Decision units load like MCMs: the C unit alone, and one LIVE_SDK_PLUGIN offering both kinds.
TEST(PluginLoader, LoadsDecisionUnitsAlsoBesideAnMcmInOnePlugin) {
  PluginRegistry registry;
  registry.load_path(live::test::test_plugin_dir(), true);
  const LoadedPlugin* c_unit = loaded_from(registry, as_loaded(test_plugin("good_unit_c")));
  ASSERT_NE(c_unit, nullptr);
  EXPECT_EQ(c_unit->mcm_factory, nullptr);
  ASSERT_EQ(c_unit->decision_units.size(), 1u);
  EXPECT_STREQ(c_unit->decision_units[0]->id, "good_unit_c");
  const LoadedPlugin* both = loaded_from(registry, as_loaded(test_plugin("mcm_and_unit")));
  ASSERT_NE(both, nullptr);
  ASSERT_EQ(both->mcms.size(), 1u);
  EXPECT_STREQ(both->mcms[0]->id, "still");
  ASSERT_EQ(both->decision_units.size(), 1u);
  EXPECT_STREQ(both->decision_units[0]->id, "still_unit");
  EXPECT_STREQ(both->decision_units[0]->file_extension, "");
}

TEST(PluginLoader, AccountsForEveryLibraryOfTheFolderExactlyOnce) {
  PluginRegistry registry;
  registry.load_path(live::test::test_plugin_dir(), true);
  const std::vector<fs::path> files =
      live::test::libraries_in(as_loaded(live::test::test_plugin_dir()));
  ASSERT_GE(files.size(), live::test::broken_plugins().size() + live::test::sound_plugins().size());
  EXPECT_EQ(registry.loaded().size() + registry.skipped().size(), files.size());
  for (const fs::path& file : files) {
    const size_t times = skips_of(registry, file).size() + (loaded_from(registry, file) ? 1 : 0);
    EXPECT_EQ(times, 1u) << file;
  }
}

TEST(PluginLoader, FindsMcmsByIdAndNamesWhatIsLoaded) {
  PluginRegistry registry;
  registry.load_path(live::test::test_plugin_dir(), true);
  const PluginRegistry::McmRef good = registry.find_mcm("good_c");
  ASSERT_NE(good.descriptor, nullptr);
  ASSERT_NE(good.plugin, nullptr);
  EXPECT_EQ(good.plugin->file, as_loaded(test_plugin("good_c")));
  EXPECT_STREQ(good.descriptor->name, "Good C");
  ASSERT_EQ(good.descriptor->param_count, 3u);
  EXPECT_STREQ(good.descriptor->params[0].id, "angle_deg");
  EXPECT_STREQ(good.descriptor->params[1].id, "axis");
  EXPECT_STREQ(good.descriptor->params[2].id, "mirror");

  const PluginRegistry::McmRef missing = registry.find_mcm("no_such_mcm");
  EXPECT_EQ(missing.descriptor, nullptr);
  EXPECT_EQ(missing.plugin, nullptr);
  // An MCM of a skipped library is not offered.
  EXPECT_EQ(registry.find_mcm("init_refuses").descriptor, nullptr);
  EXPECT_EQ(registry.find_mcm("bad_param_min_above_max").descriptor, nullptr);

  const std::string ids = registry.mcm_ids();
  for (const live::test::SoundPlugin& sound : live::test::sound_plugins()) {
    EXPECT_NE(ids.find(sound.mcm_id), std::string::npos) << ids;
  }
  EXPECT_EQ(PluginRegistry().mcm_ids(), "none is loaded");
}

TEST(PluginLoader, RealPluginsLoadedFirstKeepTheirIds) {
  PluginRegistry registry;
  registry.load_path(live::test::plugin_dir(), true);
  registry.load_path(live::test::test_plugin_dir(), true);
  const fs::path pose = real_pose_plugin();
  ASSERT_NE(loaded_from(registry, pose), nullptr);

  const auto plugin_id_skips = skips_of(registry, as_loaded(test_plugin("duplicate_plugin_id")));
  ASSERT_EQ(plugin_id_skips.size(), 1u);
  EXPECT_EQ(plugin_id_skips[0]->reason,
            "plugin id 'org.live.pose' is already taken by " + pose.string());

  const auto mcm_id_skips = skips_of(registry, as_loaded(test_plugin("duplicate_mcm_id")));
  ASSERT_EQ(mcm_id_skips.size(), 1u);
  EXPECT_EQ(mcm_id_skips[0]->reason, "MCM id 'pose' is already offered by " + pose.string());

  const PluginRegistry::McmRef found = registry.find_mcm("pose");
  ASSERT_NE(found.plugin, nullptr);
  EXPECT_EQ(found.plugin->file, pose);
  EXPECT_STREQ(found.descriptor->name, "Pose");
  // The skipped library's own MCM id is not offered either.
  EXPECT_EQ(registry.find_mcm("duplicate_plugin_id").descriptor, nullptr);
}

TEST(PluginLoader, TheFirstLibraryToClaimAPluginIdWinsEvenOverARealPlugin) {
  PluginRegistry registry;
  const fs::path impostor = as_loaded(test_plugin("duplicate_plugin_id"));
  ASSERT_TRUE(registry.load_file(impostor));
  EXPECT_FALSE(registry.load_file(real_pose_plugin()));
  ASSERT_EQ(registry.skipped().size(), 1u);
  EXPECT_EQ(registry.skipped()[0].file, real_pose_plugin());
  EXPECT_EQ(registry.skipped()[0].reason,
            "plugin id 'org.live.pose' is already taken by " + impostor.string());
  EXPECT_EQ(registry.find_mcm("pose").descriptor, nullptr);
  EXPECT_NE(registry.find_mcm("duplicate_plugin_id").descriptor, nullptr);
}

TEST(PluginLoader, TheFirstLibraryToOfferAnMcmIdWinsEvenOverARealPlugin) {
  PluginRegistry registry;
  const fs::path impostor = as_loaded(test_plugin("duplicate_mcm_id"));
  ASSERT_TRUE(registry.load_file(impostor));
  EXPECT_FALSE(registry.load_file(real_pose_plugin()));
  ASSERT_EQ(registry.skipped().size(), 1u);
  EXPECT_EQ(registry.skipped()[0].reason,
            "MCM id 'pose' is already offered by " + impostor.string());
  const PluginRegistry::McmRef found = registry.find_mcm("pose");
  ASSERT_NE(found.plugin, nullptr);
  EXPECT_EQ(found.plugin->file, impostor);
  EXPECT_STREQ(found.descriptor->name, "Duplicate MCM id");
  ASSERT_EQ(registry.loaded().size(), 1u);
}

TEST(PluginLoader, LoadsAFolderInNameOrderNotInTheFileSystemsOrder) {
  // Two copies of one plugin, the later name created first: whichever the directory lists first,
  // the loader must try "a_..." before "z_...", so "a_..." wins the id.
  const fs::path dir =
      fs::temp_directory_path() / ("live-loader-order-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(test_plugin("good_c"), dir / "z_created_first.so");
  fs::copy_file(test_plugin("good_c"), dir / "a_created_second.so");
  const fs::path first = as_loaded(dir / "a_created_second.so");
  const fs::path second = as_loaded(dir / "z_created_first.so");
  {
    PluginRegistry registry;
    registry.load_path(dir, true);
    ASSERT_EQ(registry.loaded().size(), 1u);
    EXPECT_EQ(registry.loaded()[0].file, first);
    ASSERT_EQ(registry.skipped().size(), 1u);
    EXPECT_EQ(registry.skipped()[0].file, second);
    EXPECT_EQ(registry.skipped()[0].reason,
              "plugin id 'org.live.test.good-c' is already taken by " + first.string());
  }
  fs::remove_all(dir);
}

TEST(PluginLoader, GivesTheSameResultEveryTime) {
  auto outcome = [] {
    PluginRegistry registry;
    registry.load_path(live::test::plugin_dir(), true);
    registry.load_path(live::test::test_plugin_dir(), true);
    std::vector<std::string> lines;
    for (const LoadedPlugin& plugin : registry.loaded())
      lines.push_back("loaded " + plugin.file.string());
    for (const SkippedPlugin& skipped : registry.skipped()) {
      lines.push_back("skipped " + skipped.file.string() + ": " + skipped.reason);
    }
    return lines;
  };
  const std::vector<std::string> first = outcome();
  EXPECT_EQ(outcome(), first);

  // Within a folder, libraries are tried in name order.
  PluginRegistry registry;
  registry.load_path(live::test::test_plugin_dir(), true);
  for (size_t i = 1; i < registry.loaded().size(); ++i) {
    EXPECT_LT(registry.loaded()[i - 1].file, registry.loaded()[i].file);
  }
  for (size_t i = 1; i < registry.skipped().size(); ++i) {
    EXPECT_LT(registry.skipped()[i - 1].file, registry.skipped()[i].file);
  }
}

TEST(PluginLoader, SearchesEachFolderOnce) {
  PluginRegistry registry;
  registry.load_path(live::test::test_plugin_dir(), true);
  const size_t loaded = registry.loaded().size();
  const size_t skipped = registry.skipped().size();
  // The same folder again, spelt differently: nothing is loaded or skipped twice.
  registry.load_path(live::test::test_plugin_dir() / "." / "", true);
  EXPECT_EQ(registry.loaded().size(), loaded);
  EXPECT_EQ(registry.skipped().size(), skipped);
  ASSERT_EQ(registry.searched().size(), 1u);
  EXPECT_EQ(registry.searched()[0], as_loaded(live::test::test_plugin_dir()));
}

TEST(PluginLoader, LoadsOneLibraryGivenAsAPath) {
  PluginRegistry registry;
  registry.load_path(test_plugin("good_c"), true);
  ASSERT_EQ(registry.loaded().size(), 1u);
  EXPECT_STREQ(registry.loaded()[0].descriptor->id, "org.live.test.good-c");
  EXPECT_TRUE(registry.skipped().empty());
}

TEST(PluginLoader, NotesAMissingPathOnlyWhenItWasAskedFor) {
  PluginRegistry registry;
  registry.load_path("/no/such/plugin/folder", false);
  EXPECT_TRUE(registry.skipped().empty());
  registry.load_path("/no/such/plugin/folder", true);
  ASSERT_EQ(registry.skipped().size(), 1u);
  EXPECT_EQ(registry.skipped()[0].file, fs::path("/no/such/plugin/folder"));
  EXPECT_EQ(registry.skipped()[0].reason, "no such file or directory");
}

TEST(PluginLoader, LoadsTheRealPluginsWithoutComplaint) {
  PluginRegistry registry;
  live::test::load_real_plugins(registry);
  EXPECT_TRUE(registry.skipped().empty());
  ASSERT_FALSE(registry.loaded().empty());
  EXPECT_NE(registry.find_mcm("pose").descriptor, nullptr);
}

}  // namespace
