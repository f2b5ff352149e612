// The decision unit on the host side: a script-language plugin (live/decision.h) loaded with its
// order library, orders handed to it as written and normalised, and the tasks it asks for added
// to a Session. decision.h states the contract this file keeps.
//
// The order library is docs/orders.md. A unit's default scripts are the files
// `<folder of the plugin library>/scripts/orders.<file_extension>`; more can be loaded from files.
#ifndef LIVE_HOST_ORDERS_HPP
#define LIVE_HOST_ORDERS_HPP

#include <live/decision.h>

#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/plugins.hpp"
#include "live/host/result.hpp"
#include "live/host/session.hpp"
#include "live/host/task.hpp"

namespace live {

// A message from a script, with where it is about.
struct OrderDiagnostic {
  live_log_level level = LIVE_LOG_ERROR;
  std::string file;
  uint32_t line = 0;    // from 1; 0 when unknown
  uint32_t column = 0;  // from 1; 0 when unknown
  std::string message;

  // "file:line:column: message" (the parts that are known); for a place in the order itself
  // (no file), "line 3, column 5: message".
  std::string text() const;
};

// A kill command an order's script sent, as the session took it.
struct OrderKill {
  std::string task;   // the killed task's id in the session (an order's own task by its unique id)
  TaskRef ref;        // where it lives in the session
  double time = 0.0;  // absolute seconds: the order's time plus the script's offset
};

// What one order gave.
struct OrderOutcome {
  std::string text;             // as written
  std::string order;            // normalised
  std::vector<TaskSpec> tasks;  // as added, with their unique ids and absolute times
  std::vector<TaskRef> refs;    // where they live in the session
  // The kills its script sent, in the order sent (a task killed twice is listed twice). They
  // are reported as sent, whether or not the task is still running by then, so that a caller
  // keeping its own list (live-studio) can replay them without watching the run.
  std::vector<OrderKill> kills;
  std::vector<OrderDiagnostic> diagnostics;
  // The host's refusals of the tasks and kills the unit asked for, whole. A unit should fail an
  // order whose task is refused; the validator holds it to that.
  std::vector<std::string> refusals;
};

// The order text as patterns match it: trimmed, lower case, one space between words, no final
// '.' or '!' (live::sdk::normalize_order, which units use too).
std::string normalize_order(std::string_view order);

// An order no script understands, split into the orders it is made of at " and " and ", then "
// (found in the normalised text), each part as written (empty when it holds neither).
std::vector<std::string> split_order(std::string_view order);

// The order for a message: quoted, on one line, and when long cut with its length given
// ("walk to ..." (120034 bytes)).
std::string order_for_message(std::string_view order);

class DecisionUnit {
 public:
  // Creates the unit `unit_id` of the loaded plugins for this session (its live_host) and loads
  // its default scripts. Errors name the unit (and list the units there are) or the script.
  static Result<std::unique_ptr<DecisionUnit>> create(Session& session,
                                                      const PluginRegistry& plugins,
                                                      std::string_view unit_id);
  // The same for a unit already made by the factory of the plugin library `plugin_file` (the
  // validator's), which this object then owns and destroys; its default scripts are looked for
  // beside that file.
  static Result<std::unique_ptr<DecisionUnit>> adopt(Session& session,
                                                     const PluginRegistry& plugins,
                                                     const live_decision_unit* unit,
                                                     const std::filesystem::path& plugin_file);
  ~DecisionUnit();
  DecisionUnit(const DecisionUnit&) = delete;
  DecisionUnit& operator=(const DecisionUnit&) = delete;

  const live_decision_descriptor& descriptor() const { return *unit_->descriptor; }
  // The plugin's instance, for the validator's calls that the host never makes.
  const live_decision_unit& c_unit() const { return *unit_; }

  // Loads a script; syntax errors come back as one error whose message is the first diagnostic's
  // text (file:line:column: ...); every diagnostic is kept in diagnostics().
  Status load_script(const std::string& file_name, std::string_view source);
  Status load_script_file(const std::filesystem::path& file);

  // The patterns the loaded scripts understand ("walk to <object>").
  std::vector<std::string> orders() const;

  // Runs one order now: the unit gets it as written and normalised, and the tasks it asks for are
  // added to the session at `now` + their times. An order no pattern matches is split
  // (split_order) and its parts run in sequence through OrderQueue; here it is refused. A script
  // error, or a task the session refuses, fails the order: the tasks it had added by then are
  // killed at `now`, so nothing half-done runs. The error names the order once (shortened when
  // long) and gives the first error diagnostic whole.
  Result<OrderOutcome> handle(std::string_view order, double now);

  const std::vector<OrderDiagnostic>& diagnostics() const { return diagnostics_; }
  // Whether the last handle() failed because no pattern matched the order.
  bool not_understood() const { return not_understood_; }
  // What the unit's last handle_order() returned, and whether it explained a failure with an
  // error diagnostic (the validator holds units to it).
  live_status last_status() const { return last_status_; }
  bool last_failure_explained() const { return last_failure_explained_; }
  Session& session() { return session_; }
  const Session& session() const { return session_; }

 private:
  DecisionUnit(Session& session, const PluginRegistry& plugins, const live_decision_unit* unit,
               std::filesystem::path plugin_file);
  // "handle_order of the decision unit 'lua'", for a crash report (plugin_calls.hpp).
  std::string call(const char* function) const;
  struct Sink;

  Session& session_;
  const PluginRegistry& plugins_;
  const live_decision_unit* unit_;
  bool not_understood_ = false;
  live_status last_status_ = LIVE_OK;
  bool last_failure_explained_ = true;
  std::filesystem::path plugin_file_;
  std::vector<OrderDiagnostic> diagnostics_;
};

// Orders run one after another: the next starts when every task of the one before with a finite
// end has ended (open-ended tasks go on). Call update() after every Session::step().
class OrderQueue {
 public:
  explicit OrderQueue(DecisionUnit& unit) : unit_(unit) {}

  // Queues an order; one that no pattern matches but splits (split_order) queues its parts.
  void push(std::string order);

  // Starts the next order when the current one is over. Returns its outcome when an order was
  // started this call; an error when one failed (the queue then drops the orders after it).
  Result<std::optional<OrderOutcome>> update(double now);

  bool done() const;  // nothing queued and the current order's finite tasks have ended
  const std::vector<OrderOutcome>& history() const { return history_; }

 private:
  DecisionUnit& unit_;
  std::deque<std::string> pending_;
  std::vector<OrderOutcome> history_;
};

}  // namespace live

#endif  // LIVE_HOST_ORDERS_HPP
