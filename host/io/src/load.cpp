#include "live/io/load.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "live/host/files.hpp"
#include "live/host/humanoid.hpp"
#include "live/io/bvh.hpp"
#include "live/io/gltf_export.hpp"
#include "live/io/gltf_import.hpp"

namespace live::io {

namespace {

enum class Format { gltf, bvh, unknown };

Format format_of(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".glb" || extension == ".gltf") return Format::gltf;
  if (extension == ".bvh") return Format::bvh;
  return Format::unknown;
}

Error unknown_format(const std::filesystem::path& file) {
  return Error{file.string() +
               ": unknown model format; expected a .glb, .gltf or .bvh file, or builtin:humanoid"};
}

Result<ImportedModel> import_model(const std::filesystem::path& file,
                                   const CharacterDescription* description) {
  switch (format_of(file)) {
    case Format::gltf:
      return load_gltf(file);
    case Format::bvh: {
      BvhReadOptions options;
      if (description != nullptr) options.scale = description->bvh_scale;
      return load_bvh(file, options);
    }
    case Format::unknown:
      break;
  }
  return unknown_format(file);
}

}  // namespace

Result<std::shared_ptr<Character>> load_character(const std::string& model,
                                                  const LoadCharacterOptions& options) {
  if (model == "builtin:humanoid") return make_humanoid_with_clips();
  const std::filesystem::path file(model);
  if (format_of(file) == Format::unknown) return unknown_format(file);

  std::filesystem::path description_file = options.description;
  if (description_file.empty()) {
    std::filesystem::path beside = file;
    beside.replace_extension(".character.json");
    std::error_code error;
    if (std::filesystem::exists(beside, error)) description_file = beside;
  }
  std::optional<CharacterDescription> description;
  if (!description_file.empty()) {
    auto text = read_text_file(description_file);
    if (!text) return text.error();
    auto parsed = parse_character_description(text.value(), description_file.string());
    if (!parsed) return parsed.error();
    description = std::move(parsed.value());
  }

  auto imported = import_model(file, description ? &*description : nullptr);
  if (!imported) return imported.error();
  auto character =
      build_character(std::move(imported.value()), description ? &*description : nullptr);
  if (!character) return character.error();
  character.value()->name = file.stem().string();
  return character;
}

Result<std::vector<Clip>> load_clips(const std::filesystem::path& file) {
  auto imported = import_model(file, nullptr);
  if (!imported) return imported.error();
  return std::move(imported.value().clips);
}

namespace {

bool is_bvh(const std::filesystem::path& file) {
  return format_of(file) == Format::bvh;
}

Status check_clip_file_name(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".glb" || extension == ".bvh") return success();
  return Error{file.string() + ": expected a .glb or .bvh file name for a clip"};
}

}  // namespace

Result<std::vector<uint8_t>> format_clip_file(const std::filesystem::path& file,
                                              const Character& character, const Clip& clip) {
  if (Status named = check_clip_file_name(file); !named) return named.error();
  if (is_bvh(file)) {
    auto text = format_bvh(character, clip);
    if (!text) return Error{file.string() + ": " + text.error().message, text.error().where};
    return std::vector<uint8_t>(text.value().begin(), text.value().end());
  }
  const Clip* clips[] = {&clip};
  auto bytes = format_glb(character, clips);
  if (!bytes) return Error{file.string() + ": " + bytes.error().message, bytes.error().where};
  return std::move(bytes.value());
}

Status save_clip_file(const std::filesystem::path& file, const Character& character,
                      const Clip& clip) {
  if (Status named = check_clip_file_name(file); !named) return named;
  if (is_bvh(file)) return save_bvh(file, character, clip);
  const Clip* clips[] = {&clip};
  return save_glb(file, character, clips);
}

namespace {

bool names_a_clip_file(const std::string& value) {
  const std::string file = value.substr(0, value.find('#'));
  return format_of(file) != Format::unknown;
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code error;
  return std::filesystem::equivalent(a, b, error);
}

}  // namespace

Status resolve_clip_files(TaskFile& tasks, const Scene& scene, const PluginRegistry& plugins,
                          const std::filesystem::path& base_dir) {
  for (size_t t = 0; t < tasks.tasks.size(); ++t) {
    TaskSpec& task = tasks.tasks[t];
    const PluginRegistry::McmRef mcm = plugins.find_mcm(task.mcm);
    if (mcm.descriptor == nullptr) continue;  // the session names an unknown MCM itself
    for (uint32_t p = 0; p < mcm.descriptor->param_count; ++p) {
      const live_param_info& info = mcm.descriptor->params[p];
      if (info.hint != LIVE_PARAM_HINT_CLIP || info.type != LIVE_PARAM_STRING) continue;
      ParamSet::Value* value = task.params.find(info.id);
      if (value == nullptr || !names_a_clip_file(value->text)) continue;
      const std::string where =
          tasks.source + ": tasks[" + std::to_string(t) + "].params." + info.id + ": ";
      const SceneCharacter* character =
          task.character.empty() ? &scene.characters.front() : scene.find_character(task.character);
      if (character == nullptr) continue;  // the session names an unknown character itself
      const size_t hash = value->text.find('#');
      const std::string file_name = value->text.substr(0, hash);
      const std::string clip_name = hash == std::string::npos ? "" : value->text.substr(hash + 1);
      const std::filesystem::path file = std::filesystem::path(file_name).is_absolute()
                                             ? std::filesystem::path(file_name)
                                             : base_dir / file_name;
      auto clips = load_clips(file);
      if (!clips) return Error{where + clips.error().message};
      if (clips.value().empty()) return Error{where + file_name + " holds no clip"};
      Clip* chosen = &clips.value().front();
      if (!clip_name.empty()) {
        chosen = nullptr;
        std::string names;
        for (Clip& clip : clips.value()) {
          if (clip.name == clip_name) chosen = &clip;
          names += (names.empty() ? "" : ", ") + clip.name;
        }
        if (chosen == nullptr) {
          return Error{where + file_name + " has no clip named \"" + clip_name +
                       "\"; it has: " + names};
        }
      }
      ClipLibrary& library = character->character->library;
      // The clip of this file that the library already holds, if any; else a free name.
      std::string name = chosen->name;
      bool present = false;
      for (int n = 2;; ++n) {
        const Clip* there = library.find(name);
        if (there == nullptr) break;
        if (same_file(there->source, file) && there->key_count() == chosen->key_count()) {
          present = true;
          break;
        }
        name = chosen->name + "_" + std::to_string(n);
      }
      if (!present) {
        chosen->name = name;
        if (Status added = library.add(std::move(*chosen)); !added)
          return Error{where + added.error().message};
      }
      value->text = name;
    }
  }
  return success();
}

}  // namespace live::io
