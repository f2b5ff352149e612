// The BVH writer: the skeleton as a HIERARCHY (depth first, as BVH nests it) and the clip
// sampled at a fixed rate as MOTION.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <new>
#include <unordered_set>

#include "live/host/files.hpp"
#include "live/io/bvh.hpp"

namespace live::io {

namespace {

constexpr int kDigits = 9;  // angles: 1e-6 degrees at 180

void append_number(std::string& out, double value) {
  // Values below this are rounding noise (a sine of a right angle): 0 reads better than 6e-17.
  if (std::fabs(value) < 5e-10) value = 0.0;
  char buffer[32];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, kDigits);
  out.append(buffer, result.ptr);
}

// The fewest significant digits (up to 9) whose number `accept`s, so that a float written from
// metres, or a Frame Time from a float rate, reads back as the same float without the noise of
// its binary digits: 0.3 m is written 30, not 30.0000012.
template <class Accept>
void append_shortest(std::string& out, double value, Accept accept) {
  if (std::fabs(value) < 5e-10) value = 0.0;
  char buffer[32];
  // At least the digits before the point, so that 90 is never written 9e+01.
  const int integer_digits =
      std::fabs(value) >= 1.0 ? static_cast<int>(std::floor(std::log10(std::fabs(value)))) + 1 : 1;
  for (int digits = std::min(integer_digits, kDigits); digits <= kDigits; ++digits) {
    const auto result =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, digits);
    double parsed = 0.0;
    std::from_chars(buffer, result.ptr, parsed, std::chars_format::general);
    if (digits == kDigits || accept(parsed)) {
      out.append(buffer, result.ptr);
      return;
    }
  }
}

void append_length(std::string& out, float metres, float units_per_metre) {
  append_shortest(out, double(metres) * units_per_metre, [&](double parsed) {
    return static_cast<float>(parsed / units_per_metre) == metres;
  });
}

void append_vector(std::string& out, const glm::vec3& metres, float units_per_metre) {
  for (int axis = 0; axis < 3; ++axis) {
    out += ' ';
    append_length(out, metres[axis], units_per_metre);
  }
}

// Angles (x, y, z) in radians with R = Rz(z) * Rx(x) * Ry(y), in double precision from the
// normalised quaternion. The middle angle comes from an atan2, not an asin, so that it keeps its
// precision near +-90 degrees, where asin loses half the digits.
glm::dvec3 zxy_angles(const live_quat& rotation) {
  glm::dquat q(rotation.w, rotation.x, rotation.y, rotation.z);
  const double norm = glm::length(q);
  q = norm > 0.0 ? q / norm : glm::dquat(1.0, 0.0, 0.0, 0.0);
  const double r01 = 2.0 * (q.x * q.y - q.w * q.z);
  const double r11 = 1.0 - 2.0 * (q.x * q.x + q.z * q.z);
  const double r20 = 2.0 * (q.x * q.z - q.w * q.y);
  const double r21 = 2.0 * (q.y * q.z + q.w * q.x);
  const double r22 = 1.0 - 2.0 * (q.x * q.x + q.y * q.y);
  const double cos_x = std::sqrt(r20 * r20 + r22 * r22);
  const double x = std::atan2(r21, cos_x);
  if (cos_x < 1e-12) {
    // Gimbal lock: Y and Z turn about the same axis; put it all on Z.
    const double r00 = 1.0 - 2.0 * (q.y * q.y + q.z * q.z);
    const double r10 = 2.0 * (q.x * q.y + q.w * q.z);
    return {x, 0.0, std::atan2(r10, r00)};
  }
  return {x, std::atan2(-r20, r22), std::atan2(-r01, r11)};
}

void indent(std::string& out, size_t depth) {
  out.append(depth, '\t');
}

// BVH names are one word: whitespace becomes '_'.
std::string bvh_name(const std::string& name) {
  std::string out = name.empty() ? std::string("joint") : name;
  for (char& c : out)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') c = '_';
  return out;
}

// The angle + k * 360 degrees closest to `previous`: the same rotation, without the jumps at
// +-180 that would make other tools interpolate the long way round.
double unwrap_degrees(double angle, double previous) {
  return angle - 360.0 * std::round((angle - previous) / 360.0);
}

}  // namespace

Result<std::string> format_bvh(const Character& character, const Clip& clip,
                               const BvhWriteOptions& options) {
  try {
    if (character.skeleton == nullptr || character.skeleton->bone_count() == 0)
      return Error{"character \"" + character.name + "\" has no skeleton to write as BVH"};
    const Skeleton& skeleton = *character.skeleton;
    if (!(std::isfinite(options.units_per_metre) && options.units_per_metre > 0.0f))
      return Error{"BVH units per metre must be a positive number"};
    if (!(std::isfinite(options.frame_rate) && options.frame_rate >= 0.0f))
      return Error{"the BVH frame rate must be 0 (the clip's own) or a positive number of Hz"};
    if (auto valid = clip.validate(); !valid) return valid.error();

    const uint32_t bone_count = skeleton.bone_count();
    const auto parents = skeleton.parents();
    std::vector<std::vector<uint32_t>> children(bone_count);
    for (uint32_t b = 1; b < bone_count; ++b) {
      if (parents[b] < 0 || static_cast<uint32_t>(parents[b]) >= b)
        return Error{"bone \"" + skeleton.bone_name(b) +
                     "\" is a second root: BVH holds one skeleton under one ROOT"};
      children[parents[b]].push_back(b);
    }
    std::vector<std::vector<const EndSite*>> end_sites(bone_count);
    for (const EndSite& site : character.end_sites)
      if (site.bone < bone_count) end_sites[site.bone].push_back(&site);

    std::unordered_set<std::string> names;
    for (uint32_t b = 0; b < bone_count; ++b) {
      if (!names.insert(bvh_name(skeleton.bone_name(b))).second)
        return Error{"bone \"" + skeleton.bone_name(b) + "\" is written as \"" +
                     bvh_name(skeleton.bone_name(b)) +
                     "\", the name of another bone: BVH names are one word"};
    }

    const double rate = options.frame_rate > 0.0f ? options.frame_rate
                        : clip.frame_rate > 0.0f  ? clip.frame_rate
                                                  : 30.0;
    const double end = clip.end_time();
    const double last = std::ceil(end * rate - 1e-3);
    const uint64_t frames = static_cast<uint64_t>(std::max(last, 0.0)) + 1;
    const uint64_t channels = 3 + 3 * uint64_t{bone_count};
    if (frames > kBvhMaxFrames || frames * channels > kBvhMaxValues)
      return Error{"clip \"" + clip.name + "\" at " + std::to_string(rate) + " Hz makes " +
                   std::to_string(frames) + " frames of " + std::to_string(channels) +
                   " values, more than a BVH reader takes"};
    const float units = options.units_per_metre;

    std::string out;
    out.reserve(static_cast<size_t>(frames * channels * 12 + bone_count * 128 + 256));
    out += "HIERARCHY\n";
    std::vector<uint32_t> order;  // the bones in the file's (depth-first) order
    order.reserve(bone_count);
    const auto offsets = skeleton.rest_offsets();
    auto open_joint = [&](uint32_t bone, size_t depth) {
      indent(out, depth);
      out += depth == 0 ? "ROOT " : "JOINT ";
      out += bvh_name(skeleton.bone_name(bone));
      out += '\n';
      indent(out, depth);
      out += "{\n";
      indent(out, depth + 1);
      out += "OFFSET";
      append_vector(out, bone == 0 ? character.rest_root_translation : to_glm(offsets[bone]),
                    units);
      out += '\n';
      indent(out, depth + 1);
      out += depth == 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                        : "CHANNELS 3 Zrotation Xrotation Yrotation\n";
      order.push_back(bone);
    };
    auto end_site = [&](const glm::vec3& offset, size_t depth) {
      indent(out, depth);
      out += "End Site\n";
      indent(out, depth);
      out += "{\n";
      indent(out, depth + 1);
      out += "OFFSET";
      append_vector(out, offset, units);
      out += '\n';
      indent(out, depth);
      out += "}\n";
    };

    // Depth first with an explicit stack: a long chain of bones cannot overflow ours.
    struct Open {
      uint32_t bone;
      size_t next_child;
    };
    std::vector<Open> stack;
    open_joint(0, 0);
    stack.push_back({0, 0});
    while (!stack.empty()) {
      Open& top = stack.back();
      const size_t depth = stack.size();
      if (top.next_child < children[top.bone].size()) {
        const uint32_t child = children[top.bone][top.next_child++];
        open_joint(child, depth);
        stack.push_back({child, 0});
        continue;
      }
      for (const EndSite* site : end_sites[top.bone])
        end_site(site->offset, depth);
      if (children[top.bone].empty() && end_sites[top.bone].empty())
        end_site(glm::vec3(0.0f), depth);
      indent(out, depth - 1);
      out += "}\n";
      stack.pop_back();
    }

    out += "MOTION\nFrames: ";
    out += std::to_string(frames);
    out += "\nFrame Time: ";
    const float rate_as_float = static_cast<float>(rate);
    append_shortest(out, 1.0 / rate, [&](double parsed) {
      return parsed > 0.0 && static_cast<float>(1.0 / parsed) == rate_as_float;
    });
    out += '\n';

    const ClipBinding binding = bind_clip(clip, skeleton);
    std::vector<uint32_t> cursors(clip.tracks.size(), 0);
    std::vector<live_quat> rotations(bone_count);
    std::vector<glm::dvec3> previous(bone_count, glm::dvec3(0.0));
    live_vec3 root{};
    SampleClipJob job;
    job.clip = &clip;
    job.binding = &binding;
    job.skeleton = &skeleton;
    job.rest_root_translation = character.rest_root_translation;
    job.cursors = cursors;
    job.rotations = rotations;
    job.root_translation = &root;
    // Frames that fall on keys are sampled at the keys' own times: f / rate may round to a float
    // a step away, and a step of a fast joint's interpolation is more than the digits written.
    const Track* reference = nullptr;
    for (const Track& track : clip.tracks)
      if (reference == nullptr || track.key_count() > reference->key_count()) reference = &track;
    size_t key = 0;
    for (uint64_t f = 0; f < frames; ++f) {
      double time = std::min(f / rate, end);
      if (reference != nullptr) {
        while (key + 1 < reference->key_count() && reference->times[key + 1] <= time)
          ++key;
        for (size_t k = key; k < std::min(key + 2, reference->key_count()); ++k)
          if (std::fabs(reference->times[k] - time) < 1e-4 / rate) time = reference->times[k];
      }
      job.time = static_cast<float>(time);
      if (!job.run()) return Error{"clip \"" + clip.name + "\" cannot be sampled"};
      append_length(out, root.x, units);
      for (float v : {root.y, root.z}) {
        out += ' ';
        append_length(out, v, units);
      }
      for (uint32_t bone : order) {
        glm::dvec3 degrees = zxy_angles(rotations[bone]) / sdk::kDegreesToRadians;
        if (f > 0)
          for (int axis = 0; axis < 3; ++axis)
            degrees[axis] = unwrap_degrees(degrees[axis], previous[bone][axis]);
        previous[bone] = degrees;
        for (int axis : {2, 0, 1}) {
          out += ' ';
          append_number(out, degrees[axis]);
        }
      }
      out += '\n';
    }
    return out;
  } catch (const std::bad_alloc&) {
    return Error{"out of memory while writing clip \"" + clip.name + "\" as BVH"};
  } catch (const std::exception& e) {
    return Error{std::string("writing BVH: ") + e.what()};
  }
}

Status save_bvh(const std::filesystem::path& file, const Character& character, const Clip& clip,
                const BvhWriteOptions& options) {
  try {
    auto text = format_bvh(character, clip, options);
    if (!text) return Error{file.string() + ": " + text.error().message, text.error().where};
    // A missing directory is more likely a typo than a wish: refuse it rather than create it.
    const std::filesystem::path directory =
        file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    std::error_code error;
    if (!std::filesystem::is_directory(directory, error))
      return Error{file.string() + ": cannot be written: " + directory.string() +
                   " is not a directory"};
    OutputFiles outputs;
    auto temporary = outputs.add(file);
    if (!temporary) return temporary.error();
    {
      std::ofstream stream(temporary.value(), std::ios::binary | std::ios::trunc);
      if (!stream) return Error{file.string() + ": cannot be written: " + std::strerror(errno)};
      stream.write(text.value().data(), static_cast<std::streamsize>(text.value().size()));
      stream.close();
      if (!stream) return Error{file.string() + ": writing failed: " + std::strerror(errno)};
    }
    return outputs.commit();
  } catch (const std::exception& e) {
    return Error{file.string() + ": " + e.what()};
  }
}

}  // namespace live::io
