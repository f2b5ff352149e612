// Malformed BVH: each file of tests/data/bad-bvh is a small valid file (a root Hips with 6
// channels, a joint Chest with 3, an End Site, 2 frames of 9 values) with one thing broken. Each
// must be refused with one message naming the file, the line and column of the fault, and what
// was expected against what was found.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "live/host/files.hpp"
#include "live/io/bvh.hpp"
#include "live_test.hpp"

namespace live::io {
namespace {

struct BadCase {
  const char* file;
  const char* place;  // "LINE:COLUMN"
  std::vector<const char*> words;
};

const BadCase kCases[] = {
    {"empty.bvh", "1:1", {"expected HIERARCHY, found the end of the file"}},
    {"binary_garbage.bvh", "1:1", {"expected HIERARCHY, found \"\\x89PNG\""}},
    {"truncated_motion.bvh",
     "21:1",
     {"expected 3 frame lines (Frames: at line 17), found 2", "truncated"}},
    {"too_few_values.bvh", "20:19", {"expected 9 values on the line of frame 1", "found 8"}},
    {"too_many_values.bvh", "19:23", {"expected 9 values on the line of frame 0", "found 11"}},
    {"unknown_keyword.bvh",
     "9:5",
     {"expected OFFSET, CHANNELS, JOINT, End Site or }", "joint \"Chest\", opened at line 6",
      "found \"ROTATION\""}},
    {"not_a_number.bvh", "20:10", {"expected a number (a channel value), found \"abc\""}},
    {"offset_not_a_number.bvh", "8:14", {"expected a number (an OFFSET coordinate), found \"2O\""}},
    {"more_frames_than_announced.bvh",
     "21:1",
     {"expected the end of the file after 2 frames (Frames: at line 17)", "found more: \"2\""}},
    {"frames_not_a_number.bvh",
     "17:9",
     {"expected a whole number (the number of frames), found \"two\""}},
    {"frames_fraction.bvh",
     "17:9",
     {"expected a whole number (the number of frames), found \"2.5\""}},
    {"absurd_frames.bvh",
     "17:9",
     {"expected at most 10000000 frames and 50000000 values", "found \"99999999999\""}},
    {"absurd_value_count.bvh",
     "17:9",
     {"at most 10000000 frames and 50000000 values (9 channels per frame)", "found \"6000000\""}},
    {"absurd_channel_count.bvh",
     "9:14",
     {"expected a channel count from 0 to 6, found \"4000000000\""}},
    {"missing_open_brace.bvh", "7:5", {"expected {, found \"OFFSET\""}},
    {"missing_close_brace.bvh",
     "15:1",
     {"expected OFFSET, CHANNELS, JOINT, End Site or } (in joint \"Hips\", opened at line 2)",
      "found \"MOTION\""}},
    {"nan_value.bvh", "20:14", {"expected a finite number (a channel value), found \"nan\""}},
    {"infinite_offset.bvh",
     "4:12",
     {"expected a finite number (an OFFSET coordinate), found \"1e999\""}},
    {"frame_time_zero.bvh", "18:13", {"expected a Frame Time above 0", "found \"0\""}},
    {"frame_time_negative.bvh", "18:13", {"expected a Frame Time above 0", "found \"-0.033\""}},
    {"frame_time_missing.bvh", "18:1", {"expected Frame Time:, found \"0\""}},
    {"unknown_channel.bvh",
     "9:26",
     {"expected a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation or "
      "Zrotation; 3 announced), found \"Wrotation\""}},
    {"duplicate_channel.bvh", "9:36", {"channel Zrotation listed twice for joint \"Chest\""}},
    {"duplicate_joint_name.bvh",
     "6:9",
     {"a second joint named \"Hips\" (the first is at line 2)", "must be unique"}},
    {"two_roots.bvh",
     "16:1",
     {"expected MOTION, found a second ROOT", "the first ROOT is \"Hips\" at line 2"}},
    {"missing_offset.bvh",
     "12:7",
     {"expected OFFSET in the End Site of \"Chest\" before }, found \"}\""}},
    {"missing_motion.bvh",
     "16:1",
     {"expected MOTION after the hierarchy, found the end of the file"}},
    {"long_word.bvh",
     "20:20",
     {"expected a word of at most 4096 bytes, found a longer one starting \"35555"}},
    // The hierarchy with CRLF line ends, the motion with LF, as in cmu_131_01_walk.bvh.
    {"mixed_line_ends_bad_value.bvh",
     "20:20",
     {"expected a number (a channel value), found \"35x\""}},
};

TEST(BvhBad, EveryFixtureIsRefusedAtItsPlace) {
  size_t checked = 0;
  for (const BadCase& bad : kCases) {
    SCOPED_TRACE(bad.file);
    const std::filesystem::path path = test::data_dir() / "bad-bvh" / bad.file;
    ASSERT_TRUE(std::filesystem::exists(path));
    auto model = load_bvh(path);
    ASSERT_FALSE(model);
    const std::string& message = model.error().message;
    EXPECT_EQ(message.rfind(path.string() + ":" + bad.place + ": ", 0), 0u) << message;
    EXPECT_EQ(model.error().where, bad.place);
    for (const char* words : bad.words)
      EXPECT_NE(message.find(words), std::string::npos) << message << "\n  lacks: " << words;
    // One message: one line, no trailing context dumped after it.
    EXPECT_EQ(message.find('\n'), std::string::npos);
    ++checked;
  }
  // Every file in the folder has its case above.
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::data_dir() / "bad-bvh"))
    files += entry.path().extension() == ".bvh";
  EXPECT_EQ(files, checked);
}

TEST(BvhBad, ParseNamesTheSourceAsGiven) {
  auto file = parse_bvh("HIERARCHY\nROOT\n", "given name.bvh");
  ASSERT_FALSE(file);
  EXPECT_EQ(file.error().message,
            "given name.bvh:3:1: expected a joint name after ROOT, found the end of the file");
}

TEST(BvhBad, NestingDeeperThanTheLimit) {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\n";
  for (uint32_t depth = 1; depth <= kBvhMaxDepth; ++depth)
    text += "JOINT j" + std::to_string(depth) + "\n{\nOFFSET 0 0 0\n";
  auto model = read_bvh(text, "deep.bvh");
  ASSERT_FALSE(model);
  // The joint of depth 1000 is on line 2 + 3 * 1000.
  EXPECT_EQ(model.error().message,
            "deep.bvh:3002:1: expected joints nested at most 1000 deep, found deeper");
}

TEST(BvhBad, MoreJointsThanTheLimit) {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\n";
  for (uint32_t j = 1; j <= kBvhMaxJoints; ++j)
    text += "JOINT j" + std::to_string(j) + " { OFFSET 0 0 0 }\n";
  auto model = read_bvh(text, "wide.bvh");
  ASSERT_FALSE(model);
  // Joint 10000 (the 10001st) is on line 4 + 10000, its name at column 7.
  EXPECT_EQ(model.error().message, "wide.bvh:10004:7: expected at most 10000 joints, found more");
}

TEST(BvhBad, AWordOfGigabytesIsNotScannedToItsEnd) {
  // A "number" of 64 MiB: refused at its start, after reading only the limit's worth of it.
  std::string text = "HIERARCHY\nROOT A\n{\nOFFSET ";
  text.append(size_t{64} << 20, '7');
  auto model = read_bvh(text, "huge.bvh");
  ASSERT_FALSE(model);
  EXPECT_EQ(model.error().message.rfind("huge.bvh:4:8: expected a word of at most 4096 bytes", 0),
            0u)
      << model.error().message;
}

TEST(BvhBad, NulBytesAreShownEscaped) {
  const char bytes[] = "HIERARCHY\nROOT A\n{\nOFFSET 0 \0\x01 0\n";
  const std::string text(bytes, sizeof bytes - 1);
  auto model = read_bvh(text, "nul.bvh");
  ASSERT_FALSE(model);
  EXPECT_EQ(model.error().message,
            "nul.bvh:4:10: expected a number (an OFFSET coordinate), found \"\\x00\\x01\"");
}

TEST(BvhBad, FramesThatOverflowAreRefused) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\n"
      "Frames: 18446744073709551617\nFrame Time: 0.1\n";
  auto model = read_bvh(text, "overflow.bvh");
  ASSERT_FALSE(model);
  EXPECT_EQ(model.error().message.rfind("overflow.bvh:8:9: expected a whole number", 0), 0u)
      << model.error().message;
}

TEST(BvhBad, EveryPrefixOfAValidFileIsAnErrorOrAModel) {
  // Cut a real file anywhere: never a crash; an error names the file and a place inside it.
  auto text = read_text_file(test::data_dir() / "bvh" / "makehuman_walk1.bvh");
  ASSERT_TRUE(text);
  const std::string& full = text.value();
  size_t errors = 0;
  for (size_t cut = 0; cut < full.size(); cut += 97) {
    auto model = read_bvh(std::string_view(full).substr(0, cut), "cut.bvh");
    if (model) continue;
    ++errors;
    ASSERT_EQ(model.error().message.rfind("cut.bvh:", 0), 0u) << model.error().message;
  }
  // Only cuts inside the last frame line's trailing spaces could read; nearly all are errors.
  EXPECT_GT(errors, full.size() / 97 - 3);
}

}  // namespace
}  // namespace live::io
