// The livescript decision unit behind the C ABI of live/decision.h: the library of
// livescript.hpp, reading the scene through live_host and "live.host.scene/1", asking for tasks
// through the host's task sink. No exception crosses the ABI.
#include <live/decision.h>
#include <live/entry.h>
#include <live/scene.h>
#include <live/cpp/skeleton.hpp>

#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "livescript.hpp"

namespace {
namespace livescript_plugin {

using live::livescript::CharacterInfo;
using live::livescript::ClipInfo;
using live::livescript::Diagnostic;
using live::livescript::Library;
using live::livescript::ObjectInfo;
using live::livescript::Outcome;
using live::livescript::Refusal;
using live::livescript::TaskRequest;
using live::livescript::Vec3;

constexpr char kUnitId[] = "livescript";

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.livescript", "livescript", "LIVE", "1.0.0",
    "LIVE's own small line-oriented order language: orders turned into tasks by scripts that read "
    "the scene."};

constexpr live_decision_descriptor kUnitDescriptor = {
    LIVE_ABI_VERSION_INIT,
    kUnitId,
    "livescript",
    "LIVE",
    "1.0.0",
    "Orders as patterns (\"walk to <object>\"), one task per statement, scene queries, relative "
    "times and chaining; errors with file, line and column.",
    "live"};

bool g_initialised = false;

void fail(live_error* error, const std::string& message) {
  if (error != nullptr) {
    std::snprintf(error->message, sizeof error->message, "%s", message.c_str());
    error->param[0] = '\0';
  }
}

Vec3 to_vec3(const live_vec3& v) {
  return Vec3{v.x, v.y, v.z};
}

using live::sdk::shape_name;

bool same_ignoring_case(const char* a, const std::string& b) {
  if (a == nullptr || std::strlen(a) != b.size()) return false;
  for (size_t i = 0; i < b.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

void report_to(const live_diagnostic_sink* sink, const Diagnostic& diagnostic) {
  if (sink == nullptr || sink->report == nullptr) return;
  const live_diagnostic out{static_cast<uint32_t>(diagnostic.level), diagnostic.file.c_str(),
                            diagnostic.line, diagnostic.column, diagnostic.message.c_str()};
  sink->report(sink, &out);
}

class DiagnosticsAdapter final : public live::livescript::DiagnosticSink {
 public:
  explicit DiagnosticsAdapter(const live_diagnostic_sink* sink) : sink_(sink) {}
  void report(const Diagnostic& diagnostic) override { report_to(sink_, diagnostic); }

 private:
  const live_diagnostic_sink* sink_;
};

// The scene and the task sink of one handle_order() call.
class HostEnvironment final : public live::livescript::Environment {
 public:
  HostEnvironment(const live_host* host, const live_task_sink* tasks,
                  const live_diagnostic_sink* diagnostics)
      : host_(host), tasks_(tasks), diagnostics_(diagnostics) {
    if (host_ != nullptr && host_->get_extension != nullptr) {
      scene_ = static_cast<const live_host_scene*>(host_->get_extension(host_, LIVE_HOST_SCENE_ID));
    }
  }

  void report(const Diagnostic& diagnostic) override { report_to(diagnostics_, diagnostic); }

  std::optional<CharacterInfo> first_character() override {
    live_scene_character c{};
    if (scene_ == nullptr || scene_->get_character == nullptr ||
        scene_->get_character(host_, 0, &c) != LIVE_OK) {
      return std::nullopt;
    }
    return CharacterInfo{c.name != nullptr ? c.name : "", to_vec3(c.position), c.heading_deg,
                         c.root_height};
  }

  std::optional<ObjectInfo> find_object(const std::string& name) override {
    if (host_ == nullptr) return std::nullopt;
    live_scene_object object{};
    bool found = host_->find_object != nullptr &&
                 host_->find_object(host_, name.c_str(), &object) == LIVE_OK;
    // Orders come in lower case; scene objects may be named "Red Box".
    if (!found && host_->object_count != nullptr && host_->get_object != nullptr) {
      const uint32_t count = host_->object_count(host_);
      for (uint32_t i = 0; i < count && !found; ++i) {
        found = host_->get_object(host_, i, &object) == LIVE_OK &&
                same_ignoring_case(object.name, name);
      }
    }
    if (!found) return std::nullopt;
    return ObjectInfo{object.name != nullptr ? object.name : name, to_vec3(object.position),
                      to_vec3(object.size), shape_name(object.shape)};
  }

  std::optional<ClipInfo> find_clip(const std::string& name) override {
    live_clip_summary summary{};
    if (scene_ == nullptr || scene_->get_clip_summary == nullptr ||
        scene_->get_clip_summary(host_, 0, name.c_str(), &summary) != LIVE_OK) {
      return std::nullopt;
    }
    return ClipInfo{summary.name != nullptr ? summary.name : name, summary.duration,
                    to_vec3(summary.root_displacement)};
  }

  std::optional<Refusal> add_task(const TaskRequest& request) override {
    if (tasks_ == nullptr || tasks_->add_task == nullptr) {
      return Refusal{"the host gave no task sink", ""};
    }
    std::vector<const char*> bones;
    for (const std::string& bone : request.bones)
      bones.push_back(bone.c_str());
    std::vector<std::vector<const char*>> texts(request.params.size());
    std::vector<live_param_value> values(request.params.size());
    for (size_t i = 0; i < request.params.size(); ++i) {
      const live::livescript::ParamValue& param = request.params[i];
      for (const std::string& text : param.texts)
        texts[i].push_back(text.c_str());
      values[i] =
          live_param_value{param.id.c_str(),     param.type,
                           param.number,         param.text.c_str(),
                           param.numbers.data(), static_cast<uint32_t>(param.numbers.size()),
                           texts[i].data(),      static_cast<uint32_t>(texts[i].size())};
    }
    const live_param_set params{static_cast<uint32_t>(values.size()), values.data()};
    live_task_request c_request{};
    c_request.id = request.name.c_str();
    c_request.mcm = request.mcm.c_str();
    c_request.character = request.character.empty() ? nullptr : request.character.c_str();
    c_request.bones = bones.data();
    c_request.bone_count = static_cast<uint32_t>(bones.size());
    c_request.start = request.start;
    c_request.end = request.end;
    c_request.after = request.after.empty() ? nullptr : request.after.c_str();
    c_request.priority = request.priority;
    c_request.weight =
        live_weight_function{static_cast<uint32_t>(request.weight_shape), request.weight_value,
                             request.weight_keys.empty() ? nullptr : request.weight_keys.data(),
                             static_cast<uint32_t>(request.weight_keys.size() / 2)};
    c_request.fade_in = request.fade_in;
    c_request.fade_out = request.fade_out;
    c_request.params = &params;
    live_error error{};
    const live_status status = tasks_->add_task(tasks_, &c_request, &error);
    if (status == LIVE_OK) return std::nullopt;
    return refusal(status, error);
  }

  std::optional<Refusal> kill_task(const std::string& name, double time) override {
    if (tasks_ == nullptr || tasks_->kill_task == nullptr) {
      return Refusal{"the host gave no task sink", ""};
    }
    live_error error{};
    const live_status status = tasks_->kill_task(tasks_, name.c_str(), time, &error);
    if (status == LIVE_OK) return std::nullopt;
    return refusal(status, error);
  }

 private:
  static Refusal refusal(live_status status, live_error& error) {
    error.message[sizeof error.message - 1] = '\0';
    error.param[sizeof error.param - 1] = '\0';
    if (error.message[0] == '\0') {
      return Refusal{"status " + std::to_string(status) + " and no message", error.param};
    }
    return Refusal{error.message, error.param};
  }

  const live_host* host_;
  const live_task_sink* tasks_;
  const live_diagnostic_sink* diagnostics_;
  const live_host_scene* scene_ = nullptr;
};

struct Unit {
  live_decision_unit c_unit{};
  const live_host* host = nullptr;
  Library library;
};

Unit& self(const live_decision_unit* unit) {
  return *static_cast<Unit*>(unit->unit_data);
}

void report_internal(const live_diagnostic_sink* sink, const char* file, const char* what) {
  Diagnostic diagnostic;
  diagnostic.file = file != nullptr ? file : "";
  diagnostic.message = std::string("internal error: ") + what;
  report_to(sink, diagnostic);
}

void destroy(const live_decision_unit* unit) {
  if (unit != nullptr) delete static_cast<Unit*>(unit->unit_data);
}

const void* get_extension(const live_decision_unit*, const char*) {
  return nullptr;
}

live_status load_script(const live_decision_unit* unit, const char* file_name, const char* source,
                        size_t length, const live_diagnostic_sink* diagnostics) {
  if (unit == nullptr || (source == nullptr && length > 0)) return LIVE_ERROR_INVALID_ARGUMENT;
  const std::string file = file_name != nullptr ? file_name : "<script>";
  try {
    DiagnosticsAdapter sink(diagnostics);
    return self(unit).library.load(file, std::string_view(source, source ? length : 0), sink)
               ? LIVE_OK
               : LIVE_ERROR_FAILED;
  } catch (const std::exception& e) {
    report_internal(diagnostics, file.c_str(), e.what());
  } catch (...) {
    report_internal(diagnostics, file.c_str(), "unknown");
  }
  return LIVE_ERROR_INTERNAL;
}

live_status handle_order(const live_decision_unit* unit, const char* order, double /*now*/,
                         const live_task_sink* tasks, const live_diagnostic_sink* diagnostics) {
  if (unit == nullptr || order == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  try {
    Unit& u = self(unit);
    HostEnvironment environment(u.host, tasks, diagnostics);
    switch (u.library.handle(order, environment)) {
      case Outcome::done:
        return LIVE_OK;
      case Outcome::no_match:
        return LIVE_ERROR_NOT_FOUND;
      case Outcome::failed:
        return LIVE_ERROR_FAILED;
    }
  } catch (const std::exception& e) {
    report_internal(diagnostics, nullptr, e.what());
  } catch (...) {
    report_internal(diagnostics, nullptr, "unknown");
  }
  return LIVE_ERROR_INTERNAL;
}

uint32_t order_count(const live_decision_unit* unit) {
  return unit == nullptr ? 0 : static_cast<uint32_t>(self(unit).library.patterns().size());
}

const char* get_order(const live_decision_unit* unit, uint32_t index) {
  if (unit == nullptr) return nullptr;
  const std::vector<std::string>& patterns = self(unit).library.patterns();
  return index < patterns.size() ? patterns[index].c_str() : nullptr;
}

uint32_t factory_count(const live_decision_factory*) {
  return 1;
}

const live_decision_descriptor* factory_get_descriptor(const live_decision_factory*,
                                                       uint32_t index) {
  return index == 0 ? &kUnitDescriptor : nullptr;
}

const live_decision_unit* factory_create(const live_decision_factory*, const live_host* host,
                                         const char* unit_id, live_error* error) {
  if (unit_id == nullptr || std::strcmp(unit_id, kUnitId) != 0) {
    fail(error, std::string("this plugin has no decision unit '") +
                    (unit_id != nullptr ? unit_id : "") + "'; it offers '" + kUnitId + "'");
    return nullptr;
  }
  try {
    auto unit = std::make_unique<Unit>();
    unit->host = host;
    unit->c_unit = live_decision_unit{&kUnitDescriptor, unit.get(),    &destroy,     &get_extension,
                                      &load_script,     &handle_order, &order_count, &get_order};
    return &unit.release()->c_unit;
  } catch (const std::exception& e) {
    fail(error, std::string("exception: ") + e.what());
    return nullptr;
  }
}

constexpr live_decision_factory kFactory{&factory_count, &factory_get_descriptor, &factory_create};

bool init(const char*) {
  g_initialised = true;
  return true;
}

void deinit() {
  g_initialised = false;
}

const void* get_factory(const char* factory_id) {
  if (!g_initialised || factory_id == nullptr) return nullptr;
  return std::strcmp(factory_id, LIVE_DECISION_FACTORY_ID) == 0 ? &kFactory : nullptr;
}

}  // namespace livescript_plugin
}  // namespace

LIVE_DEFINE_ENTRY = {LIVE_ABI_VERSION_INIT, &livescript_plugin::kPluginDescriptor,
                     &livescript_plugin::init, &livescript_plugin::deinit,
                     &livescript_plugin::get_factory};
