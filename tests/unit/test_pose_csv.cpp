// The pose dump: its exact header, one row per bone, and names that need CSV quoting.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <sstream>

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

}  // namespace
}  // namespace live
