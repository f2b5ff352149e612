#include "locomotion_walker.hpp"

#include <algorithm>
#include <cmath>

#include "playback_player.hpp"

namespace live::locomotion {
namespace {

constexpr float kPi = 3.14159265358979323846f;
// How far ahead a plan looks, in seconds of walking.
constexpr float kPlanHorizon = 4.0f;
// A stop is entered only from a pose this close to its entry (see Database::match_cost).
constexpr float kMaxEntryCost = 3.0f;
// The farthest from the stop point (along the way, and across it) a planned stop may end for
// the walker to enter it; the arrival correction takes up the rest.
constexpr float kEntryReach = 0.6f;
// The stride correction: at most this fraction of the walk's length.
constexpr float kStrideRange = 0.15f;
// Plans are made once the walk heads within this of the stop point.
constexpr float kPlanHeading = 30.0f * kPi / 180.0f;
// A pivot while both feet are planted turns this fraction of the asked yaw: turning on two
// planted feet slides one of them.
constexpr float kDoubleSupportTurn = 0.1f;
// The stop's position correction is at most this fraction of the distance the clip travels in
// the same frame, so that a planted foot slides no more than that fraction of the root's motion.
constexpr float kArrivalShare = 0.6f;
// A turn on the spot is taken for goals more than kTurnFrom to a side, when it leaves kTurnGain
// less to steer than the plain start; its captured turn is scaled by at most kTurnScale.
constexpr float kTurnFrom = 60.0f * kPi / 180.0f;
constexpr float kTurnGain = 20.0f * kPi / 180.0f;
constexpr float kTurnScale = 1.6f;
// rad/s: the fastest any bone of the output turns (the bound is 720 deg/s; the ground's
// own turn, at most slow_turn_rate, comes on top of the hips').
constexpr float kMaxAngularSpeed = 600.0f * kPi / 180.0f;

glm::quat yaw_quat(float yaw) {
  return glm::quat(std::cos(0.5f * yaw), 0.0f, std::sin(0.5f * yaw), 0.0f);
}

// The rotation vector (axis times angle) of a unit quaternion, on the shortest arc.
glm::vec3 log_rotation(glm::quat q) {
  if (q.w < 0.0f) q = -q;
  const glm::vec3 axis(q.x, q.y, q.z);
  const float s = glm::length(axis);
  if (s < 1e-7f) return 2.0f * axis;
  return axis * (2.0f * std::atan2(s, q.w) / s);
}

glm::quat exp_rotation(const glm::vec3& v) {
  const float angle = glm::length(v);
  if (angle < 1e-7f) return glm::normalize(glm::quat(1.0f, 0.5f * v.x, 0.5f * v.y, 0.5f * v.z));
  const glm::vec3 axis = v * (std::sin(0.5f * angle) / angle);
  return glm::quat(std::cos(0.5f * angle), axis.x, axis.y, axis.z);
}

// A critically damped spring decaying x (and its velocity v) towards 0, exactly over dt.
template <class T>
void decay_spring(T& x, T& v, float halflife, float dt) {
  const float y = 2.0f * 0.69314718f / std::max(halflife, 1e-4f);
  const T j = v + x * y;
  const float e = std::exp(-y * dt);
  x = e * (x + j * dt);
  v = e * (v - j * (y * dt));
}

}  // namespace

Walker::Walker(const Database& database, const WalkerSettings& settings)
    : db_(database), settings_(settings) {
  const uint32_t n = db_.bone_count();
  offsets_.assign(n, glm::vec3(0.0f));
  offset_velocities_.assign(n, glm::vec3(0.0f));
  output_.assign(n, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  previous_output_ = output_;
  sampled_ = output_;
  next_sampled_ = output_;
}

Ground Walker::ground_at(uint32_t clip, float frame) const {
  const ClipData& data = db_.clip(clip);
  const float last = static_cast<float>(data.frame_count - 1);
  frame = std::clamp(frame, 0.0f, last);
  const uint32_t i = std::min(static_cast<uint32_t>(frame), data.frame_count - 2);
  const float t = frame - static_cast<float>(i);
  const Ground& a = data.frames[i].ground;
  const Ground& b = data.frames[i + 1].ground;
  return Ground{a.position + (b.position - a.position) * t, a.yaw + (b.yaw - a.yaw) * t};
}

void Walker::sample(uint32_t clip, float frame, glm::quat* rotations, glm::vec3& hips) const {
  const ClipData& data = db_.clip(clip);
  frame = std::clamp(frame, 0.0f, static_cast<float>(data.frame_count - 1));
  const uint32_t i = std::min(static_cast<uint32_t>(frame), data.frame_count - 2);
  const float t = frame - static_cast<float>(i);
  const glm::quat* a = db_.rotations(clip, i);
  const glm::quat* b = db_.rotations(clip, i + 1);
  for (uint32_t bone = 0; bone < db_.bone_count(); ++bone)
    rotations[bone] = playback::slerp(a[bone], b[bone], t);
  hips = glm::mix(data.frames[i].hips_offset, data.frames[i + 1].hips_offset, t);
}

void Walker::start(const glm::quat* current_rotations, const glm::vec3& current_root,
                   const Ground& ground, const WalkGoal& goal) {
  ground_ = ground;
  goal_ = goal;
  phase_ = WalkPhase::start;
  stride_ = 1.0f;
  for (uint32_t b = 0; b < db_.bone_count(); ++b)
    output_[b] = glm::normalize(current_rotations[b]);
  output_[0] = glm::normalize(yaw_quat(-ground.yaw) * output_[0]);
  previous_output_ = output_;
  const glm::vec2 xz =
      turn(glm::vec2(current_root.x, current_root.z) - ground.position, -ground.yaw);
  output_hips_ = glm::vec3(xz.x, current_root.y, xz.y);
  choose_start();
  const StartData& start = db_.starts()[start_];
  jump(start.clip, static_cast<float>(start.entry), settings_.entry_halflife);
  update_output(0.0f);
}

void Walker::jump(uint32_t clip, float frame, float halflife) {
  const float rate = db_.clip(clip).rate;
  glm::vec3 hips(0.0f), next_hips(0.0f);
  sample(clip, frame, sampled_.data(), hips);
  sample(clip, frame + 1.0f, next_sampled_.data(), next_hips);
  for (uint32_t b = 0; b < db_.bone_count(); ++b) {
    const glm::vec3 source_velocity =
        log_rotation(output_[b] * glm::inverse(previous_output_[b])) / last_dt_;
    const glm::vec3 target_velocity =
        log_rotation(next_sampled_[b] * glm::inverse(sampled_[b])) * rate;
    offsets_[b] = log_rotation(output_[b] * glm::inverse(sampled_[b]));
    offset_velocities_[b] = source_velocity - target_velocity;
  }
  hips_offset_ = output_hips_ - hips;
  hips_offset_velocity_ = glm::vec3(0.0f);
  clip_ = clip;
  frame_ = frame;
  halflife_ = halflife;
}

Ground Walker::advance(float frames) {
  const Ground before = ground_at(clip_, frame_);
  const float target = frame_ + frames;
  const StartData& start = db_.starts()[start_];
  if (phase_ == WalkPhase::start && target >= static_cast<float>(start.exit)) {
    const float exit = static_cast<float>(start.exit);
    const Ground to_exit = relative(before, ground_at(clip_, exit));
    const float entry = static_cast<float>(start.to_loop.frame);
    const float over = target - exit;
    jump(Database::kWalkClip, entry + over, settings_.halflife);
    phase_ = WalkPhase::loop;
    return compose(to_exit, relative(ground_at(clip_, entry), ground_at(clip_, entry + over)));
  }
  if (phase_ == WalkPhase::loop && target >= static_cast<float>(db_.loop_last())) {
    const float last = static_cast<float>(db_.loop_last());
    const Ground to_last = relative(before, ground_at(clip_, last));
    const float first = static_cast<float>(db_.loop_first());
    const float over = target - last;
    jump(Database::kWalkClip, first + over, settings_.halflife);
    return compose(to_last, relative(ground_at(clip_, first), ground_at(clip_, first + over)));
  }
  frame_ = std::min(target, static_cast<float>(db_.clip(clip_).frame_count - 1));
  return relative(before, ground_at(clip_, frame_));
}

void Walker::pivot(float yaw) {
  const ClipData& data = db_.clip(clip_);
  const uint32_t f = std::min(static_cast<uint32_t>(std::lround(frame_)), data.frame_count - 1);
  const Frame& frame = data.frames[f];
  // Turn about the planted foot (the middle of its heel and toe), so that it stays put.
  glm::vec3 centre(0.0f);
  float weight = 1.0f;
  if (frame.contact[0] != frame.contact[1]) {
    const uint32_t foot = frame.contact[0] ? 0 : 1;
    centre = 0.5f * (frame.feet[foot][0] + frame.feet[foot][1]);
  } else if (frame.contact[0]) {
    centre = 0.25f * (frame.feet[0][0] + frame.feet[0][1] + frame.feet[1][0] + frame.feet[1][1]);
    weight = kDoubleSupportTurn;
  }
  const glm::vec2 pivot_point = ground_.position + turn(glm::vec2(centre.x, centre.z), ground_.yaw);
  const float turned = yaw * weight;
  ground_.position = pivot_point + turn(ground_.position - pivot_point, turned);
  ground_.yaw += turned;
}

void Walker::steer(float dt, float speed) {
  const glm::vec2 to = goal_.stop_point + aim_offset_ - ground_.position;
  if (glm::length(to) < 0.3f) return;  // near the end the stop takes over the facing
  const float error = wrap_angle(std::atan2(to.x, to.y) - ground_.yaw);
  const float t = std::clamp(speed / std::max(db_.walk_speed(), 0.1f), 0.0f, 1.0f);
  const float limit =
      settings_.slow_turn_rate + (settings_.turn_rate - settings_.slow_turn_rate) * t;
  pivot(std::clamp(3.0f * error, -limit, limit) * dt);
}

void Walker::choose_start() {
  // A turn on the spot when the goal is well to a side or behind and a captured turn comes near
  // enough (its turn scaled by at most kTurnScale), else the plain start, steering as it goes.
  start_ = 0;
  turn_scale_ = 1.0f;
  const glm::vec2 to = goal_.stop_point - ground_.position;
  if (glm::length(to) < 0.3f) return;
  const float angle = wrap_angle(std::atan2(to.x, to.y) - ground_.yaw);
  if (std::abs(angle) < kTurnFrom) return;
  float best = std::abs(angle) - kTurnGain;
  const std::vector<StartData>& starts = db_.starts();
  for (uint32_t s = 1; s < starts.size(); ++s) {
    const float needed = starts[s].turn + wrap_angle(angle - starts[s].turn);
    const float scale = needed / starts[s].turn;
    const float left = std::abs(needed - starts[s].turn);
    if (scale < 1.0f / kTurnScale || scale > kTurnScale || left >= best) continue;
    best = left;
    start_ = s;
    turn_scale_ = scale;
  }
}

Walker::Plan Walker::plan() const {
  Plan best;
  uint32_t clip = clip_, frame = static_cast<uint32_t>(frame_);
  if (!db_.walking(clip, frame)) return best;
  const glm::vec2 to = goal_.stop_point - ground_.position;
  const float distance = glm::length(to);
  if (distance > 1.5f && std::abs(wrap_angle(std::atan2(to.x, to.y) - ground_.yaw)) > kPlanHeading)
    return best;
  const glm::vec2 along_axis =
      distance > 1e-3f ? to / distance : glm::vec2(std::sin(ground_.yaw), std::cos(ground_.yaw));
  const uint32_t horizon = static_cast<uint32_t>(kPlanHorizon * db_.clip(clip).rate);
  const std::vector<StopData>& stops = db_.stops();
  const uint32_t candidates = static_cast<uint32_t>(stops.size()) * Database::kEntriesPerStop;
  Ground walked_ground;
  float walked = 0.0f, best_cost = HUGE_VALF;
  for (uint32_t step = 0; step <= horizon; ++step) {
    // Where this step of the walk stands, and its turn, once for every stop entry.
    const Ground base = compose(ground_, walked_ground);
    const float c = std::cos(base.yaw), s_yaw = std::sin(base.yaw);
    const Match* entries = db_.stop_entries(clip, frame);
    for (uint32_t candidate = 0; entries != nullptr && candidate < candidates; ++candidate) {
      const uint32_t s = candidate / Database::kEntriesPerStop;
      const Match entry = entries[candidate];
      const bool pose = stops[s].pose;
      if (entry.frame == UINT32_MAX || (entry.cost > kMaxEntryCost && !pose)) continue;
      const ClipData& stop = db_.clip(stops[s].clip);
      const Frame& from = stop.frames[entry.frame];
      const Ground end{
          base.position + glm::vec2(from.to_end.position.x * c + from.to_end.position.y * s_yaw,
                                    -from.to_end.position.x * s_yaw + from.to_end.position.y * c),
          base.yaw + from.to_end.yaw};
      const glm::vec2 error = goal_.stop_point - end.position;
      const float along = glm::dot(error, along_axis);
      const float lateral = error.x * along_axis.y - error.y * along_axis.x;
      const float left = std::max(0.0f, std::abs(along) - kStrideRange * walked);
      const float cost =
          (left / 0.05f) * (left / 0.05f) + (lateral / 0.5f) * (lateral / 0.5f) + entry.cost;
      if (cost < best_cost) {
        best_cost = cost;
        best = Plan{true, step, s, entry.frame, along, walked, lateral};
      }
    }
    const uint32_t from_clip = clip, from_frame = frame;
    if (!db_.next_walking(clip, frame)) break;
    // The start's exit frame and the loop frame it enters are the same pose: no travel between.
    Ground moved;
    if (clip == from_clip) {
      const ClipData& data = db_.clip(clip);
      const uint32_t to_frame = frame > from_frame ? frame : db_.loop_last();
      moved = relative(data.frames[from_frame].ground, data.frames[to_frame].ground);
    }
    walked_ground = compose(walked_ground, moved);
    walked += glm::length(moved.position);
  }
  return best;
}

void Walker::correct_stop(const Ground& delta, float dt) {
  const ClipData& data = db_.clip(clip_);
  const Frame& last = data.frames.back();
  const Ground end = compose(ground_, relative(ground_at(clip_, frame_), last.ground));
  // Position: in proportion to the travel left, at most a share of this frame's.
  const uint32_t i = std::min(static_cast<uint32_t>(frame_), data.frame_count - 2);
  const float t = frame_ - static_cast<float>(i);
  const float travelled =
      data.frames[i].distance + (data.frames[i + 1].distance - data.frames[i].distance) * t;
  const float remaining = last.distance - travelled;
  const float moved = glm::length(delta.position);
  if (remaining + moved > 1e-5f) {
    glm::vec2 correction = (goal_.stop_point - end.position) * (moved / (remaining + moved));
    const float length = glm::length(correction);
    if (length > kArrivalShare * moved) correction *= kArrivalShare * moved / length;
    ground_.position += correction;
  }
  // Facing: over the time it still steps (until it settles), then over what is left.
  const StopData& stop = db_.stops()[stop_];
  const float settle = static_cast<float>(stop.settle_frame);
  const float frames_left =
      frame_ < settle ? settle - frame_ : static_cast<float>(data.frame_count - 1) - frame_;
  const float error = wrap_angle(goal_.facing - end.yaw);
  const float frames_now = dt * data.rate;
  pivot(error * std::min(1.0f, frames_now / std::max(frames_left, frames_now)));
}

void Walker::step(float dt) {
  last_dt_ = std::max(dt, 1e-5f);
  if (phase_ != WalkPhase::arrived) {
    Ground delta = advance(dt * db_.clip(clip_).rate);
    if (phase_ != WalkPhase::stop) delta.position.y *= stride_;
    ground_ = compose(ground_, delta);
    const bool turning = phase_ == WalkPhase::start && start_ > 0 &&
                         frame_ < static_cast<float>(db_.starts()[start_].onset);
    if (phase_ == WalkPhase::stop) {
      correct_stop(delta, dt);
      if (frame_ >= static_cast<float>(db_.clip(clip_).frame_count - 1))
        phase_ = WalkPhase::arrived;
    } else if (turning) {
      // The captured turn on the spot, scaled to the goal's side, about the planted foot.
      pivot((turn_scale_ - 1.0f) * delta.yaw);
    } else {
      steer(dt, glm::length(delta.position) / dt);
      const Plan next = plan();
      stride_ = 1.0f;
      aim_offset_ = glm::vec2(0.0f);
      if (next.valid && next.walked > 0.3f) {
        // Aim beside the stop point by what the planned stop would miss it by across the way:
        // the walk then curves so that the stop's own drift lands on it.
        const glm::vec2 to = goal_.stop_point - ground_.position;
        const float distance = glm::length(to);
        if (distance > 1e-3f) {
          const glm::vec2 across(to.y / distance, -to.x / distance);
          aim_offset_ = across * std::clamp(next.lateral, -0.5f, 0.5f);
        }
        stride_ =
            std::clamp(1.0f + next.along / next.walked, 1.0f - kStrideRange, 1.0f + kStrideRange);
      }
      // A stop is entered only when it lands near enough for the arrival to take up the rest:
      // a goal beyond the horizon, or still behind, is walked on towards.
      if (next.valid && next.steps == 0 && std::abs(next.along) < kEntryReach &&
          std::abs(next.lateral) < kEntryReach) {
        const float fraction = frame_ - std::floor(frame_);
        stop_ = next.stop;
        const StopData& stop = db_.stops()[next.stop];
        jump(stop.clip, stop.pose ? 0.0f : static_cast<float>(next.entry) + fraction,
             stop.pose ? settings_.entry_halflife : settings_.halflife);
        phase_ = WalkPhase::stop;
      }
    }
  }
  decay(dt);
  update_output(dt);
}

void Walker::decay(float dt) {
  for (uint32_t b = 0; b < db_.bone_count(); ++b)
    decay_spring(offsets_[b], offset_velocities_[b], halflife_, dt);
  decay_spring(hips_offset_, hips_offset_velocity_, halflife_, dt);
}

void Walker::update_output(float dt) {
  previous_output_.swap(output_);
  glm::vec3 hips(0.0f);
  sample(clip_, frame_, sampled_.data(), hips);
  // No bone turns faster than kMaxAngularSpeed: captures have single frames (a toe flicking
  // over) faster than a body moves, and the blends of transitions add to them.
  const float most = kMaxAngularSpeed * dt;
  for (uint32_t b = 0; b < db_.bone_count(); ++b) {
    const glm::quat wanted = glm::normalize(exp_rotation(offsets_[b]) * sampled_[b]);
    const float angle = playback::angle_between(previous_output_[b], wanted);
    output_[b] = dt > 0.0f && angle > most
                     ? playback::slerp(previous_output_[b], wanted, most / angle)
                     : wanted;
  }
  output_hips_ = hips + hips_offset_;
}

void Walker::pose(glm::quat* rotations, glm::vec3* root) const {
  for (uint32_t b = 1; b < db_.bone_count(); ++b)
    rotations[b] = output_[b];
  rotations[0] = glm::normalize(yaw_quat(ground_.yaw) * output_[0]);
  const glm::vec2 xz =
      ground_.position + turn(glm::vec2(output_hips_.x, output_hips_.z), ground_.yaw);
  *root = glm::vec3(xz.x, output_hips_.y, xz.y);
}

}  // namespace live::locomotion
