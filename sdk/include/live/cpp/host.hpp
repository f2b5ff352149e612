// LIVE SDK, C++ layer: the host's services as a plugin instance sees them, MCM or decision unit.
//
// Header-only, C++17. Every call is safe on a host that lacks the service: it answers "none".
#ifndef LIVE_CPP_HOST_HPP
#define LIVE_CPP_HOST_HPP

#include <string>
#include <vector>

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

  live_clock clock() const {
    live_clock clock{};
    if (host_ != nullptr && host_->get_clock != nullptr) host_->get_clock(host_, &clock);
    return clock;
  }

 private:
  const live_host* host_;
};

}  // namespace live::sdk

#endif  // LIVE_CPP_HOST_HPP
