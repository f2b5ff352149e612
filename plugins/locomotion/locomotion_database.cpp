#include "locomotion_database.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "playback_player.hpp"

namespace live::locomotion {
namespace {

constexpr float kPi = 3.14159265358979323846f;
// A foot joint counts as planted within this height of its lowest over the clip, moving slower
// than kContactSpeed horizontally.
constexpr float kContactHeight = 0.03f;
constexpr float kContactSpeed = 0.3f;
// A clip whose feet never come this near the ground was read with its root lifted (some BVH
// files give the root's positions on top of its OFFSET); it is put back on the ground.
constexpr float kFloatingFeet = 0.15f;
// The facing is the hips' left-right axis averaged over this many seconds on each side.
constexpr float kFacingWindow = 0.5f;
// Walking is at least this fraction of the loop's speed.
constexpr float kSteadyFraction = 0.85f;
// A turn on the spot: slower than kSlowSpeed, turning by at least kTurnAngle (it begins once the
// facing has moved by kTurnOnset), left for the loop at a match cost below kTurnMatch.
constexpr float kSlowSpeed = 0.5f;
constexpr float kTurnAngle = 60.0f * 3.14159265358979323846f / 180.0f;
constexpr float kTurnOnset = 10.0f * 3.14159265358979323846f / 180.0f;
constexpr float kTurnMatch = 3.0f;
// A stop's straight stretch turns by less than this before it stands.
constexpr float kStraightAngle = 20.0f * kPi / 180.0f;

glm::quat yaw_quat(float yaw) {
  return glm::quat(std::cos(0.5f * yaw), 0.0f, std::sin(0.5f * yaw), 0.0f);
}

glm::vec3 to_glm(const live_vec3& v) {
  return glm::vec3(v.x, v.y, v.z);
}

// World positions of every joint from local rotations and the root's translation.
void forward_kinematics(const live_skeleton& skeleton, const glm::quat* local,
                        const glm::vec3& root, glm::quat* world_rotations,
                        glm::vec3* world_positions) {
  for (uint32_t b = 0; b < skeleton.bone_count; ++b) {
    const int32_t parent = skeleton.parents[b];
    if (parent < 0) {
      world_rotations[b] = local[b];
      world_positions[b] = root;
      continue;
    }
    world_rotations[b] = world_rotations[parent] * local[b];
    world_positions[b] =
        world_positions[parent] + world_rotations[parent] * to_glm(skeleton.rest_offsets[b]);
  }
}

// The yaw a left-right axis faces: forward = left x up.
float facing_of(const glm::vec3& left) {
  return std::atan2(-left.z, left.x);
}

}  // namespace

glm::vec2 turn(const glm::vec2& v, float yaw) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  return glm::vec2(v.x * c + v.y * s, -v.x * s + v.y * c);
}

float wrap_angle(float angle) {
  angle = std::fmod(angle + kPi, 2.0f * kPi);
  if (angle <= 0.0f) angle += 2.0f * kPi;
  return angle - kPi;
}

Ground compose(const Ground& frame, const Ground& local) {
  return Ground{frame.position + turn(local.position, frame.yaw), frame.yaw + local.yaw};
}

Ground relative(const Ground& from, const Ground& to) {
  return Ground{turn(to.position - from.position, -from.yaw), to.yaw - from.yaw};
}

bool Database::sample_clip(const DatabaseSettings& settings, const live_clip_view& view, bool pose,
                           ClipData& out, std::string& error) {
  const live_skeleton& skeleton = *settings.skeleton;
  const uint32_t n = skeleton.bone_count;
  std::vector<uint32_t> bones(n);
  for (uint32_t b = 0; b < n; ++b)
    bones[b] = b;
  playback::PlayerSettings player_settings;
  player_settings.clip = &view;
  player_settings.skeleton = &skeleton;
  player_settings.bones = bones.data();
  player_settings.bone_count = n;
  playback::ClipPlayer player(player_settings);

  out.name = view.name != nullptr ? view.name : "";
  out.rate = view.frame_rate > 0.0f ? view.frame_rate : 30.0f;
  const float duration = view.end_time - view.start_time;
  out.frame_count = static_cast<uint32_t>(std::floor(duration * out.rate + 1e-3f)) + 1;
  // A standing pose may be a single key: two frames of it, so that it interpolates like a clip.
  if (pose) out.frame_count = std::max(out.frame_count, 2u);
  if (!pose && out.frame_count < 8) {
    error = "clip \"" + out.name + "\" is too short to walk with (" +
            std::to_string(out.frame_count) + " frames)";
    return false;
  }
  out.first_rotation = static_cast<uint32_t>(rotations_.size());
  rotations_.resize(rotations_.size() + size_t{out.frame_count} * n);
  out.frames.assign(out.frame_count, Frame{});

  // Pass 1: poses and world joints; the facing before it is averaged.
  std::vector<glm::quat> world_rotations(n);
  std::vector<glm::vec3> world(n);
  std::vector<std::array<glm::vec3, 5>> joints(out.frame_count);  // hips, feet[2][2]
  std::vector<glm::vec2> forward(out.frame_count);
  const glm::vec3 rest_root = to_glm(skeleton.rest_offsets[0]);
  std::vector<float> lowest(out.frame_count, HUGE_VALF);
  for (uint32_t f = 0; f < out.frame_count; ++f) {
    const double time = view.start_time + f / static_cast<double>(out.rate);
    glm::quat* local = rotations_.data() + out.first_rotation + size_t{f} * n;
    player.sample(time, local);
    const glm::vec3 root = player.has_root_translation() ? player.root_position(time) : rest_root;
    forward_kinematics(skeleton, local, root, world_rotations.data(), world.data());
    joints[f] = {world[0], world[settings.feet[0].heel], world[settings.feet[0].toe],
                 world[settings.feet[1].heel], world[settings.feet[1].toe]};
    for (uint32_t j = 1; j < 5; ++j)
      lowest[f] = std::min(lowest[f], joints[f][j].y);
    const glm::vec3 left = world[settings.left_hip] - world[settings.right_hip];
    const float yaw = facing_of(left);
    forward[f] = glm::vec2(std::sin(yaw), std::cos(yaw));
  }
  // The clip's ground: its feet's lowest joint, a frame in twenty lower (see align_grounds()).
  std::sort(lowest.begin(), lowest.end());
  out.ground_height = lowest[lowest.size() / 20];
  const float lift = 0.0f;

  // Pass 2: ground frames (the averaged facing, unwrapped), the hips' rotation relative to them.
  const int window = static_cast<int>(std::lround(kFacingWindow * out.rate));
  float previous_yaw = 0.0f;
  for (uint32_t f = 0; f < out.frame_count; ++f) {
    glm::vec2 sum(0.0f);
    for (int k = -window; k <= window; ++k) {
      const int g = std::clamp(static_cast<int>(f) + k, 0, static_cast<int>(out.frame_count) - 1);
      sum += forward[g];
    }
    float yaw = std::atan2(sum.x, sum.y);
    if (f > 0) yaw = previous_yaw + wrap_angle(yaw - previous_yaw);
    previous_yaw = yaw;
    Frame& frame = out.frames[f];
    frame.ground = Ground{glm::vec2(joints[f][0].x, joints[f][0].z), yaw};
    glm::quat* local = rotations_.data() + out.first_rotation + size_t{f} * n;
    local[0] = glm::normalize(yaw_quat(-yaw) * local[0]);
    const auto relative_joint = [&](const glm::vec3& p) {
      const glm::vec2 xz = turn(glm::vec2(p.x, p.z) - frame.ground.position, -yaw);
      return glm::vec3(xz.x, p.y - lift, xz.y);
    };
    frame.hips_offset = relative_joint(joints[f][0]);
    for (uint32_t foot = 0; foot < 2; ++foot)
      for (uint32_t j = 0; j < 2; ++j)
        frame.feet[foot][j] = relative_joint(joints[f][1 + 2 * foot + j]);
  }
  derive_motion(joints, lift, out);
  for (Frame& frame : out.frames)
    frame.to_end = relative(frame.ground, out.frames.back().ground);
  return true;
}

// Speeds, distances, contacts and the raw features of a sampled clip.
void Database::derive_motion(const std::vector<std::array<glm::vec3, 5>>& joints, float lift,
                             ClipData& out) {
  const uint32_t count = out.frame_count;
  std::array<float, 4> floor_of{HUGE_VALF, HUGE_VALF, HUGE_VALF, HUGE_VALF};
  for (uint32_t f = 0; f < count; ++f)
    for (uint32_t j = 0; j < 4; ++j)
      floor_of[j] = std::min(floor_of[j], joints[f][1 + j].y - lift);
  for (uint32_t f = 0; f < count; ++f) {
    const uint32_t a = f > 0 ? f - 1 : 0, b = std::min(f + 1, count - 1);
    const float span = (b - a) / out.rate;
    Frame& frame = out.frames[f];
    const float yaw = frame.ground.yaw;
    const auto velocity = [&](uint32_t joint) {
      const glm::vec3 d = (joints[b][joint] - joints[a][joint]) / span;
      const glm::vec2 xz = turn(glm::vec2(d.x, d.z), -yaw);
      return glm::vec3(xz.x, d.y, xz.y);
    };
    frame.speed = glm::length(out.frames[b].ground.position - out.frames[a].ground.position) / span;
    if (f > 0) {
      frame.distance = out.frames[f - 1].distance +
                       glm::length(frame.ground.position - out.frames[f - 1].ground.position);
    }
    for (uint32_t foot = 0; foot < 2; ++foot) {
      bool planted = false;
      for (uint32_t j = 0; j < 2; ++j) {
        const uint32_t joint = 1 + 2 * foot + j;
        const glm::vec3 v = velocity(joint);
        const float height = joints[f][joint].y - lift;
        planted = planted || (height < floor_of[2 * foot + j] + kContactHeight &&
                              std::hypot(v.x, v.z) < kContactSpeed);
      }
      frame.contact[foot] = planted;
    }
    const glm::vec3 raw[5] = {frame.feet[0][0], frame.feet[1][0], velocity(1), velocity(3),
                              velocity(0)};
    for (uint32_t k = 0; k < 5; ++k)
      for (uint32_t c = 0; c < 3; ++c)
        frame.features[3 * k + c] = raw[k][c];
  }
}

void Database::align_grounds() {
  // Clips of one character stand on one ground: a clip whose ground (see sample_clip) is more
  // than 2 cm off the first grounded clip's is moved onto it. Files read right are left alone;
  // a take read with its root lifted (some BVH files give the root's positions on top of its
  // OFFSET) comes down, and is reported.
  float reference = 0.02f;
  for (const ClipData& clip : clips_) {
    if (clip.ground_height < kFloatingFeet) {
      reference = clip.ground_height;
      break;
    }
  }
  for (ClipData& clip : clips_) {
    const float shift = clip.ground_height - reference;
    if (std::abs(shift) <= 0.02f) continue;
    if (std::abs(shift) > kFloatingFeet) lifted_.push_back(clip.name);
    for (Frame& frame : clip.frames) {
      frame.hips_offset.y -= shift;
      for (auto& foot : frame.feet)
        for (glm::vec3& joint : foot)
          joint.y -= shift;
      frame.features[1] -= shift;  // the heels' heights (not yet scaled)
      frame.features[4] -= shift;
    }
    clip.ground_height = reference;
  }
}

void Database::scale_features() {
  // Each group of features (foot positions, foot velocities, hips velocity) is divided by its
  // mean standard deviation over the database, so that metres and metres per second weigh alike.
  constexpr uint32_t kGroups[3][2] = {{0, 6}, {6, 12}, {12, 15}};
  constexpr float kWeights[3] = {1.0f, 1.0f, 1.5f};
  double sum[kFeatureCount] = {}, squares[kFeatureCount] = {};
  double count = 0.0;
  for (const ClipData& clip : clips_)
    for (const Frame& frame : clip.frames) {
      for (uint32_t k = 0; k < kFeatureCount; ++k) {
        sum[k] += frame.features[k];
        squares[k] += double{frame.features[k]} * frame.features[k];
      }
      count += 1.0;
    }
  for (uint32_t g = 0; g < 3; ++g) {
    double spread = 0.0;
    for (uint32_t k = kGroups[g][0]; k < kGroups[g][1]; ++k) {
      const double mean = sum[k] / count;
      spread += std::sqrt(std::max(0.0, squares[k] / count - mean * mean));
    }
    spread /= (kGroups[g][1] - kGroups[g][0]);
    const float scale = kWeights[g] / static_cast<float>(std::max(spread, 1e-3));
    for (ClipData& clip : clips_)
      for (Frame& frame : clip.frames)
        for (uint32_t k = kGroups[g][0]; k < kGroups[g][1]; ++k)
          frame.features[k] *= scale;
  }
}

float Database::match_cost(const Frame& from, const Frame& to) const {
  float cost = 0.0f;
  for (uint32_t k = 0; k < kFeatureCount; ++k) {
    const float d = from.features[k] - to.features[k];
    cost += d * d;
  }
  return cost;
}

bool Database::find_loop(std::string& error) {
  const ClipData& walk = clips_[kWalkClip];
  const uint32_t n = walk.frame_count;
  std::vector<float> speeds;
  for (const Frame& frame : walk.frames)
    speeds.push_back(frame.speed);
  std::nth_element(speeds.begin(), speeds.begin() + n / 2, speeds.end());
  const float typical = speeds[n / 2];
  if (typical < 0.3f) {
    error = "walk clip \"" + walk.name + "\" does not walk (its median speed is " +
            std::to_string(typical) + " m/s)";
    return false;
  }
  // A closed cycle loops whole; otherwise the best pair of steady frames 0.8 to 2.5 s apart.
  if (match_cost(walk.frames[0], walk.frames[n - 1]) < 0.05f) {
    loop_first_ = 0;
    loop_last_ = n - 1;
  } else {
    const uint32_t shortest = static_cast<uint32_t>(0.8f * walk.rate);
    const uint32_t longest = static_cast<uint32_t>(2.5f * walk.rate);
    float best = HUGE_VALF;
    for (uint32_t i = 0; i < n; ++i) {
      if (walk.frames[i].speed < kSteadyFraction * typical) continue;
      for (uint32_t j = i + shortest; j < n && j <= i + longest; ++j) {
        if (walk.frames[j].speed < kSteadyFraction * typical) continue;
        const float cost = match_cost(walk.frames[i], walk.frames[j]);
        if (cost < best) {
          best = cost;
          loop_first_ = i;
          loop_last_ = j;
        }
      }
    }
    if (best == HUGE_VALF) {
      error = "walk clip \"" + walk.name + "\" has no steady stretch of 0.8 s to loop over";
      return false;
    }
  }
  const float seconds = (loop_last_ - loop_first_) / walk.rate;
  walk_speed_ = (walk.frames[loop_last_].distance - walk.frames[loop_first_].distance) / seconds;
  return true;
}

// The steady frame of [first, last] of a clip that best matches a loop frame: where a start
// leaves its clip for the loop.
void Database::exit_into_loop(uint32_t clip, uint32_t first, uint32_t last, StartData& start) {
  const ClipData& data = clips_[clip];
  const ClipData& walk = clips_[kWalkClip];
  start.to_loop = Match{};
  for (uint32_t f = first; f <= last; ++f) {
    for (uint32_t g = loop_first_; g < loop_last_; ++g) {
      const float cost = match_cost(data.frames[f], walk.frames[g]);
      if (cost < start.to_loop.cost) {
        start.to_loop = Match{g, cost};
        start.exit = f;
      }
    }
  }
}

bool Database::find_start(bool captured, std::string& error) {
  StartData plain;
  if (!captured) {
    // No start step: the walk begins in its loop, straight from the pose it starts from.
    plain.clip = kStartClip;
    plain.entry = plain.onset = plain.exit = loop_first_;
    plain.to_loop = Match{loop_first_, 0.0f};
    starts_.push_back(plain);
    return true;
  }
  const ClipData& start = clips_[kStartClip];
  const uint32_t n = start.frame_count;
  uint32_t onset = 0;
  while (onset < n && start.frames[onset].speed < 0.15f)
    ++onset;
  uint32_t steady = onset;
  while (steady < n && start.frames[steady].speed < kSteadyFraction * walk_speed_)
    ++steady;
  if (onset >= n || steady + 2 >= n) {
    error = "start clip \"" + start.name + "\" does not reach the walk's speed (" +
            std::to_string(walk_speed_) + " m/s) from standing";
    return false;
  }
  plain.clip = kStartClip;
  plain.entry = onset > static_cast<uint32_t>(0.3f * start.rate)
                    ? onset - static_cast<uint32_t>(0.3f * start.rate)
                    : 0;
  plain.onset = onset;
  exit_into_loop(kStartClip, steady,
                 std::min(n - 2, steady + static_cast<uint32_t>(1.5f * start.rate)), plain);
  starts_.push_back(plain);
  return true;
}

void Database::find_turning_starts(uint32_t clip) {
  // A turn on the spot: a stretch slower than kSlowSpeed over which the facing turns by more than
  // kTurnAngle, walking away after it. Entered at its slowest frame before it turns, left for
  // the loop from its steady walking after.
  const ClipData& data = clips_[clip];
  const uint32_t n = data.frame_count;
  uint32_t f = 0;
  while (f < n) {
    if (data.frames[f].speed >= kSlowSpeed) {
      ++f;
      continue;
    }
    uint32_t g = f;
    while (g + 1 < n && data.frames[g + 1].speed < kSlowSpeed)
      ++g;
    // The turn: from the region's start to where the facing settles after it.
    const float begin_yaw = data.frames[f].ground.yaw;
    uint32_t turning = f;
    while (turning < g && std::abs(data.frames[turning].ground.yaw - begin_yaw) < kTurnOnset)
      ++turning;
    uint32_t entry = f;
    for (uint32_t k = f; k <= turning; ++k)
      if (data.frames[k].speed < data.frames[entry].speed) entry = k;
    uint32_t steady = g;
    while (steady < n && data.frames[steady].speed < kSteadyFraction * walk_speed_)
      ++steady;
    const uint32_t window = static_cast<uint32_t>(1.0f * data.rate);
    if (steady + 2 < n && steady <= g + 2 * window) {
      StartData start;
      start.clip = clip;
      start.entry = entry;
      exit_into_loop(clip, steady, std::min(n - 2, steady + window), start);
      start.turn = data.frames[start.exit].ground.yaw - data.frames[entry].ground.yaw;
      // It walks (and may be stopped from) once the facing is within 15 degrees of its end.
      start.onset = entry;
      while (start.onset < start.exit &&
             std::abs(data.frames[start.exit].ground.yaw - data.frames[start.onset].ground.yaw) >
                 kTurnOnset * 1.5f)
        ++start.onset;
      if (std::abs(start.turn) >= kTurnAngle && start.to_loop.cost < kTurnMatch)
        starts_.push_back(start);
    }
    f = g + 1;
  }
}

bool Database::find_stop(uint32_t clip, std::string& error) {
  const ClipData& data = clips_[clip];
  const uint32_t n = data.frame_count;
  if (data.frames[n - 1].speed > 0.15f) {
    error = "stop clip \"" + data.name + "\" does not end standing (it ends at " +
            std::to_string(data.frames[n - 1].speed) + " m/s)";
    return false;
  }
  uint32_t settle = n - 1;
  while (settle > 0 && data.frames[settle - 1].speed < 0.1f)
    --settle;
  const float end_yaw = data.frames[n - 1].ground.yaw;
  uint32_t first = settle;
  while (first > 0 && std::abs(data.frames[first - 1].ground.yaw - end_yaw) < kStraightAngle &&
         data.frames[first - 1].speed > 0.05f)
    --first;
  // Entries stop a few frames before it settles: a stop needs a step to come to rest.
  const uint32_t margin = static_cast<uint32_t>(0.3f * data.rate);
  if (first + margin >= settle) {
    error = "stop clip \"" + data.name + "\" has no straight walking before it stops";
    return false;
  }
  stops_.push_back(StopData{clip, first, settle - margin, settle});
  return true;
}

void Database::add_pose_stop(uint32_t clip) {
  stops_.push_back(StopData{clip, 0, 0, 0, true});
}

void Database::match_stops() {
  // Every pose-matched entry of a stop's straight stretch (a local minimum of the cost, one a
  // step cycle or so), best first: entering earlier walks longer in the stop clip, which is how
  // a stop lands on a goal at any distance.
  walking_frames_.clear();
  for (StartData& start : starts_) {
    start.first_walking = static_cast<uint32_t>(walking_frames_.size());
    for (uint32_t f = start.onset; f <= start.exit; ++f)
      walking_frames_.emplace_back(start.clip, f);
  }
  loop_walking_ = static_cast<uint32_t>(walking_frames_.size());
  for (uint32_t f = loop_first_; f < loop_last_; ++f)
    walking_frames_.emplace_back(kWalkClip, f);
  const uint32_t walking = static_cast<uint32_t>(walking_frames_.size());
  stop_matches_.assign(size_t{walking} * stops_.size() * kEntriesPerStop, Match{});
  std::vector<float> costs;
  std::vector<Match> minima;
  bool double_support = false;
  for (uint32_t f = loop_first_; f < loop_last_; ++f) {
    const Frame& frame = clips_[kWalkClip].frames[f];
    double_support = double_support || (frame.contact[0] && frame.contact[1]);
  }
  for (uint32_t w = 0; w < walking; ++w) {
    const Frame& from = clips_[walking_frames_[w].first].frames[walking_frames_[w].second];
    for (uint32_t s = 0; s < stops_.size(); ++s) {
      const StopData& stop = stops_[s];
      if (stop.pose) {
        // Into a standing pose from a frame with both feet on the ground, when the walk has
        // any (a keyed walk whose feet slide has none: then from any frame).
        const bool both = from.contact[0] && from.contact[1];
        Match* out = &stop_matches_[(size_t{w} * stops_.size() + s) * kEntriesPerStop];
        if (both || !double_support)
          out[0] = Match{0, match_cost(from, clips_[stop.clip].frames[0])};
        continue;
      }
      costs.clear();
      for (uint32_t e = stop.first_entry; e <= stop.last_entry; ++e)
        costs.push_back(match_cost(from, clips_[stop.clip].frames[e]));
      minima.clear();
      const int count = static_cast<int>(costs.size());
      for (int e = 0; e < count; ++e) {
        bool minimum = true;
        for (int k = std::max(0, e - 4); k <= std::min(count - 1, e + 4) && minimum; ++k)
          minimum = k == e || costs[k] > costs[e] || (costs[k] == costs[e] && k > e);
        if (minimum) minima.push_back(Match{stop.first_entry + static_cast<uint32_t>(e), costs[e]});
      }
      std::sort(minima.begin(), minima.end(),
                [](const Match& a, const Match& b) { return a.cost < b.cost; });
      Match* out = &stop_matches_[(size_t{w} * stops_.size() + s) * kEntriesPerStop];
      for (uint32_t k = 0; k < kEntriesPerStop && k < minima.size(); ++k)
        out[k] = minima[k];
    }
  }
}

uint32_t Database::walking_index(uint32_t clip, uint32_t frame) const {
  if (clip == kWalkClip && frame >= loop_first_ && frame < loop_last_)
    return loop_walking_ + frame - loop_first_;
  for (const StartData& start : starts_)
    if (start.clip == clip && frame >= start.onset && frame <= start.exit)
      return start.first_walking + frame - start.onset;
  return UINT32_MAX;
}

bool Database::walking(uint32_t clip, uint32_t frame) const {
  return walking_index(clip, frame) != UINT32_MAX;
}

Match Database::stop_entry(uint32_t clip, uint32_t frame, uint32_t stop, uint32_t k) const {
  const uint32_t w = walking_index(clip, frame);
  if (w == UINT32_MAX || stop >= stops_.size() || k >= kEntriesPerStop) return Match{};
  return stop_matches_[(size_t{w} * stops_.size() + stop) * kEntriesPerStop + k];
}

const Match* Database::stop_entries(uint32_t clip, uint32_t frame) const {
  const uint32_t w = walking_index(clip, frame);
  return w == UINT32_MAX ? nullptr : &stop_matches_[size_t{w} * stops_.size() * kEntriesPerStop];
}

bool Database::next_walking(uint32_t& clip, uint32_t& frame) const {
  if (clip == kWalkClip && frame >= loop_first_ && frame < loop_last_) {
    frame = frame + 1 >= loop_last_ ? loop_first_ : frame + 1;
    return true;
  }
  for (const StartData& start : starts_) {
    if (start.clip != clip || frame < start.entry || frame > start.exit) continue;
    if (frame < start.exit) {
      ++frame;
    } else {
      clip = kWalkClip;
      frame = start.to_loop.frame;
    }
    return true;
  }
  return false;
}

bool Database::build(const DatabaseSettings& settings, Database& out, std::string& error) {
  out = Database{};
  out.bone_count_ = settings.skeleton->bone_count;
  const bool captured_start = settings.start_clip != nullptr;
  std::vector<const live_clip_view*> views = {
      captured_start ? settings.start_clip : settings.walk_clip, settings.walk_clip};
  views.insert(views.end(), settings.stop_clips.begin(), settings.stop_clips.end());
  if (settings.stand_clip != nullptr) views.push_back(settings.stand_clip);
  out.clips_.resize(views.size());
  for (size_t c = 0; c < views.size(); ++c) {
    const bool pose = settings.stand_clip != nullptr && c + 1 == views.size();
    if (!out.sample_clip(settings, *views[c], pose, out.clips_[c], error)) return false;
  }
  out.align_grounds();
  out.scale_features();
  if (!out.find_loop(error) || !out.find_start(captured_start, error)) return false;
  const uint32_t stop_end =
      static_cast<uint32_t>(views.size()) - (settings.stand_clip != nullptr ? 1 : 0);
  // A clip that does not stop is left out (the default list names every walking turn, and some
  // takes end walking); the walk needs one that does.
  std::string why;
  for (uint32_t c = 2; c < stop_end; ++c)
    if (!out.find_stop(c, why)) out.skipped_.push_back(why);
  if (out.stops_.empty() && settings.stand_clip != nullptr) out.add_pose_stop(stop_end);
  for (uint32_t c = 2; c < stop_end; ++c)
    out.find_turning_starts(c);
  if (out.stops_.empty()) {
    error = "none of the stop clips stops";
    for (const std::string& reason : out.skipped_)
      error += "; " + reason;
    return false;
  }
  out.match_stops();
  return true;
}

}  // namespace live::locomotion
