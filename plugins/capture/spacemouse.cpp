#include "spacemouse.hpp"

#include <algorithm>
#include <cmath>

namespace live::capture {

namespace {

struct Model {
  uint16_t vendor, product;
  const char* name;
};

// Product ids as the Linux kernel's and spacenavd's device tables list them.
constexpr Model kModels[] = {
    {kLogitechVendor, 0xc603, "SpaceMouse Plus XT"},
    {kLogitechVendor, 0xc605, "CADman"},
    {kLogitechVendor, 0xc606, "SpaceMouse Classic"},
    {kLogitechVendor, 0xc621, "SpaceBall 5000"},
    {kLogitechVendor, 0xc623, "SpaceTraveler"},
    {kLogitechVendor, 0xc625, "SpacePilot"},
    {kLogitechVendor, 0xc626, "SpaceNavigator"},
    {kLogitechVendor, 0xc627, "SpaceExplorer"},
    {kLogitechVendor, 0xc628, "SpaceNavigator for Notebooks"},
    {kLogitechVendor, 0xc629, "SpacePilot Pro"},
    {kLogitechVendor, 0xc62b, "SpaceMouse Pro"},
    {k3dconnexionVendor, 0xc62e, "SpaceMouse Wireless (cable)"},
    {k3dconnexionVendor, 0xc62f, "SpaceMouse Wireless (receiver)"},
    {k3dconnexionVendor, 0xc631, "SpaceMouse Pro Wireless (cable)"},
    {k3dconnexionVendor, 0xc632, "SpaceMouse Pro Wireless (receiver)"},
    {k3dconnexionVendor, 0xc633, "SpaceMouse Enterprise"},
    {k3dconnexionVendor, 0xc635, "SpaceMouse Compact"},
    {k3dconnexionVendor, 0xc636, "SpaceMouse Module"},
    {k3dconnexionVendor, 0xc652, "Universal Receiver"},
};

int16_t read_int16(const uint8_t* bytes) {
  return static_cast<int16_t>(static_cast<uint16_t>(bytes[0]) | static_cast<uint16_t>(bytes[1])
                                                                    << 8);
}

}  // namespace

const char* spacemouse_model(uint16_t vendor, uint16_t product) {
  for (const Model& model : kModels) {
    if (model.vendor == vendor && model.product == product) return model.name;
  }
  return vendor == k3dconnexionVendor ? "3Dconnexion device" : nullptr;
}

ReportKind parse_spacemouse_report(const uint8_t* data, size_t size, SpaceMouseState& state) {
  if (data == nullptr || size < 2) return ReportKind::ignored;
  switch (data[0]) {
    case 1:
      if (size >= 13) {
        for (int axis = 0; axis < 6; ++axis)
          state.axes[axis] = read_int16(data + 1 + 2 * axis);
        return ReportKind::six_axes;
      }
      if (size < 7) return ReportKind::ignored;
      for (int axis = 0; axis < 3; ++axis)
        state.axes[axis] = read_int16(data + 1 + 2 * axis);
      return ReportKind::translation;
    case 2:
      if (size < 7) return ReportKind::ignored;
      for (int axis = 0; axis < 3; ++axis)
        state.axes[3 + axis] = read_int16(data + 1 + 2 * axis);
      return ReportKind::rotation;
    case 3: {
      uint32_t buttons = 0;
      const size_t bytes = std::min<size_t>(size - 1, 4);
      for (size_t i = 0; i < bytes; ++i)
        buttons |= static_cast<uint32_t>(data[1 + i]) << (8 * i);
      state.buttons = buttons;
      return ReportKind::buttons;
    }
    default:
      return ReportKind::ignored;
  }
}

double shaped_axis(int16_t raw, double full_scale, double dead_zone) {
  const double fraction = std::clamp(static_cast<double>(raw) / full_scale, -1.0, 1.0);
  const double magnitude = std::fabs(fraction);
  if (magnitude <= dead_zone) return 0.0;
  return std::copysign((magnitude - dead_zone) / (1.0 - dead_zone), fraction);
}

Velocity velocity_of(const SpaceMouseState& state, const RateSettings& settings) {
  double shaped[6];
  for (int axis = 0; axis < 6; ++axis) {
    shaped[axis] = shaped_axis(state.axes[axis], settings.full_scale, settings.dead_zone);
  }
  Velocity velocity;
  velocity.linear = to_live_axes(shaped[0], shaped[1], shaped[2]) * settings.translation_speed;
  velocity.angular = to_live_axes(shaped[3], shaped[4], shaped[5]) * settings.rotation_speed;
  for (int axis = 0; axis < 3; ++axis) {
    velocity.linear[axis] *= settings.axis_scale[axis];
    velocity.angular[axis] *= settings.axis_scale[3 + axis];
  }
  return velocity;
}

}  // namespace live::capture
