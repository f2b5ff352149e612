// Clips: sampling each glTF interpolation against values worked out here from the glTF 2.0
// specification's formulas (appendix C), the key cursor, frame rates, validation, binding a
// clip to a skeleton by name, and SampleClipJob.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "live/host/clip.hpp"
#include "live/host/humanoid.hpp"
#include "live/host/skeleton.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr double kPi = std::numbers::pi;

Track vector_track(Interpolation interpolation, std::vector<float> times, std::vector<float> values,
                   uint32_t bone = 0) {
  Track track;
  track.bone = bone;
  track.target = TrackTarget::translation;
  track.interpolation = interpolation;
  track.times = std::move(times);
  track.values = std::move(values);
  return track;
}

Track rotation_track(Interpolation interpolation, std::vector<float> times,
                     std::vector<float> values, uint32_t bone = 0) {
  Track track = vector_track(interpolation, std::move(times), std::move(values), bone);
  track.target = TrackTarget::rotation;
  return track;
}

// A rotation of `degrees` about a unit axis, x y z w.
std::vector<float> axis_angle(double x, double y, double z, double degrees) {
  const double half = degrees * kPi / 360.0;
  return {static_cast<float>(x * std::sin(half)), static_cast<float>(y * std::sin(half)),
          static_cast<float>(z * std::sin(half)), static_cast<float>(std::cos(half))};
}

live_quat as_quat(const glm::vec4& v) {
  return live_quat{v.x, v.y, v.z, v.w};
}
live_quat as_quat(const std::vector<float>& v) {
  return live_quat{v[0], v[1], v[2], v[3]};
}

std::vector<float> concat(std::initializer_list<std::vector<float>> parts) {
  std::vector<float> out;
  for (const auto& part : parts)
    out.insert(out.end(), part.begin(), part.end());
  return out;
}

void expect_vec3(const glm::vec4& got, double x, double y, double z, double tolerance = 1e-6) {
  EXPECT_NEAR(got.x, x, tolerance);
  EXPECT_NEAR(got.y, y, tolerance);
  EXPECT_NEAR(got.z, z, tolerance);
}

// ---------------------------------------------------------------------------------------------
// STEP

TEST(SampleTrack, StepHoldsEachKeyUntilTheNext) {
  const Track track =
      vector_track(Interpolation::step, {0.5f, 1.0f, 2.0f}, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  expect_vec3(sample_track(track, 0.0f), 1, 2, 3);  // before the first key: the first value
  expect_vec3(sample_track(track, 0.5f), 1, 2, 3);
  expect_vec3(sample_track(track, 0.99f), 1, 2, 3);
  expect_vec3(sample_track(track, 1.0f), 4, 5, 6);  // on a key: that key
  expect_vec3(sample_track(track, 1.999f), 4, 5, 6);
  expect_vec3(sample_track(track, 2.0f), 7, 8, 9);
  expect_vec3(sample_track(track, 40.0f), 7, 8, 9);  // after the last: the last
  EXPECT_EQ(sample_track(track, 1.5f).w, 0.0f);      // a vector's w is 0
}

TEST(SampleTrack, StepRotationsAreTheKeysThemselves) {
  const auto a = axis_angle(1, 0, 0, 30), b = axis_angle(0, 1, 0, 60);
  const Track track = rotation_track(Interpolation::step, {0.0f, 1.0f}, concat({a, b}));
  EXPECT_LT(test::angle_between(as_quat(sample_track(track, 0.7f)), as_quat(a)), 1e-6);
  EXPECT_LT(test::angle_between(as_quat(sample_track(track, 1.2f)), as_quat(b)), 1e-6);
}

// ---------------------------------------------------------------------------------------------
// LINEAR

TEST(SampleTrack, LinearLerpsVectorsBetweenKeys) {
  // Keys at 1 s (1, 2, 3) and 3 s (5, -2, 3): at 1.5 s, u = 0.25.
  const Track track = vector_track(Interpolation::linear, {1.0f, 3.0f}, {1, 2, 3, 5, -2, 3});
  expect_vec3(sample_track(track, 1.5f), 1 + 0.25 * 4, 2 + 0.25 * -4, 3);
  expect_vec3(sample_track(track, 2.0f), 3, 0, 3);
  expect_vec3(sample_track(track, 2.9f), 1 + 0.95 * 4, 2 - 0.95 * 4, 3, 1e-5);
}

TEST(SampleTrack, ATrackStartingAfterZeroHoldsItsFirstValueBeforeIt) {
  const Track track = vector_track(Interpolation::linear, {2.0f, 4.0f}, {1, 1, 1, 3, 5, 7});
  expect_vec3(sample_track(track, 0.0f), 1, 1, 1);
  expect_vec3(sample_track(track, 1.999f), 1, 1, 1);
  expect_vec3(sample_track(track, -3.0f), 1, 1, 1);
  expect_vec3(sample_track(track, 3.0f), 2, 3, 4);
  expect_vec3(sample_track(track, 4.0f), 3, 5, 7);
  expect_vec3(sample_track(track, 9.0f), 3, 5, 7);
}

TEST(SampleTrack, LinearSlerpsRotationsAtConstantAngularSpeed) {
  // Identity to 90 degrees about X over [0, 1]: at u the rotation is 90 u degrees about X.
  const auto a = axis_angle(1, 0, 0, 0), b = axis_angle(1, 0, 0, 90);
  const Track track = rotation_track(Interpolation::linear, {0.0f, 1.0f}, concat({a, b}));
  for (double u : {0.1, 0.25, 0.5, 0.8}) {
    const live_quat got = as_quat(sample_track(track, static_cast<float>(u)));
    EXPECT_LT(test::angle_between(got, as_quat(axis_angle(1, 0, 0, 90 * u))), 1e-6) << u;
  }
}

TEST(SampleTrack, LinearRotationsTakeTheShortestArcWhenTheKeysDotIsNegative) {
  // The second key is 170 degrees about +Y, stored negated (w < 0): dot with identity < 0.
  // The short way goes 170 degrees about +Y, so at u = 0.5 it is 85 degrees about +Y. The long
  // way (190 degrees the other way round) would give 95 degrees about -Y.
  const auto a = axis_angle(0, 1, 0, 0);
  auto b = axis_angle(0, 1, 0, 170);
  for (float& c : b)
    c = -c;
  ASSERT_LT(a[3] * b[3] + a[1] * b[1], 0.0f);
  const Track track = rotation_track(Interpolation::linear, {0.0f, 2.0f}, concat({a, b}));
  const live_quat mid = as_quat(sample_track(track, 1.0f));
  EXPECT_LT(test::angle_between(mid, as_quat(axis_angle(0, 1, 0, 85))), 1e-5);
  EXPECT_NEAR(test::angle_between(mid, kIdentityQuat), 85 * kPi / 180, 1e-5);
  const live_quat quarter = as_quat(sample_track(track, 0.5f));
  EXPECT_LT(test::angle_between(quarter, as_quat(axis_angle(0, 1, 0, 42.5))), 1e-5);
  // Unit length all the way.
  for (float t = 0.0f; t <= 2.0f; t += 0.125f) {
    const glm::vec4 q = sample_track(track, t);
    EXPECT_NEAR(glm::length(q), 1.0, 1e-5) << t;
  }
}

// ---------------------------------------------------------------------------------------------
// CUBICSPLINE

// The cubic Hermite basis of glTF 2.0 appendix C, written out here on its own:
// p(s) = (2s^3 - 3s^2 + 1) v0 + td (s^3 - 2s^2 + s) b0 + (-2s^3 + 3s^2) v1 + td (s^3 - s^2) a1,
// where b0 is key 0's out-tangent, a1 key 1's in-tangent and td the key interval.
double hermite(double s, double td, double v0, double b0, double a1, double v1) {
  const double h00 = 2 * s * s * s - 3 * s * s + 1;
  const double h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s;
  const double h11 = s * s * s - s * s;
  return h00 * v0 + td * h10 * b0 + h01 * v1 + td * h11 * a1;
}

TEST(SampleTrack, CubicSplineFollowsTheHermiteBasisWithTangentsScaledByTheInterval) {
  // Keys at 1 s and 3 s (td = 2); per key: in-tangent, value, out-tangent.
  const std::vector<float> in0 = {9, 9, 9}, v0 = {1, 2, 3}, out0 = {0.5f, 0, -1};
  const std::vector<float> in1 = {2, 1, 0}, v1 = {4, 0, 1}, out1 = {-9, -9, -9};
  const Track track = vector_track(Interpolation::cubic_spline, {1.0f, 3.0f},
                                   concat({in0, v0, out0, in1, v1, out1}));
  for (double time : {1.25, 1.5, 2.0, 2.6, 2.95}) {
    const double s = (time - 1.0) / 2.0;
    const glm::vec4 got = sample_track(track, static_cast<float>(time));
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[c], hermite(s, 2.0, v0[c], out0[c], in1[c], v1[c]), 1e-5)
          << "t = " << time << " component " << c;
  }
  // One point by hand: at 2 s, s = 0.5: h00 = h01 = 0.5, h10 = 0.125, h11 = -0.125, so
  // x = 0.5 * 1 + 2 * 0.125 * 0.5 + 0.5 * 4 + 2 * -0.125 * 2 = 2.125.
  EXPECT_NEAR(sample_track(track, 2.0f).x, 2.125, 1e-6);
  // Before the first key and after the last: the values, never the tangents.
  expect_vec3(sample_track(track, 0.0f), 1, 2, 3);
  expect_vec3(sample_track(track, 1.0f), 1, 2, 3);
  expect_vec3(sample_track(track, 3.0f), 4, 0, 1);
  expect_vec3(sample_track(track, 7.0f), 4, 0, 1);
}

TEST(SampleTrack, CubicSplineSlopesAtTheKeysAreTheTangents) {
  // The tangents are derivatives per second: the curve leaves key 0 with slope out0 and reaches
  // key 1 with slope in1, whatever the interval (here 0.5 s).
  const Track track = vector_track(Interpolation::cubic_spline, {2.0f, 2.5f},
                                   {0, 0, 0, 1, 1, 1, 3, -2, 0.5f, 4, 6, -1, 2, 2, 2, 0, 0, 0});
  const float h = 1e-3f;
  const glm::vec4 start = sample_track(track, 2.0f), after = sample_track(track, 2.0f + h);
  const glm::vec4 before = sample_track(track, 2.5f - h), end = sample_track(track, 2.5f);
  expect_vec3((after - start) / h, 3, -2, 0.5, 0.02);
  expect_vec3((end - before) / h, 4, 6, -1, 0.02);
}

TEST(SampleTrack, CubicSplineRotationsAreNormalised) {
  // Values identity and 90 degrees about Z, zero tangents: at s = 0.5 the basis gives
  // (v0 + v1) / 2, which normalised is exactly the half-way rotation, 45 degrees about Z.
  const std::vector<float> zero = {0, 0, 0, 0};
  const auto v0 = axis_angle(0, 0, 1, 0), v1 = axis_angle(0, 0, 1, 90);
  const Track track = rotation_track(Interpolation::cubic_spline, {0.0f, 1.0f},
                                     concat({zero, v0, zero, zero, v1, zero}));
  const glm::vec4 mid = sample_track(track, 0.5f);
  EXPECT_NEAR(glm::length(mid), 1.0, 1e-6);
  EXPECT_LT(test::angle_between(as_quat(mid), as_quat(axis_angle(0, 0, 1, 45))), 1e-6);
  // At s = 0.25: h00 = 0.84375, h01 = 0.15625; the result is that blend, normalised.
  const glm::vec4 blend = 0.84375f * glm::vec4(v0[0], v0[1], v0[2], v0[3]) +
                          0.15625f * glm::vec4(v1[0], v1[1], v1[2], v1[3]);
  const glm::vec4 quarter = sample_track(track, 0.25f);
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(quarter[c], blend[c] / glm::length(blend), 1e-6);
  expect_vec3(sample_track(track, 2.0f), v1[0], v1[1], v1[2]);
}

TEST(SampleTrack, AnEmptyTrackGivesIdentityOrZero) {
  EXPECT_EQ(sample_track(rotation_track(Interpolation::linear, {}, {}), 1.0f),
            glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(sample_track(vector_track(Interpolation::linear, {}, {}), 1.0f), glm::vec4(0.0f));
}

TEST(SampleTrack, AOneKeyTrackHoldsThatKey) {
  const Track track = vector_track(Interpolation::linear, {0.5f}, {1, 2, 3});
  for (float t : {0.0f, 0.5f, 3.0f})
    expect_vec3(sample_track(track, t), 1, 2, 3);
}

// ---------------------------------------------------------------------------------------------
// The cursor

// 60 keys at irregular times (gaps of 0.05 to 0.25 s), values that differ per key.
Track irregular_track(Interpolation interpolation) {
  Track track = vector_track(interpolation, {}, {});
  float time = 0.3f;
  for (int k = 0; k < 60; ++k) {
    track.times.push_back(time);
    time += 0.05f + 0.2f * static_cast<float>((k * 37) % 11) / 10.0f;
    const int tuples = interpolation == Interpolation::cubic_spline ? 3 : 1;
    for (int t = 0; t < tuples; ++t)
      for (int c = 0; c < 3; ++c)
        track.values.push_back(std::sin(0.7f * static_cast<float>(k) + static_cast<float>(c + t)));
  }
  return track;
}

void expect_cursor_matches(const Track& track, const std::vector<float>& times) {
  uint32_t cursor = 0;
  for (float t : times) {
    const glm::vec4 with = sample_track(track, t, &cursor);
    const glm::vec4 without = sample_track(track, t);
    ASSERT_EQ(with, without) << "t = " << t;
    if (t > track.times.front() && t < track.times.back()) {
      // The cursor is the key interval that holds t.
      ASSERT_LE(track.times[cursor], t);
      ASSERT_GT(track.times[cursor + 1], t);
    }
  }
}

TEST(SampleTrackCursor, GivesTheSameValuesAsNoCursorForwardBackwardAndJumping) {
  for (Interpolation interpolation :
       {Interpolation::step, Interpolation::linear, Interpolation::cubic_spline}) {
    SCOPED_TRACE(std::string(interpolation_name(interpolation)));
    const Track track = irregular_track(interpolation);
    const float end = track.times.back();
    std::vector<float> forward, backward, jumps, fast;
    for (float t = 0.0f; t < end + 0.5f; t += 1.0f / 60.0f)
      forward.push_back(t);
    for (float t = end + 0.5f; t > -0.5f; t -= 1.0f / 30.0f)
      backward.push_back(t);
    uint32_t state = 12345;  // a fixed linear congruential sequence of times
    for (int i = 0; i < 400; ++i) {
      state = state * 1664525u + 1013904223u;
      jumps.push_back((static_cast<float>(state >> 8) / 16777216.0f) * (end + 1.0f) - 0.5f);
    }
    for (float t = 0.0f; t < end + 0.5f; t += 0.9f)
      fast.push_back(t);  // several keys a step
    // Exactly on every key too.
    std::vector<float> on_keys(track.times.begin(), track.times.end());
    expect_cursor_matches(track, forward);
    expect_cursor_matches(track, backward);
    expect_cursor_matches(track, jumps);
    expect_cursor_matches(track, fast);
    expect_cursor_matches(track, on_keys);
  }
}

TEST(SampleTrackCursor, AStaleOrOutOfRangeCursorIsHarmless) {
  const Track track = irregular_track(Interpolation::linear);
  for (uint32_t start : {0u, 5u, 58u, 59u, 60u, 1000u, UINT32_MAX}) {
    uint32_t cursor = start;
    EXPECT_EQ(sample_track(track, 2.0f, &cursor), sample_track(track, 2.0f)) << start;
    EXPECT_LE(track.times[cursor], 2.0f);
    EXPECT_GT(track.times[cursor + 1], 2.0f);
  }
}

// ---------------------------------------------------------------------------------------------
// regular_frame_rate

TEST(RegularFrameRate, RegularKeysGiveTheirRate) {
  std::vector<float> times;
  for (int k = 0; k < 49; ++k)
    times.push_back(static_cast<float>(k) / 24.0f);
  EXPECT_FLOAT_EQ(regular_frame_rate(times), 24.0f);
  times.clear();
  // Starting after 0, and a BVH-style Frame Time of .0083333 s (120 Hz to 1e-3 Hz).
  for (int k = 0; k < 300; ++k)
    times.push_back(1.5f + static_cast<float>(k) * 0.0083333f);
  EXPECT_FLOAT_EQ(regular_frame_rate(times), 120.0f);
  EXPECT_FLOAT_EQ(regular_frame_rate(std::vector<float>{0.0f, 0.5f}), 2.0f);
}

TEST(RegularFrameRate, IrregularKeysGiveZero) {
  EXPECT_EQ(regular_frame_rate(std::vector<float>{0.0f, 0.1f, 0.3f}), 0.0f);
  // A missing frame among 30 Hz keys.
  std::vector<float> times;
  for (int k = 0; k < 31; ++k)
    if (k != 17) times.push_back(static_cast<float>(k) / 30.0f);
  EXPECT_EQ(regular_frame_rate(times), 0.0f);
}

TEST(RegularFrameRate, OneKeyOrNoneGivesZero) {
  EXPECT_EQ(regular_frame_rate(std::vector<float>{0.7f}), 0.0f);
  EXPECT_EQ(regular_frame_rate(std::vector<float>{}), 0.0f);
  EXPECT_EQ(regular_frame_rate(std::vector<float>{1.0f, 1.0f}), 0.0f);
}

// ---------------------------------------------------------------------------------------------
// Clip::validate

Clip two_track_clip() {
  Clip clip;
  clip.name = "wave";
  clip.bone_names = {"Hips", "LeftArm"};
  clip.tracks.push_back(vector_track(Interpolation::linear, {0.0f, 1.0f}, {0, 1, 0, 0, 1, 1}, 0));
  clip.tracks.push_back(rotation_track(
      Interpolation::linear, {0.0f, 0.5f, 1.0f},
      concat({axis_angle(0, 0, 1, 0), axis_angle(0, 0, 1, 20), axis_angle(0, 0, 1, 40)}), 1));
  return clip;
}

void expect_refused(const Clip& clip, const std::string& part) {
  const Status status = clip.validate();
  ASSERT_FALSE(status) << "accepted, expected: " << part;
  EXPECT_EQ(status.error().where, "tracks[1]");
  EXPECT_NE(status.error().message.find("tracks[1]"), std::string::npos) << status.error().message;
  EXPECT_NE(status.error().message.find("wave"), std::string::npos) << status.error().message;
  EXPECT_NE(status.error().message.find(part), std::string::npos) << status.error().message;
}

TEST(ClipValidate, AcceptsAGoodClipAndReportsItsTimes) {
  Clip clip = two_track_clip();
  clip.tracks[0].times = {0.25f, 1.5f};
  EXPECT_TRUE(clip.validate());
  EXPECT_FLOAT_EQ(clip.start_time(), 0.0f);
  EXPECT_FLOAT_EQ(clip.end_time(), 1.5f);
  EXPECT_FLOAT_EQ(clip.duration(), 1.5f);
  EXPECT_EQ(clip.key_count(), 5u);
  clip.tracks[1].times = {0.5f, 0.75f, 1.0f};
  EXPECT_FLOAT_EQ(clip.start_time(), 0.25f);
}

TEST(ClipValidate, RefusesAnEmptyTrack) {
  Clip clip = two_track_clip();
  clip.tracks[1].times.clear();
  clip.tracks[1].values.clear();
  expect_refused(clip, "no keys");
}

TEST(ClipValidate, RefusesAValueCountThatDoesNotMatchTheKeys) {
  Clip clip = two_track_clip();
  clip.tracks[1].values.pop_back();
  expect_refused(clip, "11 values, expected 12");
  clip = two_track_clip();
  clip.tracks[1].interpolation = Interpolation::cubic_spline;  // now 3 tuples per key
  expect_refused(clip, "12 values, expected 36");
}

TEST(ClipValidate, RefusesTimesThatDoNotIncrease) {
  Clip clip = two_track_clip();
  clip.tracks[1].times = {0.0f, 0.5f, 0.5f};
  expect_refused(clip, "key 2");
  clip.tracks[1].times = {0.0f, 0.7f, 0.5f};
  expect_refused(clip, "not after the previous key");
}

TEST(ClipValidate, RefusesANegativeOrNaNTime) {
  Clip clip = two_track_clip();
  clip.tracks[1].times = {-0.5f, 0.5f, 1.0f};
  expect_refused(clip, "key 0");
  clip.tracks[1].times = {0.0f, std::nanf(""), 1.0f};
  expect_refused(clip, "key 1");
  clip.tracks[1].times = {0.0f, 0.5f, INFINITY};
  expect_refused(clip, "key 2");
}

TEST(ClipValidate, RefusesANonFiniteValue) {
  Clip clip = two_track_clip();
  clip.tracks[1].values[5] = std::nanf("");
  expect_refused(clip, "not a finite number");
}

TEST(ClipValidate, RefusesANonUnitQuaternion) {
  Clip clip = two_track_clip();
  for (int c = 4; c < 8; ++c)
    clip.tracks[1].values[c] *= 1.1f;  // key 1
  expect_refused(clip, "key 1 is not a unit quaternion");
  // CUBICSPLINE: the values must be unit, the tangents need not.
  clip = two_track_clip();
  Track& track = clip.tracks[1];
  track.interpolation = Interpolation::cubic_spline;
  track.values = concat({{3, 3, 3, 3},
                         axis_angle(1, 0, 0, 10),
                         {2, 0, 0, 0},
                         {0, 0, 0, 0},
                         axis_angle(1, 0, 0, 20),
                         {0, 5, 0, 0},
                         {1, 1, 1, 1},
                         axis_angle(1, 0, 0, 30),
                         {0, 0, 0, 0}});
  EXPECT_TRUE(clip.validate());
  track.values[4 + 12] = 0.5f;  // key 1's value
  expect_refused(clip, "key 1 is not a unit quaternion");
}

TEST(ClipValidate, RefusesAnUnknownBoneIndex) {
  Clip clip = two_track_clip();
  clip.tracks[1].bone = 2;
  expect_refused(clip, "bone 2");
}

// ---------------------------------------------------------------------------------------------
// bind_clip and SampleClipJob

// Three bones with rest rotations that are not identity, so that "kept at rest" is visible.
std::shared_ptr<const Skeleton> bent_skeleton() {
  SkeletonSettings settings;
  settings.bones = {
      {"Hips", "", glm::vec3(0.0f), glm::angleAxis(0.3f, glm::vec3(0, 1, 0))},
      {"Spine", "Hips", glm::vec3(0, 0.1f, 0), glm::angleAxis(-0.2f, glm::vec3(1, 0, 0))},
      {"LeftArm", "Spine", glm::vec3(0.2f, 0.1f, 0), glm::angleAxis(0.5f, glm::vec3(0, 0, 1))},
  };
  auto created = settings.create();
  EXPECT_TRUE(created) << created.error().message;
  return created.value();
}

TEST(BindClip, MapsBonesByNameAndListsTheUnmatched) {
  const auto skeleton = bent_skeleton();
  Clip clip;
  clip.name = "c";
  clip.bone_names = {"LeftArm", "Tail", "Hips", "Wing"};
  clip.tracks.push_back(rotation_track(Interpolation::linear, {0.0f}, axis_angle(1, 0, 0, 5), 0));
  clip.tracks.push_back(rotation_track(Interpolation::linear, {0.0f}, axis_angle(1, 0, 0, 5), 1));
  clip.tracks.push_back(vector_track(Interpolation::linear, {0.0f}, {1, 2, 3}, 2));
  clip.tracks.push_back(rotation_track(Interpolation::linear, {0.0f}, axis_angle(1, 0, 0, 5), 2));
  clip.tracks.push_back(vector_track(Interpolation::linear, {0.0f}, {1, 2, 3}, 0));  // not root
  const ClipBinding binding = bind_clip(clip, *skeleton);
  EXPECT_EQ(binding.skeleton_bone, (std::vector<int32_t>{2, -1, 0, -1}));
  EXPECT_EQ(binding.unmatched, (std::vector<std::string>{"Tail", "Wing"}));
  ASSERT_EQ(binding.rotation_track.size(), 3u);
  EXPECT_EQ(binding.rotation_track[0], 3u);
  EXPECT_EQ(binding.rotation_track[1], ClipBinding::kNone);
  EXPECT_EQ(binding.rotation_track[2], 0u);
  ASSERT_EQ(binding.root_translation_track.size(), 1u);
  EXPECT_EQ(binding.root_translation_track[0], 2u);  // the translation of a non-root is ignored
}

TEST(SampleClipJob, UnanimatedBonesStayAtRestAndTheRootKeepsItsRestTranslation) {
  const auto skeleton = bent_skeleton();
  Clip clip;
  clip.name = "arm";
  clip.bone_names = {"LeftArm"};
  const auto a = axis_angle(0, 1, 0, 0), b = axis_angle(0, 1, 0, 60);
  clip.tracks.push_back(rotation_track(Interpolation::linear, {0.0f, 1.0f}, concat({a, b})));
  ASSERT_TRUE(clip.validate());
  const ClipBinding binding = bind_clip(clip, *skeleton);
  std::vector<uint32_t> cursors(clip.tracks.size(), 0);
  std::vector<live_quat> rotations(skeleton->bone_count());
  live_vec3 root{};
  SampleClipJob job;
  job.clip = &clip;
  job.binding = &binding;
  job.skeleton = skeleton.get();
  job.time = 0.5f;
  job.rest_root_translation = glm::vec3(1, 0.9f, -2);
  job.cursors = cursors;
  job.rotations = rotations;
  job.root_translation = &root;
  ASSERT_TRUE(job.validate());
  ASSERT_TRUE(job.run());
  const auto rest = skeleton->rest_rotations();
  EXPECT_EQ(rotations[0].x, rest[0].x);
  EXPECT_EQ(rotations[0].y, rest[0].y);
  EXPECT_EQ(rotations[0].w, rest[0].w);
  EXPECT_EQ(rotations[1].x, rest[1].x);
  EXPECT_EQ(rotations[1].w, rest[1].w);
  EXPECT_LT(test::angle_between(rotations[2], as_quat(axis_angle(0, 1, 0, 30))), 1e-6);
  EXPECT_FLOAT_EQ(root.x, 1.0f);
  EXPECT_FLOAT_EQ(root.y, 0.9f);
  EXPECT_FLOAT_EQ(root.z, -2.0f);
  // Played forward, the cursors keep giving the values without a cursor.
  for (float t = 0.0f; t < 1.2f; t += 0.05f) {
    job.time = t;
    ASSERT_TRUE(job.run());
    EXPECT_EQ(glm::vec4(rotations[2].x, rotations[2].y, rotations[2].z, rotations[2].w),
              sample_track(clip.tracks[0], t));
  }
}

TEST(SampleClipJob, UsesTheRootTranslationTrack) {
  const auto skeleton = bent_skeleton();
  Clip clip;
  clip.name = "slide";
  clip.bone_names = {"Hips"};
  clip.tracks.push_back(vector_track(Interpolation::linear, {0.0f, 2.0f}, {0, 1, 0, 4, 1, 2}));
  const ClipBinding binding = bind_clip(clip, *skeleton);
  std::vector<uint32_t> cursors(1, 0);
  std::vector<live_quat> rotations(skeleton->bone_count());
  live_vec3 root{};
  SampleClipJob job;
  job.clip = &clip;
  job.binding = &binding;
  job.skeleton = skeleton.get();
  job.time = 0.5f;
  job.rest_root_translation = glm::vec3(7.0f);
  job.cursors = cursors;
  job.rotations = rotations;
  job.root_translation = &root;
  ASSERT_TRUE(job.run());
  EXPECT_FLOAT_EQ(root.x, 1.0f);
  EXPECT_FLOAT_EQ(root.y, 1.0f);
  EXPECT_FLOAT_EQ(root.z, 0.5f);
  // No output for the root asked: still fine.
  job.root_translation = nullptr;
  EXPECT_TRUE(job.run());
}

TEST(SampleClipJob, ValidateRefusesMissingInputsAndShortSpans) {
  const auto skeleton = bent_skeleton();
  Clip clip;
  clip.name = "c";
  clip.bone_names = {"Hips", "Spine"};
  clip.tracks.push_back(rotation_track(Interpolation::linear, {0.0f}, axis_angle(1, 0, 0, 5), 0));
  clip.tracks.push_back(rotation_track(Interpolation::linear, {0.0f}, axis_angle(1, 0, 0, 5), 1));
  const ClipBinding binding = bind_clip(clip, *skeleton);
  std::vector<uint32_t> cursors(2, 0);
  std::vector<live_quat> rotations(3);
  SampleClipJob good;
  good.clip = &clip;
  good.binding = &binding;
  good.skeleton = skeleton.get();
  good.cursors = cursors;
  good.rotations = rotations;
  ASSERT_TRUE(good.validate());

  SampleClipJob job = good;
  job.clip = nullptr;
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
  job = good;
  job.binding = nullptr;
  EXPECT_FALSE(job.validate());
  job = good;
  job.skeleton = nullptr;
  EXPECT_FALSE(job.validate());
  job = good;
  job.cursors = std::span<uint32_t>(cursors).first(1);
  EXPECT_FALSE(job.validate());
  job = good;
  job.rotations = std::span<live_quat>(rotations).first(2);
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
  job = good;
  job.time = std::nanf("");
  EXPECT_FALSE(job.validate());
  // A binding made for another skeleton (of a different size).
  const ClipBinding other = bind_clip(clip, *builtin_humanoid());
  job = good;
  job.binding = &other;
  EXPECT_FALSE(job.validate());
}

TEST(SampleClipJob, ValidateRefusesABindingMadeForAnotherClip) {
  // A binding from a clip of three tracks used with a clip of one: run() would read tracks
  // that do not exist, so validate() must say no.
  const auto skeleton = bent_skeleton();
  Clip big;
  big.name = "big";
  big.bone_names = {"Hips", "Spine", "LeftArm"};
  for (uint32_t b = 0; b < 3; ++b)
    big.tracks.push_back(rotation_track(Interpolation::linear, {0.0f}, axis_angle(1, 0, 0, 5), b));
  const ClipBinding binding = bind_clip(big, *skeleton);
  Clip small;
  small.name = "small";
  small.bone_names = {"Hips"};
  small.tracks.push_back(rotation_track(Interpolation::linear, {0.0f}, axis_angle(1, 0, 0, 5), 0));
  std::vector<uint32_t> cursors(3, 0);  // long enough for either clip
  std::vector<live_quat> rotations(3);
  SampleClipJob job;
  job.clip = &small;
  job.binding = &binding;
  job.skeleton = skeleton.get();
  job.cursors = cursors;
  job.rotations = rotations;
  EXPECT_FALSE(job.validate()) << "binding.rotation_track names tracks 1 and 2 of a 1-track clip";
}

TEST(InterpolationNames, AreGltfsAndTargetsAreWords) {
  EXPECT_EQ(interpolation_name(Interpolation::step), "STEP");
  EXPECT_EQ(interpolation_name(Interpolation::linear), "LINEAR");
  EXPECT_EQ(interpolation_name(Interpolation::cubic_spline), "CUBICSPLINE");
  EXPECT_EQ(track_target_name(TrackTarget::translation), "translation");
  EXPECT_EQ(track_target_name(TrackTarget::rotation), "rotation");
  EXPECT_EQ(track_target_name(TrackTarget::scale), "scale");
}

}  // namespace
}  // namespace live
