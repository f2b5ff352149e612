// LIVE SDK, C++ layer: write a decision unit (a script language, an order format) as a small
// class instead of C boilerplate.
//
// Header-only, C++17. A unit author writes:
//
//   class MyUnit : public live::sdk::DecisionUnit {
//    public:
//     static const live_decision_descriptor& descriptor();   // id, name, script extension
//     explicit MyUnit(const live::sdk::Host& host);         // or MyUnit()
//     live::sdk::Outcome handle_order(const live::sdk::Order& order, live::sdk::Tasks& tasks,
//                                     live::sdk::Diagnostics& diagnostics) override;
//     // optional: load_script() (a unit without scripts refuses them), orders()
//   };
//   LIVE_SDK_PLUGIN(kMyPluginDescriptor, MyUnit)   // plugin.hpp; MCM classes may be listed too
//
// The layer turns every C call of live/decision.h into a virtual call, keeps the order list's
// strings alive as the ABI promises, makes sure that every failure reaches the host with a reason,
// and stops every exception at the ABI boundary. The rules a unit follows are in decision.h;
// examples/json-unit is a whole unit in one file, plugins/livescript and plugins/lua are larger.
#ifndef LIVE_CPP_DECISION_HPP
#define LIVE_CPP_DECISION_HPP

#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "../decision.h"
#include "host.hpp"
#include "order_text.hpp"
#include "params.hpp"

namespace live::sdk {

// Where a diagnostic is: in a script (`file` is its name), or in the order itself (`file` empty;
// line and column then count in the order as written).
struct Place {
  std::string file;
  uint32_t line = 0;  // from 1; 0 when unknown
  uint32_t column = 0;
};

// Where a unit's messages go, during one call. It counts the errors, so that the layer knows
// whether a failure was explained.
class Diagnostics {
 public:
  explicit Diagnostics(const live_diagnostic_sink* host_sink) : host_sink_(host_sink) {
    counting_sink_.sink_data = this;
    counting_sink_.report = &Diagnostics::forward;
  }
  Diagnostics(const Diagnostics&) = delete;
  Diagnostics& operator=(const Diagnostics&) = delete;

  void report(live_log_level level, const std::string& message, const Place& place = {}) const {
    const live_diagnostic diagnostic{static_cast<uint32_t>(level), place.file.c_str(), place.line,
                                     place.column, message.c_str()};
    forward(&counting_sink_, &diagnostic);
  }
  void error(const std::string& message, const Place& place = {}) const {
    report(LIVE_LOG_ERROR, message, place);
  }
  void warning(const std::string& message, const Place& place = {}) const {
    report(LIVE_LOG_WARNING, message, place);
  }
  void info(const std::string& message, const Place& place = {}) const {
    report(LIVE_LOG_INFO, message, place);
  }

  uint32_t error_count() const { return errors_; }
  // The sink to hand to code that speaks C; it is counted too.
  const live_diagnostic_sink* c_sink() const { return &counting_sink_; }

 private:
  static void forward(const live_diagnostic_sink* sink, const live_diagnostic* diagnostic) {
    if (sink == nullptr || diagnostic == nullptr) return;
    Diagnostics& self = *static_cast<Diagnostics*>(sink->sink_data);
    if (diagnostic->level >= LIVE_LOG_ERROR) ++self.errors_;
    if (self.host_sink_ != nullptr && self.host_sink_->report != nullptr)
      self.host_sink_->report(self.host_sink_, diagnostic);
  }

  const live_diagnostic_sink* host_sink_;
  live_diagnostic_sink counting_sink_{};
  uint32_t errors_ = 0;
};

// A task parameter as the unit read it, typed by its form (the unit need not know the MCM's
// declarations): the host converts it to the declared type (decision.h, "Tasks").
struct TaskParam {
  std::string id;
  uint32_t type = LIVE_PARAM_FLOAT;  // a live_param_type
  double number = 0;                 // BOOL, INT, FLOAT
  std::string text;                  // CHOICE, STRING
  std::vector<double> numbers;       // FLOAT_ARRAY
  std::vector<std::string> texts;    // STRING_LIST
};

inline TaskParam number_param(std::string id, double value) {
  TaskParam param;
  param.id = std::move(id);
  param.number = value;
  return param;
}
inline TaskParam bool_param(std::string id, bool value) {
  TaskParam param = number_param(std::move(id), value ? 1 : 0);
  param.type = LIVE_PARAM_BOOL;
  return param;
}
inline TaskParam text_param(std::string id, std::string value) {
  TaskParam param;
  param.id = std::move(id);
  param.type = LIVE_PARAM_STRING;
  param.text = std::move(value);
  return param;
}
inline TaskParam numbers_param(std::string id, std::vector<double> values) {
  TaskParam param;
  param.id = std::move(id);
  param.type = LIVE_PARAM_FLOAT_ARRAY;
  param.numbers = std::move(values);
  return param;
}
inline TaskParam texts_param(std::string id, std::vector<std::string> values) {
  TaskParam param;
  param.id = std::move(id);
  param.type = LIVE_PARAM_STRING_LIST;
  param.texts = std::move(values);
  return param;
}

// A task to ask the host for (live_task_request with owned strings).
struct TaskRequest {
  std::string name;       // within the order; empty: the MCM's id
  std::string mcm;        // an MCM id
  std::string character;  // empty: the first
  std::vector<std::string> bones;
  double start = 0;       // seconds from the order's now, or from the end of `after`
  double end = HUGE_VAL;  // HUGE_VAL: open
  std::string after;      // empty: relative to the order's now
  live_priority priority = LIVE_PRIORITY_LOW;
  live_weight_shape weight_shape = LIVE_WEIGHT_CONSTANT;
  double weight_value = 1;
  std::vector<double> weight_keys;  // (u, weight) pairs, flattened
  double fade_in = 0;
  double fade_out = 0;
  std::vector<TaskParam> params;  // any order, any subset
};

// "low", "medium", "high" as a live_priority; false for anything else.
inline bool parse_priority(std::string_view text, live_priority& out) {
  static constexpr const char* kNames[] = {"low", "medium", "high"};
  for (uint32_t i = 0; i < 3; ++i) {
    if (text == kNames[i]) {
      out = static_cast<live_priority>(i);
      return true;
    }
  }
  return false;
}

// Why the host refused a task or a kill: its message (whole), and the parameter at fault.
struct Refusal {
  std::string message;
  std::string param;
};

// Where the tasks of one order go.
class Tasks {
 public:
  explicit Tasks(const live_task_sink* sink) : sink_(sink) {}

  // Asks for a task; nullopt when the host took it, else why it refused (report it at the place
  // that asked, and fail the order).
  std::optional<Refusal> add(const TaskRequest& request) const {
    if (sink_ == nullptr || sink_->add_task == nullptr)
      return Refusal{"the host gave no task sink", ""};
    std::vector<const char*> bones;
    for (const std::string& bone : request.bones)
      bones.push_back(bone.c_str());
    std::vector<std::vector<const char*>> texts(request.params.size());
    std::vector<live_param_value> values(request.params.size());
    for (size_t i = 0; i < request.params.size(); ++i) {
      const TaskParam& param = request.params[i];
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
    c_request.id = request.name.empty() ? nullptr : request.name.c_str();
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
    return refusal(sink_->add_task(sink_, &c_request, &error), error);
  }

  // Kills a task of this order (by its name) or any task (by its id), `time` seconds after now.
  std::optional<Refusal> kill(const std::string& task, double time = 0) const {
    if (sink_ == nullptr || sink_->kill_task == nullptr)
      return Refusal{"the host gave no task sink", ""};
    live_error error{};
    return refusal(sink_->kill_task(sink_, task.c_str(), time, &error), error);
  }

  const live_task_sink* c_sink() const { return sink_; }

 private:
  static std::optional<Refusal> refusal(live_status status, live_error& error) {
    if (status == LIVE_OK) return std::nullopt;
    error.message[sizeof error.message - 1] = '\0';
    error.param[sizeof error.param - 1] = '\0';
    if (error.message[0] == '\0')
      return Refusal{"refused with status " + std::to_string(status) + " and no message",
                     error.param};
    return Refusal{error.message, error.param};
  }

  const live_task_sink* sink_;
};

// An order as the host hands it (decision.h, "Orders").
struct Order {
  std::string_view text;        // as written
  std::string_view normalized;  // for pattern matching: normalize_order(text)
  double now = 0;               // host seconds

  // The text as written behind normalized.substr(begin, end - begin).
  std::string_view written(size_t begin, size_t end) const {
    std::vector<size_t> origins;
    normalize_order(text, &origins);
    return written_part(text, origins, begin, end);
  }

  // The place of byte `offset` of the text as written, for a diagnostic about the order itself.
  Place place_of(size_t offset) const {
    const TextPlace place = place_in_text(text, offset);
    return Place{"", place.line, place.column};
  }
};

// A script as the host hands it: its name (as the user gave the file) and its text.
struct Script {
  std::string_view name;
  std::string_view text;
};

// What load_script() and handle_order() answer.
class Outcome {
 public:
  static Outcome done() { return Outcome(LIVE_OK); }
  // No pattern of the unit matches the order: the host may split it (decision.h).
  static Outcome not_understood() { return Outcome(LIVE_ERROR_NOT_FOUND); }
  // Failed for this reason, at this place; the layer sends it as the error diagnostic.
  static Outcome failed(std::string message, Place place = {}) {
    Outcome outcome(LIVE_ERROR_FAILED);
    outcome.message_ = std::move(message);
    outcome.place_ = std::move(place);
    return outcome;
  }
  // Failed for the reasons already reported to the call's Diagnostics.
  static Outcome failed() { return Outcome(LIVE_ERROR_FAILED); }
  // As a C function returned it (its diagnostics went to Diagnostics::c_sink()).
  static Outcome of(live_status status) { return Outcome(status); }

  live_status status() const { return status_; }
  const std::string& message() const { return message_; }
  const Place& place() const { return place_; }

 private:
  explicit Outcome(live_status status) : status_(status) {}
  live_status status_;
  std::string message_;
  Place place_;
};

// One decision unit instance, for one host (a session). Derive from it and add, in the derived
// class:
//   static const live_decision_descriptor& descriptor();
//   explicit YourUnit(const Host& host);   // or YourUnit() for a unit that reads no scene
// A constructor may throw: the host then says why it has no unit, in the exception's words.
class DecisionUnit {
 public:
  virtual ~DecisionUnit() = default;

  // Loads an order library. A unit without scripts keeps this refusal.
  virtual Outcome load_script(const Script& script, Diagnostics& /*diagnostics*/) {
    return Outcome::failed("this decision unit loads no scripts", Place{std::string(script.name)});
  }

  // Turns an order into tasks, sent to `tasks` as it goes.
  virtual Outcome handle_order(const Order& order, Tasks& tasks, Diagnostics& diagnostics) = 0;

  // The orders it understands, as patterns ("walk to <object>"), in the order they are tried.
  // Asked again after each load_script().
  virtual std::vector<std::string> orders() const { return {}; }

  // A unit-side extension the host asks for by id (live_decision_unit::get_extension), or
  // nullptr. The struct returned must live as long as the unit.
  virtual const void* extension(const char* /*id*/) const { return nullptr; }
};

// A descriptor for a decision unit class.
constexpr live_decision_descriptor decision_descriptor(const char* id, const char* name,
                                                       const char* vendor, const char* version,
                                                       const char* description,
                                                       const char* file_extension) {
  return live_decision_descriptor{LIVE_ABI_VERSION_INIT, id, name, vendor, version, description,
                                  file_extension};
}

namespace detail {

// A failure always reaches the host with a reason: the outcome's, one the unit reported, or,
// failing both, the layer's own words.
inline live_status finish(const Outcome& outcome, const Diagnostics& diagnostics,
                          const char* unexplained, const Place& place) {
  const live_status status = outcome.status();
  if (status == LIVE_OK || status == LIVE_ERROR_NOT_FOUND) return status;
  if (!outcome.message().empty()) {
    diagnostics.error(outcome.message(), outcome.place());
  } else if (diagnostics.error_count() == 0) {
    diagnostics.error(unexplained, place);
  }
  return status;
}

inline std::string exception_text(const std::exception* e) {
  const char* what = e != nullptr ? e->what() : nullptr;
  return std::string("internal error: an exception (") +
         (what != nullptr && what[0] != '\0' ? what : "unknown") + ")";
}

// The C face of one instance of UnitT.
template <class UnitT>
struct UnitInstance {
  live_decision_unit c_unit{};
  std::unique_ptr<UnitT> impl;
  std::vector<std::string> orders;  // get_order()'s strings, kept until the next load_script()

  static UnitInstance& self(const live_decision_unit* unit) {
    return *static_cast<UnitInstance*>(unit->unit_data);
  }

  void refresh_orders() {
    try {
      orders = impl->orders();
    } catch (...) {
      orders.clear();
    }
  }

  static void destroy(const live_decision_unit* unit) {
    if (unit != nullptr) delete &self(unit);
  }

  static const void* get_extension(const live_decision_unit* unit, const char* id) {
    if (unit == nullptr || id == nullptr) return nullptr;
    try {
      return self(unit).impl->extension(id);
    } catch (...) {
      return nullptr;
    }
  }

  static live_status load_script(const live_decision_unit* unit, const char* file_name,
                                 const char* source, size_t length,
                                 const live_diagnostic_sink* sink) {
    Diagnostics diagnostics(sink);
    const Place file{file_name != nullptr ? file_name : ""};
    if (unit == nullptr || (source == nullptr && length > 0)) {
      diagnostics.error("no unit or no source text was given", file);
      return LIVE_ERROR_INVALID_ARGUMENT;
    }
    UnitInstance& instance = self(unit);
    live_status status = LIVE_ERROR_INTERNAL;
    try {
      const Script script{file.file, std::string_view(source != nullptr ? source : "", length)};
      status = finish(instance.impl->load_script(script, diagnostics), diagnostics,
                      "the unit refused the script without saying why", file);
    } catch (const std::exception& e) {
      diagnostics.error(exception_text(&e), file);
    } catch (...) {
      diagnostics.error(exception_text(nullptr), file);
    }
    instance.refresh_orders();
    return status;
  }

  static live_status handle_order(const live_decision_unit* unit, const live_order* order,
                                  const live_task_sink* sink,
                                  const live_diagnostic_sink* diagnostic_sink) {
    Diagnostics diagnostics(diagnostic_sink);
    if (unit == nullptr || order == nullptr ||
        order->struct_size < offsetof(live_order, now) + sizeof order->now ||
        order->text == nullptr || order->normalized == nullptr) {
      diagnostics.error("no order was given");
      return LIVE_ERROR_INVALID_ARGUMENT;
    }
    try {
      Tasks tasks(sink);
      const Order view{std::string_view(order->text, order->length),
                       std::string_view(order->normalized, order->normalized_length), order->now};
      return finish(self(unit).impl->handle_order(view, tasks, diagnostics), diagnostics,
                    "the order failed and the unit gave no reason", Place{});
    } catch (const std::exception& e) {
      diagnostics.error(exception_text(&e));
    } catch (...) {
      diagnostics.error(exception_text(nullptr));
    }
    return LIVE_ERROR_INTERNAL;
  }

  static uint32_t order_count(const live_decision_unit* unit) {
    return unit == nullptr ? 0 : static_cast<uint32_t>(self(unit).orders.size());
  }

  static const char* get_order(const live_decision_unit* unit, uint32_t index) {
    if (unit == nullptr || index >= self(unit).orders.size()) return nullptr;
    return self(unit).orders[index].c_str();
  }

  static const live_decision_unit* create(const live_host* host) {
    auto instance = std::make_unique<UnitInstance>();
    if constexpr (std::is_constructible_v<UnitT, const Host&>) {
      instance->impl = std::make_unique<UnitT>(Host(host));
    } else {
      instance->impl = std::make_unique<UnitT>();
    }
    instance->c_unit =
        live_decision_unit{&UnitT::descriptor(), instance.get(), &destroy,     &get_extension,
                           &load_script,         &handle_order,  &order_count, &get_order};
    instance->refresh_orders();
    return &instance.release()->c_unit;
  }
};

// The factory over a list of decision unit classes.
template <class... UnitTs>
struct DecisionFactory {
  static uint32_t count(const live_decision_factory*) { return sizeof...(UnitTs); }

  static const live_decision_descriptor* get_descriptor(const live_decision_factory*,
                                                        uint32_t index) {
    const live_decision_descriptor* descriptors[] = {&UnitTs::descriptor()...};
    return index < sizeof...(UnitTs) ? descriptors[index] : nullptr;
  }

  static const live_decision_unit* create(const live_decision_factory*, const live_host* host,
                                          const char* unit_id, live_error* error) {
    if (unit_id == nullptr) {
      fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr, "no decision unit id was given");
      return nullptr;
    }
    try {
      const live_decision_unit* created = nullptr;
      // The first class whose id matches is built (the cast to void: the fold's value is unused).
      static_cast<void>(((created == nullptr && std::strcmp(UnitTs::descriptor().id, unit_id) == 0
                              ? (created = UnitInstance<UnitTs>::create(host), true)
                              : false) ||
                         ...));
      if (created == nullptr) {
        std::string known;
        static_cast<void>(
            ((known += (known.empty() ? "" : ", ") + std::string(UnitTs::descriptor().id)), ...));
        fail(error, LIVE_ERROR_NOT_FOUND, nullptr,
             std::string("this plugin has no decision unit '") + unit_id + "' (it has: " + known +
                 ")");
      }
      return created;
    } catch (const std::exception& e) {
      fail(
          error, LIVE_ERROR_FAILED, nullptr,
          e.what() != nullptr && e.what()[0] != '\0' ? e.what() : "an exception without a message");
    } catch (...) {
      fail(error, LIVE_ERROR_FAILED, nullptr, "an exception of an unknown type");
    }
    return nullptr;
  }

  static constexpr live_decision_factory factory{&count, &get_descriptor, &create};
};

}  // namespace detail
}  // namespace live::sdk

#endif  // LIVE_CPP_DECISION_HPP
