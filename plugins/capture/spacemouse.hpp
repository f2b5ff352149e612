// 3D mice of the 3Dconnexion SpaceMouse family: which devices they are, how their HID input
// reports read, and what their axes mean in LIVE's frame. Used alike for a live device (reports
// from hidapi) and a replay (reports from a file), so that both go through the same code.
//
// Report layouts (hidraw gives the report id as the first byte):
//   older devices (SpaceNavigator, SpacePilot, SpaceExplorer...):
//     report 1: translation x, y, z as three little-endian int16 (7 bytes with the id)
//     report 2: rotation rx, ry, rz as three little-endian int16 (7 bytes)
//   newer devices (SpaceMouse Wireless, Pro Wireless, Compact, Enterprise...):
//     report 1: all six axes x, y, z, rx, ry, rz (13 bytes); they send no report 2
//   both: report 3: the buttons, a little-endian bit mask (bit 0 = button 1), 1 to 4 bytes.
// The layout is told by the length of report 1, so no table of products is needed for it.
// Other reports (LEDs, battery) are ignored.
//
// The device's axes (its own HID frame, right-handed): x to the right, y towards the user, z down;
// pushing the cap right gives +x, pulling it towards you +y, pressing it down +z; rotations
// follow the right-hand rule about the same axes. LIVE's frame is right-handed with Y up and Z
// towards the viewer (glTF), so, for a user facing the screen:
//   LIVE X = device x,  LIVE Y = -device z,  LIVE Z = device y   (for translations and rotations).
#ifndef LIVE_CAPTURE_SPACEMOUSE_HPP
#define LIVE_CAPTURE_SPACEMOUSE_HPP

#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

namespace live::capture {

inline constexpr uint16_t kLogitechVendor = 0x046d;     // 3Dconnexion's devices before 2011
inline constexpr uint16_t k3dconnexionVendor = 0x256f;  // 3Dconnexion's own vendor id
inline constexpr size_t kMaxReportSize = 64;            // a full-speed USB HID report

// The model's name when (vendor, product) is a 3D mouse LIVE drives, else nullptr. Every product
// of vendor 0x256f is one ("3Dconnexion device" for ids not in the table); under 0x046d only the
// listed products are.
const char* spacemouse_model(uint16_t vendor, uint16_t product);
inline bool is_spacemouse(uint16_t vendor, uint16_t product) {
  return spacemouse_model(vendor, product) != nullptr;
}

// The axes in the device's HID order: x, y, z, rx, ry, rz (raw counts), and the buttons.
struct SpaceMouseState {
  int16_t axes[6] = {0, 0, 0, 0, 0, 0};
  uint32_t buttons = 0;
};

enum class ReportKind { translation, rotation, six_axes, buttons, ignored };

// Reads one input report into `state` (only the fields the report carries change). A report too
// short for its id, or of an id that carries no axis or button, is `ignored`.
ReportKind parse_spacemouse_report(const uint8_t* data, size_t size, SpaceMouseState& state);

// How raw counts become speeds.
struct RateSettings {
  double full_scale = 350.0;       // counts of full deflection (the usual logical maximum)
  double dead_zone = 0.05;         // fraction of full scale read as zero
  double rotation_speed = 1.5708;  // rad/s at full deflection
  double translation_speed = 0.5;  // m/s at full deflection
  double axis_scale[6] = {1, 1, 1, 1, 1, 1};  // per LIVE axis: tx, ty, tz, rx, ry, rz
};

// One axis as a fraction of full deflection in [-1, 1]: zero inside the dead zone, then rising
// linearly from the dead zone's edge (so that speed does not jump there) to 1 at full scale,
// held at 1 beyond it.
double shaped_axis(int16_t raw, double full_scale, double dead_zone);

// The velocities the state asks for, in LIVE's axes: metres per second and radians per second
// (an angular velocity vector: the axis times the speed).
struct Velocity {
  glm::dvec3 linear{0.0};
  glm::dvec3 angular{0.0};
};
Velocity velocity_of(const SpaceMouseState& state, const RateSettings& settings);

// The device's HID axes as a vector in LIVE's frame (see the top of this file).
inline glm::dvec3 to_live_axes(double x, double y, double z) {
  return glm::dvec3(x, -z, y);
}

}  // namespace live::capture

#endif  // LIVE_CAPTURE_SPACEMOUSE_HPP
