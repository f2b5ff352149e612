// A character: its skeleton, its shape layer (the meshes a renderer draws), the dynamic
// properties of its bones (mass, muscles, joint limits) and its library of clips.
//
// Importers (live/io) read a file into an ImportedModel; build_character() adds the character
// description (groups, per-bone properties; read from JSON or guessed) and makes the Character.
#ifndef LIVE_HOST_CHARACTER_HPP
#define LIVE_HOST_CHARACTER_HPP

#include <live/host.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/clip.hpp"
#include "live/host/euler.hpp"
#include "live/host/math.hpp"
#include "live/host/result.hpp"
#include "live/host/skeleton.hpp"

namespace live {

// A triangle mesh of the shape layer. A skinned mesh has `joints` and `weights` per vertex
// (skeleton bone indices, weights summing to 1) and positions in the model's bind space; a rigid
// mesh moves with one bone and has positions in that bone's frame.
struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty, or one per position
  std::vector<uint32_t> indices;   // three per triangle
  std::vector<glm::u16vec4> joints;
  std::vector<glm::vec4> weights;
  int32_t rigid_bone = -1;  // the bone a rigid mesh follows; -1 for a skinned mesh
  glm::vec4 base_color{0.8f, 0.8f, 0.8f, 1.0f};

  bool skinned() const { return rigid_bone < 0; }
};

struct ShapeLayer {
  std::vector<Mesh> meshes;
  // Per skeleton bone: model bind space to the bone's frame. Empty when every mesh is rigid.
  std::vector<glm::mat4> inverse_bind_matrices;
};

// How far a joint may turn away from its rest rotation. The rotation limited is
// delta = inverse(rest) * local, in the bone's rest frame.
struct JointLimit {
  enum class Kind : uint8_t { none, swing_twist, euler };
  Kind kind = Kind::none;
  // swing_twist: delta = swing * twist, twist about `twist_axis` (towards the child joint).
  glm::vec3 twist_axis{0.0f, 1.0f, 0.0f};
  float swing_max = 3.14159265f;  // radians, the cone's half angle
  float twist_min = -3.14159265f;
  float twist_max = 3.14159265f;
  // euler: delta's angles in `order`, per axis x, y, z, radians.
  EulerOrder order = EulerOrder::XYZ;
  glm::vec3 euler_min{-3.14159265f};
  glm::vec3 euler_max{3.14159265f};
};

struct BoneProperties {
  float mass = 1.0f;        // kg
  float stiffness = 60.0f;  // muscle spring, N·m/rad
  float damping = 6.0f;     // N·m·s/rad
  JointLimit limit;
  // The bone's solid, for inertia and collisions (see live_bone_properties in live/character.h).
  live_shape shape = LIVE_SHAPE_CAPSULE;
  glm::vec3 shape_size{0.04f, 0.2f, 0.0f};
  glm::vec3 shape_center{0.0f};
};

// The JSON description beside a model (`Model.character.json` beside `Model.glb`):
//   { "groups": {"right_arm": ["RightArm", ...], "arms": ["left_arm", "right_arm"]},
//     "defaults": {"mass": 2, "stiffness": 60, "damping": 6},
//     "bones": {"RightForeArm": {"mass": 1.2,
//                                "limits": {"twist_axis": [0,1,0], "swing_deg": 150,
//                                           "twist_deg": [-90, 90]}},
//               "RightUpLeg": {"limits": {"euler_order": "XYZ", "min_deg": [-120, -40, -30],
//                                         "max_deg": [30, 40, 60]}}},
//     "bvh_scale": 0.01,
//     "idle": "Idle" }
// Every key is optional. Groups may name bones or groups defined before them. "idle" names the
// task the host keeps under every other (IdleDescription): a clip of the character's library,
// played in place by the playback MCM; null for none; or {"mcm": "...", "bones": [...],
// "params": {...}} for any MCM. Without the key, a character whose bones make the humanoid's
// limb groups (left_arm, right_arm, left_leg, right_leg) gets its library's `idle` clip, if any.
struct BonePropertiesOverride {
  std::optional<float> mass, stiffness, damping;
  std::optional<JointLimit> limit;
  bool twist_axis_given = false;  // else the limit's twist axis is the bone's own direction
};

// The task the host keeps on a character for the whole run, under every other (the idle; see
// idle.hpp): an MCM, its bones and its parameters, and nothing else the host would have to know
// about that MCM. The built-in humanoid plays its clip `idle`, else `stand`, with playback.
struct IdleDescription {
  std::string mcm = "playback";
  std::vector<std::string> bones{"all"};
  std::string params = "{}";  // the task's "params", a JSON object as in a task file
  // When not empty, the parameter `clip_param` is set, when the run starts, to the first of
  // `clips` that the character's library holds. None there: an error when `required` (the
  // description named the clip), else no idle (a default that does not apply).
  std::string clip_param;
  std::vector<std::string> clips;
  bool required = false;
  std::string source;  // where it was described ("Fox.character.json", "builtin:humanoid")
};

// The idle of playback playing the first of `clips` the library has, cyclic, in place (root_mode
// in_place: it sways where the character stands and faces, never moving it away).
IdleDescription playback_idle(std::vector<std::string> clips, bool required, std::string source);

struct CharacterDescription {
  std::string source;                     // the file, or empty for defaults
  std::vector<BoneGroupSettings> groups;  // empty: guessed from the bone names
  // For every bone, before its own entry. Without a mass, 70 kg are shared by the bones' volumes.
  BonePropertiesOverride defaults;
  std::map<std::string, BonePropertiesOverride> bones;
  std::optional<float> bvh_scale;  // metres per BVH unit; guessed from the skeleton's size
  bool idle_given = false;         // "idle" was there (null included)
  std::optional<IdleDescription> idle;
};

Result<CharacterDescription> parse_character_description(std::string_view text,
                                                         const std::string& source);

// Groups guessed from bone names in the common schemes (Mixamo `mixamorig:LeftArm`, CMU
// `lhumerus`, MakeHuman `upperarm01.L`, and plain `LeftArm` / `arm_L` / `Arm.L`): left_arm,
// right_arm, arms, left_leg, right_leg, legs, spine, head, upper_body, lower_body, and the feet
// (guess_foot_groups); only the groups that get at least one bone.
std::vector<BoneGroupSettings> guess_bone_groups(const std::vector<BoneSettings>& bones);

// The feet: groups `left_foot` and `right_foot` of two bones, [heel joint, toe joint], the toe
// joint under the heel joint (so that the group's bones, ascending, are heel then toe). What the
// motion report measures foot contacts on, and what foot planting and locomotion hold. Guessed
// per leg from the names: the heel is the first bone named foot or ankle (LeftFoot, lfoot,
// foot.L, LeftAnkle), the toe the first bone under it named toe (LeftToe, LeftToeBase, ltoes,
// toe1-1.L), else the heel's first child; a leg with neither name ends in its heel and toe
// (RiggedFigure's leg_joint_L_3 and leg_joint_L_5). Without any foot in the names (CesiumMan's
// unnamed joints), the two lowest chain ends of the rest pose are the toes and their parents the
// heels, the left one on the left of where the toes point.
std::vector<BoneGroupSettings> guess_foot_groups(const std::vector<BoneSettings>& bones);

// The names of the two foot groups.
inline constexpr const char* kFootGroups[2] = {"left_foot", "right_foot"};

// A BVH End Site: where a chain ends, kept for the shape layer and for writing BVH again.
struct EndSite {
  uint32_t bone = 0;       // the joint it ends
  glm::vec3 offset{0.0f};  // metres, in that joint's frame
};

// What an importer reads from a file, before the description is applied.
struct ImportedModel {
  std::string source;
  SkeletonSettings skeleton;              // groups empty unless the file names some
  glm::vec3 rest_root_translation{0.0f};  // where bone 0 stands at rest, model space
  ShapeLayer shape;
  std::vector<Clip> clips;
  std::vector<EndSite> end_sites;
  std::vector<std::string> warnings;  // things read but not kept, with their place
};

// A character's named clips: imported, recorded, or loaded later.
class ClipLibrary {
 public:
  size_t size() const { return clips_.size(); }
  const Clip& at(size_t index) const { return *clips_[index]; }
  const Clip* find(std::string_view name) const;
  std::vector<std::string> names() const;

  // Adds a clip; a clip of the same name is an error unless `replace`. Checks the clip.
  Status add(Clip clip, bool replace = false);
  bool remove(std::string_view name);

 private:
  // Pointers stay put when clips are added, so the views given to plugins stay valid.
  std::vector<std::unique_ptr<Clip>> clips_;
};

class Character {
 public:
  std::string name;
  std::string source;  // the model file, or "builtin:humanoid"
  std::shared_ptr<const Skeleton> skeleton;
  glm::vec3 rest_root_translation{0.0f};
  ShapeLayer shape;
  // One continuous skinned mesh of the whole figure, for viewers and exports, or null. Its
  // positions are in the bind space of the shape layer's inverse bind matrices (the rest pose,
  // rest_world_matrices(), when it has none). The shape layer stays the solids dynamics sees.
  // Shared: every character of a model uses the same.
  std::shared_ptr<const Mesh> body;
  std::vector<BoneProperties> bone_properties;  // per bone
  std::vector<EndSite> end_sites;
  ClipLibrary library;
  std::vector<std::string> warnings;
  // The task the host keeps under every other for the whole run, or none.
  std::optional<IdleDescription> idle;

  // The bones' world matrices at rest (bone frame to model space), parent first.
  std::vector<glm::mat4> rest_world_matrices() const;
};

// Builds a character from an import and an optional description (defaults and guessed groups
// without one). Errors name the description's file and place (`bones.RightArm.mass`).
Result<std::shared_ptr<Character>> build_character(ImportedModel model,
                                                   const CharacterDescription* description);

}  // namespace live

#endif  // LIVE_HOST_CHARACTER_HPP
