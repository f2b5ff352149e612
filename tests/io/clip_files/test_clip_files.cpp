// A recorded clip written as a file, .glb or .bvh by its extension (what `live run` and
// live-studio do with a record entry's `save`), and read back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "live/host/humanoid.hpp"
#include "live/io/load.hpp"

namespace live {
namespace {

namespace fs = std::filesystem;

class ClipFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() /
                 ("live-test-clip-files-" + std::to_string(::getpid()) + "-" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
    character_ = make_humanoid_character();
    for (const Clip& clip : make_humanoid_clips())
      if (clip.name == "wave") wave_ = clip;
    ASSERT_FALSE(wave_.tracks.empty());
  }
  void TearDown() override { fs::remove_all(directory_); }

  fs::path directory_;
  std::shared_ptr<Character> character_;
  Clip wave_;
};

TEST_F(ClipFiles, TheExtensionChoosesTheFormat) {
  auto glb = io::format_clip_file("wave.glb", *character_, wave_);
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  EXPECT_EQ(std::string(glb.value().begin(), glb.value().begin() + 4), "glTF");
  for (const char* name : {"wave.bvh", "WAVE.BVH"}) {
    auto bvh = io::format_clip_file(name, *character_, wave_);
    ASSERT_TRUE(bvh.ok()) << bvh.error().message;
    EXPECT_EQ(std::string(bvh.value().begin(), bvh.value().begin() + 9), "HIERARCHY") << name;
  }
}

TEST_F(ClipFiles, SavedFilesReadBackAsTheClip) {
  for (const char* name : {"wave.glb", "wave.bvh"}) {
    const fs::path file = directory_ / name;
    const Status saved = io::save_clip_file(file, *character_, wave_);
    ASSERT_TRUE(saved.ok()) << saved.error().message;
    auto clips = io::load_clips(file);
    ASSERT_TRUE(clips.ok()) << clips.error().message;
    ASSERT_EQ(clips.value().size(), 1u) << name;
    // BVH keeps whole frames at its rate: within one 30 Hz frame of the clip's length.
    EXPECT_NEAR(clips.value()[0].end_time(), wave_.end_time(), 1.0 / 30.0 + 1e-4) << name;
  }
  // Nothing but the two files: the temporaries were renamed.
  size_t count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(directory_))
    ++count;
  EXPECT_EQ(count, 2u);
}

TEST_F(ClipFiles, OtherNamesAreRefusedWithTheFileNamed) {
  const fs::path file = directory_ / "wave.txt";
  auto bytes = io::format_clip_file(file, *character_, wave_);
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.error().message,
            file.string() + ": expected a .glb or .bvh file name for a clip");
  const Status saved = io::save_clip_file(file, *character_, wave_);
  ASSERT_FALSE(saved.ok());
  EXPECT_EQ(saved.error().message, bytes.error().message);
  EXPECT_FALSE(fs::exists(file));
  // A folder that does not exist is named too.
  const fs::path nowhere = directory_ / "missing" / "deeper" / "wave.bvh";
  const Status failed = io::save_clip_file(nowhere, *character_, wave_);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().message.find(nowhere.string()), std::string::npos)
      << failed.error().message;
}

}  // namespace
}  // namespace live
