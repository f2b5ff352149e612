// The dynamics MCM: a task's bones become articulated bodies in a Bullet world, pulled by muscle
// springs; every other bone stays kinematic and follows the blended pose.
//
// One Simulation (dynamics_simulation.hpp) per MCM instance, i.e. per character: every dynamics
// task of the character shares it, and each holds its own bones. A bone is active while at least
// one running task holds it; a task in STANDBY lets its bones go back to the kinematic pose and
// takes them again, from where they are, when it resumes. The world advances once per frame, on
// the first evaluate() of the frame, to the frame's time, with the previous frame's blended pose
// as the kinematic pose (what the host offers: live_host::get_previous_pose). The output is local
// rotations, so an active arm is always drawn on this frame's shoulder; only the forces it feels
// from the body's motion lag one frame.
//
// `target: animated` follows the motion under the task: with the host extension
// live.host.underlying-pose/2 (sdk/include/live/underlying.h), the task asks at its start for the
// blend of the other tasks under it, and each frame its muscles pull towards that blend (this
// frame's for the task whose evaluate() steps the world; a second dynamics task of the character
// has its last, the previous frame's, since the host blends it just before that task's own
// evaluate()). A host without the extension gives the pose the bones had when the task took them,
// held.
#include <live/underlying.h>
#include <live/cpp/plugin.hpp>
#include <live/cpp/skeleton.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dynamics_simulation.hpp"

namespace {

using live::dynamics::Simulation;

constexpr const char* kTargets[] = {"animated", "rest"};
constexpr double kDefaultGravity[3] = {0.0, -live::dynamics::kStandardGravity, 0.0};

constexpr live_param_info kParams[] = {
    live::sdk::param::number("stiffness", "Stiffness",
                             "Scales the character's muscle stiffness (its N m/rad per bone); 0 "
                             "leaves the bones limp.",
                             0, 100, 1, "x"),
    live::sdk::param::number("damping", "Damping",
                             "Scales the character's muscle damping (its N m s/rad per bone).", 0,
                             100, 1, "x"),
    live::sdk::param::choice("target", "Target",
                             "What the muscles pull towards: animated (the pose the other tasks "
                             "give the bones, followed frame by frame) or rest (the rest pose).",
                             kTargets, 2, "animated"),
    live::sdk::param::numbers("gravity", "Gravity", "Gravity on the task's bones, world axes.", 3,
                              1, 1, -100, 100, kDefaultGravity, 3, "m/s2"),
    live::sdk::param::boolean("ground", "Ground",
                              "Whether the task's bones collide with the ground (y = 0).", true),
    live::sdk::param::numbers("push", "Push",
                              "An impulse [x, y, z] on push_bone's centre of mass, world axes, "
                              "given at push_time.",
                              3, 0, 1, -1000, 1000, nullptr, 0, "N s"),
    live::sdk::param::number("push_time", "Push time",
                             "When the push is given, in the task's time.", 0, 3600, 0, "s"),
    live::sdk::param::text("push_bone", "Push bone",
                           "The bone pushed; empty: the task's last bone (the farthest from the "
                           "root).",
                           "", LIVE_PARAM_HINT_BONE),
    live::sdk::param::number("substep_rate", "Substep rate",
                             "The physics' fixed step, whatever the frame rate; the last task "
                             "started sets it for the character.",
                             30, 4000, 240, "Hz"),
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.dynamics", "Dynamics", "LIVE", "1.0.0",
    "Bones driven by physics (Bullet multibodies): muscles, joint limits, gravity, a ground, "
    "pushes."};

std::string quoted(const std::string& text) {
  return "'" + text + "'";
}

using live::sdk::find_bone;

using live::sdk::task_slot;

glm::dquat to_dquat(const live_quat& q) {
  const glm::dquat d(q.w, q.x, q.y, q.z);
  const double length = glm::length(d);
  return length > 1e-12 && std::isfinite(length) ? d / length : glm::dquat(1.0, 0.0, 0.0, 0.0);
}

live_quat to_live(const glm::dquat& q) {
  const glm::quat f = glm::normalize(glm::quat(q));
  return live_quat{f.x, f.y, f.z, f.w};
}

struct TaskSetup {
  std::string id;
  std::vector<uint32_t> bones;
  bool animated = true;
  double stiffness = 1.0, damping = 1.0;
  glm::dvec3 gravity{0.0, -live::dynamics::kStandardGravity, 0.0};
  bool ground = true;
  bool has_push = false;
  glm::dvec3 push{0.0};
  double push_time = 0.0;  // host time
  uint32_t push_bone = 0;
  double substep_rate = 240.0;
};

class DynamicsMcm;

class DynamicsTask final : public live::sdk::Task {
 public:
  DynamicsTask(DynamicsMcm& mcm, TaskSetup setup)
      : mcm_(mcm), setup_(std::move(setup)), underlying_(setup_.bones.size()) {}
  // The SDK deletes a task when it ends, with or without an end() call: its bones go then.
  ~DynamicsTask() override;

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       live::sdk::Error& error) override;
  void standby(const live_eval_context& context) override;
  void resume(const live_eval_context& context) override;

  const TaskSetup& setup() const { return setup_; }
  // Whether the host blends the other tasks under this one (live.host.underlying-pose/2), and
  // where their pose of the task's bones is read each frame (one per bone, sized at the start).
  bool tracking() const { return tracking_; }
  void set_tracking(bool tracking) { tracking_ = tracking; }
  std::vector<live_quat>& underlying() { return underlying_; }
  bool holding() const { return holding_; }
  void set_holding(bool holding) { holding_ = holding; }
  bool push_due(double time) const {
    return setup_.has_push && !pushed_ && time >= setup_.push_time;
  }
  void set_pushed() { pushed_ = true; }

 private:
  DynamicsMcm& mcm_;
  TaskSetup setup_;
  std::vector<live_quat> underlying_;
  bool tracking_ = false;
  bool holding_ = false;
  bool pushed_ = false;
};

class DynamicsMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "dynamics", "Dynamics", "LIVE", "1.0.0",
        "Simulates the task's bones as articulated bodies (Bullet): muscles pull them towards a "
        "target pose against gravity, pushes and the ground, while the other bones follow the "
        "other tasks.",
        kParams);
    return kDescriptor;
  }

  DynamicsMcm(const live::sdk::Host& host, const live_character& character)
      : host_(host), character_(character), skeleton_(*character.skeleton) {
    const uint32_t n = skeleton_.bone_count;
    holders_.assign(n, 0);
    active_.assign(n, 0);
    pose_.resize(n);
    for (uint32_t b = 0; b < n; ++b)
      pose_[b] = to_dquat(skeleton_.rest_rotations[b]);
    const live_vec3& t = character_.rest_root_translation;
    root_ = glm::dvec3(t.x, t.y, t.z);
  }

  live_status validate(const live_task_info& task, const live::sdk::Params& params,
                       live::sdk::Error& error) override {
    uint32_t push_bone = 0;
    const std::string why = resolve_push_bone(task, params, push_bone);
    if (!why.empty()) return error.invalid_parameter("push_bone", why);
    if (params.value("push").number_count > 0 && task.bone_count == 0) {
      return error.invalid_parameter("push", "the task has no bones to push");
    }
    return LIVE_OK;
  }

  std::unique_ptr<live::sdk::Task> start(const live_task_info& task,
                                         const live::sdk::Params& params,
                                         const live_eval_context& context,
                                         live::sdk::Error& error) override {
    TaskSetup setup;
    setup.id = task.id != nullptr ? task.id : "";
    setup.bones.assign(task.bones, task.bones + task.bone_count);
    setup.animated = std::strcmp(params.value("target").text, "animated") == 0;
    setup.stiffness = params.number("stiffness");
    setup.damping = params.number("damping");
    const double* g = params.value("gravity").numbers;
    setup.gravity = glm::dvec3(g[0], g[1], g[2]);
    setup.ground = params.boolean("ground");
    const live_param_value& push = params.value("push");
    setup.has_push = push.number_count == 3;
    if (setup.has_push) setup.push = glm::dvec3(push.numbers[0], push.numbers[1], push.numbers[2]);
    setup.push_time = task.start + params.number("push_time");
    const std::string why = resolve_push_bone(task, params, setup.push_bone);
    if (!why.empty()) {
      error.invalid_parameter("push_bone", why);
      return nullptr;
    }
    setup.substep_rate = params.number("substep_rate");
    simulation().set_substep_rate(setup.substep_rate);
    auto started = std::make_unique<DynamicsTask>(*this, std::move(setup));
    // `animated` follows the other tasks when the host can blend them without this one; an older
    // host (or one that refuses) leaves the pose the bones had when the task took them.
    const live_host_underlying_pose* underlying = underlying_extension();
    if (started->setup().animated && underlying != nullptr && underlying->track != nullptr &&
        underlying->get != nullptr) {
      started->set_tracking(underlying->track(host_.c_host(), started->setup().id.c_str()) ==
                            LIVE_OK);
    }
    tasks_.push_back(started.get());
    take(*started, context);
    return started;
  }

  // The targets of a tracking task's bones: the pose the other tasks give them (their last blend
  // for this task: this frame's while it is evaluated). Keeps the last targets when the host has
  // none to give.
  void follow_underlying(DynamicsTask& task) {
    if (!task.tracking()) return;
    const live_host_underlying_pose* underlying = underlying_extension();
    std::vector<live_quat>& rotations = task.underlying();
    const TaskSetup& setup = task.setup();
    if (underlying == nullptr ||
        underlying->get(host_.c_host(), setup.id.c_str(), rotations.data(),
                        static_cast<uint32_t>(rotations.size()), nullptr) != LIVE_OK) {
      return;
    }
    Simulation& sim = simulation();
    for (size_t i = 0; i < setup.bones.size(); ++i) {
      const live_quat& q = rotations[i];
      if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w))
        sim.drive(setup.bones[i]).target = to_dquat(q);
    }
  }

  // Gives the task's bones to the simulation, at the previous frame's pose.
  void take(DynamicsTask& task, const live_eval_context& context) {
    if (task.holding()) return;
    Simulation& sim = simulation();
    read_previous_pose();
    const bool was_idle = sim.active_count() == 0;
    const TaskSetup& setup = task.setup();
    for (uint32_t bone : setup.bones) {
      ++holders_[bone];
      live::dynamics::BoneDrive& drive = sim.drive(bone);
      drive.target = setup.animated ? pose_[bone] : to_dquat(skeleton_.rest_rotations[bone]);
      drive.stiffness_scale = setup.stiffness;
      drive.damping_scale = setup.damping;
      drive.gravity = setup.gravity;
      drive.ground = setup.ground;
    }
    task.set_holding(true);
    if (was_idle) clock_ = context.time;  // an idle world starts its clock now
    rebuild();
  }

  // Lets the task's bones go back to the kinematic pose.
  void release(DynamicsTask& task) {
    if (!task.holding()) return;
    for (uint32_t bone : task.setup().bones)
      if (holders_[bone] > 0) --holders_[bone];
    task.set_holding(false);
    read_previous_pose();
    rebuild();
  }

  void forget(DynamicsTask& task) {
    release(task);
    for (size_t i = 0; i < tasks_.size(); ++i) {
      if (tasks_[i] == &task) {
        tasks_.erase(tasks_.begin() + static_cast<long>(i));
        break;
      }
    }
  }

  // Brings the world to this frame's time, once per frame whichever task asks first.
  void advance(const live_eval_context& context) {
    Simulation& sim = simulation();
    if (!(context.time > clock_)) {
      clock_ = context.time;  // the same frame, or a clock that went back (a new run)
      return;
    }
    read_previous_pose();
    for (DynamicsTask* task : tasks_) {
      if (task->holding()) follow_underlying(*task);
      if (task->holding() && task->push_due(context.time)) {
        sim.push(task->setup().push_bone, task->setup().push);
        task->set_pushed();
      }
    }
    sim.step(context.time - clock_, live::dynamics::KinematicPose{pose_, root_});
    clock_ = context.time;
  }

  Simulation& simulation() {
    if (!simulation_) {
      // The character's bodies, from the host's description when it has one.
      std::vector<live_bone_properties> properties(skeleton_.bone_count);
      const live_host_character* extension = character_extension();
      bool complete = extension != nullptr && extension->get_bone_properties != nullptr;
      for (uint32_t b = 0; complete && b < skeleton_.bone_count; ++b) {
        complete = extension->get_bone_properties(host_.c_host(), character_.index, b,
                                                  &properties[b]) == LIVE_OK;
      }
      simulation_ = std::make_unique<Simulation>(
          live::dynamics::character_body(skeleton_, complete ? properties.data() : nullptr),
          live::dynamics::SimulationSettings{});
    }
    return *simulation_;
  }

  void log(live_log_level level, const std::string& message) const { host_.log(level, message); }

 private:
  std::string resolve_push_bone(const live_task_info& task, const live::sdk::Params& params,
                                uint32_t& bone) const {
    const char* name = params.value("push_bone").text;
    if (name[0] == '\0') {
      bone = task.bone_count > 0 ? task.bones[task.bone_count - 1] : 0;
      return "";
    }
    const int found = find_bone(skeleton_, name);
    if (found < 0) return "expected a bone of the character, found \"" + std::string(name) + "\"";
    if (task_slot(task, static_cast<uint32_t>(found)) < 0) {
      return "the bone " + quoted(name) +
             " is not among the task's bones; only the task's bones can be pushed";
    }
    bone = static_cast<uint32_t>(found);
    return "";
  }

  const live_host_underlying_pose* underlying_extension() const {
    const live_host* host = host_.c_host();
    if (host == nullptr || host->get_extension == nullptr) return nullptr;
    return static_cast<const live_host_underlying_pose*>(
        host->get_extension(host, LIVE_HOST_UNDERLYING_POSE_ID));
  }

  const live_host_character* character_extension() const {
    const live_host* host = host_.c_host();
    if (host == nullptr || host->get_extension == nullptr) return nullptr;
    return static_cast<const live_host_character*>(
        host->get_extension(host, LIVE_HOST_CHARACTER_ID));
  }

  void read_previous_pose() {
    live_pose_snapshot snapshot{};
    if (!host_.previous_pose(character_.index, snapshot) || snapshot.local_rotations == nullptr ||
        snapshot.bone_count != skeleton_.bone_count) {
      return;  // keep the last pose read (the rest pose at first)
    }
    for (uint32_t b = 0; b < skeleton_.bone_count; ++b)
      pose_[b] = to_dquat(snapshot.local_rotations[b]);
    const live_vec3& t = snapshot.root_translation;
    if (std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z))
      root_ = glm::dvec3(t.x, t.y, t.z);
  }

  void rebuild() {
    for (uint32_t b = 0; b < skeleton_.bone_count; ++b)
      active_[b] = holders_[b] > 0 ? 1 : 0;
    simulation().set_active(active_, live::dynamics::KinematicPose{pose_, root_});
  }

  live::sdk::Host host_;
  live_character character_;
  const live_skeleton& skeleton_;
  std::unique_ptr<Simulation> simulation_;
  std::vector<DynamicsTask*> tasks_;  // started and not ended
  std::vector<uint32_t> holders_;     // per bone: how many tasks hold it
  std::vector<uint8_t> active_;
  std::vector<glm::dquat> pose_;  // the previous frame's blended pose
  glm::dvec3 root_{0.0};
  double clock_ = -std::numeric_limits<double>::infinity();  // the time the world has reached
};

live_status DynamicsTask::evaluate(const live_eval_context& context, live_pose_view& pose,
                                   live::sdk::Error& error) {
  if (pose.bone_count != setup_.bones.size() ||
      (pose.bone_count > 0 && pose.rotations == nullptr)) {
    return error.failed("the pose view does not hold the task's bones");
  }
  mcm_.advance(context);
  Simulation& sim = mcm_.simulation();
  if (!holding_) return LIVE_OK;  // the validator may evaluate in STANDBY: the view stays as given
  for (uint32_t bone : setup_.bones) {
    if (sim.failed(bone)) {
      // The host ends the task and its bones return to the kinematic pose; no NaN gets out.
      mcm_.log(LIVE_LOG_WARNING, "dynamics task '" + setup_.id + "': " + sim.failure());
      return error.failed(sim.failure());
    }
  }
  for (uint32_t i = 0; i < pose.bone_count; ++i)
    pose.rotations[i] = to_live(sim.local_rotation(setup_.bones[i]));
  if (pose.root_translation != nullptr && !setup_.bones.empty() && setup_.bones.front() == 0) {
    const glm::dvec3 root = sim.root_translation();
    *pose.root_translation = live_vec3{static_cast<float>(root.x), static_cast<float>(root.y),
                                       static_cast<float>(root.z)};
  }
  return LIVE_OK;
}

void DynamicsTask::standby(const live_eval_context&) {
  mcm_.release(*this);
}

void DynamicsTask::resume(const live_eval_context& context) {
  mcm_.take(*this, context);
}

DynamicsTask::~DynamicsTask() {
  mcm_.forget(*this);
}

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, DynamicsMcm);
