#include "live/io/load.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "live/host/files.hpp"
#include "live/host/humanoid.hpp"
#include "live/io/bvh.hpp"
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
  if (model == "builtin:humanoid") return make_humanoid_character();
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
  auto character = build_character(std::move(imported.value()), description ? &*description : nullptr);
  if (!character) return character.error();
  character.value()->name = file.stem().string();
  return character;
}

Result<std::vector<Clip>> load_clips(const std::filesystem::path& file) {
  auto imported = import_model(file, nullptr);
  if (!imported) return imported.error();
  return std::move(imported.value().clips);
}

}  // namespace live::io
