// 3D mouse reports, as spacemouse.hpp documents them: both layouts, the buttons, the device ids,
// the dead zone, and the axes mapped into LIVE's frame with their signs.
#include <gtest/gtest.h>

#include <cmath>

#include "spacemouse.hpp"

namespace live::capture {
namespace {

TEST(CaptureSpaceMouse, OlderLayoutReadsTranslationAndRotationFromReportsOneAndTwo) {
  SpaceMouseState state;
  // x = 0x015e = 350, y = 0xfff6 = -10, z = 0x0100 = 256 (little-endian int16).
  const uint8_t translation[] = {0x01, 0x5e, 0x01, 0xf6, 0xff, 0x00, 0x01};
  EXPECT_EQ(parse_spacemouse_report(translation, sizeof translation, state),
            ReportKind::translation);
  EXPECT_EQ(state.axes[0], 350);
  EXPECT_EQ(state.axes[1], -10);
  EXPECT_EQ(state.axes[2], 256);
  EXPECT_EQ(state.axes[3], 0);  // the rotation is untouched
  // rx = 0x8000 = -32768, ry = 0x7fff = 32767, rz = 0xffff = -1.
  const uint8_t rotation[] = {0x02, 0x00, 0x80, 0xff, 0x7f, 0xff, 0xff};
  EXPECT_EQ(parse_spacemouse_report(rotation, sizeof rotation, state), ReportKind::rotation);
  EXPECT_EQ(state.axes[3], -32768);
  EXPECT_EQ(state.axes[4], 32767);
  EXPECT_EQ(state.axes[5], -1);
  EXPECT_EQ(state.axes[0], 350);  // the translation is kept
}

TEST(CaptureSpaceMouse, NewerLayoutReadsAllSixAxesFromReportOne) {
  SpaceMouseState state;
  // x..rz = 1, -2, 3, -4, 5, -350.
  const uint8_t report[] = {0x01, 0x01, 0x00, 0xfe, 0xff, 0x03, 0x00,
                            0xfc, 0xff, 0x05, 0x00, 0xa2, 0xfe};
  EXPECT_EQ(parse_spacemouse_report(report, sizeof report, state), ReportKind::six_axes);
  const int16_t expected[6] = {1, -2, 3, -4, 5, -350};
  for (int axis = 0; axis < 6; ++axis)
    EXPECT_EQ(state.axes[axis], expected[axis]) << axis;
}

TEST(CaptureSpaceMouse, ButtonsAreALittleEndianBitMask) {
  SpaceMouseState state;
  const uint8_t one[] = {0x03, 0x01};
  EXPECT_EQ(parse_spacemouse_report(one, sizeof one, state), ReportKind::buttons);
  EXPECT_EQ(state.buttons, 1u);
  const uint8_t both[] = {0x03, 0x03, 0x00};
  parse_spacemouse_report(both, sizeof both, state);
  EXPECT_EQ(state.buttons, 3u);
  // A SpaceMouse Pro's button 13 (bit 12) is in the second byte; the fourth byte's top bit is 31.
  const uint8_t wide[] = {0x03, 0x00, 0x10, 0x00, 0x80};
  parse_spacemouse_report(wide, sizeof wide, state);
  EXPECT_EQ(state.buttons, (1u << 12) | (1u << 31));
  const uint8_t released[] = {0x03, 0x00};
  parse_spacemouse_report(released, sizeof released, state);
  EXPECT_EQ(state.buttons, 0u);
}

TEST(CaptureSpaceMouse, ShortAndOtherReportsChangeNothing) {
  SpaceMouseState state;
  state.axes[0] = 7;
  state.buttons = 5;
  const uint8_t short_translation[] = {0x01, 0x5e, 0x01};
  const uint8_t short_rotation[] = {0x02, 0x5e, 0x01, 0x00, 0x00, 0x00};
  const uint8_t led[] = {0x04, 0x01};
  const uint8_t battery[] = {0x17, 0x64};
  const uint8_t id_only[] = {0x03};
  for (const auto& [data, size] :
       {std::pair{short_translation, sizeof short_translation},
        std::pair{short_rotation, sizeof short_rotation}, std::pair{led, sizeof led},
        std::pair{battery, sizeof battery}, std::pair{id_only, sizeof id_only}}) {
    EXPECT_EQ(parse_spacemouse_report(data, size, state), ReportKind::ignored);
  }
  EXPECT_EQ(parse_spacemouse_report(nullptr, 7, state), ReportKind::ignored);
  EXPECT_EQ(state.axes[0], 7);
  EXPECT_EQ(state.buttons, 5u);
}

TEST(CaptureSpaceMouse, KnowsTheFamilysVendorAndProductIds) {
  EXPECT_STREQ(spacemouse_model(0x046d, 0xc626), "SpaceNavigator");
  EXPECT_STREQ(spacemouse_model(0x256f, 0xc635), "SpaceMouse Compact");
  // Every 3Dconnexion product is one; a Logitech keyboard or an unknown vendor is not.
  EXPECT_TRUE(is_spacemouse(0x256f, 0x1234));
  EXPECT_FALSE(is_spacemouse(0x046d, 0xc31c));
  EXPECT_FALSE(is_spacemouse(0x1234, 0xc626));
}

TEST(CaptureSpaceMouse, DeadZoneReadsSmallDeflectionsAsZeroAndRisesWithoutAJump) {
  // 5% of 350 counts is 17.5 counts.
  EXPECT_EQ(shaped_axis(0, 350, 0.05), 0.0);
  EXPECT_EQ(shaped_axis(17, 350, 0.05), 0.0);
  EXPECT_EQ(shaped_axis(-17, 350, 0.05), 0.0);
  // Just past the edge the speed is near zero, not 5%: (18/350 - 0.05) / 0.95.
  EXPECT_NEAR(shaped_axis(18, 350, 0.05), (18.0 / 350.0 - 0.05) / 0.95, 1e-12);
  EXPECT_LT(shaped_axis(18, 350, 0.05), 0.002);
  // Half deflection: (0.5 - 0.05) / 0.95.
  EXPECT_NEAR(shaped_axis(175, 350, 0.05), 0.45 / 0.95, 1e-12);
  EXPECT_NEAR(shaped_axis(-175, 350, 0.05), -0.45 / 0.95, 1e-12);
  EXPECT_DOUBLE_EQ(shaped_axis(350, 350, 0.05), 1.0);
  // Beyond full scale (some devices reach 500 counts) it is held at full speed.
  EXPECT_DOUBLE_EQ(shaped_axis(500, 350, 0.05), 1.0);
  EXPECT_DOUBLE_EQ(shaped_axis(-32768, 350, 0.05), -1.0);
  // No dead zone: linear from zero.
  EXPECT_DOUBLE_EQ(shaped_axis(35, 350, 0.0), 0.1);
}

TEST(CaptureSpaceMouse, AxesMapIntoLiveFrameWithTheirDocumentedSigns) {
  RateSettings settings;
  settings.dead_zone = 0.0;
  settings.translation_speed = 2.0;
  settings.rotation_speed = 3.0;
  auto velocity = [&](int axis, int16_t value) {
    SpaceMouseState state;
    state.axes[axis] = value;
    return velocity_of(state, settings);
  };
  // Device x right -> LIVE +X; y towards the user -> LIVE +Z; z down -> LIVE -Y.
  EXPECT_EQ(velocity(0, 350).linear, glm::dvec3(2, 0, 0));
  EXPECT_EQ(velocity(1, 350).linear, glm::dvec3(0, 0, 2));
  EXPECT_EQ(velocity(2, 350).linear, glm::dvec3(0, -2, 0));
  // Rotations about the same axes, right-hand rule.
  EXPECT_EQ(velocity(3, 350).angular, glm::dvec3(3, 0, 0));
  EXPECT_EQ(velocity(4, 350).angular, glm::dvec3(0, 0, 3));
  EXPECT_EQ(velocity(5, 350).angular, glm::dvec3(0, -3, 0));
  // Pressing the cap down (+z) moves down; lifting it (-z) moves up.
  EXPECT_EQ(velocity(2, -350).linear, glm::dvec3(0, 2, 0));
  EXPECT_EQ(velocity(0, 350).angular, glm::dvec3(0));
}

TEST(CaptureSpaceMouse, AxisScaleFlipsAndLocksLiveAxes) {
  RateSettings settings;
  settings.dead_zone = 0.0;
  settings.translation_speed = 1.0;
  settings.rotation_speed = 1.0;
  const double scale[6] = {-1, 0, 2, 1, -1, 0.5};
  for (int axis = 0; axis < 6; ++axis)
    settings.axis_scale[axis] = scale[axis];
  SpaceMouseState state;
  for (int16_t& axis : state.axes)
    axis = 350;
  const Velocity v = velocity_of(state, settings);
  // Unscaled: linear (1, -1, 1) and angular (1, -1, 1) in LIVE axes (see the mapping above).
  EXPECT_EQ(v.linear, glm::dvec3(-1, 0, 2));
  EXPECT_EQ(v.angular, glm::dvec3(1, 1, 0.5));
}

}  // namespace
}  // namespace live::capture
