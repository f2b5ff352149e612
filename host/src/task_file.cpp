#include "live/host/task_file.hpp"

#include <live/cpp/params.hpp>

#include <cmath>
#include <set>

#include "json_reader.hpp"
#include "live/host/files.hpp"

namespace live {

namespace {

using jsonio::index_path;
using jsonio::key_path;
using nlohmann::json;

// A time in a task file: seconds, at most about eleven days, which no animation reaches.
constexpr double kMaxTime = 1e6;

class TaskFileReader {
 public:
  TaskFileReader(const std::string& source, const PluginRegistry& plugins)
      : reader_(source), plugins_(plugins) {}

  // One task object on its own, with the path its errors name.
  Result<TaskSpec> read_one_task(std::string_view text, const std::string& path) {
    auto parsed = reader_.parse(text);
    if (!parsed) return parsed.error();
    return read_task(parsed.value(), path, 0);
  }

  Result<TaskFile> read(std::string_view text) {
    auto parsed = reader_.parse(text);
    if (!parsed) return parsed.error();
    const json& root = parsed.value();
    if (!root.is_object()) return reader_.expected("", "a JSON object with \"tasks\"", root);
    if (auto bad = reader_.check_keys(
            root, "", {"description", "blend_mode", "euler_order", "tasks", "record", "idle"})) {
      return *bad;
    }
    TaskFile file;
    file.source = reader_.source();
    if (root.contains("blend_mode")) {
      const json& mode = root["blend_mode"];
      const auto parsed_mode =
          mode.is_string() ? parse_blend_mode(mode.get<std::string>()) : std::nullopt;
      if (!parsed_mode) return reader_.expected("blend_mode", "quaternion or euler", mode);
      file.blend_mode = parsed_mode;
    }
    if (root.contains("euler_order")) {
      const json& order = root["euler_order"];
      EulerOrder parsed_order{};
      if (!order.is_string() ||
          !sdk::parse_euler_order(order.get<std::string>().c_str(), parsed_order)) {
        return reader_.expected("euler_order", "one of XYZ, XZY, YXZ, YZX, ZXY, ZYX", order);
      }
      file.euler_order = parsed_order;
    }
    if (root.contains("idle")) {
      if (!root["idle"].is_boolean())
        return reader_.expected("idle", "true or false (whether the host keeps the idle)",
                                root["idle"]);
      file.idle = root["idle"].get<bool>();
    }
    if (!root.contains("tasks")) return reader_.fail("", "expected a \"tasks\" array");
    const json& tasks = root["tasks"];
    if (!tasks.is_array()) return reader_.expected("tasks", "an array of tasks", tasks);
    std::set<std::string> ids;
    for (size_t i = 0; i < tasks.size(); ++i) {
      auto task = read_task(tasks[i], index_path("tasks", i), i);
      if (!task) return task.error();
      if (!ids.insert(task.value().id).second) {
        return reader_.fail(key_path(index_path("tasks", i), "id"),
                            "expected an id no other task has, found \"" + task.value().id + "\"");
      }
      file.tasks.push_back(std::move(task.value()));
    }
    if (root.contains("record")) {
      const json& records = root["record"];
      if (!records.is_array()) return reader_.expected("record", "an array of recordings", records);
      for (size_t i = 0; i < records.size(); ++i) {
        auto record = read_record(records[i], index_path("record", i));
        if (!record) return record.error();
        file.records.push_back(std::move(record.value()));
      }
    }
    return file;
  }

 private:
  Result<TaskFile::Record> read_record(const json& item, const std::string& path) {
    if (!item.is_object()) return reader_.expected(path, "an object", item);
    if (auto bad =
            reader_.check_keys(item, path, {"clip", "bones", "start", "end", "character", "save"}))
      return *bad;
    TaskFile::Record record;
    if (!item.contains("clip")) return reader_.fail(path, "a recording needs a \"clip\" name");
    auto clip = reader_.text(item["clip"], key_path(path, "clip"));
    if (!clip) return clip.error();
    if (clip.value().empty())
      return reader_.expected(key_path(path, "clip"), "a clip name", item["clip"]);
    record.spec.clip = clip.value();
    if (item.contains("character")) {
      auto character = reader_.text(item["character"], key_path(path, "character"));
      if (!character) return character.error();
      record.spec.character = character.value();
    }
    if (item.contains("bones")) {
      const json& bones = item["bones"];
      if (!bones.is_array()) return reader_.expected(key_path(path, "bones"), "an array", bones);
      for (size_t b = 0; b < bones.size(); ++b) {
        auto bone = reader_.text(bones[b], index_path(key_path(path, "bones"), b));
        if (!bone) return bone.error();
        record.spec.bones.push_back(bone.value());
      }
    }
    auto start = time(item, path, "start", 0.0);
    if (!start) return start.error();
    auto end = time(item, path, "end", kOpenEnd);
    if (!end) return end.error();
    if (!(end.value() > start.value()))
      return reader_.fail(key_path(path, "end"), "expected an end after the start");
    record.spec.start = start.value();
    record.spec.end = end.value();
    if (item.contains("save")) {
      auto save = reader_.text(item["save"], key_path(path, "save"));
      if (!save) return save.error();
      const std::string& name = save.value();
      auto ends_with = [&](std::string_view suffix) {
        return name.size() > suffix.size() &&
               name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
      };
      if (!ends_with(".glb") && !ends_with(".bvh"))
        return reader_.expected(key_path(path, "save"), "a .glb or .bvh file name", item["save"]);
      record.save = name;
    }
    return record;
  }

  Result<double> time(const json& task, const std::string& path, const char* key, double fallback) {
    if (!task.contains(key)) return fallback;
    return reader_.number(task[key], key_path(path, key), 0.0, kMaxTime);
  }

  Result<TaskSpec> read_task(const json& task, const std::string& path, size_t index) {
    if (!task.is_object()) return reader_.expected(path, "a task object", task);
    if (auto bad = reader_.check_keys(
            task, path,
            {"id", "description", "mcm", "character", "bones", "start", "end", "priority", "weight",
             "fade_in", "fade_out", "kill_at", "params"})) {
      return *bad;
    }
    TaskSpec spec;
    spec.id = "t" + std::to_string(index + 1);
    if (task.contains("id")) {
      auto id = reader_.text(task["id"], key_path(path, "id"));
      if (!id) return id.error();
      if (id.value().empty())
        return reader_.expected(key_path(path, "id"), "a non-empty id", task["id"]);
      spec.id = id.value();
    }
    if (!task.contains("mcm"))
      return reader_.fail(path, "expected an \"mcm\" (" + plugins_.mcm_ids() + ")");
    auto mcm = reader_.text(task["mcm"], key_path(path, "mcm"));
    if (!mcm) return mcm.error();
    spec.mcm = mcm.value();
    const PluginRegistry::McmRef ref = plugins_.find_mcm(spec.mcm);
    if (ref.descriptor == nullptr) {
      return reader_.expected(key_path(path, "mcm"),
                              "one of the loaded MCMs (" + plugins_.mcm_ids() + ")", task["mcm"]);
    }
    if (task.contains("character")) {
      auto character = reader_.text(task["character"], key_path(path, "character"));
      if (!character) return character.error();
      spec.character = character.value();
    }

    if (!task.contains("bones"))
      return reader_.fail(path, "expected \"bones\": bone or group names");
    const json& bones = task["bones"];
    const std::string bones_path = key_path(path, "bones");
    if (bones.is_string()) {
      spec.bones.push_back(bones.get<std::string>());
    } else if (bones.is_array() && !bones.empty()) {
      for (size_t b = 0; b < bones.size(); ++b) {
        auto name = reader_.text(bones[b], index_path(bones_path, b));
        if (!name) return name.error();
        spec.bones.push_back(name.value());
      }
    } else {
      return reader_.expected(bones_path, "a bone or group name, or an array of them", bones);
    }

    auto start = time(task, path, "start", 0.0);
    if (!start) return start.error();
    spec.start = start.value();
    if (task.contains("end") && !task["end"].is_null()) {
      auto end = reader_.number(task["end"], key_path(path, "end"), 0.0, kMaxTime);
      if (!end) return end.error();
      if (!(end.value() > spec.start)) {
        return reader_.expected(
            key_path(path, "end"),
            "an end after the start (" + jsonio::Reader::format(spec.start) + ")", task["end"]);
      }
      spec.end = end.value();
    }
    auto fade_in = time(task, path, "fade_in", 0.0);
    if (!fade_in) return fade_in.error();
    spec.fade_in = fade_in.value();
    auto fade_out = time(task, path, "fade_out", 0.0);
    if (!fade_out) return fade_out.error();
    spec.fade_out = fade_out.value();
    auto kill_at = time(task, path, "kill_at", kOpenEnd);
    if (!kill_at) return kill_at.error();
    spec.kill_at = kill_at.value();

    if (task.contains("priority")) {
      const json& priority = task["priority"];
      const auto parsed =
          priority.is_string() ? parse_priority(priority.get<std::string>()) : std::nullopt;
      if (!parsed) return reader_.expected(key_path(path, "priority"), kPriorityChoices, priority);
      spec.priority = *parsed;
    }
    if (task.contains("weight")) {
      auto weight = read_weight(task["weight"], key_path(path, "weight"));
      if (!weight) return weight.error();
      spec.weight = std::move(weight.value());
    }
    if (spec.weight.needs_end() && !std::isfinite(spec.end)) {
      return reader_.fail(
          key_path(path, "weight.shape"),
          std::string("the shape \"") + weight_shape_name(spec.weight.shape) +
              "\" is placed on the task's normalised time, so the task needs an \"end\"");
    }

    auto params = read_params(task.contains("params") ? task["params"] : json::object(),
                              key_path(path, "params"), *ref.descriptor);
    if (!params) return params.error();
    spec.params = std::move(params.value());
    return spec;
  }

  Result<WeightFunction> read_weight(const json& value, const std::string& path) {
    WeightFunction weight;
    if (value.is_number()) {  // shorthand: a constant
      auto w = reader_.number(value, path, 0.0, 1e6);
      if (!w) return w.error();
      weight.value = w.value();
      return weight;
    }
    if (!value.is_object()) return reader_.expected(path, "a weight object or a number", value);
    if (auto bad = reader_.check_keys(value, path, {"shape", "value", "keys"})) return *bad;
    if (value.contains("shape")) {
      const json& shape = value["shape"];
      const auto parsed =
          shape.is_string() ? parse_weight_shape(shape.get<std::string>()) : std::nullopt;
      if (!parsed) {
        return reader_.expected(key_path(path, "shape"), "constant, rise, ease_in, bell or keys",
                                shape);
      }
      weight.shape = *parsed;
    }
    if (value.contains("value")) {
      auto w = reader_.number(value["value"], key_path(path, "value"), 0.0, 1e6);
      if (!w) return w.error();
      weight.value = w.value();
    }
    if (weight.shape == LIVE_WEIGHT_KEYS) {
      const std::string keys_path = key_path(path, "keys");
      if (!value.contains("keys") || !value["keys"].is_array() || value["keys"].empty()) {
        return reader_.expected(keys_path, "an array of [u, weight] pairs",
                                value.contains("keys") ? value["keys"] : json());
      }
      const json& keys = value["keys"];
      for (size_t k = 0; k < keys.size(); ++k) {
        const std::string key = index_path(keys_path, k);
        if (!keys[k].is_array() || keys[k].size() != 2) {
          return reader_.expected(key, "a [u, weight] pair", keys[k]);
        }
        auto u = reader_.number(keys[k][0], index_path(key, 0), 0.0, 1.0);
        if (!u) return u.error();
        auto w = reader_.number(keys[k][1], index_path(key, 1), 0.0, 1e6);
        if (!w) return w.error();
        if (k > 0 && !(u.value() > weight.keys.back().first)) {
          return reader_.expected(
              index_path(key, 0),
              "a u above the previous key's " + jsonio::Reader::format(weight.keys.back().first),
              keys[k][0]);
        }
        weight.keys.emplace_back(u.value(), w.value());
      }
    } else if (value.contains("keys")) {
      return reader_.fail(key_path(path, "keys"), "keys belong to the shape \"keys\" only");
    }
    return weight;
  }

  Result<ParamSet> read_params(const json& params, const std::string& path,
                               const live_mcm_descriptor& descriptor) {
    if (!params.is_object()) return reader_.expected(path, "an object of parameters", params);
    ParamSet set = ParamSet::defaults(descriptor);
    for (auto it = params.begin(); it != params.end(); ++it) {
      const std::string param_path = key_path(path, it.key());
      const live_param_info* info = nullptr;
      for (uint32_t i = 0; i < descriptor.param_count; ++i) {
        if (it.key() == descriptor.params[i].id) info = &descriptor.params[i];
      }
      if (info == nullptr) {
        std::string declared;
        for (uint32_t i = 0; i < descriptor.param_count; ++i) {
          declared += (declared.empty() ? "" : ", ") + std::string(descriptor.params[i].id);
        }
        return reader_.fail(param_path, "MCM '" + std::string(descriptor.id) +
                                            "' has no such parameter; it declares " +
                                            (declared.empty() ? "none" : declared));
      }
      ParamSet::Value& value = *set.find(info->id);
      if (auto error = convert(it.value(), param_path, *info, value)) return *error;
      live_error refused{};
      live_param_value view = set.c_set().values[&value - set.values().data()];
      if (sdk::check_param_value(*info, view, &refused) != LIVE_OK) {
        return reader_.fail(param_path, refused.message);
      }
    }
    for (uint32_t i = 0; i < descriptor.param_count; ++i) {
      const live_param_info& info = descriptor.params[i];
      if ((info.flags & LIVE_PARAM_FLAG_REQUIRED) != 0 && !params.contains(info.id)) {
        return reader_.fail(path, std::string("expected a value for \"") + info.id +
                                      "\", which MCM '" + descriptor.id + "' requires");
      }
    }
    return set;
  }

  // Converts a JSON value to the declared type; the bounds are checked afterwards.
  std::optional<Error> convert(const json& v, const std::string& path, const live_param_info& info,
                               ParamSet::Value& value) {
    switch (info.type) {
      case LIVE_PARAM_BOOL:
        if (!v.is_boolean()) return reader_.expected(path, "true or false", v);
        value.number = v.get<bool>() ? 1.0 : 0.0;
        return std::nullopt;
      case LIVE_PARAM_INT:
      case LIVE_PARAM_FLOAT:
        if (!v.is_number()) return reader_.expected(path, "a number", v);
        value.number = v.get<double>();
        return std::nullopt;
      case LIVE_PARAM_CHOICE:
        if (!v.is_string())
          return reader_.expected(path, "one of " + sdk::describe_choices(info), v);
        value.text = v.get<std::string>();
        return std::nullopt;
      case LIVE_PARAM_STRING:
        if (!v.is_string()) return reader_.expected(path, "a text", v);
        value.text = v.get<std::string>();
        return std::nullopt;
      case LIVE_PARAM_FLOAT_ARRAY: {
        // Flat ([x, y, z]) or nested ([[u, x, y, z], ...]) arrays of numbers.
        if (!v.is_array()) return reader_.expected(path, sdk::describe_array_shape(info), v);
        const uint32_t tuple = info.tuple_size == 0 ? 1 : info.tuple_size;
        value.numbers.clear();
        for (size_t i = 0; i < v.size(); ++i) {
          const std::string item = index_path(path, i);
          if (v[i].is_number()) {
            value.numbers.push_back(v[i].get<double>());
          } else if (v[i].is_array() && tuple > 1) {
            if (v[i].size() != tuple) {
              return reader_.expected(item, "an element of " + std::to_string(tuple) + " numbers",
                                      v[i]);
            }
            for (size_t k = 0; k < v[i].size(); ++k) {
              if (!v[i][k].is_number())
                return reader_.expected(index_path(item, k), "a number", v[i][k]);
              value.numbers.push_back(v[i][k].get<double>());
            }
          } else {
            return reader_.expected(item, "a number", v[i]);
          }
        }
        return std::nullopt;
      }
      case LIVE_PARAM_STRING_LIST:
        value.texts.clear();
        if (v.is_string()) {
          value.texts.push_back(v.get<std::string>());
          return std::nullopt;
        }
        if (!v.is_array()) return reader_.expected(path, "an array of texts", v);
        for (size_t i = 0; i < v.size(); ++i) {
          if (!v[i].is_string()) return reader_.expected(index_path(path, i), "a text", v[i]);
          value.texts.push_back(v[i].get<std::string>());
        }
        return std::nullopt;
      default:
        return reader_.fail(path, "the MCM declares an unknown parameter type");
    }
  }

  jsonio::Reader reader_;
  const PluginRegistry& plugins_;
};

}  // namespace

Result<TaskFile> parse_task_file(std::string_view text, const std::string& source,
                                 const PluginRegistry& plugins) {
  return TaskFileReader(source, plugins).read(text);
}

Result<TaskSpec> parse_task(std::string_view task_json, const std::string& source,
                            const std::string& path, const PluginRegistry& plugins) {
  return TaskFileReader(source, plugins).read_one_task(task_json, path);
}

Result<TaskFile> load_task_file(const std::filesystem::path& file, const PluginRegistry& plugins) {
  auto text = read_text_file(file);
  if (!text) return text.error();
  return parse_task_file(text.value(), file.string(), plugins);
}

Result<std::vector<TaskRef>> add_tasks(Session& session, const TaskFile& file) {
  std::vector<TaskRef> refs;
  for (size_t i = 0; i < file.tasks.size(); ++i) {
    auto added = session.add_task(file.tasks[i]);
    if (!added) {
      const std::string task_path = index_path("tasks", i);
      const std::string where =
          added.error().where.empty() ? task_path : key_path(task_path, added.error().where);
      return Error{file.source + ": " + where + ": " + added.error().message, where};
    }
    refs.push_back(added.value());
  }
  return refs;
}

Result<std::vector<size_t>> add_records(Session& session, const TaskFile& file) {
  std::vector<size_t> recordings;
  for (size_t i = 0; i < file.records.size(); ++i) {
    auto added = session.add_recording(file.records[i].spec);
    if (!added) {
      const std::string record_path = index_path("record", i);
      const std::string where =
          added.error().where.empty() ? record_path : key_path(record_path, added.error().where);
      return Error{file.source + ": " + where + ": " + added.error().message, where};
    }
    recordings.push_back(added.value());
  }
  return recordings;
}

}  // namespace live
