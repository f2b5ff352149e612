#include "task_file_writer.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace live::studio {

namespace {

using nlohmann::ordered_json;

const live_param_info* declared(const PluginRegistry& plugins, const std::string& mcm,
                                const std::string& id) {
  const PluginRegistry::McmRef ref = plugins.find_mcm(mcm);
  if (ref.descriptor == nullptr) return nullptr;
  for (uint32_t i = 0; i < ref.descriptor->param_count; ++i)
    if (id == ref.descriptor->params[i].id) return &ref.descriptor->params[i];
  return nullptr;
}

ordered_json param_json(const ParamSet::Value& value, const live_param_info* info) {
  switch (value.type) {
    case LIVE_PARAM_BOOL:
      return value.number != 0.0;
    case LIVE_PARAM_INT:
      return static_cast<long long>(std::llround(value.number));
    case LIVE_PARAM_FLOAT:
      return value.number;
    case LIVE_PARAM_CHOICE:
    case LIVE_PARAM_STRING:
      return value.text;
    case LIVE_PARAM_FLOAT_ARRAY: {
      const uint32_t tuple = info != nullptr && info->tuple_size > 1 ? info->tuple_size : 1;
      ordered_json array = ordered_json::array();
      if (tuple == 1 || value.numbers.size() % tuple != 0) {
        for (double n : value.numbers)
          array.push_back(n);
        return array;
      }
      for (size_t i = 0; i < value.numbers.size(); i += tuple) {
        ordered_json element = ordered_json::array();
        for (size_t k = 0; k < tuple; ++k)
          element.push_back(value.numbers[i + k]);
        array.push_back(std::move(element));
      }
      return array;
    }
    case LIVE_PARAM_STRING_LIST:
      return value.texts;
    default:
      return nullptr;
  }
}

ordered_json weight_json(const WeightFunction& weight) {
  ordered_json out = {{"shape", weight_shape_name(weight.shape)}, {"value", weight.value}};
  if (weight.shape == LIVE_WEIGHT_KEYS) {
    ordered_json keys = ordered_json::array();
    for (const auto& [u, w] : weight.keys)
      keys.push_back({u, w});
    out["keys"] = std::move(keys);
  }
  return out;
}

}  // namespace

std::string format_task_file(const TaskFile& file, const PluginRegistry& plugins) {
  ordered_json root = ordered_json::object();
  if (file.blend_mode) root["blend_mode"] = blend_mode_name(*file.blend_mode);
  if (file.euler_order) root["euler_order"] = sdk::euler_order_name(*file.euler_order);
  if (!file.idle) root["idle"] = false;
  ordered_json tasks = ordered_json::array();
  for (const TaskSpec& spec : file.tasks) {
    ordered_json task = ordered_json::object();
    task["id"] = spec.id;
    task["mcm"] = spec.mcm;
    if (!spec.character.empty()) task["character"] = spec.character;
    task["bones"] = spec.bones;
    task["start"] = spec.start;
    if (std::isfinite(spec.end)) task["end"] = spec.end;
    task["priority"] = priority_name(spec.priority);
    task["weight"] = weight_json(spec.weight);
    task["fade_in"] = spec.fade_in;
    task["fade_out"] = spec.fade_out;
    if (std::isfinite(spec.kill_at)) task["kill_at"] = spec.kill_at;
    ordered_json params = ordered_json::object();
    for (const ParamSet::Value& value : spec.params.values())
      params[value.id] = param_json(value, declared(plugins, spec.mcm, value.id));
    task["params"] = std::move(params);
    tasks.push_back(std::move(task));
  }
  root["tasks"] = std::move(tasks);
  if (!file.records.empty()) {
    ordered_json records = ordered_json::array();
    for (const TaskFile::Record& record : file.records) {
      ordered_json item = {{"clip", record.spec.clip}};
      if (!record.spec.character.empty()) item["character"] = record.spec.character;
      if (!record.spec.bones.empty()) item["bones"] = record.spec.bones;
      item["start"] = record.spec.start;
      if (std::isfinite(record.spec.end)) item["end"] = record.spec.end;
      if (!record.save.empty()) item["save"] = record.save;
      records.push_back(std::move(item));
    }
    root["record"] = std::move(records);
  }
  return root.dump(2) + "\n";
}

bool same_task(const TaskSpec& a, const TaskSpec& b, const PluginRegistry& plugins) {
  TaskFile first, second;
  first.tasks.push_back(a);
  second.tasks.push_back(b);
  return format_task_file(first, plugins) == format_task_file(second, plugins);
}

}  // namespace live::studio
