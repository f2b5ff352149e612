// Rate control and tracker mapping (motion.hpp): velocities integrated over time in each frame of
// axes, and absolute readings relative to their calibration. Expected values are rotations
// composed by hand from their axis and angle.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "motion.hpp"

namespace live::capture {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::dquat about(double degrees, glm::dvec3 axis) {
  return glm::angleAxis(degrees * kPi / 180.0, glm::normalize(axis));
}

// The angle between two rotations, in degrees.
double degrees_between(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat r = glm::conjugate(a) * b;
  return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::fabs(r.w)) * 180.0 / kPi;
}

const glm::dvec3 kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

TEST(CaptureMotion, ConstantAngularVelocityIntegratesToSpeedTimesTime) {
  // 90 deg/s about Y for one second, in one step or in 30 and in 1000: always 90 degrees, since
  // a constant turn about one axis composes exactly.
  const glm::dvec3 angular = kY * (kPi / 2.0);
  for (int steps : {1, 30, 1000}) {
    glm::dquat local(1, 0, 0, 0);
    for (int i = 0; i < steps; ++i)
      local = integrate_rotation(local, angular, 1.0 / steps, Axes::parent, glm::dquat(1, 0, 0, 0));
    EXPECT_LT(degrees_between(local, about(90, kY)), 1e-9) << steps << " steps";
  }
  // Zero velocity or zero time leave the rotation alone.
  const glm::dquat start = about(30, kX);
  EXPECT_LT(degrees_between(
                integrate_rotation(start, glm::dvec3(0), 1.0, Axes::world, glm::dquat(1, 0, 0, 0)),
                start),
            1e-12);
  EXPECT_LT(
      degrees_between(integrate_rotation(start, angular, 0.0, Axes::world, about(10, kZ)), start),
      1e-12);
}

TEST(CaptureMotion, TheAxesFrameDecidesWhereTheTurnIsApplied) {
  const glm::dquat local = about(90, kX);       // the bone is turned 90 degrees about X
  const glm::dquat parent = about(90, kZ);      // and its parent 90 degrees about Z
  const glm::dvec3 angular = kY * (kPi / 2.0);  // 90 degrees about Y over one second
  // parent: turn * local; bone: local * turn.
  EXPECT_LT(degrees_between(integrate_rotation(local, angular, 1.0, Axes::parent, parent),
                            about(90, kY) * local),
            1e-9);
  EXPECT_LT(degrees_between(integrate_rotation(local, angular, 1.0, Axes::bone, parent),
                            local * about(90, kY)),
            1e-9);
  // world: the bone's world rotation (parent * local) turns by 90 degrees about the world's Y.
  const glm::dquat turned = integrate_rotation(local, angular, 1.0, Axes::world, parent);
  EXPECT_LT(degrees_between(parent * turned, about(90, kY) * parent * local), 1e-9);
  // These are three different rotations here.
  EXPECT_GT(degrees_between(about(90, kY) * local, local * about(90, kY)), 1.0);
}

TEST(CaptureMotion, TranslationIntegratesInTheWorldOrInTheBonesFrame) {
  const glm::dvec3 root(0, 1, 0);
  EXPECT_EQ(integrate_translation(root, glm::dvec3(0.5, 0, 0), 2.0, Axes::world, about(90, kY)),
            glm::dvec3(1, 1, 0));
  EXPECT_EQ(integrate_translation(root, glm::dvec3(0.5, 0, 0), 2.0, Axes::parent, about(90, kY)),
            glm::dvec3(1, 1, 0));
  // In the frame of a bone turned 90 degrees about Y, its +X is the world's -Z.
  const glm::dvec3 moved =
      integrate_translation(root, glm::dvec3(0.5, 0, 0), 2.0, Axes::bone, about(90, kY));
  EXPECT_NEAR(glm::length(moved - glm::dvec3(0, 1, -1)), 0.0, 1e-12);
}

TEST(CaptureMotion, ATrackerReadingEqualToItsCalibrationGivesTheCalibratedPose) {
  TrackerCalibration calibration;
  calibration.sensor_rotation = about(40, glm::dvec3(1, 2, 3));
  calibration.sensor_position = glm::dvec3(0.3, 0.2, 0.1);
  calibration.local = about(25, kX);
  const glm::dquat parent = about(-30, kZ);
  calibration.world = parent * calibration.local;
  calibration.root = glm::dvec3(0, 0.9, 0);
  for (Axes axes : {Axes::world, Axes::parent, Axes::bone}) {
    EXPECT_LT(
        degrees_between(tracked_rotation(calibration, calibration.sensor_rotation, axes, parent),
                        calibration.local),
        1e-9);
    EXPECT_NEAR(glm::length(tracked_root(calibration, calibration.sensor_position, 0.01, axes) -
                            calibration.root),
                0.0, 1e-15);
  }
}

TEST(CaptureMotion, ATrackerTurnIsAppliedRelativeToTheCalibration) {
  TrackerCalibration calibration;
  calibration.sensor_rotation = about(20, kZ);
  calibration.local = about(30, kX);
  calibration.world = calibration.local;  // a root: no parent
  const glm::dquat identity(1, 0, 0, 0);
  // The sensor turns a further 90 degrees about Y, in the tracker's (world) frame.
  const glm::dquat reading = about(90, kY) * calibration.sensor_rotation;
  EXPECT_LT(degrees_between(tracked_rotation(calibration, reading, Axes::world, identity),
                            about(90, kY) * calibration.local),
            1e-9);
  EXPECT_LT(degrees_between(tracked_rotation(calibration, reading, Axes::parent, identity),
                            about(90, kY) * calibration.local),
            1e-9);
  // In the bone's frame: the turn as the sensor's own frame sees it, r0^-1 * r.
  EXPECT_LT(
      degrees_between(tracked_rotation(calibration, reading, Axes::bone, identity),
                      calibration.local * (glm::conjugate(calibration.sensor_rotation) * reading)),
      1e-9);
  // With Axes::world, a parent that has turned since calibration is undone: the bone's world
  // orientation follows the sensor alone.
  const glm::dquat parent_now = about(45, kX);
  const glm::dquat local = tracked_rotation(calibration, reading, Axes::world, parent_now);
  EXPECT_LT(degrees_between(parent_now * local, about(90, kY) * calibration.world), 1e-9);
}

TEST(CaptureMotion, TrackerPositionsMoveTheRootByTheirScale) {
  TrackerCalibration calibration;
  calibration.sensor_position = glm::dvec3(10, 20, 30);  // centimetres
  calibration.root = glm::dvec3(0, 0.95, 0);
  const glm::dvec3 root = tracked_root(calibration, glm::dvec3(60, 20, 30), 0.01, Axes::world);
  EXPECT_NEAR(glm::length(root - glm::dvec3(0.5, 0.95, 0)), 0.0, 1e-12);
}

}  // namespace
}  // namespace live::capture
