// LIVE SDK, C++ layer: the host's services as a plugin instance sees them, MCM or decision unit.
//
// Header-only, C++17. Every call is safe on a host that lacks the service: it answers "none".
#ifndef LIVE_CPP_HOST_HPP
#define LIVE_CPP_HOST_HPP

#include <string>
#include <vector>

#include "../character.h"
#include "../host.h"

namespace live::sdk {

// The host's services, with the C struct's plumbing hidden.
class Host {
 public:
  explicit Host(const live_host* host) : host_(host) {}

  const live_host* c_host() const { return host_; }

  void log(live_log_level level, const std::string& message) const {
    if (host_ != nullptr && host_->log != nullptr) host_->log(host_, level, message.c_str());
  }

  // The blended pose of the previous frame, or false when the host has none for this character.
  bool previous_pose(uint32_t character, live_pose_snapshot& out) const {
    return host_ != nullptr && host_->get_previous_pose != nullptr &&
           host_->get_previous_pose(host_, character, &out) == LIVE_OK;
  }

  bool find_object(const char* name, live_scene_object& out) const {
    return host_ != nullptr && host_->find_object != nullptr &&
           host_->find_object(host_, name, &out) == LIVE_OK;
  }

  // The names of the scene's objects, in the scene's order (for messages and suggestions).
  std::vector<std::string> object_names() const {
    std::vector<std::string> names;
    if (host_ == nullptr || host_->object_count == nullptr || host_->get_object == nullptr) {
      return names;
    }
    const uint32_t count = host_->object_count(host_);
    for (uint32_t i = 0; i < count; ++i) {
      live_scene_object object{};
      if (host_->get_object(host_, i, &object) == LIVE_OK && object.name != nullptr)
        names.emplace_back(object.name);
    }
    return names;
  }

  // The scene's object names, quoted and separated by commas ("it has none" when there are
  // none): what a message refusing an object lists. Allocates.
  std::string quoted_object_names() const { return quoted_list(object_names()); }

  // The names of the clips in character `character`'s library (live.host.character/1).
  std::vector<std::string> clip_names(uint32_t character) const {
    const auto* library = host_ != nullptr && host_->get_extension != nullptr
                              ? static_cast<const live_host_character*>(
                                    host_->get_extension(host_, LIVE_HOST_CHARACTER_ID))
                              : nullptr;
    std::vector<std::string> names;
    if (library == nullptr || library->clip_count == nullptr || library->get_clip == nullptr)
      return names;
    const uint32_t count = library->clip_count(host_, character);
    for (uint32_t c = 0; c < count; ++c) {
      live_clip_view view{};
      if (library->get_clip(host_, character, c, &view) == LIVE_OK && view.name != nullptr)
        names.emplace_back(view.name);
    }
    return names;
  }

  // The same, quoted and separated by commas, as a refusal lists them. Allocates.
  std::string quoted_clip_names(uint32_t character) const {
    return quoted_list(clip_names(character));
  }

  live_clock clock() const {
    live_clock clock{};
    if (host_ != nullptr && host_->get_clock != nullptr) host_->get_clock(host_, &clock);
    return clock;
  }

 private:
  static std::string quoted_list(const std::vector<std::string>& names) {
    std::string list;
    for (const std::string& name : names)
      list += (list.empty() ? "\"" : ", \"") + name + "\"";
    return list.empty() ? "it has none" : list;
  }

  const live_host* host_;
};

}  // namespace live::sdk

#endif  // LIVE_CPP_HOST_HPP
