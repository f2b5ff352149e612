// Which reading of position channels the BVH reader takes (whole translations, or changes added to
// the OFFSETs), judged where it shows: a person read right stands on the ground. Every take of
// ACCAD's Male1 set (assets/mocap/accad-male1, whose root OFFSET is a place in the capture volume
// and whose root channels are whole positions) and every file of tests/data/bvh, read with no
// option, is walked through its frames by a chain product over the clip's own keys (translation
// keys where a joint has them, OFFSETs elsewhere) plus the End Sites, independent of LIVE's
// runtime forward kinematics, which moves the root only.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "live/io/bvh.hpp"
#include "live_test.hpp"

namespace live::io {
namespace {

namespace fs = std::filesystem;

fs::path accad_dir() {
  return test::source_dir() / "assets" / "mocap" / "accad-male1";
}

const float* key(const Track& track, uint32_t frame) {
  return track.values.data() + size_t{frame} * track.components();
}

struct FrameFigures {
  double lowest;  // the lowest joint or End Site along the up axis, metres
  double highest;
  double root;  // the root joint's height
};

// Per frame: how high the lowest and highest points and the root are along `up` (1 for Y).
std::vector<FrameFigures> frame_figures(const ImportedModel& model, int up) {
  const Clip& clip = model.clips.at(0);
  const size_t bones = model.skeleton.bones.size();
  std::vector<const Track*> rotation(bones, nullptr), translation(bones, nullptr);
  for (const Track& track : clip.tracks)
    (track.target == TrackTarget::rotation ? rotation : translation)[track.bone] = &track;
  std::vector<int> parent(bones, -1);
  for (size_t b = 1; b < bones; ++b)
    for (size_t p = 0; p < b; ++p)
      if (model.skeleton.bones[p].name == model.skeleton.bones[b].parent) parent[b] = int(p);

  const uint32_t frames = static_cast<uint32_t>(clip.tracks.at(0).key_count());
  std::vector<FrameFigures> figures;
  std::vector<glm::dvec3> position(bones);
  std::vector<glm::dquat> world(bones);
  for (uint32_t f = 0; f < frames; ++f) {
    FrameFigures figure{1e30, -1e30, 0.0};
    for (size_t b = 0; b < bones; ++b) {
      glm::dvec3 t = b == 0 ? glm::dvec3(model.rest_root_translation)
                            : glm::dvec3(model.skeleton.bones[b].offset);
      if (translation[b] != nullptr) {
        const float* v = key(*translation[b], f);
        t = glm::dvec3(v[0], v[1], v[2]);
      }
      glm::dquat q(1.0, 0.0, 0.0, 0.0);
      if (rotation[b] != nullptr) {
        const float* v = key(*rotation[b], f);
        q = glm::dquat(v[3], v[0], v[1], v[2]);
      }
      position[b] = b == 0 ? t : position[parent[b]] + world[parent[b]] * t;
      world[b] = b == 0 ? q : world[parent[b]] * q;
      figure.lowest = std::min(figure.lowest, position[b][up]);
      figure.highest = std::max(figure.highest, position[b][up]);
    }
    for (const EndSite& site : model.end_sites) {
      const glm::dvec3 p = position[site.bone] + world[site.bone] * glm::dvec3(site.offset);
      figure.lowest = std::min(figure.lowest, p[up]);
      figure.highest = std::max(figure.highest, p[up]);
    }
    figure.root = position[0][up];
    figures.push_back(figure);
  }
  return figures;
}

double median_of(std::vector<FrameFigures> figures, double FrameFigures::*field) {
  std::vector<double> values;
  for (const FrameFigures& f : figures)
    values.push_back(f.*field);
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

bool has_warning(const ImportedModel& model, const std::string& part) {
  for (const std::string& warning : model.warnings)
    if (warning.find(part) != std::string::npos) return true;
  return false;
}

std::vector<fs::path> accad_takes() {
  std::vector<fs::path> takes;
  for (const auto& entry : fs::directory_iterator(accad_dir()))
    if (entry.path().extension() == ".bvh") takes.push_back(entry.path());
  std::sort(takes.begin(), takes.end());
  return takes;
}

bool contains_any(const std::string& name, std::initializer_list<const char*> parts) {
  for (const char* part : parts)
    if (name.find(part) != std::string::npos) return true;
  return false;
}

// Takes in which the actor lies or crawls: the lowest point is then a knee, a hand or the back,
// whose joint lies a few cm above the floor it rests on.
bool lying_take(const std::string& name) {
  return contains_any(name, {"_A8_", "_A9_", "_A10_", "_A11_", "_A12_"});
}
// Takes in which the hips are low for much of the take (lying, crawling, crouching).
bool low_take(const std::string& name) {
  return lying_take(name) || contains_any(name, {"_A7_", "Crouch"});
}

TEST(BvhGround, EveryAccadTakeStandsOnTheGround) {
  const std::vector<fs::path> takes = accad_takes();
  ASSERT_EQ(takes.size(), 69u);
  for (const fs::path& take : takes) {
    SCOPED_TRACE(take.filename().string());
    auto model = load_bvh(take);
    ASSERT_TRUE(model) << model.error().message;
    // Centimetres (hip height about 98 units), and the root's channels read as its place.
    EXPECT_TRUE(has_warning(model.value(), "0.01 m per unit guessed"));
    EXPECT_TRUE(
        has_warning(model.value(), "the root's position channels read as its whole position"));
    EXPECT_TRUE(has_warning(model.value(), "lies nearest the ground"));
    const std::vector<FrameFigures> figures = frame_figures(model.value(), 1);
    // The toe End Sites dip a few cm into the floor at toe-off in the capture itself.
    EXPECT_NEAR(median_of(figures, &FrameFigures::lowest), 0.0,
                lying_take(take.filename().string()) ? 0.08 : 0.05);
    double lowest_ever = 1e30;
    for (const FrameFigures& f : figures)
      lowest_ever = std::min(lowest_ever, f.lowest);
    EXPECT_GT(lowest_ever, -0.11);
    if (!low_take(take.filename().string())) {
      const double hips = median_of(figures, &FrameFigures::root);
      EXPECT_GT(hips, 0.85);
      EXPECT_LT(hips, 1.12);
    }
  }
}

TEST(BvhGround, AccadWalkAndStandHipsNearOneMetre) {
  // The figures: B3 Walk read the other way had its hips at 1.97 to 2.06 m.
  for (const char* name : {"Male1_B3_Walk.bvh", "Male1_A1_Stand.bvh"}) {
    SCOPED_TRACE(name);
    auto model = load_bvh(accad_dir() / name);
    ASSERT_TRUE(model) << model.error().message;
    double low = 1e30, high = -1e30;
    for (const FrameFigures& f : frame_figures(model.value(), 1)) {
      low = std::min(low, f.root);
      high = std::max(high, f.root);
    }
    EXPECT_GT(low, 0.95);
    EXPECT_LT(high, 1.09);
    // Read the other way on purpose, it floats: the warning's figure for that reading is right.
    BvhReadOptions added;
    added.joint_positions = BvhJointPositions::add_to_offset;
    auto floating = load_bvh(accad_dir() / name, added);
    ASSERT_TRUE(floating);
    EXPECT_GT(median_of(frame_figures(floating.value(), 1), &FrameFigures::lowest), 0.9);
  }
}

// The files of tests/data/bvh come in other units and orientations: MakeHuman's and Animated
// Drawings' stand along Z (their scale warning says so), and the guessed decade makes some
// taller than a person. Each stands on the ground when its lowest point lies within 5% of its
// height of zero along its up axis.
TEST(BvhGround, EveryFixtureStandsOnTheGround) {
  const std::pair<const char*, int> files[] = {
      {"animdrawings_wave_hello.bvh", 2},
      {"animdrawings_zombie.bvh", 2},
      {"cmu_131_01_walk.bvh", 1},
      {"makehuman_walk1.bvh", 2},
      {"wspr_milad.bvh", 1},
  };
  for (const auto& [name, up] : files) {
    SCOPED_TRACE(name);
    auto model = load_bvh(test::data_dir() / "bvh" / name);
    ASSERT_TRUE(model) << model.error().message;
    const std::vector<FrameFigures> figures = frame_figures(model.value(), up);
    const double lowest = median_of(figures, &FrameFigures::lowest);
    const double height = median_of(figures, &FrameFigures::highest) - lowest;
    EXPECT_GT(height, 0.5);
    EXPECT_LT(std::abs(lowest), 0.05 * height);
    EXPECT_GT(median_of(figures, &FrameFigures::root), 0.4 * height);
  }
  // makehuman_tpose.bvh is a pose whose root lies at the origin with the legs 0.8 m below it:
  // no reading stands it on the ground, and it keeps MakeHuman's (test_bvh_read.cpp checks it).
}

TEST(BvhGround, MakehumanKeepsItsReadingAndSaysWhy) {
  auto model = load_bvh(test::data_dir() / "bvh" / "makehuman_walk1.bvh");
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_TRUE(has_warning(model.value(),
                          "the root's position channels read as changes added to its OFFSET"));
  EXPECT_TRUE(has_warning(model.value(), "lies nearest the ground"));
  // Files whose readings agree (no OFFSET where a position channel is) get no such warning.
  auto cmu = load_bvh(test::data_dir() / "bvh" / "cmu_131_01_walk.bvh");
  ASSERT_TRUE(cmu);
  EXPECT_FALSE(has_warning(cmu.value(), "position channels read"));
}

}  // namespace
}  // namespace live::io
