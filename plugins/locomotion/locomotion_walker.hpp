// The locomotion MCM's runtime: one walk of one character to a stop point, through the
// database's graph (start step, walking loop, a stop), frame by frame.
//
// Root motion. The character's ground frame moves by the captured ground deltas of the frames
// it plays, so it walks at the speed its clips were captured at. Three corrections are added,
// each small and spread so that planted feet slide little:
//   - steering: a yaw towards the stop point, at most turn_rate (more at low speed, when the
//     start step turns the body round), applied as a pivot about the planted foot, so that the
//     foot on the ground stays where it is and the swing foot lands turned;
//   - stride: while walking, the ground delta along the direction of travel is scaled by up to
//     12% so that the planned stop lands on the stop point (distance matching);
//   - arrival: in the stop, what remains of the error in position is taken up in proportion to
//     the distance the clip still travels (none once it stands) and the error in facing over the
//     time it still steps, pivoting as above.
// Planning. Every frame of walking, the walker follows the graph forward (up to 4 s) from where
// it is and, for each stop and each future frame, adds the stop's own travel from its matched
// entry: the pair that ends nearest the stop point (after the stride correction the remaining
// walk allows), at the lowest match cost, is the plan; when its entry is the current frame, the
// walker enters that stop.
// Transitions (the start step into the loop, the loop's wrap, a stop's entry, and the first
// frame, from whatever pose the character had) are inertialized (Bollo 2016): the difference
// between the pose it left and the one it enters, and of their velocities, decays as a
// critically damped spring while the new clip plays underneath, so nothing jumps and nothing
// is cross-faded.
#ifndef LIVE_PLUGINS_LOCOMOTION_LOCOMOTION_WALKER_HPP
#define LIVE_PLUGINS_LOCOMOTION_LOCOMOTION_WALKER_HPP

#include <cstdint>
#include <vector>

#include "locomotion_database.hpp"

namespace live::locomotion {

struct WalkGoal {
  glm::vec2 stop_point{0.0f};  // (x, z) where the hips come to rest above the ground
  float facing = 0.0f;         // the yaw to stand facing at the end
};

struct WalkerSettings {
  float turn_rate = 1.0f;        // rad/s: steering while walking at full speed
  float slow_turn_rate = 3.5f;   // rad/s: steering at a standstill (the start step)
  float halflife = 0.15f;        // s: inertialization of transitions
  float entry_halflife = 0.25f;  // s: inertialization of the first frame
};

// Where the walk is.
enum class WalkPhase { start, loop, stop, arrived };

class Walker {
 public:
  // Allocates every buffer step() uses.
  Walker(const Database& database, const WalkerSettings& settings);

  // Begins from the character's current pose: its local rotations [bone_count], its root's
  // world translation and the ground frame it stands in (where its hips are and which way it
  // faces).
  void start(const glm::quat* current_rotations, const glm::vec3& current_root,
             const Ground& ground, const WalkGoal& goal);
  // Advances by dt seconds: plays, steers, plans, enters the stop. No allocation.
  void step(float dt);
  // The pose of this frame: local rotations of every bone, the root's world translation.
  void pose(glm::quat* rotations, glm::vec3* root) const;

  WalkPhase phase() const { return phase_; }
  const Ground& ground() const { return ground_; }
  const WalkGoal& goal() const { return goal_; }
  uint32_t clip() const { return clip_; }
  float frame() const { return frame_; }
  // The horizontal distance from the root to the stop point, and the facing error (rad).
  float stop_error() const { return glm::length(goal_.stop_point - ground_.position); }
  float facing_error() const { return std::abs(wrap_angle(goal_.facing - ground_.yaw)); }
  uint32_t stop_taken() const { return stop_; }    // the stop entered, once phase() is stop
  uint32_t start_taken() const { return start_; }  // the start it began with

 private:
  struct Plan {
    bool valid = false;
    uint32_t steps = 0;    // database frames of walking before the entry
    uint32_t stop = 0;     // into stops()[stop]
    uint32_t entry = 0;    // at this frame of its clip
    float along = 0.0f;    // the stop point's error along the way, m
    float walked = 0.0f;   // the walk before the entry, m
    float lateral = 0.0f;  // the stop point's error across the way, m (positive: to the left)
  };

  Ground ground_at(uint32_t clip, float frame) const;
  void sample(uint32_t clip, float frame, glm::quat* rotations, glm::vec3& hips) const;
  // Moves along the current clip by `frames`, across the start's exit and the loop's wrap;
  // returns the ground delta, in the ground frame before the move.
  Ground advance(float frames);
  void jump(uint32_t clip, float frame, float halflife);
  void steer(float dt, float speed);
  void pivot(float yaw);
  void choose_start();
  Plan plan() const;
  void correct_stop(const Ground& delta, float dt);
  void decay(float dt);
  void update_output(float dt);

  const Database& db_;
  WalkerSettings settings_;
  WalkGoal goal_;
  Ground ground_;
  WalkPhase phase_ = WalkPhase::start;
  uint32_t clip_ = Database::kStartClip;
  float frame_ = 0.0f;
  uint32_t stop_ = 0;
  uint32_t start_ = 0;       // db_.starts()[start_] began the walk
  float turn_scale_ = 1.0f;  // its turn on the spot, scaled to the goal
  float stride_ = 1.0f;
  glm::vec2 aim_offset_{0.0f};  // steering aims this far beside the stop point
  float halflife_ = 0.15f;
  float last_dt_ = 1.0f / 60.0f;
  // Inertialization: per bone an offset rotation (scaled axis) and its velocity, and the same
  // for the hips' position relative to the ground frame.
  std::vector<glm::vec3> offsets_, offset_velocities_;
  glm::vec3 hips_offset_{0.0f}, hips_offset_velocity_{0.0f};
  // The output of the last two frames (hips relative to the ground frame), for the velocities
  // a transition carries over.
  std::vector<glm::quat> output_, previous_output_, sampled_, next_sampled_;
  glm::vec3 output_hips_{0.0f};
};

}  // namespace live::locomotion

#endif  // LIVE_PLUGINS_LOCOMOTION_LOCOMOTION_WALKER_HPP
