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
#include <vector>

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

// A probe decision unit beside the MCM in the same plugin: "hold <angle>" asks for a probe task
// on the order's text as written, "boom" throws, "quiet" fails without a word, "wrong" fails
// with a reason at a place in the order.
class ProbeUnit final : public live::sdk::DecisionUnit {
 public:
  static const live_decision_descriptor& descriptor() {
    static constexpr live_decision_descriptor kDescriptor = live::sdk::decision_descriptor(
        "probe-unit", "Probe unit", "LIVE", "1.0.0", "Drives the decision layer.", "");
    return kDescriptor;
  }

  live::sdk::Outcome handle_order(const live::sdk::Order& order, live::sdk::Tasks& tasks,
                                  live::sdk::Diagnostics& diagnostics) override {
    if (order.normalized == "boom") throw std::runtime_error("probe exploded");
    if (order.normalized == "quiet") return live::sdk::Outcome::failed();
    if (order.normalized == "wrong") {
      return live::sdk::Outcome::failed("wrong on purpose", order.place_of(order.text.size() - 1));
    }
    if (order.normalized.rfind("hold ", 0) != 0) return live::sdk::Outcome::not_understood();
    live::sdk::TaskRequest request;
    request.mcm = "probe";
    request.bones = {std::string(order.written(5, order.normalized.size()))};
    request.params = {live::sdk::number_param("angle", 0.5), live::sdk::texts_param("tags", {"a"})};
    diagnostics.info("holding");
    if (auto refused = tasks.add(request)) return live::sdk::Outcome::failed(refused->message);
    return live::sdk::Outcome::done();
  }

  std::vector<std::string> orders() const override { return {"hold <bone>"}; }

  static constexpr int kExtension = 7;
  const void* extension(const char* id) const override {
    return std::strcmp(id, "live.probe-unit/1") == 0 ? &kExtension : nullptr;
  }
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

// One entry offers both kinds.
LIVE_SDK_PLUGIN(kProbePlugin, ProbeMcm, ProbeUnit);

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
  CHECK(entry.get_factory("live.decision-factory/1") == nullptr);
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

// What the host's sinks receive from the probe unit.
struct UnitCalls {
  std::vector<std::string> bones, param_ids, diagnostics;
  std::vector<uint32_t> param_types;
  bool named = true;
  std::string refusal;  // when set, add_task refuses with it

  live_task_sink tasks{this, &UnitCalls::add_task, nullptr};
  live_diagnostic_sink sink{this, &UnitCalls::report};

  static live_status add_task(const live_task_sink* sink, const live_task_request* request,
                              live_error* error) {
    UnitCalls& self = *static_cast<UnitCalls*>(sink->sink_data);
    if (!self.refusal.empty()) {
      return live::sdk::fail(error, LIVE_ERROR_INVALID_PARAMETER, nullptr, self.refusal);
    }
    self.named = request->id != nullptr;
    for (uint32_t i = 0; i < request->bone_count; ++i)
      self.bones.emplace_back(request->bones[i]);
    for (uint32_t i = 0; i < request->params->count; ++i) {
      self.param_ids.emplace_back(request->params->values[i].id);
      self.param_types.push_back(request->params->values[i].type);
    }
    return LIVE_OK;
  }
  static void report(const live_diagnostic_sink* sink, const live_diagnostic* d) {
    std::string text = d->file != nullptr ? d->file : "";
    text += ":" + std::to_string(d->line) + ":" + std::to_string(d->column) + ": ";
    static_cast<UnitCalls*>(sink->sink_data)->diagnostics.push_back(text + d->message);
  }
};

live_status send(const live_decision_unit* unit, const std::string& text, UnitCalls& calls) {
  const std::string normalized = live::sdk::normalize_order(text);
  const live_order order{sizeof(live_order), text.c_str(),      text.size(),
                         normalized.c_str(), normalized.size(), 0.0};
  return unit->handle_order(unit, &order, &calls.tasks, &calls.sink);
}

void check_decision_layer() {
  const live_entry& entry = live_plugin_entry;
  CHECK(entry.init("abi_check"));
  const auto* factory =
      static_cast<const live_decision_factory*>(entry.get_factory(LIVE_DECISION_FACTORY_ID));
  CHECK(factory != nullptr);
  if (factory == nullptr) return;
  CHECK(factory->count(factory) == 1);
  CHECK(std::strcmp(factory->get_descriptor(factory, 0)->id, "probe-unit") == 0);
  CHECK(factory->get_descriptor(factory, 1) == nullptr);
  live_error error{};
  CHECK(factory->create(factory, nullptr, "probe", &error) == nullptr);
  CHECK(std::string(error.message) ==
        "this plugin has no decision unit 'probe' (it has: probe-unit)");
  const live_decision_unit* unit = factory->create(factory, nullptr, "probe-unit", &error);
  CHECK(unit != nullptr);
  if (unit == nullptr) return;
  CHECK(unit->order_count(unit) == 1 && std::strcmp(unit->get_order(unit, 0), "hold <bone>") == 0);
  CHECK(unit->get_order(unit, 1) == nullptr);
  CHECK(unit->get_extension(unit, "live.probe-unit/1") == &ProbeUnit::kExtension);
  CHECK(unit->get_extension(unit, "live.no-such-extension/1") == nullptr);

  // The order reaches the unit as written: the bone keeps its case.
  UnitCalls held;
  CHECK(send(unit, "  Hold   RightForeArm", held) == LIVE_OK);
  CHECK(held.bones == std::vector<std::string>{"RightForeArm"});
  CHECK(!held.named);  // an empty name goes as NULL: the host names it after its MCM
  CHECK(held.param_ids == (std::vector<std::string>{"angle", "tags"}));
  CHECK(held.param_types == (std::vector<uint32_t>{LIVE_PARAM_FLOAT, LIVE_PARAM_STRING_LIST}));
  CHECK(held.diagnostics == std::vector<std::string>{":0:0: holding"});

  // A refusal comes back to the unit whole enough to report.
  UnitCalls refused;
  refused.refusal = "bones[0]: no bone 'x'";
  CHECK(send(unit, "hold x", refused) == LIVE_ERROR_FAILED);
  CHECK(refused.diagnostics.back() == ":0:0: bones[0]: no bone 'x'");

  // Every failure reaches the host with a reason; an exception never leaves the plugin.
  UnitCalls boom, quiet, wrong, unknown;
  CHECK(send(unit, "boom", boom) == LIVE_ERROR_INTERNAL);
  CHECK(boom.diagnostics ==
        std::vector<std::string>{":0:0: internal error: an exception (probe exploded)"});
  CHECK(send(unit, "quiet", quiet) == LIVE_ERROR_FAILED);
  CHECK(quiet.diagnostics ==
        std::vector<std::string>{":0:0: the order failed and the unit gave no reason"});
  CHECK(send(unit, "wrong again.", wrong) == LIVE_ERROR_NOT_FOUND);
  // The place counts in the text as written: its second line, at the '!'.
  CHECK(send(unit, " \nWrong!", wrong) == LIVE_ERROR_FAILED);
  CHECK(wrong.diagnostics == std::vector<std::string>{":2:6: wrong on purpose"});
  CHECK(send(unit, "dance", unknown) == LIVE_ERROR_NOT_FOUND && unknown.diagnostics.empty());
  CHECK(unit->handle_order(unit, nullptr, &unknown.tasks, &unknown.sink) ==
        LIVE_ERROR_INVALID_ARGUMENT);

  // A unit without scripts refuses one, naming it.
  UnitCalls script;
  CHECK(unit->load_script(unit, "x.txt", "", 0, &script.sink) == LIVE_ERROR_FAILED);
  CHECK(script.diagnostics ==
        std::vector<std::string>{"x.txt:0:0: this decision unit loads no scripts"});
  CHECK(unit->order_count(unit) == 1);
  unit->destroy(unit);
  entry.deinit();
  CHECK(entry.get_factory(LIVE_DECISION_FACTORY_ID) == nullptr);
}

void check_order_text() {
  std::vector<size_t> origins;
  CHECK(live::sdk::normalize_order("  Walk  to the\tRed Box. !", &origins) ==
        "walk to the red box");
  CHECK(origins.size() == 19 && origins[0] == 2 && origins[4] == 6 && origins[18] == 21);
  CHECK(live::sdk::quote_for_message(std::string(200, 'a'), 10) == "\"aaaaaaaaaa...\" (200 bytes)");
  // Never half a character: "é" is two bytes.
  CHECK(live::sdk::quote_for_message("abcdefghi\xC3\xA9z", 10) == "\"abcdefghi...\" (12 bytes)");
  const live::sdk::TextPlace place = live::sdk::place_in_text("ab\r\n\xC3\xA9x", 6);
  CHECK(place.line == 2 && place.column == 2);
  const std::vector<std::string> objects = {"stand", "red box", "chair"};
  CHECK(live::sdk::closest_name("RED BX", objects) == 1);
  CHECK(live::sdk::closest_name("blue box", objects) == 1);
  CHECK(live::sdk::closest_name("teapot", objects) == -1);
  CHECK(live::sdk::unknown_object_message("chiar", objects) ==
        "expected an object of the scene (stand, red box, chair), found \"chiar\": did you mean "
        "\"chair\"?");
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
  check_decision_layer();
  check_order_text();
  if (failures == 0) {
    std::printf("C++%ld: the SDK headers and C++ layer compile and work through the C entry\n",
                (__cplusplus / 100) % 100);
  }
  return failures == 0 ? 0 : 1;
}
