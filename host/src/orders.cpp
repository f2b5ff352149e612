#include "live/host/orders.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include <live/cpp/order_text.hpp>

#include <nlohmann/json.hpp>

#include "live/host/files.hpp"
#include "live/host/plugin_calls.hpp"
#include "live/host/task_file.hpp"

namespace live {

namespace {

using nlohmann::json;

// A script asks for tasks in the order's own seconds; more than a day ahead is a script bug.
constexpr double kMaxRelativeTime = 1e5;

void copy_message(live_error* error, const std::string& message) {
  if (error == nullptr) return;
  const size_t n = std::min(message.size(), sizeof(error->message) - 1);
  std::memcpy(error->message, message.data(), n);
  error->message[n] = '\0';
}

bool finite_time(double t) {
  return std::isfinite(t) && std::fabs(t) <= kMaxRelativeTime;
}

// A request's parameter as JSON, by the type the script gave it; the task reader then converts
// it to the declared type and checks it, with the messages a task file gets.
Result<json> param_json(const live_param_value& value) {
  switch (value.type) {
    case LIVE_PARAM_BOOL:
      return json(value.number != 0.0);
    case LIVE_PARAM_INT:
    case LIVE_PARAM_FLOAT:
      if (!std::isfinite(value.number)) return Error{"expected a finite number"};
      return json(value.number);
    case LIVE_PARAM_CHOICE:
    case LIVE_PARAM_STRING:
      return json(value.text != nullptr ? value.text : "");
    case LIVE_PARAM_FLOAT_ARRAY: {
      json array = json::array();
      for (uint32_t i = 0; i < value.number_count; ++i) {
        if (value.numbers == nullptr || !std::isfinite(value.numbers[i]))
          return Error{"expected finite numbers"};
        array.push_back(value.numbers[i]);
      }
      return array;
    }
    case LIVE_PARAM_STRING_LIST: {
      json array = json::array();
      for (uint32_t i = 0; i < value.text_count; ++i) {
        if (value.texts == nullptr || value.texts[i] == nullptr) return Error{"expected texts"};
        array.push_back(value.texts[i]);
      }
      return array;
    }
    default:
      return Error{"unknown parameter type " + std::to_string(value.type)};
  }
}

bool task_over(const Session& session, const TaskRef& ref) {
  return session.scheduler(ref.character).task_state(ref.task) == LIVE_TASK_KILL;
}

}  // namespace

std::string OrderDiagnostic::text() const {
  if (file.empty() && line > 0) {
    std::string out = "line ";
    out += std::to_string(line);
    if (column > 0) {
      out += ", column ";
      out += std::to_string(column);
    }
    return out + ": " + message;
  }
  std::string out = file;
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on ":" + std::to_string().
  if (line > 0) {
    out += ':';
    out += std::to_string(line);
  }
  if (line > 0 && column > 0) {
    out += ':';
    out += std::to_string(column);
  }
  return out.empty() ? message : out + ": " + message;
}

std::string normalize_order(std::string_view order) {
  return sdk::normalize_order(order);
}

std::string order_for_message(std::string_view order) {
  return sdk::quote_for_message(order);
}

std::vector<std::string> split_order(std::string_view order) {
  std::vector<size_t> origins;  // the written byte of each normalised one
  const std::string text = sdk::normalize_order(order, &origins);
  std::vector<std::string> parts;
  size_t begin = 0;
  while (begin <= text.size()) {
    size_t best = std::string::npos, length = 0;
    for (std::string_view separator : {std::string_view(" and "), std::string_view(", then ")}) {
      const size_t at = text.find(separator, begin);
      if (at < best) best = at, length = separator.size();
    }
    const size_t end = best == std::string::npos ? text.size() : best;
    // An empty part is no order: nothing to split into.
    if (end == begin) return {};
    parts.emplace_back(sdk::written_part(order, origins, begin, end));
    if (best == std::string::npos) break;
    begin = best + length;
  }
  if (parts.size() < 2) return {};
  return parts;
}

// What the unit's sinks see during one call into it.
struct DecisionUnit::Sink {
  live_task_sink tasks{};
  live_diagnostic_sink diagnostics{};
  DecisionUnit* self = nullptr;
  double now = 0.0;
  OrderOutcome* outcome = nullptr;     // null while loading a script
  std::vector<std::string> names;      // the script's names of outcome->tasks
  std::vector<OrderDiagnostic>* into;  // where diagnostics go
  // Every refusal sent through a live_error, whole: the error truncates it, and a unit that
  // reports the truncated text gets the whole one shown.
  std::vector<std::string> refusals;

  static Sink& of(const live_task_sink* sink) { return *static_cast<Sink*>(sink->sink_data); }

  // The unique id for a script's name: the name when free, else name-2, name-3, ...
  std::string unique_id(const std::string& name) const {
    std::set<std::string> taken;
    const Session& session = self->session_;
    for (uint32_t c = 0; c < session.character_count(); ++c) {
      const Scheduler& scheduler = session.scheduler(c);
      for (uint32_t t = 0; t < scheduler.task_count(); ++t)
        taken.insert(scheduler.task_spec(t).id);
    }
    if (!taken.count(name)) return name;
    for (int n = 2;; ++n) {
      std::string id = name + "-" + std::to_string(n);
      if (!taken.count(id)) return id;
    }
  }

  // A task by the script's name in this order, else by its id in the session.
  std::optional<TaskRef> find(const std::string& name, const TaskSpec** spec) const {
    for (size_t i = 0; outcome != nullptr && i < names.size(); ++i) {
      if (names[i] == name) {
        *spec = &outcome->tasks[i];
        return outcome->refs[i];
      }
    }
    const Session& session = self->session_;
    for (uint32_t c = 0; c < session.character_count(); ++c) {
      const Scheduler& scheduler = session.scheduler(c);
      for (uint32_t t = 0; t < scheduler.task_count(); ++t) {
        if (scheduler.task_spec(t).id == name) {
          *spec = &scheduler.task_spec(t);
          return TaskRef{c, t};
        }
      }
    }
    return std::nullopt;
  }

  Result<TaskRef> add(const live_task_request& request) {
    if (outcome == nullptr) return Error{"tasks can be added only while an order runs"};
    if (request.mcm == nullptr || request.mcm[0] == '\0') return Error{"mcm: expected an MCM id"};
    const std::string name = request.id != nullptr && request.id[0] != '\0'
                                 ? std::string(request.id)
                                 : std::string(request.mcm);
    for (const std::string& used : names)
      if (used == name)
        return Error{"id: expected a name no other task of this order has, found '" + name + "'"};
    if (request.bone_count == 0 || request.bones == nullptr)
      return Error{"bones: expected at least one bone or group name"};
    if (!finite_time(request.start)) return Error{"start: expected a finite time"};
    if (!(finite_time(request.end) || request.end == HUGE_VAL))
      return Error{"end: expected a finite time, or an open end"};
    if (!finite_time(request.fade_in) || !finite_time(request.fade_out))
      return Error{"fade_in/fade_out: expected finite times"};

    // Times are the order's (from now), or from the end of the task named by `after`.
    double base = now;
    if (request.after != nullptr && request.after[0] != '\0') {
      const TaskSpec* after = nullptr;
      if (!find(request.after, &after))
        return Error{std::string("after: no task named '") + request.after + "'"};
      const double after_end = std::min(after->end, after->kill_at + after->fade_out);
      if (!std::isfinite(after_end))
        return Error{std::string("after: task '") + request.after +
                     "' has an open end, so nothing can start after it"};
      base = after_end;
    }
    const double start = base + request.start;
    if (start < now - 1e-9) {
      return Error{"start: expected a time at or after the order's start, found " +
                   std::to_string(start - now) + " s before it"};
    }

    json task;
    task["id"] = unique_id(name);
    task["mcm"] = request.mcm;
    if (request.character != nullptr) task["character"] = request.character;
    json bones = json::array();
    for (uint32_t b = 0; b < request.bone_count; ++b) {
      if (request.bones[b] == nullptr) return Error{"bones: expected names, found a null"};
      bones.push_back(request.bones[b]);
    }
    task["bones"] = std::move(bones);
    task["start"] = std::max(start, now);
    if (request.end != HUGE_VAL) task["end"] = base + request.end;
    if (request.priority > LIVE_PRIORITY_HIGH) {
      return Error{"priority: expected low, medium or high, found " +
                   std::to_string(request.priority)};
    }
    task["priority"] = priority_name(static_cast<live_priority>(request.priority));
    json weight;
    if (request.weight.shape > LIVE_WEIGHT_KEYS)
      return Error{"weight: unknown shape " + std::to_string(request.weight.shape)};
    weight["shape"] = weight_shape_name(static_cast<live_weight_shape>(request.weight.shape));
    if (request.weight.shape == LIVE_WEIGHT_KEYS) {
      json keys = json::array();
      for (uint32_t k = 0; k < request.weight.key_count; ++k) {
        if (request.weight.keys == nullptr) return Error{"weight.keys: expected key pairs"};
        keys.push_back(json::array({request.weight.keys[2 * k], request.weight.keys[2 * k + 1]}));
      }
      weight["keys"] = std::move(keys);
    } else {
      weight["value"] = request.weight.value;
    }
    task["weight"] = std::move(weight);
    task["fade_in"] = request.fade_in;
    task["fade_out"] = request.fade_out;
    json params = json::object();
    if (request.params != nullptr) {
      for (uint32_t i = 0; i < request.params->count; ++i) {
        const live_param_value& value = request.params->values[i];
        if (value.id == nullptr) return Error{"params: a parameter without an id"};
        auto converted = param_json(value);
        if (!converted)
          return Error{std::string("params.") + value.id + ": " + converted.error().message};
        params[value.id] = std::move(converted.value());
      }
    }
    task["params"] = std::move(params);

    // No source: the order's error names the order, once.
    const std::string path = "task '" + name + "'";
    auto spec = parse_task(task.dump(), "", path, self->plugins_);
    if (!spec) return spec.error();
    auto added = self->session_.add_task(spec.value());
    if (!added) {
      return Error{path + ": " + (added.error().where.empty() ? "" : added.error().where + ": ") +
                   added.error().message};
    }
    names.push_back(name);
    outcome->tasks.push_back(std::move(spec.value()));
    outcome->refs.push_back(added.value());
    return added.value();
  }

  void refuse(live_error* error, const std::string& message) {
    copy_message(error, message);
    if (message.size() >= sizeof(live_error::message)) refusals.push_back(message);
    if (outcome != nullptr) outcome->refusals.push_back(message);
  }

  static live_status add_task(const live_task_sink* sink, const live_task_request* request,
                              live_error* error) {
    if (sink == nullptr || request == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
    auto added = of(sink).add(*request);
    if (!added) {
      of(sink).refuse(error, added.error().message);
      return LIVE_ERROR_INVALID_PARAMETER;
    }
    return LIVE_OK;
  }

  static live_status kill_task(const live_task_sink* sink, const char* task_id, double time,
                               live_error* error) {
    if (sink == nullptr || task_id == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
    Sink& self = of(sink);
    if (!finite_time(time) || time < 0.0) {
      copy_message(error, "kill: expected a time at or after the order's start");
      return LIVE_ERROR_INVALID_ARGUMENT;
    }
    const TaskSpec* spec = nullptr;
    const std::optional<TaskRef> ref = self.find(task_id, &spec);
    if (!ref) {
      self.refuse(error, std::string("kill: no task named '") + task_id + "'");
      return LIVE_ERROR_NOT_FOUND;
    }
    const double at = self.now + time;
    self.self->session_.kill(*ref, at);
    // Kills can only come while an order runs (a script being loaded has no sink outcome).
    if (self.outcome != nullptr) self.outcome->kills.push_back(OrderKill{spec->id, *ref, at});
    return LIVE_OK;
  }

  static void report(const live_diagnostic_sink* sink, const live_diagnostic* diagnostic) {
    if (sink == nullptr || diagnostic == nullptr) return;
    Sink& self = *static_cast<Sink*>(sink->sink_data);
    OrderDiagnostic copy;
    copy.level = diagnostic->level <= LIVE_LOG_ERROR
                     ? static_cast<live_log_level>(diagnostic->level)
                     : LIVE_LOG_ERROR;
    copy.file = diagnostic->file != nullptr ? diagnostic->file : "";
    copy.line = diagnostic->line;
    copy.column = diagnostic->column;
    copy.message = diagnostic->message != nullptr ? diagnostic->message : "";
    self.restore_refusals(copy.message);
    self.into->push_back(copy);
  }

  // A refusal the unit repeats as the live_error gave it, cut, becomes the whole of it again.
  void restore_refusals(std::string& message) const {
    const size_t kept = sizeof(live_error::message) - 1;
    for (const std::string& whole : refusals) {
      const size_t at = message.find(std::string_view(whole).substr(0, kept));
      if (at != std::string::npos && message.compare(at, whole.size(), whole) != 0)
        message.replace(at, kept, whole);
    }
  }

  Sink(DecisionUnit* unit, std::vector<OrderDiagnostic>* found) : self(unit), into(found) {
    tasks.sink_data = this;
    tasks.add_task = &Sink::add_task;
    tasks.kill_task = &Sink::kill_task;
    this->diagnostics.sink_data = this;
    this->diagnostics.report = &Sink::report;
  }
};

Result<std::unique_ptr<DecisionUnit>> DecisionUnit::create(Session& session,
                                                           const PluginRegistry& plugins,
                                                           std::string_view unit_id) {
  std::string known;
  for (const LoadedPlugin& plugin : plugins.loaded()) {
    for (const live_decision_descriptor* descriptor : plugin.decision_units) {
      known += (known.empty() ? "" : ", ") + std::string(descriptor->id);
      if (unit_id != descriptor->id) continue;
      live_error error{};
      const live_decision_unit* unit = nullptr;
      {
        const PluginCallScope scope(
            "create of the decision unit '" + std::string(descriptor->id) + "'",
            plugin.file.string());
        unit = plugin.decision_factory->create(plugin.decision_factory, session.host(),
                                               descriptor->id, &error);
      }
      if (unit == nullptr) {
        error.message[sizeof error.message - 1] = '\0';
        return Error{"decision unit '" + std::string(unit_id) + "' could not be created: " +
                     (error.message[0] != '\0' ? std::string(error.message)
                                               : "its factory returned NULL and gave no reason")};
      }
      auto adopted = adopt(session, plugins, unit, plugin.file);
      if (!adopted) {
        return Error{"decision unit '" + std::string(unit_id) + "': " + adopted.error().message};
      }
      return adopted;
    }
  }
  return Error{"no decision unit '" + std::string(unit_id) + "' among the loaded plugins (" +
               (known.empty() ? "none is loaded" : "there are: " + known) + ")"};
}

Result<std::unique_ptr<DecisionUnit>> DecisionUnit::adopt(
    Session& session, const PluginRegistry& plugins, const live_decision_unit* unit,
    const std::filesystem::path& plugin_file) {
  if (unit->load_script == nullptr || unit->handle_order == nullptr || unit->destroy == nullptr ||
      unit->descriptor == nullptr || unit->descriptor->id == nullptr) {
    if (unit->destroy != nullptr) unit->destroy(unit);
    return Error{"the unit lacks its descriptor, load_script, handle_order or destroy"};
  }
  std::unique_ptr<DecisionUnit> made(new DecisionUnit(session, plugins, unit, plugin_file));
  // A unit without scripts says so with an empty extension.
  const char* extension = unit->descriptor->file_extension;
  if (extension == nullptr || extension[0] == '\0') return made;
  const std::filesystem::path script =
      made->plugin_file_.parent_path() / "scripts" / (std::string("orders.") + extension);
  if (std::filesystem::exists(script)) {
    if (Status loaded = made->load_script_file(script); !loaded) return loaded.error();
  }
  return made;
}

DecisionUnit::DecisionUnit(Session& session, const PluginRegistry& plugins,
                           const live_decision_unit* unit, std::filesystem::path plugin_file)
    : session_(session), plugins_(plugins), unit_(unit), plugin_file_(std::move(plugin_file)) {}

DecisionUnit::~DecisionUnit() {
  const PluginCallScope scope(call("destroy"), plugin_file_.string());
  unit_->destroy(unit_);
}

std::string DecisionUnit::call(const char* function) const {
  return std::string(function) + " of the decision unit '" + unit_->descriptor->id + "'";
}

Status DecisionUnit::load_script(const std::string& file_name, std::string_view source) {
  std::vector<OrderDiagnostic> found;
  Sink sink(this, &found);
  live_status status = LIVE_OK;
  {
    const PluginCallScope scope(call("load_script") + " (" + file_name + ")",
                                plugin_file_.string());
    status = unit_->load_script(unit_, file_name.c_str(), source.data(), source.size(),
                                &sink.diagnostics);
  }
  diagnostics_.insert(diagnostics_.end(), found.begin(), found.end());
  if (status == LIVE_OK) return success();
  for (const OrderDiagnostic& d : found)
    if (d.level == LIVE_LOG_ERROR) return Error{d.text()};
  return Error{file_name + ": the " + descriptor().id + " unit refused the script (status " +
               std::to_string(status) + ")"};
}

Status DecisionUnit::load_script_file(const std::filesystem::path& file) {
  auto text = read_text_file(file);
  if (!text) return text.error();
  return load_script(file.string(), text.value());
}

std::vector<std::string> DecisionUnit::orders() const {
  std::vector<std::string> out;
  if (unit_->order_count == nullptr || unit_->get_order == nullptr) return out;
  const PluginCallScope scope(call("order_count/get_order"), plugin_file_.string());
  // A count that says more than any unit knows is a bug, not a reason to loop for hours.
  const uint32_t count = std::min<uint32_t>(unit_->order_count(unit_), 100000);
  for (uint32_t i = 0; i < count; ++i) {
    const char* pattern = unit_->get_order(unit_, i);
    if (pattern != nullptr) out.emplace_back(pattern);
  }
  return out;
}

Result<OrderOutcome> DecisionUnit::handle(std::string_view order, double now) {
  OrderOutcome outcome;
  outcome.text = std::string(order);
  outcome.order = normalize_order(order);
  not_understood_ = false;
  Sink sink(this, &outcome.diagnostics);
  sink.now = now;
  sink.outcome = &outcome;
  const live_order request{sizeof(live_order),    outcome.text.c_str(), outcome.text.size(),
                           outcome.order.c_str(), outcome.order.size(), now};
  live_status status = LIVE_OK;
  {
    const PluginCallScope scope(call("handle_order") + " (order " + order_for_message(order) + ")",
                                plugin_file_.string());
    status = unit_->handle_order(unit_, &request, &sink.tasks, &sink.diagnostics);
  }
  last_status_ = status;
  diagnostics_.insert(diagnostics_.end(), outcome.diagnostics.begin(), outcome.diagnostics.end());
  if (status == LIVE_OK) {
    for (const OrderDiagnostic& d : outcome.diagnostics)
      session_.log(d.level, d.text());
    last_failure_explained_ = true;
    return outcome;
  }
  // Nothing half-done runs: what the order had added goes before it starts.
  for (const TaskRef& ref : outcome.refs)
    session_.kill(ref, now);
  // The first error is the order's; the other messages go to the log.
  const OrderDiagnostic* shown = nullptr;
  for (const OrderDiagnostic& d : outcome.diagnostics) {
    if (shown == nullptr && d.level == LIVE_LOG_ERROR) {
      shown = &d;
    } else {
      session_.log(d.level, d.text());
    }
  }
  last_failure_explained_ = shown != nullptr;
  not_understood_ = status == LIVE_ERROR_NOT_FOUND;
  std::string message = shown != nullptr ? shown->text() : "";
  if (not_understood_ && message.empty()) {
    std::string known;
    for (const std::string& pattern : orders())
      known += (known.empty() ? "" : "; ") + pattern;
    message = "no script of the " + std::string(descriptor().id) + " unit understands it (" +
              (known.empty() ? "it knows no order" : "it knows: " + known) + ")";
  }
  if (message.empty()) {
    message = "the " + std::string(descriptor().id) + " unit failed (status " +
              std::to_string(status) + ") and gave no reason";
  }
  return Error{"order " + order_for_message(order) + ": " + message};
}

void OrderQueue::push(std::string order) {
  pending_.push_back(std::move(order));
}

bool OrderQueue::done() const {
  if (!pending_.empty()) return false;
  if (history_.empty()) return true;
  const OrderOutcome& last = history_.back();
  for (size_t i = 0; i < last.tasks.size(); ++i) {
    if (std::isfinite(last.tasks[i].end) && !task_over(unit_.session(), last.refs[i])) return false;
  }
  return true;
}

Result<std::optional<OrderOutcome>> OrderQueue::update(double now) {
  if (pending_.empty()) return std::optional<OrderOutcome>();
  if (!history_.empty()) {
    const OrderOutcome& last = history_.back();
    for (size_t i = 0; i < last.tasks.size(); ++i)
      if (std::isfinite(last.tasks[i].end) && !task_over(unit_.session(), last.refs[i]))
        return std::optional<OrderOutcome>();
  }
  std::string order = std::move(pending_.front());
  pending_.pop_front();
  auto outcome = unit_.handle(order, now);
  if (!outcome) {
    // An order none understands may be several: run its parts in turn instead.
    const std::vector<std::string> parts = split_order(order);
    if (parts.empty() || !unit_.not_understood()) {
      pending_.clear();
      return outcome.error();
    }
    pending_.insert(pending_.begin(), parts.begin(), parts.end());
    return update(now);
  }
  history_.push_back(outcome.value());
  return std::optional<OrderOutcome>(std::move(outcome.value()));
}

}  // namespace live
