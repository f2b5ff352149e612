// `live clip info FILE` and `live clip dump FILE`: LIVE's reading of a glTF or BVH file (its
// skeleton, groups and clips), and a clip sampled into the columns of `live run --dump-poses`,
// so that any tool can compare its own reading of the file with LIVE's.
#include <live/cpp/params.hpp>

#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include <boost/program_options.hpp>

#include "commands.hpp"
#include "live/host/files.hpp"
#include "live/host/forward_kinematics.hpp"
#include "live/host/pose_csv.hpp"
#include "live/io/load.hpp"

namespace live::cli {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

constexpr double kMaxDumpFps = 1000.0;
constexpr double kMaxDumpFrames = 1e7;  // a dump larger than this is a typo in --fps

void print_tree(const Skeleton& skeleton, uint32_t bone, int depth) {
  std::cout << "  " << std::string(2 * depth, ' ') << skeleton.bone_name(bone) << "\n";
  for (uint32_t child = bone + 1; child < skeleton.bone_count(); ++child)
    if (skeleton.parents()[child] == static_cast<int32_t>(bone))
      print_tree(skeleton, child, depth + 1);
}

std::string interpolations_of(const Clip& clip) {
  std::set<std::string_view> kinds;
  for (const Track& track : clip.tracks)
    kinds.insert(interpolation_name(track.interpolation));
  std::string text;
  for (std::string_view kind : kinds)
    text += (text.empty() ? "" : ", ") + std::string(kind);
  return text;
}

int info(const Character& character, const std::string& file) {
  const Skeleton& skeleton = *character.skeleton;
  std::cout << "file: " << file << "\n";
  std::cout << "skeleton: " << skeleton.bone_count() << " joints, root " << skeleton.bone_name(0)
            << "\n";
  print_tree(skeleton, 0, 0);
  if (!character.end_sites.empty())
    std::cout << "end sites: " << character.end_sites.size() << "\n";
  std::cout << "groups:";
  if (skeleton.groups().empty()) std::cout << " none";
  std::cout << "\n";
  for (const BoneGroup& group : skeleton.groups()) {
    std::cout << "  " << group.name << " (" << group.bones.size() << "):";
    for (uint32_t bone : group.bones)
      std::cout << " " << skeleton.bone_name(bone);
    std::cout << "\n";
  }
  size_t meshes = 0, triangles = 0;
  for (const Mesh& mesh : character.shape.meshes) {
    ++meshes;
    triangles += mesh.indices.size() / 3;
  }
  std::cout << "shape layer: " << meshes << " meshes, " << triangles << " triangles\n";
  std::cout << "clips: " << character.library.size() << "\n";
  for (size_t c = 0; c < character.library.size(); ++c) {
    const Clip& clip = character.library.at(c);
    std::cout << "  " << clip.name << ": " << sdk::format_number(clip.duration()) << " s (keys "
              << sdk::format_number(clip.start_time()) << " to "
              << sdk::format_number(clip.end_time()) << "), " << clip.tracks.size() << " tracks, "
              << clip.key_count() << " keys, ";
    if (clip.frame_rate > 0.0f)
      std::cout << sdk::format_number(clip.frame_rate) << " fps";
    else
      std::cout << "irregular keys";
    std::cout << ", " << interpolations_of(clip) << "\n";
    const ClipBinding binding = bind_clip(clip, skeleton);
    for (const std::string& name : binding.unmatched)
      std::cout << "    warning: animates '" << name << "', which is not in the skeleton\n";
  }
  std::cout << "warnings: " << character.warnings.size() << "\n";
  for (const std::string& warning : character.warnings)
    std::cout << "  " << warning << "\n";
  return kExitOk;
}

int dump(const Character& character, const std::string& file, const std::string& clip_name,
         double fps, const fs::path& out) {
  const Clip* clip = nullptr;
  if (clip_name.empty()) {
    if (character.library.size() == 0) {
      std::cerr << "error: " << file << ": has no clip to dump\n";
      return kExitFailure;
    }
    clip = &character.library.at(0);
  } else {
    clip = character.library.find(clip_name);
    if (clip == nullptr) {
      std::cerr << "error: " << file << ": no clip named '" << clip_name << "'; it has:";
      for (const std::string& name : character.library.names())
        std::cerr << " '" << name << "'";
      std::cerr << "\n";
      return kExitFailure;
    }
  }
  if (fps <= 0.0) fps = clip->frame_rate > 0.0f ? clip->frame_rate : 30.0;
  const double frames_needed = std::floor(clip->end_time() * fps + 1e-6) + 1;
  if (frames_needed > kMaxDumpFrames) {
    std::cerr << "live clip dump: --fps: " << fps << " gives " << frames_needed
              << " frames; at most " << kMaxDumpFrames << "\n";
    return kExitUsage;
  }
  const uint64_t frames = static_cast<uint64_t>(frames_needed);

  const Skeleton& skeleton = *character.skeleton;
  const ClipBinding binding = bind_clip(*clip, skeleton);
  std::vector<uint32_t> cursors(clip->tracks.size(), 0);
  std::vector<live_quat> rotations(skeleton.bone_count());
  std::vector<glm::quat> world_rotations(skeleton.bone_count());
  std::vector<glm::vec3> world_positions(skeleton.bone_count());
  std::vector<live_mat4> world_matrices(skeleton.bone_count());
  live_vec3 root{};
  SampleClipJob sample;
  sample.clip = clip;
  sample.binding = &binding;
  sample.skeleton = &skeleton;
  sample.rest_root_translation = character.rest_root_translation;
  sample.cursors = cursors;
  sample.rotations = rotations;
  sample.root_translation = &root;
  LocalToWorldJob fk;
  fk.skeleton = &skeleton;
  fk.local_rotations = rotations;
  fk.world_rotations = world_rotations;
  fk.world_positions = world_positions;
  fk.world_matrices = world_matrices;

  OutputFiles outputs;
  auto temporary = outputs.add(out);
  if (!temporary) {
    std::cerr << "error: " << temporary.error().message << "\n";
    return kExitFailure;
  }
  PoseCsvWriter writer;
  if (Status opened = writer.open(temporary.value()); !opened) {
    std::cerr << "error: " << opened.error().message << "\n";
    return kExitFailure;
  }
  for (uint64_t frame = 0; frame < frames; ++frame) {
    const double time = static_cast<double>(frame) / fps;
    sample.time = static_cast<float>(time);
    sample.run();
    fk.root_translation = to_glm(root);
    fk.run();
    writer.write_pose(frame, time, character.name, skeleton, rotations, world_matrices);
  }
  for (Status status : {writer.close(), outputs.commit()}) {
    if (!status) {
      std::cerr << "error: " << status.error().message << "\n";
      return kExitFailure;
    }
  }
  std::cout << "Wrote " << out.string() << ": clip '" << clip->name << "', " << frames
            << " frames at " << sdk::format_number(fps) << " fps, " << skeleton.bone_count()
            << " bones\n";
  return kExitOk;
}

}  // namespace

int clip_command(const std::vector<std::string>& args) {
  const std::string usage =
      "Usage: live clip info FILE [--description F]\n"
      "       live clip dump FILE [--clip NAME] [--fps N] --out F.csv [--description F]\n\n"
      "FILE is a .glb, .gltf or .bvh file. `info` prints the skeleton (joints, hierarchy, "
      "groups),\nevery clip (duration, keys, frame rate) and the warnings; `dump` samples a "
      "clip and writes\nframe,time,character,bone,qx,qy,qz,qw,px,py,pz (as `live run "
      "--dump-poses`).\n";
  if (args.empty() || args.front() == "--help" || args.front() == "-h") {
    (args.empty() ? std::cerr : std::cout) << usage;
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string action = args.front();
  if (action != "info" && action != "dump") {
    std::cerr << "live clip: unknown action '" << action << "'; expected info or dump\n\n" << usage;
    return kExitUsage;
  }
  std::string file, clip_name, out, description;
  double fps = 0.0;
  po::options_description described("Options");
  described.add_options()("file", po::value(&file), "the model or motion file")(
      "clip", po::value(&clip_name), "the clip to dump; default: the first")(
      "fps", po::value(&fps), "samples per second; default: the clip's own rate, else 30")(
      "out,o", po::value(&out), "the CSV file to write")(
      "description", po::value(&description),
      "the character description (JSON); default: FILE's stem + .character.json, if any");
  po::positional_options_description positional;
  positional.add("file", 1);
  po::variables_map values;
  try {
    po::store(po::command_line_parser(std::vector<std::string>(args.begin() + 1, args.end()))
                  .options(described)
                  .positional(positional)
                  .run(),
              values);
    po::notify(values);
  } catch (const po::error& e) {
    std::cerr << "live clip " << action << ": " << e.what() << "\n\n" << usage;
    return kExitUsage;
  }
  if (file.empty()) {
    std::cerr << "live clip " << action << ": expected a FILE\n\n" << usage;
    return kExitUsage;
  }
  if (action == "dump" && out.empty()) {
    std::cerr << "live clip dump: expected --out F.csv\n\n" << usage;
    return kExitUsage;
  }
  if (values.count("fps") && !(fps > 0.0 && fps <= kMaxDumpFps)) {
    std::cerr << "live clip dump: --fps: expected a number in (0, " << kMaxDumpFps << "], found "
              << fps << "\n";
    return kExitUsage;
  }
  io::LoadCharacterOptions load_options;
  load_options.description = description;
  auto character = io::load_character(file, load_options);
  if (!character) {
    std::cerr << "error: " << character.error().message << "\n";
    return kExitFailure;
  }
  if (action == "info") return info(*character.value(), file);
  return dump(*character.value(), file, clip_name, fps, out);
}

}  // namespace live::cli
