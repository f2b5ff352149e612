// The livescript decision unit as a LIVE plugin: the library of livescript.hpp as a
// live::sdk::DecisionUnit, reading the scene through live_host and "live.host.scene/1" and asking
// for tasks through the host's task sink. The SDK's C++ layer is the C ABI and its exception
// barrier.
#include <live/scene.h>
#include <live/cpp/plugin.hpp>
#include <live/cpp/skeleton.hpp>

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
using live::livescript::Refusal;
using live::livescript::TaskRequest;
using live::livescript::Vec3;
using live::sdk::Diagnostics;
using live::sdk::Outcome;

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.livescript", "livescript", "LIVE", "1.0.0",
    "LIVE's own small line-oriented order language: orders turned into tasks by scripts that read "
    "the scene."};

Vec3 to_vec3(const live_vec3& v) {
  return Vec3{v.x, v.y, v.z};
}

bool same_ignoring_case(const char* a, const std::string& b) {
  if (a == nullptr || std::strlen(a) != b.size()) return false;
  for (size_t i = 0; i < b.size(); ++i) {
    if (live::sdk::ascii_lower(a[i]) != live::sdk::ascii_lower(b[i])) return false;
  }
  return true;
}

void report_to(const Diagnostics& diagnostics, const Diagnostic& diagnostic) {
  diagnostics.report(diagnostic.level, diagnostic.message,
                     live::sdk::Place{diagnostic.file, diagnostic.line, diagnostic.column});
}

class DiagnosticsAdapter final : public live::livescript::DiagnosticSink {
 public:
  explicit DiagnosticsAdapter(const Diagnostics& diagnostics) : diagnostics_(diagnostics) {}
  void report(const Diagnostic& diagnostic) override { report_to(diagnostics_, diagnostic); }

 private:
  const Diagnostics& diagnostics_;
};

// The scene and the task sink of one handle_order() call.
class HostEnvironment final : public live::livescript::Environment {
 public:
  HostEnvironment(const live::sdk::Host& host, const live::sdk::Tasks& tasks,
                  const Diagnostics& diagnostics)
      : host_(host), tasks_(tasks), diagnostics_(diagnostics) {
    const live_host* c_host = host.c_host();
    if (c_host != nullptr && c_host->get_extension != nullptr) {
      scene_ =
          static_cast<const live_host_scene*>(c_host->get_extension(c_host, LIVE_HOST_SCENE_ID));
    }
  }

  void report(const Diagnostic& diagnostic) override { report_to(diagnostics_, diagnostic); }

  std::optional<CharacterInfo> first_character() override {
    live_scene_character c{};
    if (scene_ == nullptr || scene_->get_character == nullptr ||
        scene_->get_character(host_.c_host(), 0, &c) != LIVE_OK) {
      return std::nullopt;
    }
    return CharacterInfo{c.name != nullptr ? c.name : "", to_vec3(c.position), c.heading_deg,
                         c.root_height};
  }

  std::optional<ObjectInfo> find_object(const std::string& name) override {
    const live_host* c_host = host_.c_host();
    live_scene_object object{};
    bool found = host_.find_object(name.c_str(), object);
    // Orders are matched normalised (lower case); scene objects may be named "Red Box".
    if (!found && c_host != nullptr && c_host->object_count != nullptr &&
        c_host->get_object != nullptr) {
      const uint32_t count = c_host->object_count(c_host);
      for (uint32_t i = 0; i < count && !found; ++i) {
        found = c_host->get_object(c_host, i, &object) == LIVE_OK &&
                same_ignoring_case(object.name, name);
      }
    }
    if (!found) return std::nullopt;
    return ObjectInfo{object.name != nullptr ? object.name : name, to_vec3(object.position),
                      to_vec3(object.size), live::sdk::shape_name(object.shape)};
  }

  std::vector<std::string> object_names() override { return host_.object_names(); }

  std::optional<ClipInfo> find_clip(const std::string& name) override {
    live_clip_summary summary{};
    if (scene_ == nullptr || scene_->get_clip_summary == nullptr ||
        scene_->get_clip_summary(host_.c_host(), 0, name.c_str(), &summary) != LIVE_OK) {
      return std::nullopt;
    }
    return ClipInfo{summary.name != nullptr ? summary.name : name, summary.duration,
                    to_vec3(summary.root_displacement)};
  }

  std::optional<Refusal> add_task(const TaskRequest& request) override {
    return tasks_.add(request);
  }

  std::optional<Refusal> kill_task(const std::string& name, double time) override {
    return tasks_.kill(name, time);
  }

 private:
  const live::sdk::Host& host_;
  const live::sdk::Tasks& tasks_;
  const Diagnostics& diagnostics_;
  const live_host_scene* scene_ = nullptr;
};

class LivescriptUnit final : public live::sdk::DecisionUnit {
 public:
  static const live_decision_descriptor& descriptor() {
    static constexpr live_decision_descriptor kDescriptor = live::sdk::decision_descriptor(
        "livescript", "livescript", "LIVE", "1.0.0",
        "Orders as patterns (\"walk to <object>\"), one task per statement, scene queries, "
        "relative times and chaining; errors with file, line and column.",
        "live");
    return kDescriptor;
  }

  explicit LivescriptUnit(const live::sdk::Host& host) : host_(host) {}

  Outcome load_script(const live::sdk::Script& script, Diagnostics& diagnostics) override {
    DiagnosticsAdapter sink(diagnostics);
    return library_.load(script.name.empty() ? "<script>" : std::string(script.name), script.text,
                         sink)
               ? Outcome::done()
               : Outcome::failed();
  }

  // Patterns are matched against the normalised order; the script sees no other text.
  Outcome handle_order(const live::sdk::Order& order, live::sdk::Tasks& tasks,
                       Diagnostics& diagnostics) override {
    HostEnvironment environment(host_, tasks, diagnostics);
    switch (library_.handle(order.normalized, environment)) {
      case live::livescript::Outcome::done:
        return Outcome::done();
      case live::livescript::Outcome::no_match:
        return Outcome::not_understood();
      case live::livescript::Outcome::failed:
        break;
    }
    return Outcome::failed();
  }

  std::vector<std::string> orders() const override { return library_.patterns(); }

 private:
  live::sdk::Host host_;
  Library library_;
};

}  // namespace livescript_plugin
}  // namespace

LIVE_SDK_PLUGIN(livescript_plugin::kPluginDescriptor, livescript_plugin::LivescriptUnit);
