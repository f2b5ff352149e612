// The pose MCM: the simplest motion generator, and the worked example for plugin authors.
//
// It holds the task's bones at one rotation given as Euler angles, or moves them through a few
// keyed rotations over the task's normalised time, by slerp. Everything a plugin needs is here:
// declared parameters, checks that name the parameter they refuse, a per-task state allocated at
// start, and an evaluate() that allocates nothing.
#include <live/cpp/euler.hpp>
#include <live/cpp/plugin.hpp>

#include <cmath>
#include <memory>
#include <vector>

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtc/quaternion.hpp>

namespace {

constexpr double kZeroAngles[3] = {0, 0, 0};

constexpr const char* kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

constexpr live_param_info kParams[] = {
    live::sdk::param::numbers("euler_deg", "Rotation",
                              "The rotation held, as Euler angles (x, y, z) in degrees.", 3, 1, 1,
                              -360, 360, kZeroAngles, 3, "deg"),
    live::sdk::param::choice("order", "Euler order",
                             "How the angles compose: XYZ is Rx(x) * Ry(y) * Rz(z).", kOrders, 6,
                             "XYZ"),
    live::sdk::param::numbers("keys", "Keys",
                              "Rotations over the task's normalised time, [u, x, y, z] in degrees "
                              "with u from 0 to 1 ascending; when given, euler_deg is not used.",
                              4, 0, 64, -360, 360, nullptr, 0, "deg"),
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.pose", "Pose", "LIVE", "1.0.0",
    "Holds bones at a rotation, or moves them through keyed rotations."};

glm::quat to_glm(const live_quat& q) {
  return glm::quat(q.w, q.x, q.y, q.z);
}

live_quat to_live(const glm::quat& q) {
  return live_quat{q.x, q.y, q.z, q.w};
}

// The rotation of Euler angles in degrees, per axis.
glm::quat rotation_from_degrees(const double* degrees, live::sdk::EulerOrder order) {
  const double radians[3] = {degrees[0] * live::sdk::kDegreesToRadians,
                             degrees[1] * live::sdk::kDegreesToRadians,
                             degrees[2] * live::sdk::kDegreesToRadians};
  return to_glm(live::sdk::euler_to_quat(radians, order));
}

class PoseTask final : public live::sdk::Task {
 public:
  PoseTask(std::vector<float> key_times, std::vector<glm::quat> key_rotations)
      : key_times_(std::move(key_times)), key_rotations_(std::move(key_rotations)) {}

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       live::sdk::Error&) override {
    const live_quat rotation = to_live(rotation_at(static_cast<float>(context.u)));
    for (uint32_t i = 0; i < pose.bone_count; ++i)
      pose.rotations[i] = rotation;
    return LIVE_OK;
  }

 private:
  glm::quat rotation_at(float u) {
    const size_t last = key_times_.size() - 1;
    if (last == 0 || u <= key_times_[0]) return key_rotations_[0];
    if (u >= key_times_[last]) return key_rotations_[last];
    // Time runs forward, so the segment is found from where the last frame left it: amortised
    // constant time. Moving back (a seek) restarts the walk.
    if (u < key_times_[cursor_]) cursor_ = 0;
    while (u >= key_times_[cursor_ + 1])
      ++cursor_;
    const float span = key_times_[cursor_ + 1] - key_times_[cursor_];
    const float t = span > 0 ? (u - key_times_[cursor_]) / span : 1.0f;
    // glm::slerp takes the shortest arc and falls back to a linear blend for tiny angles.
    return glm::normalize(glm::slerp(key_rotations_[cursor_], key_rotations_[cursor_ + 1], t));
  }

  std::vector<float> key_times_;
  std::vector<glm::quat> key_rotations_;
  size_t cursor_ = 0;
};

class PoseMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "pose", "Pose", "LIVE", "1.0.0",
        "Holds the task's bones at a rotation, or slerps them through keyed rotations.", kParams);
    return kDescriptor;
  }

  PoseMcm(const live::sdk::Host&, const live_character&) {}

  live_status validate(const live_task_info& task, const live::sdk::Params& params,
                       live::sdk::Error& error) override {
    const live_param_value& keys = params.value("keys");
    if (keys.number_count == 0) return LIVE_OK;
    if (!std::isfinite(task.end)) {
      return error.invalid_parameter(
          "keys", "keys are placed on the task's normalised time, so the task needs an end");
    }
    for (uint32_t k = 0; k < keys.number_count / 4; ++k) {
      const double u = keys.numbers[4 * k];
      if (u < 0 || u > 1) {
        return error.invalid_parameter("keys", "the key at index " + std::to_string(k) +
                                                   ": expected u in [0, 1], found " +
                                                   live::sdk::format_number(u));
      }
      if (k > 0 && u <= keys.numbers[4 * (k - 1)]) {
        return error.invalid_parameter(
            "keys", "the key at index " + std::to_string(k) +
                        ": expected u above the previous key's " +
                        live::sdk::format_number(keys.numbers[4 * (k - 1)]) + ", found " +
                        live::sdk::format_number(u));
      }
    }
    return LIVE_OK;
  }

  std::unique_ptr<live::sdk::Task> start(const live_task_info&, const live::sdk::Params& params,
                                         const live_eval_context&, live::sdk::Error&) override {
    live::sdk::EulerOrder order = live::sdk::EulerOrder::XYZ;
    live::sdk::parse_euler_order(params.value("order").text, order);  // checked: a declared choice
    std::vector<float> times;
    std::vector<glm::quat> rotations;
    const live_param_value& keys = params.value("keys");
    if (keys.number_count == 0) {
      times.push_back(0.0f);
      rotations.push_back(rotation_from_degrees(params.value("euler_deg").numbers, order));
    }
    for (uint32_t k = 0; k < keys.number_count / 4; ++k) {
      times.push_back(static_cast<float>(keys.numbers[4 * k]));
      rotations.push_back(rotation_from_degrees(keys.numbers + 4 * k + 1, order));
    }
    return std::make_unique<PoseTask>(std::move(times), std::move(rotations));
  }
};

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, PoseMcm);
