// json-unit: a LIVE decision unit built out of tree on the SDK's C++ layer. An order is a JSON list
// of tasks as in a task file: [{"mcm": "pose", "bones": ["Head"], "params": {"order": "ZYX"}}].
// Read as written, names and choices keep their case and a syntax error its line and column.
#include <live/cpp/plugin.hpp>

#include <nlohmann/json.hpp>

#include <stdexcept>  // std::string and std::vector come with the SDK's layer

namespace {

using live::sdk::Outcome;
using nlohmann::json;

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.example.json-unit", "JSON unit", "LIVE examples", "0.1.0",
    "A decision unit whose orders are JSON lists of tasks."};

// A parameter typed by its JSON value; the host converts it to the type the MCM declares.
live::sdk::TaskParam param(const std::string& id, const json& value) {
  try {
    if (value.is_boolean()) return live::sdk::bool_param(id, value.get<bool>());
    if (value.is_number()) return live::sdk::number_param(id, value.get<double>());
    if (value.is_string()) return live::sdk::text_param(id, value.get<std::string>());
    if (value.is_array() && !value.empty() && value[0].is_string())
      return live::sdk::texts_param(id, value.get<std::vector<std::string>>());
    if (value.is_array()) return live::sdk::numbers_param(id, value.get<std::vector<double>>());
  } catch (const json::exception&) {  // a list of numbers and texts mixed
  }
  throw std::invalid_argument("params." + id +
                              ": expected a number, true, false, a text or a list of either");
}

// Takes the field `key` out of `task` as a T (`fallback` when absent or null); throws naming it.
template <class T>
T take(json& task, const char* key, T fallback, const char* expected) {
  const auto it = task.find(key);
  if (it == task.end()) return fallback;
  const json value = *it;
  task.erase(it);
  if (value.is_null()) return fallback;
  try {
    return value.get<T>();
  } catch (const json::exception&) {
    throw std::invalid_argument(std::string(key) + ": expected " + expected + ", found " +
                                value.type_name());
  }
}

// One task of the list; throws naming the field at fault.
live::sdk::TaskRequest task_request(json task) {
  if (!task.is_object()) throw std::invalid_argument("expected a task object");
  live::sdk::TaskRequest request;
  request.name = take<std::string>(task, "id", "", "a text");
  request.mcm = take<std::string>(task, "mcm", "", "an MCM id");
  request.character = take<std::string>(task, "character", "", "a character's name");
  request.bones = take<std::vector<std::string>>(task, "bones", {}, "a list of bone names");
  request.start = take(task, "start", 0.0, "seconds");
  request.end = take(task, "end", HUGE_VAL, "seconds, or null for an open end");
  request.after = take<std::string>(task, "after", "", "a task's name");
  if (!live::sdk::parse_priority(take<std::string>(task, "priority", "low", "a text"),
                                 request.priority))
    throw std::invalid_argument("priority: expected low, medium or high");
  request.weight_value = take(task, "weight", 1.0, "a number");
  request.fade_in = take(task, "fade_in", 0.0, "seconds");
  request.fade_out = take(task, "fade_out", 0.0, "seconds");
  const json params = take(task, "params", json::object(), "an object");
  if (!params.is_object()) throw std::invalid_argument("params: expected an object");
  for (const auto& [id, value] : params.items())
    request.params.push_back(param(id, value));
  // What is left was misspelt: say so rather than ignore it.
  if (!task.empty()) throw std::invalid_argument(task.begin().key() + ": unknown field");
  return request;
}

class JsonUnit final : public live::sdk::DecisionUnit {
 public:
  static const live_decision_descriptor& descriptor() {
    // No file extension: this unit loads no scripts (the layer refuses them for it).
    static constexpr live_decision_descriptor kDescriptor = live::sdk::decision_descriptor(
        "json", "JSON tasks", "LIVE examples", "0.1.0",
        "An order is a JSON list of tasks, each written as in a task file.", "");
    return kDescriptor;
  }

  Outcome handle_order(const live::sdk::Order& order, live::sdk::Tasks& tasks,
                       live::sdk::Diagnostics&) override {
    // Not a list: not this unit's order (the host then shows the example below).
    if (order.normalized.rfind('[', 0) != 0) return Outcome::not_understood();
    json list;
    try {
      list = json::parse(order.text.begin(), order.text.end());
    } catch (const json::parse_error& e) {
      const std::string what = e.what();  // "[json...] parse error at line 2, column 9: why"
      return Outcome::failed("malformed JSON: " + what.substr(what.find(": ") + 2),
                             order.place_of(e.byte > 0 ? e.byte - 1 : 0));
    }
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = "[" + std::to_string(i) + "]";
      try {
        if (auto refused = tasks.add(task_request(list[i])))
          return Outcome::failed(where + ": " + refused->message);
      } catch (const std::exception& e) {
        return Outcome::failed(where + " " + e.what());
      }
    }
    return Outcome::done();
  }

  // An example rather than a pattern: `live orders --decision json` shows what an order is.
  std::vector<std::string> orders() const override {
    return {
        R"([{"mcm": "pose", "bones": ["Head"], "end": 2, "params": {"euler_deg": [0, 20, 0]}}])"};
  }
};

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, JsonUnit);
