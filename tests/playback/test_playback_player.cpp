// The playback runtime driven directly: sampled poses against values computed by hand from the
// fixture files' keys, the glTF interpolations, cursors, the cycle rules, root motion, the closest
// entry.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "playback_test.hpp"

namespace live::test::playback {
namespace {

using live::playback::ClipPlayer;
using live::playback::TrackCursor;

// Float keys and float slerp: a few 1e-7 rad apart from the double computation.
constexpr double kTolerance = 2e-6;

struct HandValue {
  const char* clip;
  const char* bone;
  float time;
  glm::quat expected;
};

void expect_samples(Fixture& fixture, const std::vector<HandValue>& values, bool cyclic = false) {
  for (const HandValue& v : values) {
    SCOPED_TRACE(std::string(v.clip) + " " + v.bone + " at " + std::to_string(v.time));
    auto player = fixture.player(v.clip, cyclic);
    std::vector<glm::quat> pose(player->bone_count());
    player->sample(v.time, pose.data());
    EXPECT_LT(angle(pose[fixture.bone(v.bone)], v.expected), kTolerance);
  }
}

// Expected values: /tmp-style python over the files' accessors (tests/data/gltf), slerp in double
// along the shortest arc between the two keys around the time: s = (t - t_k) / (t_k+1 - t_k).
TEST(PlaybackSampling, FoxWalkAndRunEqualTheKeysSlerpedByHand) {
  Fixture fox("gltf/Fox.glb");
  expect_samples(
      fox,
      {// animations[1] "Walk" b_Head_05: keys 3 (t=0.125) (0.00090374, 0.00595107, -0.30844513,
       // 0.95122308) and 4 (t=0.16666667) (0.00088697, 0.00635012, -0.29778051, 0.95461285),
       // s = 0.36
       {"Walk", "b_Head_05", 0.14f, xyzw(0.00089772f, 0.00609482f, -0.30461025f, 0.95245716f)},
       // b_LeftLeg01_015: keys 12 (t=0.5) (-0.04285610, 0.02327031, 0.81246400, -0.58096826) and
       // 13 (t=0.54166669) (-0.03928911, 0.01494360, 0.85791624, -0.51206720), s = 0.48
       {"Walk", "b_LeftLeg01_015", 0.52f,
        xyzw(-0.04117936f, 0.01929000f, 0.83500043f, -0.54836706f)},
       // On a key: key 12 itself.
       {"Walk", "b_LeftLeg01_015", 0.5f,
        xyzw(-0.04285610f, 0.02327031f, 0.81246400f, -0.58096826f)},
       // animations[2] "Run" b_Spine01_02: keys 7 (t=0.29166666) (-1.29e-07, -1.09e-07,
       // -0.57205969, 0.82021195) and 8 (t=0.33333334) (-1.29e-07, -1.08e-07, -0.57351142,
       // 0.81919754), s = 0.2
       {"Run", "b_Spine01_02", 0.3f, xyzw(-1.3e-07f, -1.1e-07f, -0.57235020f, 0.82000930f)},
       // b_RightLeg02_020: keys 20 (t=0.99166667) (8.0e-09, 1.5e-08, -0.82121360, 0.57062095)
       // and 21 (t=1.03333330) (1.8e-08, 1.4e-08, -0.78565949, 0.61865914), s = 0.2
       {"Run", "b_RightLeg02_020", 1.0f, xyzw(1e-08f, 1e-08f, -0.81433350f, 0.58039723f)}});
}

TEST(PlaybackSampling, CesiumManEqualsTheKeysSlerpedByHand) {
  Fixture man("gltf/CesiumMan.glb");
  // animations[0], node 12: keys 16 (t=0.66666698) (0.63076961, -0.12642866, -0.00977337,
  // -0.76553899) and 17 (t=0.70833302) (0.63035977, -0.13272527, -0.01175857, -0.76478243),
  // s = 0.800005.
  expect_samples(man, {{"animation_0", "node_12", 0.7f,
                        xyzw(0.63044401f, -0.13146645f, -0.01136158f, -0.76493649f)}});
  // The root's translation track (node 2): keys 16 (2.4e-08, -0.02462971, 0.65734601) and 17
  // (9.7e-09, -0.02490171, 0.65326208), lerped at s = 0.800005: (1e-08, -0.02484731, 0.65407885)
  // in node 2's parent frame. Node 0 above it has the matrix columns (1,0,0), (0,0,-1), (0,1,0)
  // (Z up to Y up), which the importer bakes into the root: (x, y, z) -> (x, z, -y).
  auto player = man.player("animation_0", false, {0});
  ASSERT_TRUE(player->has_root_translation());
  const glm::vec3 root = player->root_position(0.7);
  EXPECT_NEAR(root.x, 0.00000001f, 1e-6);
  EXPECT_NEAR(root.y, 0.65407885f, 1e-6);
  EXPECT_NEAR(root.z, 0.02484731f, 1e-6);
}

TEST(PlaybackSampling, RiggedSimpleHoldsItsFirstKeyBeforeItAndInterpolatesAfter) {
  Fixture rigged("gltf/RiggedSimple.glb");
  auto player = rigged.player("animation_0", false);
  EXPECT_NEAR(player->start(), 0.04166662f, 1e-7);  // the keys do not start at 0
  expect_samples(rigged,
                 {// Bone.001 before its first key (t=0.04166662): key 0 (-4.7e-09,
                  // 0.00028992, 4.2e-12, -0.99999994).
                  {"animation_0", "Bone.001", 0.0f, xyzw(0.0f, 0.00028992f, 0.0f, -0.99999994f)},
                  {"animation_0", "Bone.001", 0.02f, xyzw(0.0f, 0.00028992f, 0.0f, -0.99999994f)},
                  // Keys 1 (t=0.08333331) (0.01232780, 0.00028990, -3.57e-06, -0.99992400) and 2
                  // (t=0.125) (0.02469593, 0.00028983, -7.16e-06, -0.99969500), s = 0.4.
                  {"animation_0", "Bone.001", 0.1f,
                   xyzw(0.01727539f, 0.00028988f, -0.00000501f, -0.99985073f)}});
}

TEST(PlaybackSampling, SimpleSkinEqualsItsKeysSlerpedByHand) {
  Fixture skin("gltf/SimpleSkin.gltf");
  // Its one track (node 2, rotation about Z) has keys every 0.5 s: key 1 (0, 0, 0.383, 0.924),
  // key 2 (0, 0, 0.707, 0.707), key 4 (0, 0, 0.383, 0.924), key 5 (0, 0, 0, 1). The file's keys
  // are not quite unit (|key 1| = 1.00024, |key 2| = 0.99985): they are normalised, then slerped
  // (s = 0.5 between keys 1 and 2, s = 0.4 between keys 4 and 5).
  expect_samples(skin,
                 {{"animation_0", "node_2", 0.75f, xyzw(0.0f, 0.0f, 0.55567263f, 0.83140118f)},
                  {"animation_0", "node_2", 2.2f, xyzw(0.0f, 0.0f, 0.23358907f, 0.97233541f)},
                  // Past the last key (5.5 s), a one-shot clip holds it: (0, 0, 0, 1).
                  {"animation_0", "node_2", 9.0f, xyzw(0.0f, 0.0f, 0.0f, 1.0f)}});
}

// Tracks written here by hand, for the interpolations the fixtures do not use.
struct HandTrack {
  std::vector<float> times;
  std::vector<float> values;
  live_track_view view(uint32_t interpolation, uint32_t target = LIVE_TRACK_ROTATION) const {
    live_track_view track{};
    track.bone = 0;
    track.bone_name = "b0";
    track.target = target;
    track.interpolation = interpolation;
    track.key_count = static_cast<uint32_t>(times.size());
    track.times = times.data();
    track.values = values.data();
    return track;
  }
};

TEST(PlaybackSampling, StepHoldsEachKeyUntilTheNext) {
  // Two rotations about Z, 0 and 90 degrees, at 1 s and 2 s.
  const float s = std::sqrt(0.5f);
  const HandTrack keys{{1.0f, 2.0f}, {0, 0, 0, 1, 0, 0, s, s}};
  const live_track_view track = keys.view(LIVE_INTERPOLATION_STEP);
  TrackCursor cursor;
  EXPECT_LT(angle(live::playback::sample_rotation(track, 1.99f, cursor), xyzw(0, 0, 0, 1)), 1e-7);
  EXPECT_LT(angle(live::playback::sample_rotation(track, 2.0f, cursor), xyzw(0, 0, s, s)), 1e-7);
}

TEST(PlaybackSampling, CubicSplineFollowsTheGltfHermiteFormula) {
  // Translation keys (in-tangent, value, out-tangent) at t = 0 and 2: values 0 and 1 on x,
  // out-tangent of key 0 = 1, in-tangent of key 1 = 0. At s = 0.5 (t = 1), with dt = 2:
  // p = (2s^3 - 3s^2 + 1) 0 + (s^3 - 2s^2 + s) 2 * 1 + (-2s^3 + 3s^2) 1 + (s^3 - s^2) 2 * 0
  //   = 0.125 * 2 + 0.5 = 0.75.
  const HandTrack translation{{0.0f, 2.0f}, {9, 9, 9, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 7, 7, 7}};
  TrackCursor cursor;
  const glm::vec3 p = live::playback::sample_translation(
      translation.view(LIVE_INTERPOLATION_CUBIC_SPLINE, LIVE_TRACK_TRANSLATION), 1.0f, cursor);
  EXPECT_NEAR(p.x, 0.75f, 1e-6);
  EXPECT_NEAR(p.y, 0.0f, 1e-6);
  // Rotations: values identity and 90 degrees about Z with zero tangents; at s = 0.5 the Hermite
  // blend is 0.5 (0,0,0,1) + 0.5 (0,0,s,s) = (0, 0, 0.35355, 0.85355), normalised: 22.5 degrees
  // about Z, (0, 0, 0.38268343, 0.92387953).
  const float s = std::sqrt(0.5f);
  const HandTrack rotation{
      {0.0f, 2.0f}, {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, s, s, 0, 0, 0, 0}};
  const glm::quat q =
      live::playback::sample_rotation(rotation.view(LIVE_INTERPOLATION_CUBIC_SPLINE), 1.0f, cursor);
  EXPECT_NEAR(glm::length(glm::vec4(q.x, q.y, q.z, q.w)), 1.0f, 1e-6);
  EXPECT_LT(angle(q, xyzw(0, 0, 0.38268343f, 0.92387953f)), 1e-6);
}

TEST(PlaybackSampling, LinearRotationsTakeTheShortestArc) {
  // 0 and 270 degrees about Z are 90 degrees apart the short way; the second key is written with
  // w < 0, (0, 0, sin 135, cos 135). Halfway is -45 degrees: (0, 0, -0.38268343, 0.92387953).
  const float s = std::sqrt(0.5f);
  const HandTrack keys{{0.0f, 1.0f}, {0, 0, 0, 1, 0, 0, s, -s}};
  TrackCursor cursor;
  const glm::quat q =
      live::playback::sample_rotation(keys.view(LIVE_INTERPOLATION_LINEAR), 0.5f, cursor);
  EXPECT_LT(angle(q, xyzw(0, 0, -0.38268343f, 0.92387953f)), 1e-6);
}

TEST(PlaybackSampling, TheCursorGivesWhatAFreshSearchGives) {
  // Forward, backward and jumping times over the makehuman walk: a sample with a cursor that has
  // seen other times equals a sample with a new cursor.
  Fixture walk("bvh/makehuman_walk1.bvh");
  const live_clip_view clip = walk.clip("makehuman_walk1");
  std::mt19937 random(3);
  std::uniform_real_distribution<float> time(-0.1f, 0.6f);
  for (uint32_t t = 0; t < clip.track_count; ++t) {
    const live_track_view& track = clip.tracks[t];
    if (track.target != LIVE_TRACK_ROTATION) continue;
    TrackCursor kept;
    for (int k = 0; k < 200; ++k) {
      const float at = k < 100 ? k * 0.006f : time(random);
      TrackCursor fresh;
      const glm::quat a = live::playback::sample_rotation(track, at, kept);
      const glm::quat b = live::playback::sample_rotation(track, at, fresh);
      ASSERT_LT(angle(a, b), 1e-6) << "track " << t << " at " << at;
    }
  }
}

TEST(PlaybackSampling, TheBatchGivesWhatThePerBoneSamplerGives) {
  // sample() runs the LINEAR rotation tracks in a batch; sample_per_bone() through
  // sample_rotation(). Forward (across every key, before the first and after the last), then
  // backward and jumping times, one-shot and cyclic (the closing interval of an open cycle too),
  // on every fixture clip: within 1e-6 rad for every bone.
  struct Case {
    const char* file;
    const char* clip;
  };
  const Case cases[] = {{"gltf/Fox.glb", "Walk"},
                        {"gltf/Fox.glb", "Run"},
                        {"gltf/CesiumMan.glb", "animation_0"},
                        {"gltf/RiggedSimple.glb", "animation_0"},
                        {"gltf/SimpleSkin.gltf", "animation_0"},
                        {"bvh/makehuman_walk1.bvh", "makehuman_walk1"},
                        {"bvh/cmu_131_01_walk.bvh", "cmu_131_01_walk"}};
  bool scattered = false;
  for (const Case& c : cases) {
    Fixture fixture(c.file);
    for (bool cyclic : {false, true}) {
      SCOPED_TRACE(std::string(c.clip) + (cyclic ? " cyclic" : " one-shot"));
      auto batched = fixture.player(c.clip, cyclic);
      auto reference = fixture.player(c.clip, cyclic);
      ASSERT_GT(batched->batched_count(), 0u);
      scattered = scattered || batched->batched_count() < batched->bone_count();
      const double span = batched->end() - batched->start();
      std::vector<glm::quat> a(batched->bone_count()), b(batched->bone_count());
      std::mt19937 random(5);
      std::uniform_real_distribution<double> jump(batched->start() - 0.5, batched->end() + 2.0);
      for (int k = 0; k < 600; ++k) {
        const double time = k < 400 ? batched->start() - 0.2 + (span + 1.5) * k / 400.0
                                    : (k < 450 ? batched->end() - 0.01 * (k - 400) : jump(random));
        batched->sample(time, a.data());
        reference->sample_per_bone(time, b.data());
        for (uint32_t i = 0; i < a.size(); ++i) {
          ASSERT_LT(angle(a[i], b[i]), 1e-6) << "bone " << i << " at " << time;
          ASSERT_NEAR(glm::dot(a[i], a[i]), 1.0f, 1e-6f) << "bone " << i << " at " << time;
        }
      }
    }
  }
  // Some fixture leaves bones to the one-by-one path, so both paths meet in one pose.
  EXPECT_TRUE(scattered);
}

TEST(PlaybackSampling, SharedTablesGiveWhatThePerPlayerReloadGives) {
  // A player reading the shared interval tables and one reloading its own lanes give the same
  // floats, into glm quaternions and straight into a pose view's live_quat alike: forward over
  // every key, backward, and jumping, one-shot and cyclic, on every fixture clip.
  struct Case {
    const char* file;
    const char* clip;
  };
  const Case cases[] = {{"gltf/Fox.glb", "Walk"},
                        {"gltf/CesiumMan.glb", "animation_0"},
                        {"gltf/RiggedSimple.glb", "animation_0"},
                        {"gltf/SimpleSkin.gltf", "animation_0"},
                        {"bvh/makehuman_walk1.bvh", "makehuman_walk1"},
                        {"bvh/cmu_131_01_walk.bvh", "cmu_131_01_walk"}};
  for (const Case& c : cases) {
    Fixture fixture(c.file);
    for (bool cyclic : {false, true}) {
      SCOPED_TRACE(std::string(c.clip) + (cyclic ? " cyclic" : " one-shot"));
      auto shared = fixture.player(c.clip, cyclic);
      auto own = fixture.player(c.clip, cyclic, {}, 1.0, 0.0, false);
      ASSERT_GT(shared->shared_group_count(), 0u);
      ASSERT_EQ(own->shared_group_count(), 0u);
      const double span = shared->end() - shared->start();
      std::vector<glm::quat> a(shared->bone_count()), b(shared->bone_count());
      std::vector<live_quat> view(shared->bone_count());
      std::mt19937 random(9);
      std::uniform_real_distribution<double> jump(shared->start() - 0.5, shared->end() + 2.0);
      for (int k = 0; k < 600; ++k) {
        const double time = k < 400 ? shared->start() - 0.2 + (span + 1.5) * k / 400.0
                                    : (k < 450 ? shared->end() - 0.01 * (k - 400) : jump(random));
        shared->sample(time, a.data());
        own->sample(time, b.data());
        shared->sample(time, view.data());
        for (uint32_t i = 0; i < a.size(); ++i) {
          ASSERT_EQ(a[i], b[i]) << "bone " << i << " at " << time;
          ASSERT_EQ(view[i].x, a[i].x) << "bone " << i << " at " << time;
          ASSERT_EQ(view[i].y, a[i].y) << "bone " << i << " at " << time;
          ASSERT_EQ(view[i].z, a[i].z) << "bone " << i << " at " << time;
          ASSERT_EQ(view[i].w, a[i].w) << "bone " << i << " at " << time;
        }
      }
    }
  }
}

TEST(PlaybackSampling, PlayersOfTheSameKeysShareOneTable) {
  // Two characters loaded from the same file (their clips in memory of their own) and the tasks
  // of one character: players of the same keys share one table, and sample what a player of its
  // own gives; other keys (another clip, other bones) get tables of their own, and the tables go
  // when their players do.
  const size_t before = ClipPlayer::shared_table_count();
  {
    Fixture first("gltf/Fox.glb"), second("gltf/Fox.glb");
    auto a = first.player("Walk", true, {}, 1.0, 0.3);
    const size_t one = ClipPlayer::shared_table_count();
    ASSERT_GT(one, before);
    auto b = first.player("Walk", true, {}, 1.0, 1.1);
    auto c = second.player("Walk", true, {}, 1.0, 0.3);
    EXPECT_EQ(ClipPlayer::shared_table_count(), one);
    auto alone = second.player("Walk", true, {}, 1.0, 0.3, false);
    std::vector<glm::quat> pa(a->bone_count()), pc(c->bone_count()), po(alone->bone_count());
    for (int k = 0; k < 200; ++k) {
      const double time = 0.013 * k;
      a->sample(time, pa.data());
      c->sample(time, pc.data());
      alone->sample(time, po.data());
      for (uint32_t i = 0; i < pa.size(); ++i) {
        ASSERT_EQ(pa[i], pc[i]) << "bone " << i << " at " << time;
        ASSERT_EQ(pa[i], po[i]) << "bone " << i << " at " << time;
      }
    }
    auto run = first.player("Run", true);
    const size_t two = ClipPlayer::shared_table_count();
    EXPECT_GT(two, one);
    std::vector<uint32_t> some = first.all_bones();
    some.resize(some.size() / 2);
    auto half = first.player("Walk", true, some);
    EXPECT_GT(ClipPlayer::shared_table_count(), two);
  }
  EXPECT_EQ(ClipPlayer::shared_table_count(), before);
}

TEST(PlaybackSampling, BonesTheClipDoesNotAnimateKeepTheirRestRotation) {
  // RiggedSimple's clip animates Bone.001 only; Bone keeps its rest rotation.
  Fixture rigged("gltf/RiggedSimple.glb");
  auto player = rigged.player("animation_0", false);
  std::vector<glm::quat> pose(player->bone_count());
  player->sample(1.0, pose.data());
  const live_quat& rest = rigged.skeleton().rest_rotations[rigged.bone("Bone")];
  EXPECT_LT(angle(pose[rigged.bone("Bone")], xyzw(rest.x, rest.y, rest.z, rest.w)), 1e-7);
}

// A one-bone skeleton and a clip of one rotation track about Z, for the cycle rules.
struct OneBone {
  const char* names[1] = {"b0"};
  int32_t parents[1] = {-1};
  live_quat rest[1] = {{0, 0, 0, 1}};
  live_vec3 offsets[1] = {{0, 0, 0}};
  live_skeleton skeleton{1, names, parents, rest, offsets, 0, nullptr};
  HandTrack keys;
  live_track_view track{};
  live_clip_view clip{};
  uint32_t bone = 0;

  // Keys every 0.25 s at these angles (degrees about Z).
  explicit OneBone(const std::vector<float>& degrees) {
    for (size_t k = 0; k < degrees.size(); ++k) {
      const float half = degrees[k] * 3.14159265f / 360.0f;
      keys.times.push_back(0.25f * k);
      keys.values.insert(keys.values.end(), {0, 0, std::sin(half), std::cos(half)});
    }
    track = keys.view(LIVE_INTERPOLATION_LINEAR);
    clip = live_clip_view{"spin", 0.0f, keys.times.back(), 4.0f, 1, &track};
  }
  ClipPlayer player() const {
    live::playback::PlayerSettings settings;
    settings.clip = &clip;
    settings.skeleton = &skeleton;
    settings.bones = &bone;
    settings.bone_count = 1;
    settings.cyclic = true;
    return ClipPlayer(settings);
  }
  static double degrees_of(const glm::quat& q) {
    return 2.0 * std::atan2(q.z, q.w) * 180.0 / 3.14159265358979;
  }
};

TEST(PlaybackCycle, AClipThatRepeatsItsFirstPoseWrapsFromItsLastKeyToItsSecond) {
  // 0, 40, 80, 40, 0 degrees: the last key repeats the first; the period is the key span, 1 s.
  OneBone spin({0, 40, 80, 40, 0});
  ClipPlayer player = spin.player();
  EXPECT_TRUE(player.closed());
  EXPECT_DOUBLE_EQ(player.period(), 1.0);
  glm::quat q;
  player.sample(1.125, &q);  // = 0.125: halfway from 0 to 40
  EXPECT_NEAR(OneBone::degrees_of(q), 20.0, 1e-4);
  player.sample(3.5, &q);
  EXPECT_NEAR(OneBone::degrees_of(q), 80.0, 1e-4);
}

TEST(PlaybackCycle, AClipThatDoesNotRepeatItsFirstPoseClosesOverOneMoreFrame) {
  // 0, 90, 180, 270 degrees at 4 keys per second: a steady spin whose last key is not the first.
  // The period is the span plus one frame, 1 s, and the closing frame goes on at the same speed,
  // from 270 to 360 (= 0) degrees: the spin stays steady across the wrap.
  OneBone spin({0, 90, 180, 270});
  ClipPlayer player = spin.player();
  EXPECT_FALSE(player.closed());
  EXPECT_FLOAT_EQ(player.frame_interval(), 0.25f);
  EXPECT_DOUBLE_EQ(player.period(), 1.0);
  glm::quat previous;
  player.sample(0.0, &previous);
  for (int k = 1; k <= 120; ++k) {  // 3 cycles at 40 frames per second
    glm::quat q;
    player.sample(k / 40.0, &q);
    EXPECT_NEAR(angle(previous, q) * 180.0 / 3.14159265358979, 9.0, 1e-3) << "frame " << k;
    previous = q;
  }
  glm::quat q;
  player.sample(0.875, &q);  // halfway through the closing frame: 315 degrees
  EXPECT_NEAR(angle(q, xyzw(0, 0, std::sin(315.0f * 3.14159265f / 360.0f),
                            std::cos(315.0f * 3.14159265f / 360.0f))),
              0.0, 1e-5);
}

// The largest change of angular velocity (rad per frame, as a rotation vector in the parent's
// frame) of any bone between consecutive frames at 30 fps, at the wraps and elsewhere, over
// three cycles.
struct VelocityJumps {
  double at_wraps = 0.0;
  double elsewhere = 0.0;
};

glm::dvec3 rotation_vector(const glm::quat& from, const glm::quat& to) {
  glm::dquat r = glm::dquat(to) * glm::conjugate(glm::dquat(from));
  if (r.w < 0) r = -r;
  const glm::dvec3 v(r.x, r.y, r.z);
  const double s = glm::length(v);
  return s < 1e-12 ? 2.0 * v : v * (2.0 * std::atan2(s, r.w) / s);
}

VelocityJumps velocity_jumps(ClipPlayer& player, double fps) {
  const uint32_t bones = player.bone_count();
  const int frames = static_cast<int>(3 * player.period() * fps) + 2;
  std::vector<std::vector<glm::quat>> poses(frames, std::vector<glm::quat>(bones));
  for (int k = 0; k < frames; ++k)
    player.sample(player.start() + k / fps, poses[k].data());
  VelocityJumps jumps;
  for (int k = 1; k + 1 < frames; ++k) {
    const double t0 = (k - 1) / fps, t2 = (k + 1) / fps;
    // The frames k-1..k+1 straddle a wrap when they lie in different cycles.
    const bool wrap = std::floor(t0 / player.period()) != std::floor(t2 / player.period());
    for (uint32_t b = 0; b < bones; ++b) {
      const glm::dvec3 before = rotation_vector(poses[k - 1][b], poses[k][b]);
      const glm::dvec3 after = rotation_vector(poses[k][b], poses[k + 1][b]);
      double& worst = wrap ? jumps.at_wraps : jumps.elsewhere;
      worst = std::max(worst, glm::length(after - before));
    }
  }
  return jumps;
}

TEST(PlaybackCycle, TheMakehumanWalkShowsNoJumpInAngularVelocityAtTheWrap) {
  Fixture walk("bvh/makehuman_walk1.bvh");
  auto player = walk.player("makehuman_walk1", true);
  const VelocityJumps jumps = velocity_jumps(*player, 30.0);
  EXPECT_GT(jumps.elsewhere, 0.0);
  EXPECT_LE(jumps.at_wraps, jumps.elsewhere)
      << "closed " << player->closed() << ", period " << player->period();
}

TEST(PlaybackCycle, TheFoxWalkShowsNoJumpInAngularVelocityAtTheWrap) {
  Fixture fox("gltf/Fox.glb");
  auto player = fox.player("Walk", true);
  const VelocityJumps jumps = velocity_jumps(*player, 30.0);
  EXPECT_GT(jumps.elsewhere, 0.0);
  EXPECT_LE(jumps.at_wraps, jumps.elsewhere)
      << "closed " << player->closed() << ", period " << player->period();
}

TEST(PlaybackRootMotion, NCyclesMoveTheRootNTimesThePerCycleDisplacement) {
  // cmu_131_01_walk.bvh: the Hips' first position (5.2300, 16.9002, -33.8986) and last (2.2348,
  // 16.0803, 11.9624), at the guessed 0.1 m per unit, 994 frames at 120 fps. Its last pose is not
  // its first, so a cycle is the span plus one frame and travels span-plus-one-frame / span times
  // the horizontal first-to-last displacement.
  Fixture cmu("bvh/cmu_131_01_walk.bvh");
  auto player = cmu.player("cmu_131_01_walk", true);
  ASSERT_TRUE(player->has_root_translation());
  ASSERT_FALSE(player->closed());
  const double scale = player->period() / (player->end() - player->start());
  const glm::dvec3 expected((2.2348 - 5.2300) * 0.1 * scale, 0.0,
                            (11.9624 + 33.8986) * 0.1 * scale);
  const glm::vec3 d = player->cycle_displacement();
  EXPECT_NEAR(d.x, expected.x, 1e-4);
  EXPECT_NEAR(d.y, 0.0, 1e-7);
  EXPECT_NEAR(d.z, expected.z, 1e-4);
  for (double from : {0.0, 1.3, 5.0}) {
    const glm::vec3 origin = player->root_position(from);
    for (int n = 1; n <= 4; ++n) {
      const glm::vec3 moved = player->root_position(from + n * player->period()) - origin;
      EXPECT_NEAR(moved.x, n * d.x, 2e-4) << n << " cycles from " << from;
      EXPECT_NEAR(moved.y, 0.0, 2e-4) << n << " cycles from " << from;
      EXPECT_NEAR(moved.z, n * d.z, 2e-4) << n << " cycles from " << from;
    }
  }
  // No jump across a wrap: over the frame before it, the closing frame and the frame after, the
  // root moves no more than about one frame's mean travel on the ground (4.6 m over 994 frames: 4.6
  // mm). (This walk is no real cycle: its height differs by 8 cm between its ends, closed over the
  // closing frame.)
  const double frame = 1.0 / 120.0;
  const double wrap = player->start() + player->period();
  const float per_frame = glm::length(d) / 994.0f;
  for (double at : {wrap - 2 * frame, wrap - frame, wrap}) {
    glm::vec3 step = player->root_position(at + frame) - player->root_position(at);
    step.y = 0.0f;
    EXPECT_LT(glm::length(step), 1.5f * per_frame) << at;
  }
}

TEST(PlaybackRootMotion, TheHeadingTurnsTheTravelOntoIt) {
  using live::playback::heading_yaw;
  using live::playback::yaw_rotation;
  const glm::vec3 travel(-0.3f, 0.0f, 4.6f);
  for (float heading_deg : {0.0f, 90.0f, -45.0f, 180.0f}) {
    const float heading = heading_deg * 3.14159265f / 180.0f;
    const glm::vec3 turned = yaw_rotation(heading_yaw(travel, heading)) * travel;
    EXPECT_NEAR(turned.x / glm::length(turned), std::sin(heading), 1e-5) << heading_deg;
    EXPECT_NEAR(turned.z / glm::length(turned), std::cos(heading), 1e-5) << heading_deg;
    EXPECT_NEAR(turned.y, 0.0f, 1e-6);
  }
}

TEST(PlaybackEntry, ClosestChoosesFrameKWhenStartingFromFrameKsPose) {
  for (const auto& [file, clip] : {std::pair<std::string, std::string>{"gltf/Fox.glb", "Walk"},
                                   {"bvh/makehuman_walk1.bvh", "makehuman_walk1"}}) {
    Fixture fixture(file);
    auto player = fixture.player(clip, true);
    ASSERT_GT(player->frame_count(), 8u);
    std::vector<glm::quat> pose(player->bone_count());
    for (uint32_t k : {0u, 1u, 5u, player->frame_count() / 2, player->frame_count() - 1}) {
      player->sample(player->frame_time(k), pose.data());
      double time = -1.0;
      EXPECT_EQ(player->closest_frame(pose.data(), glm::quat(1, 0, 0, 0), &time), k) << clip;
      EXPECT_DOUBLE_EQ(time, player->frame_time(k));
    }
  }
}

TEST(PlaybackEntry, TheFramesOfAClosedCycleLeaveOutItsRepeatedLastFrame) {
  OneBone closed({0, 40, 80, 40, 0});
  EXPECT_EQ(closed.player().frame_count(), 4u);
  OneBone open({0, 90, 180, 270});
  EXPECT_EQ(open.player().frame_count(), 4u);
}

}  // namespace
}  // namespace live::test::playback
