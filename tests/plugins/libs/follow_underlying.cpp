// A plugin whose tasks follow the motion under them (live.host.underlying-pose/2): each frame a
// task writes its underlying pose turned by `add_deg` about each bone's X axis, and reports what
// it saw through live.host.task-metric/1, so that a test can tell which frame's outputs, and
// which tasks' outputs, a tracking task sees from inside its evaluate():
//   seen_x_deg      the X angle (XYZ Euler) of its first bone's underlying rotation;
//   joint_x/y/z_m   the world position of its first bone's joint in the underlying pose (the
//                   world matrix's translation, which the bones above it decide);
//   root_x/z_m      the underlying root translation.
#include <live/status.h>
#include <live/underlying.h>
#include <live/cpp/plugin.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.test.follow-underlying", "Follow underlying", "LIVE tests", "1.0.0",
    "Writes the underlying pose turned about X, and reports what it saw."};

constexpr live_param_info kParams[] = {
    live::sdk::param::number("add_deg", "Added angle",
                             "Turns each bone's underlying rotation about its X axis.", -180, 180,
                             0, "deg"),
};

constexpr double kDegrees = 3.14159265358979323846 / 180.0;

live_quat multiply(const live_quat& a, const live_quat& b) {
  return live_quat{
      a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
      a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

// The X angle of the XYZ Euler decomposition (R = Rx Ry Rz).
double x_angle_deg(const live_quat& q) {
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  return std::atan2(2.0 * (w * x - y * z), 1.0 - 2.0 * (x * x + y * y)) / kDegrees;
}

class FollowTask final : public live::sdk::Task {
 public:
  FollowTask(const live_host* host, const live_host_underlying_pose* underlying,
             const live_host_task_metric* metric, std::string id, uint32_t bones, double add_deg)
      : host_(host),
        underlying_(underlying),
        metric_(metric),
        id_(std::move(id)),
        rotations_(bones),
        turn_{static_cast<float>(std::sin(0.5 * add_deg * kDegrees)), 0.0f, 0.0f,
              static_cast<float>(std::cos(0.5 * add_deg * kDegrees))} {}

  live_status evaluate(const live_eval_context&, live_pose_view& pose,
                       live::sdk::Error& error) override {
    live_vec3 root{};
    if (underlying_->get(host_, id_.c_str(), rotations_.data(),
                         static_cast<uint32_t>(rotations_.size()), &root) != LIVE_OK) {
      return error.failed("the host gave no underlying pose");
    }
    live_pose_snapshot whole{};
    if (underlying_->get_pose(host_, id_.c_str(), &whole) != LIVE_OK || pose.bone_count == 0) {
      return error.failed("the host gave no underlying snapshot");
    }
    for (uint32_t i = 0; i < pose.bone_count; ++i)
      pose.rotations[i] = multiply(rotations_[i], turn_);
    if (pose.root_translation != nullptr) *pose.root_translation = root;
    const live_mat4& joint = whole.world_matrices[pose.bones[0]];
    report("seen_x_deg", x_angle_deg(rotations_[0]));
    report("joint_x_m", joint.m[12]);
    report("joint_y_m", joint.m[13]);
    report("joint_z_m", joint.m[14]);
    report("root_x_m", whole.root_translation.x);
    report("root_z_m", whole.root_translation.z);
    return LIVE_OK;
  }

 private:
  void report(const char* name, double value) const {
    metric_->set_task_metric(host_, id_.c_str(), name, value);
  }

  const live_host* host_;
  const live_host_underlying_pose* underlying_;
  const live_host_task_metric* metric_;
  std::string id_;
  std::vector<live_quat> rotations_;
  live_quat turn_;
};

class FollowMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "follow_underlying", "Follow underlying", "LIVE tests", "1.0.0",
        "Writes the underlying pose turned about X, and reports what it saw.", kParams);
    return kDescriptor;
  }

  FollowMcm(const live::sdk::Host& host, const live_character&) : host_(host.c_host()) {}

  std::unique_ptr<live::sdk::Task> start(const live_task_info& task,
                                         const live::sdk::Params& params, const live_eval_context&,
                                         live::sdk::Error& error) override {
    const auto* underlying = static_cast<const live_host_underlying_pose*>(
        host_->get_extension(host_, LIVE_HOST_UNDERLYING_POSE_ID));
    const auto* metric = static_cast<const live_host_task_metric*>(
        host_->get_extension(host_, LIVE_HOST_TASK_METRIC_ID));
    if (underlying == nullptr || metric == nullptr) {
      error.failed("the host offers no underlying pose or task metric");
      return nullptr;
    }
    if (underlying->track(host_, task.id) != LIVE_OK) {
      error.failed("the host refused to track the task");
      return nullptr;
    }
    return std::make_unique<FollowTask>(host_, underlying, metric, task.id, task.bone_count,
                                        params.number("add_deg"));
  }

 private:
  const live_host* host_;
};

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, FollowMcm);
