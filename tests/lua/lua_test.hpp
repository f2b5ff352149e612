// The Lua unit driven without the host's DecisionUnit: a real Session (the default scene) serves
// live_host and live.host.scene/1, and the sinks keep copies of what the unit sends, so a test can
// check every field of every request as the unit made it.
#ifndef LIVE_TESTS_LUA_TEST_HPP
#define LIVE_TESTS_LUA_TEST_HPP

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"
#include "lua_unit.hpp"

namespace live::test::lua {

struct CapturedParam {
  std::string id;
  uint32_t type = 0;
  double number = 0.0;
  std::string text;
  std::vector<double> numbers;
  std::vector<std::string> texts;
};

struct CapturedTask {
  bool has_id = false, has_character = false, has_after = false;
  std::string id, mcm, character, after;
  std::vector<std::string> bones;
  double start = 0.0, end = 0.0;
  uint32_t priority = 0;
  uint32_t weight_shape = 0;
  double weight_value = 0.0;
  std::vector<double> weight_keys;
  double fade_in = 0.0, fade_out = 0.0;
  std::vector<CapturedParam> params;

  const CapturedParam* param(const std::string& param_id) const {
    for (const CapturedParam& p : params)
      if (p.id == param_id) return &p;
    return nullptr;
  }
};

struct CapturedDiagnostic {
  uint32_t level = 0;
  std::string file;
  uint32_t line = 0, column = 0;
  std::string message;
};

// The sinks of one call: what the unit sent, copied (its pointers live only during the call).
class Capture {
 public:
  Capture() {
    tasks_.sink_data = this;
    tasks_.add_task = &Capture::add_task;
    tasks_.kill_task = &Capture::kill_task;
    diagnostic_sink_.sink_data = this;
    diagnostic_sink_.report = &Capture::report;
  }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

  const live_task_sink* task_sink() const { return &tasks_; }
  const live_diagnostic_sink* diagnostic_sink() const { return &diagnostic_sink_; }

  std::vector<CapturedTask> tasks;
  std::vector<std::pair<std::string, double>> kills;
  std::vector<CapturedDiagnostic> diagnostics;
  std::string refusal;  // when set, add_task refuses every task with this message

  std::vector<CapturedDiagnostic> errors() const {
    std::vector<CapturedDiagnostic> out;
    for (const CapturedDiagnostic& d : diagnostics)
      if (d.level == LIVE_LOG_ERROR) out.push_back(d);
    return out;
  }

 private:
  static Capture& of(const void* data) { return *static_cast<Capture*>(const_cast<void*>(data)); }
  static live_status add_task(const live_task_sink* sink, const live_task_request* r,
                              live_error* error) {
    Capture& self = of(sink->sink_data);
    if (!self.refusal.empty()) {
      std::snprintf(error->message, sizeof error->message, "%s", self.refusal.c_str());
      return LIVE_ERROR_INVALID_PARAMETER;
    }
    CapturedTask task;
    task.has_id = r->id != nullptr;
    task.id = r->id != nullptr ? r->id : "";
    task.mcm = r->mcm != nullptr ? r->mcm : "";
    task.has_character = r->character != nullptr;
    task.character = r->character != nullptr ? r->character : "";
    for (uint32_t i = 0; i < r->bone_count; ++i)
      task.bones.emplace_back(r->bones[i]);
    task.start = r->start;
    task.end = r->end;
    task.has_after = r->after != nullptr;
    task.after = r->after != nullptr ? r->after : "";
    task.priority = r->priority;
    task.weight_shape = r->weight.shape;
    task.weight_value = r->weight.value;
    for (uint32_t i = 0; i < 2 * r->weight.key_count; ++i)
      task.weight_keys.push_back(r->weight.keys[i]);
    task.fade_in = r->fade_in;
    task.fade_out = r->fade_out;
    for (uint32_t i = 0; r->params != nullptr && i < r->params->count; ++i) {
      const live_param_value& v = r->params->values[i];
      CapturedParam p;
      p.id = v.id;
      p.type = v.type;
      p.number = v.number;
      p.text = v.text != nullptr ? v.text : "";
      for (uint32_t k = 0; k < v.number_count; ++k)
        p.numbers.push_back(v.numbers[k]);
      for (uint32_t k = 0; k < v.text_count; ++k)
        p.texts.emplace_back(v.texts[k]);
      task.params.push_back(std::move(p));
    }
    self.tasks.push_back(std::move(task));
    return LIVE_OK;
  }
  static live_status kill_task(const live_task_sink* sink, const char* id, double time,
                               live_error*) {
    of(sink->sink_data).kills.emplace_back(id, time);
    return LIVE_OK;
  }
  static void report(const live_diagnostic_sink* sink, const live_diagnostic* d) {
    of(sink->sink_data)
        .diagnostics.push_back(CapturedDiagnostic{d->level, d->file != nullptr ? d->file : "",
                                                  d->line, d->column,
                                                  d->message != nullptr ? d->message : ""});
  }

  live_task_sink tasks_{};
  live_diagnostic_sink diagnostic_sink_{};
};

class LuaTest : public ::testing::Test {
 protected:
  void SetUp() override { make_unit(live::lua::LuaUnitSettings{}); }

  void make_unit(const live::lua::LuaUnitSettings& settings, Scene scene = default_scene()) {
    unit_.reset();
    session_ = std::make_unique<Session>(std::move(scene), plugins_, SessionSettings{});
    std::string error;
    unit_ = live::lua::LuaUnit::create(session_->host(), settings, error);
    ASSERT_TRUE(unit_) << error;
  }

  // Loads a script; its diagnostics stay in load_capture_.
  live_status load(const std::string& source, const std::string& name = "test.lua") {
    load_capture_ = std::make_unique<Capture>();
    return unit_->load_script(name.c_str(), source.data(), source.size(),
                              load_capture_->diagnostic_sink());
  }

  // Runs an order; what it sent stays in capture_.
  live_status order(const std::string& text, double now = 0.0) {
    capture_ = std::make_unique<Capture>();
    return unit_->handle_order(text.c_str(), now, capture_->task_sink(),
                               capture_->diagnostic_sink());
  }

  // The one error diagnostic of the last call, expected at `file:line` saying `part`.
  static void expect_one_error(const Capture& capture, const std::string& file, uint32_t line,
                               const std::string& part) {
    const std::vector<CapturedDiagnostic> errors = capture.errors();
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].file, file);
    EXPECT_EQ(errors[0].line, line) << errors[0].message;
    EXPECT_NE(errors[0].message.find(part), std::string::npos)
        << "expected \"" << part << "\" in\n  " << errors[0].message;
  }

  const live_host_scene& scene() const {
    return *static_cast<const live_host_scene*>(
        session_->host()->get_extension(session_->host(), LIVE_HOST_SCENE_ID));
  }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<live::lua::LuaUnit> unit_;
  std::unique_ptr<Capture> load_capture_ = std::make_unique<Capture>();
  std::unique_ptr<Capture> capture_ = std::make_unique<Capture>();
};

}  // namespace live::test::lua

#endif  // LIVE_TESTS_LUA_TEST_HPP
