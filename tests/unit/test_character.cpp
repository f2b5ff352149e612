// Characters: the JSON description (every key, and one message per defect naming the file and
// the JSON path), build_character with and without one, bone groups guessed from the naming
// schemes of real files, the clip library, and the built-in humanoid's shape and muscle layers.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "live/host/character.hpp"
#include "live/host/files.hpp"
#include "live/host/forward_kinematics.hpp"
#include "live/host/humanoid.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;

std::filesystem::path characters_dir() {
  return test::data_dir() / "characters";
}

// A description file of tests/data/characters, parsed with its file name as the source.
Result<CharacterDescription> parse_file(const std::string& name) {
  auto text = read_text_file(characters_dir() / name);
  EXPECT_TRUE(text) << text.error().message;
  if (!text) return Error{"unreadable"};
  return parse_character_description(text.value(), name);
}

// The message of a refused description; checks it names `source` and `path`, and that the
// error's `where` is the path.
void expect_refusal(const Result<CharacterDescription>& parsed, const std::string& source,
                    const std::string& path, const std::string& what) {
  ASSERT_FALSE(parsed) << "accepted; expected a refusal at " << path;
  const Error& error = parsed.error();
  EXPECT_NE(error.message.find(source + ": "), std::string::npos) << error.message;
  EXPECT_NE(error.message.find(path + ": "), std::string::npos) << error.message;
  EXPECT_NE(error.message.find(what), std::string::npos) << error.message;
  EXPECT_EQ(error.where, path) << error.message;
}

// ---------------------------------------------------------------------------------------------
// parse_character_description

TEST(CharacterDescription, ReadsEveryKey) {
  auto parsed = parse_file("humanoid.character.json");
  ASSERT_TRUE(parsed) << parsed.error().message;
  const CharacterDescription& d = parsed.value();
  EXPECT_EQ(d.source, "humanoid.character.json");
  // Groups come out ordered so that each follows the groups it names ("reach" names
  // "right_hand_chain"), whatever the JSON order.
  ASSERT_EQ(d.groups.size(), 3u);
  std::map<std::string, size_t> order;
  for (size_t g = 0; g < d.groups.size(); ++g)
    order[d.groups[g].name] = g;
  ASSERT_EQ(order.count("reach"), 1u);
  ASSERT_EQ(order.count("right_hand_chain"), 1u);
  ASSERT_EQ(order.count("left_leg"), 1u);
  EXPECT_LT(order["right_hand_chain"], order["reach"]);
  EXPECT_EQ(d.groups[order["reach"]].members,
            (std::vector<std::string>{"right_hand_chain", "RightArm", "Chest"}));
  EXPECT_EQ(d.groups[order["left_leg"]].members,
            (std::vector<std::string>{"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToe"}));

  EXPECT_FALSE(d.defaults.mass);
  EXPECT_FLOAT_EQ(d.defaults.stiffness.value(), 50.0f);
  EXPECT_FLOAT_EQ(d.defaults.damping.value(), 5.0f);
  EXPECT_FALSE(d.defaults.limit);

  ASSERT_EQ(d.bones.size(), 3u);
  const BonePropertiesOverride& fore = d.bones.at("RightForeArm");
  EXPECT_FLOAT_EQ(fore.mass.value(), 1.2f);
  EXPECT_FALSE(fore.stiffness);
  ASSERT_TRUE(fore.limit);
  EXPECT_EQ(fore.limit->kind, JointLimit::Kind::swing_twist);
  EXPECT_TRUE(fore.twist_axis_given);
  EXPECT_FLOAT_EQ(fore.limit->twist_axis.x, 0.0f);
  EXPECT_FLOAT_EQ(fore.limit->twist_axis.y, 1.0f);  // [0, 2, 0] normalised
  EXPECT_NEAR(fore.limit->swing_max, 150 * kDeg, 1e-6);
  EXPECT_NEAR(fore.limit->twist_min, -90 * kDeg, 1e-6);
  EXPECT_NEAR(fore.limit->twist_max, 90 * kDeg, 1e-6);

  const BonePropertiesOverride& thigh = d.bones.at("RightUpLeg");
  EXPECT_FALSE(thigh.mass);
  EXPECT_FLOAT_EQ(thigh.stiffness.value(), 80.0f);
  EXPECT_FLOAT_EQ(thigh.damping.value(), 8.0f);
  ASSERT_TRUE(thigh.limit);
  EXPECT_FALSE(thigh.twist_axis_given);
  EXPECT_EQ(thigh.limit->kind, JointLimit::Kind::euler);
  EXPECT_EQ(thigh.limit->order, EulerOrder::ZYX);
  EXPECT_NEAR(thigh.limit->euler_min.x, -120 * kDeg, 1e-6);
  EXPECT_NEAR(thigh.limit->euler_min.y, -40 * kDeg, 1e-6);
  EXPECT_NEAR(thigh.limit->euler_min.z, -30 * kDeg, 1e-6);
  EXPECT_NEAR(thigh.limit->euler_max.x, 30 * kDeg, 1e-6);
  EXPECT_NEAR(thigh.limit->euler_max.y, 40 * kDeg, 1e-6);
  EXPECT_NEAR(thigh.limit->euler_max.z, 60 * kDeg, 1e-6);

  // Only a swing given: the twist keeps its full default range.
  const BonePropertiesOverride& head = d.bones.at("Head");
  ASSERT_TRUE(head.limit);
  EXPECT_EQ(head.limit->kind, JointLimit::Kind::swing_twist);
  EXPECT_NEAR(head.limit->swing_max, 45 * kDeg, 1e-6);
  EXPECT_FLOAT_EQ(head.limit->twist_min, JointLimit{}.twist_min);
  EXPECT_FLOAT_EQ(head.limit->twist_max, JointLimit{}.twist_max);

  ASSERT_TRUE(d.bvh_scale);
  EXPECT_FLOAT_EQ(*d.bvh_scale, 0.01f);
}

TEST(CharacterDescription, AnEmptyObjectIsAllDefaults) {
  auto parsed = parse_character_description("{}", "empty.json");
  ASSERT_TRUE(parsed) << parsed.error().message;
  EXPECT_TRUE(parsed.value().groups.empty());
  EXPECT_TRUE(parsed.value().bones.empty());
  EXPECT_FALSE(parsed.value().bvh_scale);
}

TEST(CharacterDescription, RefusesAnUnknownKey) {
  expect_refusal(parse_file("bad_unknown_key.character.json"), "bad_unknown_key.character.json",
                 "bones.Head.mas", "unknown key");
  expect_refusal(parse_character_description(R"({"group": {}})", "d.json"), "d.json", "group",
                 "unknown key");
  expect_refusal(
      parse_character_description(R"({"bones": {"Head": {"limits": {"swing": 3}}}})", "d.json"),
      "d.json", "bones.Head.limits.swing", "unknown key");
}

TEST(CharacterDescription, RefusesAWrongType) {
  expect_refusal(parse_file("bad_wrong_type.character.json"), "bad_wrong_type.character.json",
                 "defaults.stiffness", "expected a number, found \"high\"");
  expect_refusal(parse_character_description(R"({"groups": []})", "d.json"), "d.json", "groups",
                 "expected an object");
  expect_refusal(parse_character_description(R"({"bones": {"Head": 3}})", "d.json"), "d.json",
                 "bones.Head", "expected an object, found 3");
  expect_refusal(parse_character_description(R"({"groups": {"g": ["Head", 7]}})", "d.json"),
                 "d.json", "groups.g[1]", "expected a text, found 7");
  expect_refusal(parse_character_description(R"({"groups": {"g": []}})", "d.json"), "d.json",
                 "groups.g", "non-empty array");
  expect_refusal(
      parse_character_description(
          R"({"bones": {"Head": {"limits": {"twist_axis": [0, 1], "swing_deg": 9}}}})", "d.json"),
      "d.json", "bones.Head.limits.twist_axis", "an array of 3 numbers");
}

TEST(CharacterDescription, RefusesANumberOutOfRange) {
  expect_refusal(parse_file("bad_mass_range.character.json"), "bad_mass_range.character.json",
                 "bones.LeftArm.mass", "expected a number in [");
  expect_refusal(parse_character_description(R"({"defaults": {"mass": 0}})", "d.json"), "d.json",
                 "defaults.mass", "found 0");
  expect_refusal(parse_character_description(R"({"bvh_scale": 0})", "d.json"), "d.json",
                 "bvh_scale", "expected a number in [");
  expect_refusal(parse_character_description(
                     R"({"bones": {"Head": {"limits": {"swing_deg": 181}}}})", "d.json"),
                 "d.json", "bones.Head.limits.swing_deg", "found 181");
  expect_refusal(
      parse_character_description(
          R"({"bones": {"Head": {"limits": {"twist_axis": [0, 0, 0], "swing_deg": 9}}}})",
          "d.json"),
      "d.json", "bones.Head.limits.twist_axis", "non-zero");
}

TEST(CharacterDescription, RefusesATwistMinAboveItsMax) {
  expect_refusal(parse_file("bad_twist_order.character.json"), "bad_twist_order.character.json",
                 "bones.LeftArm.limits.twist_deg", "min <= max");
  expect_refusal(
      parse_character_description(
          R"({"bones": {"Leg": {"limits": {"min_deg": [0, 9, 0], "max_deg": [1, 1, 1]}}}})",
          "d.json"),
      "d.json", "bones.Leg.limits.min_deg", "min <= max on axis y");
}

TEST(CharacterDescription, RefusesSwingTwistAndEulerKeysTogether) {
  expect_refusal(parse_file("bad_mixed_limits.character.json"), "bad_mixed_limits.character.json",
                 "bones.LeftArm.limits", "either swing_deg/twist_deg or euler_order");
  expect_refusal(parse_character_description(R"({"bones": {"Leg": {"limits": {}}}})", "d.json"),
                 "d.json", "bones.Leg.limits", "expected swing_deg and twist_deg");
  expect_refusal(parse_character_description(
                     R"({"bones": {"Leg": {"limits": {"min_deg": [0, 0, 0]}}}})", "d.json"),
                 "d.json", "bones.Leg.limits", "expected max_deg");
}

TEST(CharacterDescription, RefusesGroupsThatNameEachOtherInACircle) {
  expect_refusal(parse_file("bad_group_cycle.character.json"), "bad_group_cycle.character.json",
                 "groups.arms", "circle");
  expect_refusal(parse_character_description(R"({"groups": {"g": ["g"]}})", "d.json"), "d.json",
                 "groups.g", "circle");
}

TEST(CharacterDescription, RefusesAnUnknownEulerOrder) {
  expect_refusal(parse_file("bad_euler_order.character.json"), "bad_euler_order.character.json",
                 "bones.LeftLeg.limits.euler_order",
                 "expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, found \"XYX\"");
}

TEST(CharacterDescription, MalformedJsonNamesTheLineAndColumn) {
  auto parsed = parse_character_description("{\n  \"bones\": {,}\n}", "broken.json");
  ASSERT_FALSE(parsed);
  EXPECT_NE(parsed.error().message.find("broken.json:2:"), std::string::npos)
      << parsed.error().message;
  auto array = parse_character_description("[1, 2]", "array.json");
  ASSERT_FALSE(array);
  EXPECT_NE(array.error().message.find("array.json: expected an object"), std::string::npos)
      << array.error().message;
}

// ---------------------------------------------------------------------------------------------
// build_character

// The built-in humanoid's bones as an importer would give them: no groups.
ImportedModel humanoid_model() {
  ImportedModel model;
  model.source = "humanoid.glb";
  model.skeleton = humanoid_settings();
  model.skeleton.groups.clear();
  model.rest_root_translation = kHumanoidRootHeight;
  return model;
}

std::vector<std::string> group_bone_names(const Skeleton& skeleton, const std::string& group) {
  std::vector<std::string> names;
  const BoneGroup* found = skeleton.find_group(group);
  if (found == nullptr) return {"<no group " + group + ">"};
  for (uint32_t bone : found->bones)
    names.push_back(skeleton.bone_name(bone));
  return names;
}

uint32_t bone_index(const Character& character, const char* name) {
  const auto bone = character.skeleton->find_bone(name);
  EXPECT_TRUE(bone) << name;
  return bone.value_or(0);
}

float capsule_volume(const glm::vec3& size) {
  // A cylinder of radius r and length h, and a sphere of radius r from its two caps.
  const double r = size.x, h = size.y;
  return static_cast<float>(std::numbers::pi * r * r * h +
                            4.0 / 3.0 * std::numbers::pi * r * r * r);
}

TEST(BuildCharacter, AppliesTheDescriptionsGroupsAndOverrides) {
  auto description = parse_file("humanoid.character.json");
  ASSERT_TRUE(description) << description.error().message;
  auto built = build_character(humanoid_model(), &description.value());
  ASSERT_TRUE(built) << built.error().message;
  const Character& c = *built.value();
  const Skeleton& skeleton = *c.skeleton;
  EXPECT_EQ(c.source, "humanoid.glb");
  EXPECT_EQ(group_bone_names(skeleton, "reach"),
            (std::vector<std::string>{"Chest", "RightArm", "RightForeArm", "RightHand"}));
  EXPECT_EQ(group_bone_names(skeleton, "right_hand_chain"),
            (std::vector<std::string>{"RightForeArm", "RightHand"}));
  // The description's groups replace the guessed ones.
  EXPECT_EQ(skeleton.find_group("right_arm"), nullptr);
  ASSERT_EQ(c.bone_properties.size(), skeleton.bone_count());

  const BoneProperties& fore = c.bone_properties[bone_index(c, "RightForeArm")];
  EXPECT_FLOAT_EQ(fore.mass, 1.2f);
  EXPECT_FLOAT_EQ(fore.stiffness, 50.0f);  // from the defaults
  EXPECT_FLOAT_EQ(fore.damping, 5.0f);
  EXPECT_EQ(fore.limit.kind, JointLimit::Kind::swing_twist);
  EXPECT_NEAR(fore.limit.swing_max, 150 * kDeg, 1e-6);
  EXPECT_FLOAT_EQ(fore.limit.twist_axis.y, 1.0f);  // the description's own axis

  const BoneProperties& thigh = c.bone_properties[bone_index(c, "RightUpLeg")];
  EXPECT_FLOAT_EQ(thigh.stiffness, 80.0f);
  EXPECT_FLOAT_EQ(thigh.damping, 8.0f);
  EXPECT_EQ(thigh.limit.kind, JointLimit::Kind::euler);
  EXPECT_EQ(thigh.limit.order, EulerOrder::ZYX);
  EXPECT_NEAR(thigh.limit.euler_max.z, 60 * kDeg, 1e-6);
  // No axis in the description: the bone's own direction, towards RightLeg at (0, -0.42, 0).
  EXPECT_NEAR(thigh.limit.twist_axis.x, 0.0f, 1e-6);
  EXPECT_NEAR(thigh.limit.twist_axis.y, -1.0f, 1e-6);
  EXPECT_NEAR(thigh.limit.twist_axis.z, 0.0f, 1e-6);

  const BoneProperties& spine = c.bone_properties[bone_index(c, "Spine")];
  EXPECT_FLOAT_EQ(spine.stiffness, 50.0f);
  EXPECT_EQ(spine.limit.kind, JointLimit::Kind::none);
}

TEST(BuildCharacter, SharesSeventyKilogramsByVolumeWhenNoMassIsGiven) {
  auto built = build_character(humanoid_model(), nullptr);
  ASSERT_TRUE(built) << built.error().message;
  const Character& c = *built.value();
  double total_mass = 0.0, total_volume = 0.0;
  for (const BoneProperties& p : c.bone_properties) {
    EXPECT_EQ(p.shape, LIVE_SHAPE_CAPSULE);
    EXPECT_GT(p.mass, 0.0f);
    total_mass += p.mass;
    total_volume += capsule_volume(p.shape_size);
  }
  EXPECT_NEAR(total_mass, 70.0, 1e-3);
  for (const BoneProperties& p : c.bone_properties)
    EXPECT_NEAR(p.mass, 70.0 * capsule_volume(p.shape_size) / total_volume, 1e-3);
  // A longer bone of the same proportions weighs more: the thigh (0.42 m) than the shin's foot.
  EXPECT_GT(c.bone_properties[bone_index(c, "LeftUpLeg")].mass,
            c.bone_properties[bone_index(c, "LeftFoot")].mass);
  // Each capsule lies along its bone, towards the child joint: the forearm's towards the hand.
  const BoneProperties& fore = c.bone_properties[bone_index(c, "LeftForeArm")];
  EXPECT_NEAR(fore.limit.twist_axis.x, 1.0f, 1e-6);
  EXPECT_NEAR(fore.shape_center.x, 0.125f, 1e-6);  // half of LeftHand's offset 0.25
}

TEST(BuildCharacter, AMassInTheDefaultsGoesToEveryBoneUnlessItHasItsOwn) {
  auto description = parse_character_description(
      R"({"defaults": {"mass": 2}, "bones": {"Head": {"mass": 4.5}}})", "d.json");
  ASSERT_TRUE(description) << description.error().message;
  auto built = build_character(humanoid_model(), &description.value());
  ASSERT_TRUE(built) << built.error().message;
  const Character& c = *built.value();
  for (uint32_t bone = 0; bone < c.skeleton->bone_count(); ++bone)
    EXPECT_FLOAT_EQ(c.bone_properties[bone].mass,
                    c.skeleton->bone_name(bone) == "Head" ? 4.5f : 2.0f)
        << c.skeleton->bone_name(bone);
}

TEST(BuildCharacter, RefusesAnUnknownBoneInBones) {
  auto description =
      parse_character_description(R"({"bones": {"Tail": {"mass": 1}}})", "fox.character.json");
  ASSERT_TRUE(description) << description.error().message;
  auto built = build_character(humanoid_model(), &description.value());
  ASSERT_FALSE(built);
  EXPECT_EQ(built.error().where, "bones.Tail");
  EXPECT_NE(built.error().message.find("fox.character.json: bones.Tail: "), std::string::npos)
      << built.error().message;
}

TEST(BuildCharacter, RefusesAGroupNamingAnUnknownMember) {
  auto description = parse_character_description(R"({"groups": {"arm": ["LeftArm", "LeftWing"]}})",
                                                 "fox.character.json");
  ASSERT_TRUE(description) << description.error().message;
  auto built = build_character(humanoid_model(), &description.value());
  ASSERT_FALSE(built);
  EXPECT_EQ(built.error().where, "groups.arm[1]");
  EXPECT_NE(built.error().message.find("fox.character.json: groups.arm[1]: "), std::string::npos)
      << built.error().message;
  EXPECT_NE(built.error().message.find("LeftWing"), std::string::npos) << built.error().message;
}

TEST(BuildCharacter, GuessesGroupsWithoutADescriptionAndKeepsTheModelsOwn) {
  auto built = build_character(humanoid_model(), nullptr);
  ASSERT_TRUE(built) << built.error().message;
  const Skeleton& s = *built.value()->skeleton;
  EXPECT_EQ(group_bone_names(s, "left_arm"),
            (std::vector<std::string>{"LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"}));
  EXPECT_EQ(group_bone_names(s, "right_leg"),
            (std::vector<std::string>{"RightUpLeg", "RightLeg", "RightFoot", "RightToe"}));
  EXPECT_EQ(group_bone_names(s, "spine"), (std::vector<std::string>{"Spine", "Chest"}));
  EXPECT_EQ(group_bone_names(s, "head"), (std::vector<std::string>{"Neck", "Head"}));
  EXPECT_EQ(group_bone_names(s, "lower_body").front(), "Hips");
  EXPECT_EQ(group_bone_names(s, "all").size(), 21u);

  ImportedModel model = humanoid_model();
  model.skeleton.groups = {{"mine", {"Head", "Neck"}}};
  auto kept = build_character(std::move(model), nullptr);
  ASSERT_TRUE(kept) << kept.error().message;
  EXPECT_EQ(group_bone_names(*kept.value()->skeleton, "mine"),
            (std::vector<std::string>{"Neck", "Head"}));
  EXPECT_EQ(kept.value()->skeleton->find_group("left_arm"), nullptr);
}

TEST(BuildCharacter, PutsTheModelsClipsInTheLibraryAndRefusesABadOne) {
  ImportedModel model = humanoid_model();
  Clip clip;
  clip.name = "nod";
  clip.bone_names = {"Head"};
  Track track;
  track.times = {0.0f, 1.0f};
  track.values = {0, 0, 0, 1, 0.2588190f, 0, 0, 0.9659258f};
  clip.tracks.push_back(track);
  model.clips.push_back(clip);
  auto built = build_character(model, nullptr);
  ASSERT_TRUE(built) << built.error().message;
  ASSERT_EQ(built.value()->library.size(), 1u);
  EXPECT_EQ(built.value()->library.at(0).name, "nod");

  model.clips[0].tracks[0].times = {1.0f, 0.5f};
  auto refused = build_character(model, nullptr);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("humanoid.glb: "), std::string::npos)
      << refused.error().message;
  EXPECT_EQ(refused.error().where, "tracks[0]");
}

TEST(BuildCharacter, GuessesTheFeetWhenTheDescriptionsGroupsHaveNone) {
  // humanoid.character.json has groups, but no feet: the guessed ones are added.
  auto description = parse_file("humanoid.character.json");
  ASSERT_TRUE(description) << description.error().message;
  auto built = build_character(humanoid_model(), &description.value());
  ASSERT_TRUE(built) << built.error().message;
  const Skeleton& s = *built.value()->skeleton;
  EXPECT_EQ(group_bone_names(s, "left_foot"), (std::vector<std::string>{"LeftFoot", "LeftToe"}));
  EXPECT_EQ(group_bone_names(s, "right_foot"), (std::vector<std::string>{"RightFoot", "RightToe"}));
  EXPECT_EQ(s.find_group("right_arm"), nullptr) << "only the feet are guessed";
}

TEST(BuildCharacter, KeepsTheDescriptionsFeet) {
  // A description may say which joints are a foot's heel and toe, in either order.
  auto description = parse_character_description(
      R"({"groups": {"left_foot": ["LeftToe", "LeftLeg"], "right_foot": ["RightLeg", "RightToe"]}})",
      "d.json");
  ASSERT_TRUE(description) << description.error().message;
  auto built = build_character(humanoid_model(), &description.value());
  ASSERT_TRUE(built) << built.error().message;
  const Skeleton& s = *built.value()->skeleton;
  EXPECT_EQ(group_bone_names(s, "left_foot"), (std::vector<std::string>{"LeftLeg", "LeftToe"}));
  EXPECT_EQ(group_bone_names(s, "right_foot"), (std::vector<std::string>{"RightLeg", "RightToe"}));
}

TEST(BuildCharacter, RefusesAFootThatIsNotAHeelAndAToeUnderIt) {
  for (const char* groups : {R"({"groups": {"left_foot": ["LeftLeg", "LeftFoot", "LeftToe"]}})",
                             R"({"groups": {"left_foot": ["LeftToe"]}})",
                             R"({"groups": {"left_foot": ["LeftFoot", "RightToe"]}})"}) {
    auto description = parse_character_description(groups, "feet.character.json");
    ASSERT_TRUE(description) << description.error().message;
    auto built = build_character(humanoid_model(), &description.value());
    ASSERT_FALSE(built) << groups;
    EXPECT_EQ(built.error().where, "groups.left_foot");
    EXPECT_NE(built.error().message.find("feet.character.json: groups.left_foot: expected two "
                                         "bones, [heel joint, toe joint], the toe joint under the "
                                         "heel joint"),
              std::string::npos)
        << built.error().message;
  }
}

TEST(Humanoid, FeetAreTheFootAndToeJoints) {
  const auto humanoid = builtin_humanoid();
  EXPECT_EQ(group_bone_names(*humanoid, "left_foot"),
            (std::vector<std::string>{"LeftFoot", "LeftToe"}));
  EXPECT_EQ(group_bone_names(*humanoid, "right_foot"),
            (std::vector<std::string>{"RightFoot", "RightToe"}));
}

// ---------------------------------------------------------------------------------------------
// guess_bone_groups on the naming schemes of real files

std::vector<BoneSettings> bones_named(const std::vector<std::string>& names) {
  std::vector<BoneSettings> bones;
  for (const std::string& name : names)
    bones.push_back(BoneSettings{name, "", {}, {}});
  return bones;
}

// The joint names of a BVH file, in file order (ROOT and JOINT lines).
std::vector<std::string> bvh_joint_names(const std::string& file) {
  std::ifstream in(test::data_dir() / "bvh" / file);
  EXPECT_TRUE(in) << file;
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword, name;
    words >> keyword >> name;
    if (keyword == "MOTION") break;
    if (keyword == "ROOT" || keyword == "JOINT") names.push_back(name);
  }
  return names;
}

using Groups = std::map<std::string, std::vector<std::string>>;

Groups guess(const std::vector<std::string>& names) {
  Groups groups;
  for (const BoneGroupSettings& g : guess_bone_groups(bones_named(names)))
    groups[g.name] = g.members;
  return groups;
}

std::vector<std::string> prefixed(const std::string& prefix, std::vector<std::string> names) {
  for (std::string& name : names)
    name = prefix + name;
  return names;
}

TEST(GuessBoneGroups, CmuWalkFile) {
  // tests/data/bvh/cmu_131_01_walk.bvh names its joints the way the cgspeed conversion of the
  // CMU database does: LHipJoint, LeftHip, ... lhand, LFingers, LThumb.
  const auto names = bvh_joint_names("cmu_131_01_walk.bvh");
  ASSERT_EQ(names.size(), 31u);
  Groups g = guess(names);
  EXPECT_EQ(g["left_arm"], (std::vector<std::string>{"LeftCollar", "LeftShoulder", "LeftElbow",
                                                     "LeftWrist", "lhand", "LFingers", "LThumb"}));
  EXPECT_EQ(g["right_arm"],
            (std::vector<std::string>{"RightCollar", "RightShoulder", "RightElbow", "RightWrist",
                                      "rhand", "RFingers", "RThumb"}));
  EXPECT_EQ(g["left_leg"],
            (std::vector<std::string>{"LHipJoint", "LeftHip", "LeftKnee", "LeftAnkle", "LeftToe"}));
  EXPECT_EQ(g["right_leg"], (std::vector<std::string>{"RHipJoint", "RightHip", "RightKnee",
                                                      "RightAnkle", "RightToe"}));
  EXPECT_EQ(g["spine"], (std::vector<std::string>{"lowerback", "Chest", "Chest2"}));
  EXPECT_EQ(g["head"], (std::vector<std::string>{"lowerneck", "Neck", "Head"}));
  EXPECT_EQ(g["arms"], (std::vector<std::string>{"left_arm", "right_arm"}));
  EXPECT_EQ(g["legs"], (std::vector<std::string>{"left_leg", "right_leg"}));
  EXPECT_EQ(g["upper_body"], (std::vector<std::string>{"spine", "head", "arms"}));
  EXPECT_EQ(g["lower_body"], (std::vector<std::string>{"Hips", "legs"}));
}

// A BVH file's joints with their parents and offsets (file units), in file order.
std::vector<BoneSettings> bvh_bones(const std::string& file) {
  std::ifstream in(test::data_dir() / "bvh" / file);
  EXPECT_TRUE(in) << file;
  std::vector<BoneSettings> bones;
  std::vector<std::string> open;  // the joints whose braces are open, outermost first
  std::string pending;            // a joint named, its brace not yet open
  bool in_end_site = false;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword, name;
    words >> keyword;
    if (keyword == "MOTION") break;
    if (keyword == "ROOT" || keyword == "JOINT") {
      words >> name;
      bones.push_back(BoneSettings{name, open.empty() ? "" : open.back(), {}, {}});
      pending = name;
    } else if (keyword == "End") {
      in_end_site = true;
      pending = "<end>";
    } else if (keyword == "OFFSET" && !in_end_site) {
      words >> bones.back().offset.x >> bones.back().offset.y >> bones.back().offset.z;
    } else if (keyword == "{") {
      open.push_back(pending);
    } else if (keyword == "}") {
      if (!open.empty() && open.back() == "<end>") in_end_site = false;
      if (!open.empty()) open.pop_back();
    }
  }
  return bones;
}

using Feet = std::map<std::string, std::vector<std::string>>;

Feet feet_of(const std::vector<BoneSettings>& bones) {
  Feet feet;
  for (const BoneGroupSettings& g : guess_foot_groups(bones))
    feet[g.name] = g.members;
  return feet;
}

TEST(GuessFootGroups, RealBvhFiles) {
  // The heel and toe joints of each file, read from its hierarchy.
  const std::map<std::string, Feet> expected = {
      {"cmu_131_01_walk.bvh",
       {{"left_foot", {"LeftAnkle", "LeftToe"}}, {"right_foot", {"RightAnkle", "RightToe"}}}},
      {"makehuman_walk1.bvh",
       {{"left_foot", {"Foot_L", "Toe_L"}}, {"right_foot", {"Foot_R", "Toe_R"}}}},
      {"animdrawings_zombie.bvh",
       {{"left_foot", {"LeftFoot", "LeftToeBase"}}, {"right_foot", {"RightFoot", "RightToeBase"}}}},
      {"animdrawings_wave_hello.bvh",
       {{"left_foot", {"LeftFoot", "LeftToeBase"}}, {"right_foot", {"RightFoot", "RightToeBase"}}}},
      // Its feet end the legs: no toe joint, so no foot group.
      {"wspr_milad.bvh", {}},
  };
  for (const auto& [file, feet] : expected) {
    const std::vector<BoneSettings> bones = bvh_bones(file);
    ASSERT_GT(bones.size(), 20u) << file;
    EXPECT_EQ(feet_of(bones), feet) << file;
    // guess_bone_groups gives the same feet beside the other groups.
    Feet from_all;
    for (const BoneGroupSettings& g : guess_bone_groups(bones))
      if (g.name == "left_foot" || g.name == "right_foot") from_all[g.name] = g.members;
    EXPECT_EQ(from_all, feet) << file;
  }
}

TEST(GuessFootGroups, MixamoTakesTheToeBaseBeforeTheToeEnd) {
  std::vector<BoneSettings> bones = {{"mixamorig:Hips", "", {}, {}}};
  for (const std::string side : {"Left", "Right"}) {
    std::string parent = "mixamorig:Hips";
    for (const char* part : {"UpLeg", "Leg", "Foot", "ToeBase", "Toe_End"}) {
      const std::string name = "mixamorig:" + side + part;
      bones.push_back({name, parent, {0, -0.1f, 0}, {}});
      parent = name;
    }
  }
  EXPECT_EQ(feet_of(bones),
            (Feet{{"left_foot", {"mixamorig:LeftFoot", "mixamorig:LeftToeBase"}},
                  {"right_foot", {"mixamorig:RightFoot", "mixamorig:RightToeBase"}}}));
}

TEST(GuessFootGroups, AFootWithoutAToeNameTakesItsFirstChild) {
  // The Fox's paws: b_LeftFoot01_017 then b_LeftFoot02_018.
  std::vector<BoneSettings> bones = {{"b_Hip_01", "", {}, {}},
                                     {"b_LeftLeg01_015", "b_Hip_01", {}, {}},
                                     {"b_LeftLeg02_016", "b_LeftLeg01_015", {}, {}},
                                     {"b_LeftFoot01_017", "b_LeftLeg02_016", {}, {}},
                                     {"b_LeftFoot02_018", "b_LeftFoot01_017", {}, {}}};
  EXPECT_EQ(feet_of(bones), (Feet{{"left_foot", {"b_LeftFoot01_017", "b_LeftFoot02_018"}}}));
}

TEST(GuessFootGroups, ALegWithoutFootNamesEndsInItsHeelAndToe) {
  // RiggedFigure's legs: leg_joint_L_1 (hip), _2 (knee), _3 (ankle), _5 (toe).
  std::vector<BoneSettings> bones = {{"torso_joint_1", "", {}, {}}};
  for (const std::string side : {"L", "R"}) {
    std::string parent = "torso_joint_1";
    for (const char* n : {"1", "2", "3", "5"}) {
      const std::string name = "leg_joint_" + side + "_" + n;
      bones.push_back({name, parent, {}, {}});
      parent = name;
    }
  }
  EXPECT_EQ(feet_of(bones), (Feet{{"left_foot", {"leg_joint_L_3", "leg_joint_L_5"}},
                                  {"right_foot", {"leg_joint_R_3", "leg_joint_R_5"}}}));
}

TEST(GuessFootGroups, UnnamedJointsTakeTheTwoLowestChainEndsOfTheRestPose) {
  // The humanoid's bones renamed j0, j1, ...: its toes are the two lowest ends, LeftToe (+X,
  // the left of a character whose toes point to +Z) first.
  SkeletonSettings humanoid = humanoid_settings();
  std::map<std::string, std::string> renamed;
  for (size_t b = 0; b < humanoid.bones.size(); ++b)
    renamed[humanoid.bones[b].name] = std::string("j").append(std::to_string(b));
  for (BoneSettings& bone : humanoid.bones) {
    bone.name = renamed[bone.name];
    if (!bone.parent.empty()) bone.parent = renamed[bone.parent];
  }
  EXPECT_EQ(feet_of(humanoid.bones),
            (Feet{{"left_foot", {renamed["LeftFoot"], renamed["LeftToe"]}},
                  {"right_foot", {renamed["RightFoot"], renamed["RightToe"]}}}));
  // Turned to face +X, its left is -Z: the same joints, found by where the toes point.
  humanoid.bones[0].rest_rotation =
      glm::angleAxis(std::numbers::pi_v<float> / 2, glm::vec3(0, 1, 0));
  EXPECT_EQ(feet_of(humanoid.bones),
            (Feet{{"left_foot", {renamed["LeftFoot"], renamed["LeftToe"]}},
                  {"right_foot", {renamed["RightFoot"], renamed["RightToe"]}}}));
  // Arms hanging as low as the feet leave no two lowest ends to choose: no guess.
  for (BoneSettings& bone : humanoid.bones)
    if (bone.name == renamed["LeftHand"] || bone.name == renamed["RightHand"])
      bone.offset = {0.0f, -1.5f, 0.0f};
  EXPECT_EQ(feet_of(humanoid.bones), Feet{});
}

TEST(GuessBoneGroups, CmuAsfNames) {
  // The names of the CMU database's own ASF skeleton.
  Groups g =
      guess({"root",      "lhipjoint", "lfemur", "ltibia",    "lfoot",     "ltoes",     "rhipjoint",
             "rfemur",    "rtibia",    "rfoot",  "rtoes",     "lowerback", "upperback", "thorax",
             "lowerneck", "upperneck", "head",   "lclavicle", "lhumerus",  "lradius",   "lwrist",
             "lhand",     "lfingers",  "lthumb", "rclavicle", "rhumerus",  "rradius",   "rwrist",
             "rhand",     "rfingers",  "rthumb"});
  EXPECT_EQ(g["left_arm"], (std::vector<std::string>{"lclavicle", "lhumerus", "lradius", "lwrist",
                                                     "lhand", "lfingers", "lthumb"}));
  EXPECT_EQ(g["right_arm"], (std::vector<std::string>{"rclavicle", "rhumerus", "rradius", "rwrist",
                                                      "rhand", "rfingers", "rthumb"}));
  EXPECT_EQ(g["left_leg"],
            (std::vector<std::string>{"lhipjoint", "lfemur", "ltibia", "lfoot", "ltoes"}));
  EXPECT_EQ(g["right_leg"],
            (std::vector<std::string>{"rhipjoint", "rfemur", "rtibia", "rfoot", "rtoes"}));
  EXPECT_EQ(g["spine"], (std::vector<std::string>{"lowerback", "upperback", "thorax"}));
  EXPECT_EQ(g["head"], (std::vector<std::string>{"lowerneck", "upperneck", "head"}));
  EXPECT_EQ(g["lower_body"], (std::vector<std::string>{"root", "legs"}));
}

TEST(GuessBoneGroups, MakeHumanWalkFile) {
  // tests/data/bvh/makehuman_walk1.bvh: MakeHuman's older rig, with _L / _R suffixes and
  // "__" helper joints.
  const auto names = bvh_joint_names("makehuman_walk1.bvh");
  ASSERT_EQ(names.size(), 75u);  // 75 ROOT and JOINT lines
  Groups g = guess(names);
  const std::vector<std::string> left_arm = {
      "__Clavicle_L", "Clavicle_L", "UpArm_L",    "LoArm_L",    "Hand_L",    "__Thumb1_L",
      "Thumb1_L",     "Thumb2_L",   "Thumb3_L",   "__Index1_L", "Index1_L",  "Index2_L",
      "Index3_L",     "Middle1_L",  "Middle2_L",  "Middle3_L",  "__Ring1_L", "Ring1_L",
      "Ring2_L",      "Ring3_L",    "__Pinky1_L", "Pinky1_L",   "Pinky2_L",  "Pinky3_L"};
  EXPECT_EQ(g["left_arm"], left_arm);
  std::vector<std::string> right_arm = left_arm;
  for (std::string& name : right_arm)
    name.back() = 'R';
  EXPECT_EQ(g["right_arm"], right_arm);
  EXPECT_EQ(g["left_leg"],
            (std::vector<std::string>{"__UpLeg_L", "UpLeg_L", "LoLeg_L", "Foot_L", "Toe_L"}));
  EXPECT_EQ(g["right_leg"],
            (std::vector<std::string>{"__UpLeg_R", "UpLeg_R", "LoLeg_R", "Foot_R", "Toe_R"}));
  EXPECT_EQ(g["spine"], (std::vector<std::string>{"Spine1", "Spine2", "Spine3"}));
  EXPECT_EQ(g["head"], (std::vector<std::string>{"Neck", "Head", "__Jaw", "Jaw", "__Eye_L", "Eye_L",
                                                 "__Eye_R", "Eye_R"}));
  EXPECT_EQ(g["lower_body"], (std::vector<std::string>{"Root", "Hips", "legs"}));
}

TEST(GuessBoneGroups, MakeHumanDefaultRigNames) {
  // MakeHuman's default rig: upperarm01.L, finger2-1.R, pelvis.L, and face bones that belong
  // to no limb.
  Groups g =
      guess({"root",          "spine05",        "spine01",      "neck01",       "head",
             "jaw",           "eye.L",          "eye.R",        "levator02.L",  "orbicularis03.R",
             "risorius03.L",  "temporalis01.R", "oris06.L",     "breast.L",     "clavicle.L",
             "shoulder01.L",  "upperarm01.L",   "upperarm02.L", "lowerarm01.L", "wrist.L",
             "metacarpal1.L", "finger2-1.L",    "clavicle.R",   "shoulder01.R", "upperarm01.R",
             "lowerarm02.R",  "wrist.R",        "finger1-3.R",  "pelvis.L",     "upperleg01.L",
             "lowerleg02.L",  "foot.L",         "toe1-1.L",     "pelvis.R",     "upperleg02.R",
             "lowerleg01.R",  "foot.R",         "toe5-3.R"});
  EXPECT_EQ(g["left_arm"],
            (std::vector<std::string>{"clavicle.L", "shoulder01.L", "upperarm01.L", "upperarm02.L",
                                      "lowerarm01.L", "wrist.L", "metacarpal1.L", "finger2-1.L"}));
  EXPECT_EQ(g["right_arm"], (std::vector<std::string>{"clavicle.R", "shoulder01.R", "upperarm01.R",
                                                      "lowerarm02.R", "wrist.R", "finger1-3.R"}));
  EXPECT_EQ(g["left_leg"], (std::vector<std::string>{"pelvis.L", "upperleg01.L", "lowerleg02.L",
                                                     "foot.L", "toe1-1.L"}));
  EXPECT_EQ(g["right_leg"], (std::vector<std::string>{"pelvis.R", "upperleg02.R", "lowerleg01.R",
                                                      "foot.R", "toe5-3.R"}));
  EXPECT_EQ(g["spine"], (std::vector<std::string>{"spine05", "spine01"}));
  EXPECT_EQ(g["head"], (std::vector<std::string>{"neck01", "head", "jaw", "eye.L", "eye.R"}));
}

TEST(GuessBoneGroups, MixamoNames) {
  const std::vector<std::string> left_arm = {"LeftShoulder",    "LeftArm",        "LeftForeArm",
                                             "LeftHand",        "LeftHandThumb1", "LeftHandIndex1",
                                             "LeftHandMiddle1", "LeftHandRing1",  "LeftHandPinky1"};
  const std::vector<std::string> left_leg = {"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase",
                                             "LeftToe_End"};
  auto right = [](std::vector<std::string> names) {
    for (std::string& name : names)
      name.replace(0, 4, "Right");
    return names;
  };
  std::vector<std::string> names = {"Hips", "Spine",       "Spine1",  "Spine2",  "Neck",
                                    "Head", "HeadTop_End", "LeftEye", "RightEye"};
  for (const auto& part : {left_arm, right(left_arm), left_leg, right(left_leg)})
    names.insert(names.end(), part.begin(), part.end());
  Groups g = guess(prefixed("mixamorig:", names));
  EXPECT_EQ(g["left_arm"], prefixed("mixamorig:", left_arm));
  EXPECT_EQ(g["right_arm"], prefixed("mixamorig:", right(left_arm)));
  EXPECT_EQ(g["left_leg"], prefixed("mixamorig:", left_leg));
  EXPECT_EQ(g["right_leg"], prefixed("mixamorig:", right(left_leg)));
  EXPECT_EQ(g["spine"], prefixed("mixamorig:", {"Spine", "Spine1", "Spine2"}));
  EXPECT_EQ(g["head"],
            prefixed("mixamorig:", {"Neck", "Head", "HeadTop_End", "LeftEye", "RightEye"}));
  EXPECT_EQ(g["lower_body"], (std::vector<std::string>{"mixamorig:Hips", "legs"}));
}

TEST(GuessBoneGroups, FoxJointNames) {
  // The 24 joint names of tests/data/gltf/Fox.glb's skin, read from its JSON chunk.
  Groups g =
      guess({"_rootJoint",        "b_Root_00",        "b_Hip_01",          "b_Spine01_02",
             "b_Spine02_03",      "b_Neck_04",        "b_Head_05",         "b_RightUpperArm_06",
             "b_RightForeArm_07", "b_RightHand_08",   "b_LeftUpperArm_09", "b_LeftForeArm_010",
             "b_LeftHand_011",    "b_Tail01_012",     "b_Tail02_013",      "b_Tail03_014",
             "b_LeftLeg01_015",   "b_LeftLeg02_016",  "b_LeftFoot01_017",  "b_LeftFoot02_018",
             "b_RightLeg01_019",  "b_RightLeg02_020", "b_RightFoot01_021", "b_RightFoot02_022"});
  EXPECT_EQ(g["left_arm"],
            (std::vector<std::string>{"b_LeftUpperArm_09", "b_LeftForeArm_010", "b_LeftHand_011"}));
  EXPECT_EQ(g["right_arm"], (std::vector<std::string>{"b_RightUpperArm_06", "b_RightForeArm_07",
                                                      "b_RightHand_08"}));
  EXPECT_EQ(g["left_leg"], (std::vector<std::string>{"b_LeftLeg01_015", "b_LeftLeg02_016",
                                                     "b_LeftFoot01_017", "b_LeftFoot02_018"}));
  EXPECT_EQ(g["right_leg"], (std::vector<std::string>{"b_RightLeg01_019", "b_RightLeg02_020",
                                                      "b_RightFoot01_021", "b_RightFoot02_022"}));
  EXPECT_EQ(g["spine"], (std::vector<std::string>{"b_Spine01_02", "b_Spine02_03"}));
  EXPECT_EQ(g["head"], (std::vector<std::string>{"b_Neck_04", "b_Head_05"}));
  EXPECT_EQ(g["lower_body"],
            (std::vector<std::string>{"_rootJoint", "b_Root_00", "b_Hip_01", "legs"}));
}

TEST(GuessBoneGroups, CesiumManRigNames) {
  // CesiumMan.glb's joints have no names; its rig is RiggedFigure.glb's, whose 19 joint names
  // these are (from its JSON chunk).
  Groups g =
      guess({"torso_joint_1", "torso_joint_2", "torso_joint_3", "neck_joint_1", "neck_joint_2",
             "arm_joint_L_1", "arm_joint_R_1", "arm_joint_L_2", "arm_joint_R_2", "arm_joint_L_3",
             "arm_joint_R_3", "leg_joint_L_1", "leg_joint_R_1", "leg_joint_L_2", "leg_joint_R_2",
             "leg_joint_L_3", "leg_joint_R_3", "leg_joint_L_5", "leg_joint_R_5"});
  EXPECT_EQ(g["left_arm"],
            (std::vector<std::string>{"arm_joint_L_1", "arm_joint_L_2", "arm_joint_L_3"}));
  EXPECT_EQ(g["right_arm"],
            (std::vector<std::string>{"arm_joint_R_1", "arm_joint_R_2", "arm_joint_R_3"}));
  EXPECT_EQ(g["left_leg"], (std::vector<std::string>{"leg_joint_L_1", "leg_joint_L_2",
                                                     "leg_joint_L_3", "leg_joint_L_5"}));
  EXPECT_EQ(g["right_leg"], (std::vector<std::string>{"leg_joint_R_1", "leg_joint_R_2",
                                                      "leg_joint_R_3", "leg_joint_R_5"}));
  EXPECT_EQ(g["spine"],
            (std::vector<std::string>{"torso_joint_1", "torso_joint_2", "torso_joint_3"}));
  EXPECT_EQ(g["head"], (std::vector<std::string>{"neck_joint_1", "neck_joint_2"}));
}

TEST(GuessBoneGroups, PlainNamesAndOnlyGroupsThatGetBones) {
  Groups g = guess({"arm_L", "Arm.R", "L_Hand", "thigh_l", "Tail"});
  EXPECT_EQ(g["left_arm"], (std::vector<std::string>{"arm_L", "L_Hand"}));
  EXPECT_EQ(g["right_arm"], (std::vector<std::string>{"Arm.R"}));
  EXPECT_EQ(g["left_leg"], (std::vector<std::string>{"thigh_l"}));
  EXPECT_EQ(g.count("right_leg"), 0u);
  EXPECT_EQ(g.count("spine"), 0u);
  EXPECT_EQ(g.count("head"), 0u);
  EXPECT_EQ(g["legs"], (std::vector<std::string>{"left_leg"}));
  EXPECT_TRUE(guess({"Tail", "Wing"}).empty());
}

// ---------------------------------------------------------------------------------------------
// ClipLibrary

Clip one_key_clip(const std::string& name, float angle_z = 0.0f) {
  Clip clip;
  clip.name = name;
  clip.bone_names = {"Head"};
  Track track;
  track.times = {0.0f};
  track.values = {0, 0, std::sin(angle_z / 2), std::cos(angle_z / 2)};
  clip.tracks.push_back(track);
  return clip;
}

TEST(ClipLibrary, AddFindReplaceRemove) {
  ClipLibrary library;
  EXPECT_EQ(library.size(), 0u);
  EXPECT_EQ(library.find("walk"), nullptr);
  ASSERT_TRUE(library.add(one_key_clip("walk")));
  ASSERT_TRUE(library.add(one_key_clip("sit")));
  EXPECT_EQ(library.size(), 2u);
  EXPECT_EQ(library.names(), (std::vector<std::string>{"walk", "sit"}));
  const Clip* walk = library.find("walk");
  ASSERT_NE(walk, nullptr);
  EXPECT_EQ(walk, &library.at(0));

  // A second clip of the same name is refused, and the first is untouched.
  const Status duplicate = library.add(one_key_clip("walk", 1.0f));
  ASSERT_FALSE(duplicate);
  EXPECT_NE(duplicate.error().message.find("\"walk\""), std::string::npos);
  EXPECT_EQ(library.find("walk")->tracks[0].values[2], 0.0f);

  // Replacing keeps the clip where it was.
  ASSERT_TRUE(library.add(one_key_clip("walk", 1.0f), true));
  EXPECT_EQ(library.size(), 2u);
  EXPECT_EQ(library.find("walk"), walk);
  EXPECT_FLOAT_EQ(walk->tracks[0].values[2], std::sin(0.5f));

  // Adding more keeps earlier clips where they were.
  for (int i = 0; i < 50; ++i) {
    std::string name = "c";  // appended, not "c" + ...: GCC 12 warns falsely on that at -O3
    name += std::to_string(i);
    ASSERT_TRUE(library.add(one_key_clip(name)));
  }
  EXPECT_EQ(library.find("walk"), walk);

  EXPECT_TRUE(library.remove("walk"));
  EXPECT_FALSE(library.remove("walk"));
  EXPECT_EQ(library.find("walk"), nullptr);
  EXPECT_EQ(library.size(), 51u);
  EXPECT_EQ(library.at(0).name, "sit");
}

TEST(ClipLibrary, RefusesAnUnnamedOrInvalidClip) {
  ClipLibrary library;
  EXPECT_FALSE(library.add(one_key_clip("")));
  Clip bad = one_key_clip("bad");
  bad.tracks[0].values = {0, 0, 0, 2};
  const Status refused = library.add(bad);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().where, "tracks[0]");
  EXPECT_EQ(library.size(), 0u);
}

// ---------------------------------------------------------------------------------------------
// The built-in humanoid

class HumanoidCharacter : public ::testing::Test {
 protected:
  std::shared_ptr<Character> character_ = make_humanoid_character();
  const Skeleton& skeleton() const { return *character_->skeleton; }

  // Where a bone ends: its first child's joint, or for a leaf the far end of its solid.
  float bone_length(uint32_t bone) const {
    const auto parents = skeleton().parents();
    for (uint32_t c = bone + 1; c < skeleton().bone_count(); ++c)
      if (parents[c] == static_cast<int32_t>(bone))
        return glm::length(to_glm(skeleton().rest_offsets()[c]));
    const BoneProperties& p = character_->bone_properties[bone];
    return glm::length(p.shape_center) + 0.5f * p.shape_size.y;
  }
};

TEST_F(HumanoidCharacter, HasOneRigidMeshPerBone) {
  EXPECT_EQ(character_->name, "humanoid");
  EXPECT_EQ(character_->source, "builtin:humanoid");
  ASSERT_EQ(character_->shape.meshes.size(), skeleton().bone_count());
  EXPECT_TRUE(character_->shape.inverse_bind_matrices.empty());
  EXPECT_EQ(character_->library.size(), 0u);
  for (uint32_t bone = 0; bone < skeleton().bone_count(); ++bone) {
    const Mesh& mesh = character_->shape.meshes[bone];
    EXPECT_EQ(mesh.rigid_bone, static_cast<int32_t>(bone));
    EXPECT_FALSE(mesh.skinned());
    EXPECT_EQ(mesh.name, skeleton().bone_name(bone));
    EXPECT_EQ(mesh.normals.size(), mesh.positions.size()) << mesh.name;
    EXPECT_TRUE(mesh.joints.empty());
    ASSERT_FALSE(mesh.indices.empty()) << mesh.name;
    EXPECT_EQ(mesh.indices.size() % 3, 0u) << mesh.name;
    for (uint32_t index : mesh.indices)
      ASSERT_LT(index, mesh.positions.size()) << mesh.name;
  }
  EXPECT_EQ(character_->bone_properties[0].shape, LIVE_SHAPE_BOX);  // the hips
}

TEST_F(HumanoidCharacter, EveryMeshStaysNearItsBone) {
  for (uint32_t bone = 0; bone < skeleton().bone_count(); ++bone) {
    const Mesh& mesh = character_->shape.meshes[bone];
    const BoneProperties& p = character_->bone_properties[bone];
    // The box's half diagonal plays the radius for the hips.
    const float radius = p.shape == LIVE_SHAPE_BOX
                             ? glm::length(p.shape_size) * 0.5f + glm::length(p.shape_center)
                             : p.shape_size.x;
    const float bound = bone_length(bone) + radius + 1e-5f;
    for (const glm::vec3& v : mesh.positions)
      ASSERT_LE(glm::length(v), bound)
          << mesh.name << " vertex " << v.x << " " << v.y << " " << v.z << " (length "
          << bone_length(bone) << ", radius " << radius << ")";
  }
}

TEST_F(HumanoidCharacter, EveryCapsuleMeshIsTheSolidItsPropertiesDescribe) {
  // The capsule of live_bone_properties: radius size.x, a cylinder of length size.y along the
  // twist axis, centred at shape_center. Every vertex of the drawn capsule is one radius from
  // that segment, or physics and picture disagree.
  for (uint32_t bone = 0; bone < skeleton().bone_count(); ++bone) {
    const BoneProperties& p = character_->bone_properties[bone];
    if (p.shape != LIVE_SHAPE_CAPSULE) continue;
    const Mesh& mesh = character_->shape.meshes[bone];
    const glm::vec3 axis = p.limit.twist_axis;
    const glm::vec3 a = p.shape_center - axis * (0.5f * p.shape_size.y);
    const glm::vec3 b = p.shape_center + axis * (0.5f * p.shape_size.y);
    float worst = 0.0f;
    for (const glm::vec3& v : mesh.positions) {
      const float along = std::clamp(glm::dot(v - a, axis), 0.0f, p.shape_size.y);
      const float distance = glm::length(v - (a + axis * along));
      worst = std::max(worst, std::fabs(distance - p.shape_size.x));
    }
    (void)b;
    EXPECT_LT(worst, 1e-4f) << mesh.name << ": radius " << p.shape_size.x << ", cylinder "
                            << p.shape_size.y;
  }
}

TEST_F(HumanoidCharacter, NormalsAndWindingFaceOutwards) {
  for (const Mesh& mesh : character_->shape.meshes) {
    glm::vec3 centre(0.0f);
    for (const glm::vec3& v : mesh.positions)
      centre += v;
    centre /= static_cast<float>(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      EXPECT_NEAR(glm::length(mesh.normals[i]), 1.0f, 1e-5f) << mesh.name;
      ASSERT_GT(glm::dot(mesh.normals[i], mesh.positions[i] - centre), 0.0f)
          << mesh.name << " vertex " << i;
    }
    for (size_t t = 0; t < mesh.indices.size(); t += 3) {
      const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                      c = mesh.positions[mesh.indices[t + 2]];
      const glm::vec3 face = glm::cross(b - a, c - a);
      ASSERT_GT(glm::length(face), 0.0f) << mesh.name << " triangle " << t / 3 << " is degenerate";
      ASSERT_GT(glm::dot(face, (a + b + c) / 3.0f - centre), 0.0f)
          << mesh.name << " triangle " << t / 3 << " winds inwards";
    }
  }
}

TEST_F(HumanoidCharacter, MassesFollowTheTableAndMusclesScaleWithThem) {
  double total = 0.0;
  for (const BoneProperties& p : character_->bone_properties) {
    total += p.mass;
    EXPECT_FLOAT_EQ(p.stiffness, 30.0f + 20.0f * p.mass);
    EXPECT_FLOAT_EQ(p.damping, 0.1f * p.stiffness);
  }
  // humanoid.cpp's table: torso 10 + 8 + 14 + 1.5 + 5, each arm 1.5 + 2 + 1.2 + 0.45, each leg
  // 7 + 3.25 + 1 + 0.2: 38.5 + 2 * 5.15 + 2 * 11.45 = 71.7 kg.
  EXPECT_NEAR(total, 71.7, 1e-4);
  EXPECT_FLOAT_EQ(character_->bone_properties[*skeleton().find_bone("LeftUpLeg")].mass, 7.0f);
  EXPECT_FLOAT_EQ(character_->bone_properties[*skeleton().find_bone("RightHand")].mass, 0.45f);
}

TEST_F(HumanoidCharacter, EveryJointButTheFreeRootIsLimitedToANonEmptyRange) {
  for (uint32_t bone = 0; bone < skeleton().bone_count(); ++bone) {
    const JointLimit& limit = character_->bone_properties[bone].limit;
    const std::string& name = skeleton().bone_name(bone);
    EXPECT_NEAR(glm::length(limit.twist_axis), 1.0f, 1e-5f) << name;
    if (bone == 0) {
      EXPECT_EQ(limit.kind, JointLimit::Kind::none) << name;
      continue;
    }
    ASSERT_NE(limit.kind, JointLimit::Kind::none) << name;
    if (limit.kind == JointLimit::Kind::swing_twist) {
      EXPECT_GT(limit.swing_max, 0.0f) << name;
      EXPECT_LE(limit.swing_max, std::numbers::pi_v<float>) << name;
      EXPECT_LT(limit.twist_min, limit.twist_max) << name;
    } else {
      for (int axis = 0; axis < 3; ++axis)
        EXPECT_LT(limit.euler_min[axis], limit.euler_max[axis]);
    }
  }
  // The elbows bend the forearm forwards (+Z) about Y: negative on the left, positive on the
  // right; the knees bend the shin backwards about +X.
  const JointLimit& left_elbow =
      character_->bone_properties[*skeleton().find_bone("LeftForeArm")].limit;
  EXPECT_EQ(left_elbow.kind, JointLimit::Kind::euler);
  EXPECT_NEAR(left_elbow.euler_min.y, -150 * kDeg, 1e-6);
  EXPECT_NEAR(left_elbow.euler_max.y, 0.0f, 1e-6);
  const JointLimit& right_knee =
      character_->bone_properties[*skeleton().find_bone("RightLeg")].limit;
  EXPECT_NEAR(right_knee.euler_max.x, 150 * kDeg, 1e-6);
  // Twist axes point at the child joint: the left forearm's along +X, the right thigh's down.
  EXPECT_NEAR(left_elbow.twist_axis.x, 1.0f, 1e-6);
  EXPECT_NEAR(character_->bone_properties[*skeleton().find_bone("RightUpLeg")].limit.twist_axis.y,
              -1.0f, 1e-6);
}

TEST_F(HumanoidCharacter, RestWorldMatricesMatchForwardKinematicsOfTheRestPose) {
  const uint32_t n = skeleton().bone_count();
  const auto rest = skeleton().rest_rotations();
  std::vector<glm::quat> world_rotations(n);
  std::vector<glm::vec3> world_positions(n);
  std::vector<live_mat4> world_matrices(n);
  LocalToWorldJob fk;
  fk.skeleton = &skeleton();
  fk.local_rotations = rest;
  fk.root_translation = character_->rest_root_translation;
  fk.world_rotations = world_rotations;
  fk.world_positions = world_positions;
  fk.world_matrices = world_matrices;
  ASSERT_TRUE(fk.run());
  const std::vector<glm::mat4> matrices = character_->rest_world_matrices();
  ASSERT_EQ(matrices.size(), n);
  for (uint32_t bone = 0; bone < n; ++bone)
    for (int column = 0; column < 4; ++column)
      for (int row = 0; row < 4; ++row)
        EXPECT_NEAR(matrices[bone][column][row], world_matrices[bone].m[column * 4 + row], 1e-6)
            << skeleton().bone_name(bone);
  // By hand: the left hand's joint at rest is Chest (0.95 + 0.1 + 0.15 = 1.2 m high) plus the
  // shoulder's (0.04, 0.17, 0) and 0.14 + 0.28 + 0.25 m along +X: (0.71, 1.37, 0).
  const glm::vec4 hand = matrices[*skeleton().find_bone("LeftHand")][3];
  EXPECT_NEAR(hand.x, 0.71f, 1e-6);
  EXPECT_NEAR(hand.y, 1.37f, 1e-6);
  EXPECT_NEAR(hand.z, 0.0f, 1e-6);
}

}  // namespace
}  // namespace live
