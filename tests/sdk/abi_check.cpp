// The SDK seen from C++ (built twice, as C++17 and as C++20): the C headers and the header-only
// C++ layer compile with -pedantic -Werror, the C and C++ compilers agree on the layout of every
// ABI struct, and the layer's templates, which only compile when a plugin instantiates them,
// work when a small MCM is driven through the C entry exactly as the host drives one.
#include <live/live.h>
#include <live/cpp/euler.hpp>
#include <live/cpp/params.hpp>
#include <live/cpp/plugin.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "abi_layout.h"

static_assert(LIVE_ABI_VERSION_MAJOR == 1, "this test describes ABI 1");
static_assert(sizeof(live_quat) == 16 && offsetof(live_quat, x) == 0 &&
                  offsetof(live_quat, y) == 4 && offsetof(live_quat, z) == 8 &&
                  offsetof(live_quat, w) == 12,
              "live_quat is laid out as glTF's x, y, z, w");
static_assert(std::is_same_v<live_status, int32_t>, "live_status is an int32_t");

// A struct that crosses the boundary must mean the same to C: no C++ member may sneak in.
#define LIVE_CHECK_C_COMPATIBLE(T)                                               \
  static_assert(std::is_standard_layout_v<T> && std::is_trivially_copyable_v<T>, \
                #T " is a plain C struct");
LIVE_LAYOUT_TYPES(LIVE_CHECK_C_COMPATIBLE)

namespace {

int failures = 0;

void check(bool passed, const char* what, int line) {
  if (!passed) {
    std::fprintf(stderr, "abi_check.cpp:%d: failed: %s\n", line, what);
    ++failures;
  }
}
#define CHECK(condition) check((condition), #condition, __LINE__)

constexpr size_t kCxxLayout[] = {LIVE_LAYOUT_FACTS};

bool near(float a, double b) {
  return std::fabs(a - b) < 1e-6;
}

// A probe MCM: it holds every bone at a rotation of `angle` radians about z.
constexpr live_param_info kProbeParams[] = {
    live::sdk::param::number("angle", "Angle", "The rotation about z.", -3, 3, 1, "rad"),
};

constexpr live_plugin_descriptor kProbePlugin = {"org.live.test.probe", "Probe", "LIVE", "1.0.0",
                                                 "Drives the C++ layer from the C side."};

class ProbeTask final : public live::sdk::Task {
 public:
  explicit ProbeTask(double angle)
      : rotation_{0.0f, 0.0f, static_cast<float>(std::sin(0.5 * angle)),
                  static_cast<float>(std::cos(0.5 * angle))} {}

  live_status evaluate(const live_eval_context&, live_pose_view& pose, live::sdk::Error&) override {
    for (uint32_t i = 0; i < pose.bone_count; ++i) {
      pose.rotations[i] = rotation_;
    }
    return LIVE_OK;
  }

 private:
  live_quat rotation_;
};

class ProbeMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "probe", "Probe", "LIVE", "1.0.0", "Holds bones about z.", kProbeParams);
    return kDescriptor;
  }

  ProbeMcm(const live::sdk::Host& host, const live_character&) : host_(host) {}

  live_status validate(const live_task_info& task, const live::sdk::Params& params,
                       live::sdk::Error&) override {
    // A bug on purpose for a large task: an undeclared id throws, and the layer must turn that
    // into LIVE_ERROR_INTERNAL instead of letting it unwind into the host.
    if (task.bone_count > 2) static_cast<void>(params.number("undeclared"));
    return LIVE_OK;
  }

  std::unique_ptr<live::sdk::Task> start(const live_task_info&, const live::sdk::Params& params,
                                         const live_eval_context&, live::sdk::Error&) override {
    host_.log(LIVE_LOG_INFO, "probe started");
    return std::make_unique<ProbeTask>(params.number("angle"));
  }

 private:
  live::sdk::Host host_;
};

std::string last_log;

void record_log(const live_host*, uint32_t, const char* message) {
  last_log = message;
}

void check_params_layer() {
  for (const live_param_info& info : kProbeParams) {
    live_error error{};
    CHECK(live::sdk::check_param_info(info, &error) == LIVE_OK);
  }
  live_param_value value{};
  value.id = "angle";
  value.type = LIVE_PARAM_FLOAT;
  value.number = 4.0;  // above the declared 3
  live_error error{};
  CHECK(live::sdk::check_param_value(kProbeParams[0], value, &error) ==
        LIVE_ERROR_INVALID_PARAMETER);
  CHECK(std::strcmp(error.param, "angle") == 0);
  CHECK(std::strstr(error.message, "[-3, 3] rad") != nullptr);
}

void check_euler_layer() {
  const double quarter_turn_about_y[3] = {0.0, 0.5 * 3.14159265358979323846, 0.0};
  const live_quat q = live::sdk::euler_to_quat(quarter_turn_about_y, live::sdk::EulerOrder::XYZ);
  CHECK(near(q.x, 0.0) && near(q.y, std::sqrt(0.5)) && near(q.z, 0.0) && near(q.w, std::sqrt(0.5)));
  live::sdk::EulerOrder order = live::sdk::EulerOrder::XYZ;
  CHECK(live::sdk::parse_euler_order("ZYX", order) && order == live::sdk::EulerOrder::ZYX);
  CHECK(!live::sdk::parse_euler_order("zyx", order));
}

}  // namespace

LIVE_SDK_PLUGIN(kProbePlugin, ProbeMcm);

namespace {

void check_plugin_layer() {
  const live_entry& entry = live_plugin_entry;
  CHECK(live_version_is_compatible(entry.abi_version));
  CHECK(entry.descriptor == &kProbePlugin);
  CHECK(entry.get_factory(LIVE_MCM_FACTORY_ID) == nullptr);  // before init()
  CHECK(entry.init("abi_check"));
  const auto* factory =
      static_cast<const live_mcm_factory*>(entry.get_factory(LIVE_MCM_FACTORY_ID));
  CHECK(factory != nullptr);
  CHECK(entry.get_factory("live.mcm-factory/2") == nullptr);
  CHECK(entry.get_factory(LIVE_DECISION_FACTORY_ID) == nullptr);
  if (factory == nullptr) return;
  CHECK(factory->count(factory) == 1);
  const live_mcm_descriptor* descriptor = factory->get_descriptor(factory, 0);
  CHECK(descriptor != nullptr && std::strcmp(descriptor->id, "probe") == 0 &&
        descriptor->param_count == 1);
  CHECK(factory->get_descriptor(factory, 1) == nullptr);

  const char* const names[] = {"Root", "Tip"};
  const int32_t parents[] = {-1, 0};
  const live_quat rest[] = {{0, 0, 0, 1}, {0, 0, 0, 1}};
  const live_vec3 offsets[] = {{0, 0, 0}, {0, 1, 0}};
  const live_skeleton skeleton{2, names, parents, rest, offsets, 0, nullptr};
  const live_character character{0, "probe", &skeleton, {0, 0, 0}};
  live_host host{};
  host.abi_version = LIVE_ABI_VERSION_INIT;
  host.log = &record_log;

  live_error error{};
  CHECK(factory->create(factory, &host, "no-such-mcm", &character, &error) == nullptr);
  CHECK(std::strstr(error.message, "no-such-mcm") != nullptr);
  const live_mcm* mcm = factory->create(factory, &host, "probe", &character, &error);
  CHECK(mcm != nullptr);
  if (mcm == nullptr) return;

  const uint32_t bones[] = {0, 1};
  const live_task_info task{"t1", 2, bones, 0.0, 1.0, LIVE_PRIORITY_LOW, 0.0, 0.0};
  live_param_value value{};
  value.id = "angle";
  value.type = LIVE_PARAM_FLOAT;
  value.number = 0.5;
  const live_param_set params{1, &value};
  const live_param_set empty{0, nullptr};
  error = live_error{};
  CHECK(mcm->validate_task(mcm, &task, &params, &error) == LIVE_OK);
  CHECK(mcm->validate_task(mcm, &task, &empty, &error) == LIVE_ERROR_INVALID_PARAMETER);

  const uint32_t too_many[] = {0, 1, 1};
  const live_task_info buggy{"t2", 3, too_many, 0.0, 1.0, LIVE_PRIORITY_LOW, 0.0, 0.0};
  error = live_error{};
  CHECK(mcm->validate_task(mcm, &buggy, &params, &error) == LIVE_ERROR_INTERNAL);
  CHECK(std::strstr(error.message, "undeclared") != nullptr);

  const live_eval_context context{0, 0.0, 1.0 / 30.0, 0.0, 0.0};
  void* task_data = nullptr;
  error = live_error{};
  CHECK(mcm->start_task(mcm, &task, &params, &context, &task_data, &error) == LIVE_OK);
  CHECK(task_data != nullptr);
  CHECK(last_log == "probe started");
  live_quat rotations[2] = {{1, 0, 0, 0}, {1, 0, 0, 0}};
  live_vec3 root{0, 0, 0};
  live_pose_view pose{2, bones, rotations, &root};
  CHECK(mcm->evaluate(mcm, task_data, &context, &pose, &error) == LIVE_OK);
  for (const live_quat& q : rotations) {
    CHECK(near(q.x, 0.0) && near(q.y, 0.0) && near(q.z, std::sin(0.25)) &&
          near(q.w, std::cos(0.25)));
  }
  mcm->standby(mcm, task_data, &context);
  mcm->resume(mcm, task_data, &context);
  mcm->end_task(mcm, task_data, LIVE_END_REACHED, &context);
  mcm->destroy(mcm);
  entry.deinit();
  CHECK(entry.get_factory(LIVE_MCM_FACTORY_ID) == nullptr);
}

}  // namespace

int main() {
  CHECK(live_c_layout_count == sizeof kCxxLayout / sizeof kCxxLayout[0]);
  for (size_t i = 0; i < live_c_layout_count && i < sizeof kCxxLayout / sizeof kCxxLayout[0]; ++i) {
    if (live_c_layout[i] != kCxxLayout[i]) {
      std::fprintf(stderr, "layout fact %zu: C says %zu, C++ says %zu\n", i, live_c_layout[i],
                   kCxxLayout[i]);
      ++failures;
    }
  }
  check_params_layer();
  check_euler_layer();
  check_plugin_layer();
  if (failures == 0) {
    std::printf("C++%ld: the SDK headers and C++ layer compile and work through the C entry\n",
                (__cplusplus / 100) % 100);
  }
  return failures == 0 ? 0 : 1;
}
