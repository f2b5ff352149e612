// A minimal LIVE motion generator (MCM), built out of tree against an installed SDK.
//
// The MCM "sway" swings each bone of its task to and fro about one axis of the bone's own frame:
//   angle(t) = amplitude * sin(2 pi t / period + phase), t the task's own time.
// Every generator does the same three things, marked 1, 2 and 3 below: it declares its parameters,
// turns their values into a per-task state when a task starts, and writes one frame per call of
// evaluate(). The SDK's C++ layer (live/cpp/plugin.hpp) turns this into the plain C ABI the host
// loads, checks every parameter set against the declarations before this code sees it, and stops
// exceptions at the boundary.
#include <live/cpp/plugin.hpp>

#include <cmath>
#include <memory>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiansPerDegree = kPi / 180.0;

constexpr const char* kAxes[] = {"x", "y", "z"};

// 1. The declarations. The host reads them to check task files, `live plugins` prints them and the
// GUI builds its task editor from them, so a user never needs this source to set a task up. They
// must stay valid and constant from init() to deinit(): a constexpr table is.
constexpr live_param_info kParams[] = {
    live::sdk::param::number("amplitude_deg", "Amplitude",
                             "The largest angle of the sway, either side of the rest pose.", 0, 90,
                             10, "deg"),
    live::sdk::param::number("period_s", "Period", "Seconds for one swing there and back.", 0.1, 60,
                             2, "s"),
    live::sdk::param::choice("axis", "Axis", "The axis of the bone's own frame to swing about.",
                             kAxes, 3, "z"),
    live::sdk::param::number("phase_deg", "Phase",
                             "Where in the swing the task starts: 90 starts at the largest angle.",
                             -360, 360, 0, "deg"),
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.example.minimal-mcm", "Minimal MCM", "Example", "0.1.0",
    "A template for new motion generators: sways bones about an axis."};

// The Hamilton product a * b: b's rotation applied in a's frame.
live_quat multiply(const live_quat& a, const live_quat& b) {
  const float x = a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y;
  const float y = a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x;
  const float z = a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w;
  const float w = a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z;
  return live_quat{x, y, z, w};
}

// 2. The state of one running task: everything evaluate() needs, computed once at start.
class SwayTask final : public live::sdk::Task {
 public:
  SwayTask(const live_skeleton& skeleton, double amplitude, double period, int axis, double phase)
      : skeleton_(skeleton),
        amplitude_(amplitude),
        angular_speed_(2.0 * kPi / period),
        axis_(axis),
        phase_(phase) {}

  // 3. One frame. It runs for every task on every frame, so it allocates nothing, takes no lock
  // and does no I/O. task_time keeps running while the task is in STANDBY, so the sway comes back
  // in step with the clock rather than where it left off.
  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       live::sdk::Error&) override {
    const double half_angle =
        0.5 * amplitude_ * std::sin(angular_speed_ * context.task_time + phase_);
    float sway[4] = {0.0f, 0.0f, 0.0f, static_cast<float>(std::cos(half_angle))};
    sway[axis_] = static_cast<float>(std::sin(half_angle));
    const live_quat rotation{sway[0], sway[1], sway[2], sway[3]};
    for (uint32_t i = 0; i < pose.bone_count; ++i) {
      // On top of the rest rotation, not of pose.rotations[i]: that holds last frame's blended
      // result, and adding to it would accumulate the sway frame after frame. The host hands
      // out only indices of this character's skeleton.
      pose.rotations[i] = multiply(skeleton_.rest_rotations[pose.bones[i]], rotation);
    }
    return LIVE_OK;
  }

 private:
  // Owned by the host, which keeps the skeleton alive longer than any task of this character.
  const live_skeleton& skeleton_;
  double amplitude_;      // radians
  double angular_speed_;  // radians per second
  int axis_;              // 0, 1, 2 for x, y, z: an index into a quaternion's vector part
  double phase_;          // radians
};

// One instance per character; it starts that character's tasks.
class SwayMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "sway", "Sway", "Example", "0.1.0",
        "Swings the task's bones to and fro about one axis, with a sine.", kParams);
    return kDescriptor;
  }

  SwayMcm(const live::sdk::Host&, const live_character& character)
      : skeleton_(*character.skeleton) {}

  // The layer has already checked every value against its declaration (bounds, choices), so
  // there is nothing to refuse here: a period of zero cannot reach SwayTask's division.
  std::unique_ptr<live::sdk::Task> start(const live_task_info&, const live::sdk::Params& params,
                                         const live_eval_context&, live::sdk::Error&) override {
    const int axis = params.value("axis").text[0] - 'x';
    return std::make_unique<SwayTask>(skeleton_, params.number("amplitude_deg") * kRadiansPerDegree,
                                      params.number("period_s"), axis,
                                      params.number("phase_deg") * kRadiansPerDegree);
  }

 private:
  const live_skeleton& skeleton_;
};

}  // namespace

// The library's one exported symbol, offering the MCM classes listed after the descriptor.
LIVE_SDK_PLUGIN(kPluginDescriptor, SwayMcm);
