// The pose dump: its exact header, one row per bone, and names that need CSV quoting; read back
// (parse_pose_csv), the same rotations and positions to the bit, quoted names included.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "live/host/humanoid.hpp"
#include "live/host/motion_report.hpp"
#include "live/host/pose_csv.hpp"
#include "live_test.hpp"

namespace live {
namespace {

TEST(PoseCsvWriter, WritesTheHeaderAndQuotesNamesThatNeedIt) {
  PluginRegistry plugins;
  Scene scene = default_scene();
  scene.characters[0].name = "Ann \"the, dancer\"";
  Session session(std::move(scene), plugins, SessionSettings{});
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("live-pose-csv-" + std::to_string(::getpid()) + ".csv");
  PoseCsvWriter writer;
  ASSERT_TRUE(writer.open(file));
  session.step();
  writer.write_frame(session);
  ASSERT_TRUE(writer.close());

  std::ifstream in(file);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "frame,time,character,bone,qx,qy,qz,qw,px,py,pz");
  EXPECT_EQ(first, "0,0,\"Ann \"\"the, dancer\"\"\",Hips,0,0,0,1,0,0.95,0");
  int rows = 1;
  for (std::string line; std::getline(in, line);)
    ++rows;
  EXPECT_EQ(rows, 21);
  std::filesystem::remove(file);
}

TEST(PoseCsvWriter, ReportsAFileItCannotOpen) {
  PoseCsvWriter writer;
  const Status opened = writer.open("/nonexistent-folder/poses.csv");
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().message.rfind("/nonexistent-folder/poses.csv: cannot be written: ", 0),
            0u)
      << opened.error().message;
}

TEST(PoseCsvReader, ReadsBackWhatTheWriterWroteToTheBit) {
  // Two characters, one with a name that needs quoting, and a moving pose (a pose task on the
  // arms), written for 12 frames at 24 fps and read back.
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  Scene scene = default_scene();
  scene.characters[0].name = "Ann \"the, dancer\"";
  scene.characters.push_back(scene.characters[0]);
  scene.characters[1].name = "bob";
  scene.characters[1].character = make_humanoid_character("bob");
  scene.characters[1].position = {2, 0, 1};
  scene.characters[1].rest_root_translation = glm::vec3(2, 0, 1) + kHumanoidRootHeight;
  const Scene read_scene = scene;
  SessionSettings settings;
  settings.fps = 24.0;
  Session session(std::move(scene), plugins, settings);
  TaskSpec arms = test::pose_task(plugins, "arms", {"arms"}, 0, 1, LIVE_PRIORITY_LOW, {0, 40, 0});
  arms.character = "bob";
  arms.fade_in = 0.4;
  ASSERT_TRUE(session.add_task(arms));
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("live-pose-csv-read-" + std::to_string(::getpid()) + ".csv");
  PoseCsvWriter writer;
  ASSERT_TRUE(writer.open(file));
  MotionRecorder recorder(session, 12);
  for (int frame = 0; frame < 12; ++frame) {
    session.step();
    writer.write_frame(session);
    recorder.record();
  }
  ASSERT_TRUE(writer.close());
  auto dump = read_pose_csv(file, read_scene);
  std::filesystem::remove(file);
  ASSERT_TRUE(dump) << dump.error().message;
  EXPECT_EQ(dump.value().fps, 24.0);
  ASSERT_EQ(dump.value().characters.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    const MotionFrames& read = dump.value().characters[c];
    const MotionFrames& kept = recorder.characters()[c];
    EXPECT_EQ(read.frame_count(), 12u);
    ASSERT_EQ(read.local_rotations.size(), kept.local_rotations.size());
    for (size_t i = 0; i < read.local_rotations.size(); ++i) {
      EXPECT_EQ(read.local_rotations[i].x, kept.local_rotations[i].x) << i;
      EXPECT_EQ(read.local_rotations[i].w, kept.local_rotations[i].w) << i;
      EXPECT_EQ(read.world_positions[i], kept.world_positions[i]) << i;
    }
  }
  // bob's arms moved: his left arm's rotation on the last frame is not its first.
  const uint32_t arm = *read_scene.characters[1].skeleton->find_bone("LeftArm");
  const MotionFrames& bob = dump.value().characters[1];
  EXPECT_GT(test::angle_between(bob.local_rotations[arm], bob.local_rotations[11 * 21 + arm]), 0.1);
}

TEST(PoseCsvReader, AcceptsCrlfAndBlankLinesAndRefusesAQuoteLeftOpen) {
  const Scene scene = default_scene();
  std::string text = std::string(kPoseCsvHeader) + "\r\n";
  for (int frame = 0; frame < 2; ++frame)
    for (uint32_t b = 0; b < scene.characters[0].skeleton->bone_count(); ++b)
      text += std::to_string(frame) + "," + (frame == 0 ? "0" : "0.5") + ",humanoid," +
              scene.characters[0].skeleton->bone_name(b) + ",0,0,0,1,0,0,0\r\n";
  text += "\r\n";
  auto read = parse_pose_csv(text, "crlf.csv", scene);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read.value().fps, 2.0);
  EXPECT_EQ(read.value().characters[0].frame_count(), 2u);
  auto open = parse_pose_csv(std::string(kPoseCsvHeader) + "\n0,0,\"humanoid,Hips,0,0,0,1,0,0,0\n",
                             "open.csv", scene);
  ASSERT_FALSE(open);
  EXPECT_EQ(open.error().message, "open.csv: line 2: a quote is not closed");
}

}  // namespace
}  // namespace live
