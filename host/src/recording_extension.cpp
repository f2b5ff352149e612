// The host extension live.host.recording/1: the session's recordings (recorder.hpp), begun and
// ended by plugins. A plugin's recording is an ordinary one of the session: the same checks as a
// task file's `record` entry, the same clip in the character's library when it ends.
#include <live/cpp/params.hpp>

#include <cmath>
#include <exception>
#include <string>

#include "live/host/session.hpp"

namespace live {

namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() > suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

live_status refuse(live_error* error, const std::string& message) {
  return sdk::fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr, message);
}

}  // namespace

const live_host_recording* Session::recording_extension() {
  static constexpr live_host_recording kExtension{&host_begin_recording, &host_end_recording,
                                                  &host_recording_stored};
  return &kExtension;
}

live_status Session::host_begin_recording(const live_host* host,
                                          const live_recording_request* request,
                                          uint32_t* recording, live_error* error) {
  if (host == nullptr || request == nullptr || recording == nullptr)
    return refuse(error, "begin: no host, request or handle was given");
  try {
    Session& session = self(host);
    if (request->character >= session.scene_.characters.size()) {
      return refuse(error, "the scene has no character " + std::to_string(request->character));
    }
    const SceneCharacter& character = session.scene_.characters[request->character];
    if (request->bone_count > 0 && request->bones == nullptr)
      return refuse(error, "the request has a bone count but no bones");
    RecordSpec spec;
    spec.character = character.name;
    for (uint32_t i = 0; i < request->bone_count; ++i) {
      const uint32_t bone = request->bones[i];
      if (bone >= character.skeleton->bone_count()) {
        return refuse(error, "bones[" + std::to_string(i) + "]: " + std::to_string(bone) +
                                 " is not a bone of '" + character.name + "' (it has " +
                                 std::to_string(character.skeleton->bone_count()) + ")");
      }
      spec.bones.push_back(character.skeleton->bone_name(bone));
    }
    spec.clip = request->clip != nullptr ? request->clip : "";
    // Frames already computed are gone: a start in the past counts from the current frame.
    const double now = static_cast<double>(session.clock_frame_) / session.settings_.fps;
    spec.start = std::isfinite(request->start) ? std::max(request->start, now) : request->start;
    spec.end = request->end;
    const std::string save = request->save != nullptr ? request->save : "";
    if (!save.empty() && !ends_with(save, ".glb") && !ends_with(save, ".bvh")) {
      return refuse(error, "save: expected a .glb or .bvh file name, found \"" + save + "\"");
    }
    auto added = session.add_recording(spec);
    if (!added) {
      const Error& why = added.error();
      return refuse(error, why.where.empty() ? why.message : why.where + ": " + why.message);
    }
    session.recordings_[added.value()].save = save;
    *recording = static_cast<uint32_t>(added.value());
    return LIVE_OK;
  } catch (const std::exception& e) {
    return sdk::fail(error, LIVE_ERROR_INTERNAL, nullptr, std::string("exception: ") + e.what());
  }
}

live_status Session::host_end_recording(const live_host* host, uint32_t recording, double time,
                                        live_error* error) {
  if (host == nullptr) return refuse(error, "end: no host was given");
  Session& session = self(host);
  if (recording >= session.recordings_.size()) {
    return sdk::fail(error, LIVE_ERROR_NOT_FOUND, nullptr,
                     "end: there is no recording " + std::to_string(recording));
  }
  Recording& r = session.recordings_[recording];
  // NaN compares false: it changes nothing, like a time past the end.
  if (time < r.stop) r.stop = time;
  return LIVE_OK;
}

live_status Session::host_recording_stored(const live_host* host, uint32_t recording,
                                           bool* stored) {
  if (host == nullptr || stored == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  const Session& session = self(host);
  if (recording >= session.recordings_.size()) return LIVE_ERROR_NOT_FOUND;
  *stored = session.recordings_[recording].stored;
  return LIVE_OK;
}

}  // namespace live
