#include "validator_units.hpp"

#include <live/cpp/order_text.hpp>
#include <live/cpp/params.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "live/host/orders.hpp"
#include "live/host/plugins.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"

namespace live::validator {
namespace {

namespace fs = std::filesystem;

// What one order or script may take, in a sanitizer build too: a unit bounds its work.
constexpr double kMaxCallSeconds = 10.0;
// A diagnostic longer than this echoes what it was given instead of quoting a part of it.
constexpr size_t kMaxDiagnosticBytes = 4096;
constexpr size_t kLongOrderBytes = 100 * 1024;
constexpr uint32_t kMaxOrdersListed = 100000;
constexpr size_t kKnownOrdersTried = 16;

// No script of any language: unbalanced brackets, control bytes and invalid UTF-8.
constexpr char kBadScript[] = "\x01\x02 ((( ]]] }{ <<< >>> \"never closed\n\xff\xfe end )\n";

std::string status_name(live_status status) {
  switch (status) {
    case LIVE_OK:
      return "LIVE_OK";
    case LIVE_ERROR_INVALID_ARGUMENT:
      return "LIVE_ERROR_INVALID_ARGUMENT";
    case LIVE_ERROR_INVALID_PARAMETER:
      return "LIVE_ERROR_INVALID_PARAMETER";
    case LIVE_ERROR_NOT_FOUND:
      return "LIVE_ERROR_NOT_FOUND";
    case LIVE_ERROR_UNSUPPORTED:
      return "LIVE_ERROR_UNSUPPORTED";
    case LIVE_ERROR_FAILED:
      return "LIVE_ERROR_FAILED";
    case LIVE_ERROR_INTERNAL:
      return "LIVE_ERROR_INTERNAL";
    default:
      return "status " + std::to_string(status);
  }
}

// The pattern with each placeholder ("<object>") replaced by a scene object's name, taken in
// turn from the second (the default scene's red box): "walk to red box".
std::string filled(const std::string& pattern, const std::vector<std::string>& objects) {
  std::string out;
  size_t placeholder = 0;
  for (size_t i = 0; i < pattern.size(); ++i) {
    const size_t close = pattern[i] == '<' ? pattern.find('>', i) : std::string::npos;
    if (close == std::string::npos || objects.empty()) {
      out += pattern[i];
      continue;
    }
    out += objects[(1 + placeholder++) % objects.size()];
    i = close;
  }
  return out;
}

bool has_placeholder(const std::string& pattern) {
  const size_t open = pattern.find('<');
  return open != std::string::npos && pattern.find('>', open) != std::string::npos;
}

// The order list as the ABI gives it, checked: get_order() answers for every index below
// order_count() and for none above.
Failure listed_orders(const live_decision_unit& unit, std::vector<std::string>& out) {
  out.clear();
  const uint32_t count = unit.order_count(&unit);
  if (count > kMaxOrdersListed) {
    return "order_count() says " + std::to_string(count) + " orders; expected at most " +
           std::to_string(kMaxOrdersListed);
  }
  for (uint32_t i = 0; i < count; ++i) {
    const char* pattern = unit.get_order(&unit, i);
    if (pattern == nullptr) {
      return "order_count() is " + std::to_string(count) + " but get_order(" + std::to_string(i) +
             ") is NULL: `live orders` would list " + std::to_string(i) + " of them";
    }
    if (pattern[0] == '\0') return "get_order(" + std::to_string(i) + ") is empty";
    out.emplace_back(pattern);
  }
  if (unit.get_order(&unit, count) != nullptr) {
    return Failure("get_order(order_count()) should return NULL");
  }
  if (unit.get_order(&unit, std::numeric_limits<uint32_t>::max()) != nullptr) {
    return Failure("get_order(UINT32_MAX) should return NULL");
  }
  if (unit.order_count(&unit) != count) return Failure("order_count() changed between two calls");
  return Failure();
}

// Creates the unit twice (the first is destroyed at once) and keeps the second.
Failure create_unit(const live_decision_factory& factory, const live_host* host,
                    const live_decision_descriptor& descriptor, const live_decision_unit*& kept) {
  for (int round = 0; round < 2; ++round) {
    live_error error{};
    const live_decision_unit* unit = factory.create(&factory, host, descriptor.id, &error);
    error.message[sizeof error.message - 1] = '\0';
    if (unit == nullptr) {
      return std::string("create(\"") + descriptor.id + "\") returned NULL " +
             (error.message[0] != '\0' ? "(" + std::string(error.message) + ")"
                                       : "without a reason (live_error.message is empty)");
    }
    if (unit->destroy == nullptr || unit->get_extension == nullptr ||
        unit->load_script == nullptr || unit->handle_order == nullptr ||
        unit->order_count == nullptr || unit->get_order == nullptr) {
      if (unit->destroy != nullptr) unit->destroy(unit);
      return Failure(
          "the instance lacks one of destroy, get_extension, load_script, handle_order, "
          "order_count and get_order");
    }
    if (unit->descriptor == nullptr || unit->descriptor->id == nullptr ||
        std::strcmp(unit->descriptor->id, descriptor.id) != 0) {
      unit->destroy(unit);
      return Failure("the instance's descriptor is not the factory's");
    }
    if (round == 0) {
      unit->destroy(unit);
    } else {
      kept = unit;
    }
  }
  return Failure();
}

// One unit, driven through the host's own DecisionUnit, so that it meets what `live run` does.
class UnitChecker {
 public:
  UnitChecker(DecisionUnit& unit, Session& session, const PluginRegistry& registry)
      : unit_(unit), session_(session), registry_(registry) {
    for (const SceneObject& object : session.scene().objects)
      objects_.push_back(object.name);
  }

  const std::vector<std::string>& objects() const { return objects_; }

  // What one call of handle_order() answered and left behind.
  struct Answer {
    bool ok = false;
    OrderOutcome outcome;  // when ok
    std::string error;     // when not
    live_status status = LIVE_OK;
    bool explained = true;
    double seconds = 0;
    size_t tasks_added = 0;
    size_t longest_diagnostic = 0;
  };

  Answer send(const std::string& order) {
    const size_t tasks_before = task_count();
    const size_t diagnostics_before = unit_.diagnostics().size();
    const auto begin = std::chrono::steady_clock::now();
    auto result = unit_.handle(order, 0.0);
    Answer answer;
    answer.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    answer.status = unit_.last_status();
    answer.explained = unit_.last_failure_explained();
    answer.tasks_added = task_count() - tasks_before;
    for (size_t i = diagnostics_before; i < unit_.diagnostics().size(); ++i)
      answer.longest_diagnostic =
          std::max(answer.longest_diagnostic, unit_.diagnostics()[i].message.size());
    answer.ok = result.ok();
    if (answer.ok) {
      answer.outcome = std::move(result.value());
    } else {
      answer.error = result.error().message;
    }
    return answer;
  }

  // What every answer must be: quick, quoting little, and explained when it failed.
  static Failure common(const Answer& answer, const std::string& what) {
    if (answer.seconds > kMaxCallSeconds) {
      return "handle_order took " + sdk::format_number(answer.seconds) + " s for " + what +
             "; a unit bounds the work of one order";
    }
    if (answer.longest_diagnostic > kMaxDiagnosticBytes) {
      return "a diagnostic of " + std::to_string(answer.longest_diagnostic) + " bytes for " + what +
             " echoes the order; quote a part of it (live::sdk::quote_for_message)";
    }
    if (!answer.ok && answer.status != LIVE_ERROR_NOT_FOUND && !answer.explained) {
      return "handle_order returned " + status_name(answer.status) + " for " + what +
             " without an error diagnostic, so the host can give no reason";
    }
    return Failure();
  }

  // A pattern the unit lists, filled from the scene, must run, and every task it asks for must
  // be one the host takes.
  Failure known(const std::string& pattern) {
    const std::string order = filled(pattern, objects_);
    const std::string what =
        "the order " + sdk::quote_for_message(order) +
        (order == pattern ? "" : " (its pattern " + sdk::quote_for_message(pattern) + ")");
    const Answer answer = send(order);
    if (Failure failure = common(answer, what)) return failure;
    if (!answer.ok) {
      return what + " failed on the validator's scene (the default scene, with the MCMs " +
             registry_.mcm_ids() + "): " + answer.error;
    }
    if (!answer.outcome.refusals.empty()) {
      return "the host refused a task of " + what + " (" + answer.outcome.refusals.front() +
             "), yet handle_order returned LIVE_OK: report the refusal and fail the order";
    }
    return Failure();
  }

  // An order nothing the unit knows understands: LIVE_ERROR_NOT_FOUND, and no task.
  Failure unknown(const std::string& order, const std::string& what) {
    const Answer answer = send(order);
    if (Failure failure = common(answer, what)) return failure;
    if (answer.tasks_added > 0) {
      return "handle_order asked for " + std::to_string(answer.tasks_added) + " task(s) for " +
             what;
    }
    if (answer.status == LIVE_ERROR_NOT_FOUND) return Failure();
    if (answer.ok) {
      return "handle_order returned LIVE_OK for " + what +
             "; expected LIVE_ERROR_NOT_FOUND (nothing the unit knows understands it)";
    }
    return "handle_order returned " + status_name(answer.status) + " for " + what + " (" +
           answer.error +
           "); expected LIVE_ERROR_NOT_FOUND, which lets the host split an order and list the "
           "ones it knows";
  }

  // An order that must be refused, not understood or failed with a reason, and make no task.
  Failure refused(const std::string& order, const std::string& what) {
    const Answer answer = send(order);
    if (Failure failure = common(answer, what)) return failure;
    if (answer.ok) return "handle_order returned LIVE_OK for " + what;
    if (answer.tasks_added > 0) {
      return "handle_order asked for " + std::to_string(answer.tasks_added) + " task(s) for " +
             what;
    }
    return Failure();
  }

  // A script the unit may load (`may_load`) or must refuse; either way with the rules of
  // decision.h: a refusal explained, and no change to the orders.
  Failure load(const std::string& name, std::string_view source, bool may_load,
               const std::string& what) {
    // Compared as the host lists them (the list itself is checked on its own).
    const std::vector<std::string> before = unit_.orders();
    const size_t diagnostics_before = unit_.diagnostics().size();
    const auto begin = std::chrono::steady_clock::now();
    const Status loaded = unit_.load_script(name, source);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    bool explained = false;
    for (size_t i = diagnostics_before; i < unit_.diagnostics().size(); ++i)
      explained |= unit_.diagnostics()[i].level == LIVE_LOG_ERROR;
    if (seconds > kMaxCallSeconds) {
      return "load_script took " + sdk::format_number(seconds) + " s for " + what;
    }
    if (loaded && !may_load) {
      return "load_script accepted " + what +
             "; refuse a script that is not of the unit's language, with an error diagnostic";
    }
    if (!loaded && !explained) {
      return "load_script refused " + what +
             " without an error diagnostic, so the host can give no reason";
    }
    const std::vector<std::string> after = unit_.orders();
    if (after != before) {
      return "the orders changed after load_script of " + what + " (" +
             std::to_string(before.size()) + " before, " + std::to_string(after.size()) +
             " after); " +
             (loaded ? "an empty script declares none" : "a failed load changes nothing");
    }
    return Failure();
  }

 private:
  size_t task_count() const {
    size_t count = 0;
    for (uint32_t c = 0; c < session_.character_count(); ++c)
      count += session_.scheduler(c).task_count();
    return count;
  }

  DecisionUnit& unit_;
  Session& session_;
  const PluginRegistry& registry_;
  std::vector<std::string> objects_;
};

void check_unit(const LoadedPlugin& plugin, const live_decision_descriptor& descriptor,
                Session& session, const PluginRegistry& registry, const RunCheck& check) {
  const std::string id = descriptor.id;
  const live_decision_unit* created = nullptr;
  if (!check(id + ": create", [&] {
        return create_unit(*plugin.decision_factory, session.host(), descriptor, created);
      })) {
    return;
  }
  check(id + ": get_extension (unknown id)", [&] {
    return created->get_extension(created, "live.no-such-extension/1") == nullptr
               ? Failure()
               : Failure("get_extension of an unknown id should return NULL");
  });
  const std::string extension = descriptor.file_extension;
  const fs::path script = plugin.file.parent_path() / "scripts" / ("orders." + extension);
  std::error_code missing;
  const bool has_script = !extension.empty() && fs::exists(script, missing);
  std::unique_ptr<DecisionUnit> unit;
  if (!check(id + (has_script ? ": load_script (scripts/orders." + extension + ")"
                              : ": ready (no scripts/orders." + extension + ")"),
             [&]() -> Failure {
               // Owned from here on: adopt() destroys the unit when it fails.
               auto adopted = DecisionUnit::adopt(session, registry, created, plugin.file);
               if (!adopted) return adopted.error().message;
               unit = std::move(adopted.value());
               return Failure();
             })) {
    return;
  }
  std::vector<std::string> orders;
  check(id + ": order_count/get_order", [&] { return listed_orders(unit->c_unit(), orders); });
  UnitChecker checker(*unit, session, registry);
  const std::string ext = extension.empty() ? "txt" : extension;
  check(id + ": load_script (empty)",
        [&] { return checker.load("validator-empty." + ext, "", true, "an empty script"); });
  check(id + ": load_script (bad)", [&] {
    return checker.load("validator-bad." + ext, std::string_view(kBadScript, sizeof kBadScript - 1),
                        false, "a script of control bytes, open brackets and invalid UTF-8");
  });
  for (size_t i = 0; i < orders.size() && i < kKnownOrdersTried; ++i) {
    const std::string order = filled(orders[i], checker.objects());
    check(id + ": handle_order (known: " + sdk::quote_for_message(order, 60) + ")",
          [&] { return checker.known(orders[i]); });
  }
  check(id + ": handle_order (unknown)", [&] {
    return checker.unknown("validator qwxz no such order 42", "an order no unit knows");
  });
  check(id + ": handle_order (empty)", [&] { return checker.unknown("", "an empty order"); });
  check(id + ": handle_order (100 KB)", [&] {
    std::string words;
    while (words.size() < kLongOrderBytes)
      words += "and the red validator ";
    return checker.refused(words, "an order of " + std::to_string(words.size()) + " bytes");
  });
  const auto with_object = std::find_if(orders.begin(), orders.end(), has_placeholder);
  if (with_object != orders.end()) {
    check(id + ": handle_order (100 KB object name)", [&] {
      const std::vector<std::string> name{std::string(kLongOrderBytes, 'x')};
      return checker.refused(filled(*with_object, name),
                             "the pattern " + sdk::quote_for_message(*with_object) +
                                 " naming an object of " + std::to_string(kLongOrderBytes) +
                                 " bytes the scene lacks");
    });
  }
  if (!orders.empty()) {
    check(id + ": handle_order (known, after the failures)",
          [&] { return checker.known(orders.front()); });
  }
  check(id + ": destroy", [&] {
    unit.reset();
    return Failure();
  });
}

}  // namespace

void check_decision_units(const fs::path& file, const ValidatorSettings& settings,
                          const RunCheck& check) {
  PluginRegistry registry;
  if (!check("units: loaded by the host", [&]() -> Failure {
        if (registry.load_file(file)) return Failure();
        const std::string why =
            registry.skipped().empty() ? "no reason given" : registry.skipped().back().reason;
        return "the host skips this plugin (" + why + "), so its units cannot be run";
      })) {
    return;
  }
  // The MCMs the tasks need, as `live run` finds them; the plugin itself was loaded first, so a
  // copy of it on the search path is skipped, not used instead.
  registry.load_search_path(plugin_search_path(settings.plugin_paths, current_program_path()),
                            settings.plugin_paths.size());
  const LoadedPlugin& plugin = registry.loaded().front();
  Session session(default_scene(), registry, SessionSettings{});
  for (const live_decision_descriptor* descriptor : plugin.decision_units)
    check_unit(plugin, *descriptor, session, registry, check);
}

}  // namespace live::validator
