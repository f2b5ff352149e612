#include "live/host/character.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

namespace live {

const Clip* ClipLibrary::find(std::string_view name) const {
  for (const auto& clip : clips_)
    if (clip->name == name) return clip.get();
  return nullptr;
}

std::vector<std::string> ClipLibrary::names() const {
  std::vector<std::string> names;
  names.reserve(clips_.size());
  for (const auto& clip : clips_) names.push_back(clip->name);
  return names;
}

Status ClipLibrary::add(Clip clip, bool replace) {
  if (clip.name.empty()) return Error{"a clip needs a name"};
  if (Status checked = clip.validate(); !checked) return checked;
  for (auto& existing : clips_) {
    if (existing->name != clip.name) continue;
    if (!replace) return Error{"the library already has a clip named \"" + clip.name + "\""};
    *existing = std::move(clip);
    return success();
  }
  clips_.push_back(std::make_unique<Clip>(std::move(clip)));
  return success();
}

bool ClipLibrary::remove(std::string_view name) {
  const auto it = std::find_if(clips_.begin(), clips_.end(),
                               [&](const auto& clip) { return clip->name == name; });
  if (it == clips_.end()) return false;
  clips_.erase(it);
  return true;
}

std::vector<glm::mat4> Character::rest_world_matrices() const {
  std::vector<glm::mat4> world(skeleton->bone_count());
  const auto parents = skeleton->parents();
  const auto rotations = skeleton->rest_rotations();
  const auto offsets = skeleton->rest_offsets();
  for (uint32_t bone = 0; bone < skeleton->bone_count(); ++bone) {
    const glm::vec3 translation = bone == 0 ? rest_root_translation : to_glm(offsets[bone]);
    const glm::mat4 local =
        glm::translate(glm::mat4(1.0f), translation) * glm::mat4_cast(to_glm(rotations[bone]));
    world[bone] = parents[bone] < 0 ? local : world[parents[bone]] * local;
  }
  return world;
}

namespace {

// Where a bone points: towards its first child's joint, else its End Site, else its parent's
// direction continued. Zero for a lone root.
glm::vec3 bone_extent(const ImportedModel& model, const Skeleton& skeleton, uint32_t bone) {
  const auto parents = skeleton.parents();
  const auto offsets = skeleton.rest_offsets();
  for (uint32_t child = bone + 1; child < skeleton.bone_count(); ++child)
    if (parents[child] == static_cast<int32_t>(bone)) return to_glm(offsets[child]);
  for (const EndSite& end : model.end_sites)
    if (end.bone == bone) return end.offset;
  if (parents[bone] >= 0) {
    // A leaf without an end: a short piece the way its parent went, in this bone's frame.
    const glm::vec3 incoming = to_glm(offsets[bone]);
    const glm::quat rest = to_glm(skeleton.rest_rotations()[bone]);
    return glm::conjugate(rest) * incoming * 0.35f;
  }
  return glm::vec3(0.0f);
}

bool is_under(const Skeleton& skeleton, uint32_t bone, uint32_t ancestor) {
  for (int32_t b = skeleton.parents()[bone]; b >= 0; b = skeleton.parents()[b])
    if (static_cast<uint32_t>(b) == ancestor) return true;
  return false;
}

float capsule_volume(const glm::vec3& size) {
  const float r = size.x, length = size.y;
  return std::numbers::pi_v<float> * r * r * (length + 4.0f / 3.0f * r);
}

constexpr float kDefaultBodyMass = 70.0f;  // kg, shared by volume when the description is silent

Error description_error(const CharacterDescription& description, const std::string& path,
                        const std::string& what) {
  const std::string file = description.source.empty() ? "character description"
                                                      : description.source;
  return Error{file + ": " + path + ": " + what, path};
}

}  // namespace

Result<std::shared_ptr<Character>> build_character(ImportedModel model,
                                                   const CharacterDescription* description) {
  const CharacterDescription defaults;
  const CharacterDescription& desc = description != nullptr ? *description : defaults;

  SkeletonSettings settings = model.skeleton;
  std::set<std::string> bone_names;
  for (const BoneSettings& bone : settings.bones) bone_names.insert(bone.name);
  if (!desc.groups.empty()) {
    std::set<std::string> known = bone_names;
    for (const BoneGroupSettings& group : desc.groups) {
      for (size_t m = 0; m < group.members.size(); ++m)
        if (known.count(group.members[m]) == 0)
          return description_error(desc, "groups." + group.name + "[" + std::to_string(m) + "]",
                                   "no bone or earlier group is named \"" + group.members[m] +
                                       "\"");
      known.insert(group.name);
    }
    settings.groups = desc.groups;
  } else if (settings.groups.empty()) {
    settings.groups = guess_bone_groups(settings.bones);
  }
  // Groups given without feet get the guessed ones (see guess_foot_groups).
  const auto has_group = [&](std::string_view name) {
    return std::any_of(settings.groups.begin(), settings.groups.end(),
                       [&](const BoneGroupSettings& group) { return group.name == name; });
  };
  if (!has_group(kFootGroups[0]) && !has_group(kFootGroups[1]))
    for (BoneGroupSettings& foot : guess_foot_groups(settings.bones))
      settings.groups.push_back(std::move(foot));
  for (const auto& [name, unused] : desc.bones)
    if (bone_names.count(name) == 0)
      return description_error(desc, "bones." + name, "the model has no bone of that name");

  auto created = settings.create();
  if (!created) {
    const std::string where = model.source.empty() ? std::string{} : model.source + ": ";
    return Error{where + created.error().message, created.error().where};
  }

  for (const char* foot : kFootGroups) {
    const BoneGroup* group = created.value()->find_group(foot);
    if (group == nullptr) continue;
    const auto& bones = group->bones;
    if (bones.size() != 2 || !is_under(*created.value(), bones[1], bones[0]))
      return description_error(desc, std::string("groups.") + foot,
                               "expected two bones, [heel joint, toe joint], the toe joint under "
                               "the heel joint");
  }

  auto character = std::make_shared<Character>();
  character->source = model.source;
  character->skeleton = created.value();
  character->rest_root_translation = model.rest_root_translation;
  const Skeleton& skeleton = *character->skeleton;

  // Shapes from the bones' extents; masses by volume unless the description gives them.
  character->bone_properties.assign(skeleton.bone_count(), BoneProperties{});
  float total_volume = 0.0f;
  for (uint32_t bone = 0; bone < skeleton.bone_count(); ++bone) {
    BoneProperties& properties = character->bone_properties[bone];
    const glm::vec3 extent = bone_extent(model, skeleton, bone);
    const float length = glm::length(extent);
    properties.limit.twist_axis = length > 1e-6f ? extent / length : glm::vec3(0, 1, 0);
    properties.shape = LIVE_SHAPE_CAPSULE;
    const float radius = std::max(0.01f, 0.18f * length);
    properties.shape_size = glm::vec3(radius, std::max(0.0f, length - 2.0f * radius), 0.0f);
    properties.shape_center = extent * 0.5f;
    total_volume += capsule_volume(properties.shape_size);
  }
  auto apply = [](const BonePropertiesOverride& given, BoneProperties& properties) {
    if (given.mass) properties.mass = *given.mass;
    if (given.stiffness) properties.stiffness = *given.stiffness;
    if (given.damping) properties.damping = *given.damping;
    if (given.limit) {
      // The twist axis comes from the skeleton unless the description names one.
      const glm::vec3 axis = properties.limit.twist_axis;
      properties.limit = *given.limit;
      if (!given.twist_axis_given) properties.limit.twist_axis = axis;
    }
  };
  for (uint32_t bone = 0; bone < skeleton.bone_count(); ++bone) {
    BoneProperties& properties = character->bone_properties[bone];
    if (!desc.defaults.mass && total_volume > 0.0f)
      properties.mass = kDefaultBodyMass * capsule_volume(properties.shape_size) / total_volume;
    apply(desc.defaults, properties);
    const auto it = desc.bones.find(skeleton.bone_name(bone));
    if (it != desc.bones.end()) apply(it->second, properties);
  }

  character->shape = std::move(model.shape);
  character->end_sites = std::move(model.end_sites);
  character->warnings = std::move(model.warnings);
  for (Clip& clip : model.clips) {
    if (Status added = character->library.add(std::move(clip)); !added) {
      const std::string where = model.source.empty() ? std::string{} : model.source + ": ";
      return Error{where + added.error().message, added.error().where};
    }
  }
  return character;
}

}  // namespace live
