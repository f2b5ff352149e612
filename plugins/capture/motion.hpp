// How device input becomes a bone's motion: rate control for 3D mice (velocities integrated into
// the bone's orientation and the root's position) and absolute mapping for trackers (each
// reading relative to the one taken at calibration, applied to the bone's pose at that moment).
//
// `Axes` says in which frame the device's axes act on the bone:
//   world:  the world's (LIVE's X right, Y up, Z towards the viewer), whatever the parents do;
//   parent: the bone's parent frame (the frame its local rotation is expressed in);
//   bone:   the bone's own frame, so that "turn right" is about the bone's own axis.
#ifndef LIVE_CAPTURE_MOTION_HPP
#define LIVE_CAPTURE_MOTION_HPP

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace live::capture {

enum class Axes { world, parent, bone };

// The rotation of an angular velocity (axis times rad/s) held for `dt` seconds.
glm::dquat rotation_over(const glm::dvec3& angular, double dt);

// The bone's new local rotation after turning at `angular` for `dt` in `axes`. `parent_world` is
// the parent's world rotation (identity for the root).
glm::dquat integrate_rotation(const glm::dquat& local, const glm::dvec3& angular, double dt,
                              Axes axes, const glm::dquat& parent_world);

// The root's new world position after moving at `linear` for `dt` in `axes`; `bone_world` is the
// root bone's world rotation (used by Axes::bone).
glm::dvec3 integrate_translation(const glm::dvec3& root, const glm::dvec3& linear, double dt,
                                 Axes axes, const glm::dquat& bone_world);

// A tracker sensor's reference: its reading and the bone's pose when the task took it.
struct TrackerCalibration {
  glm::dquat sensor_rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 sensor_position{0.0};
  glm::dquat local{1.0, 0.0, 0.0, 0.0};  // the bone's local rotation
  glm::dquat world{1.0, 0.0, 0.0, 0.0};  // its world rotation: parent_world * local
  glm::dvec3 root{0.0};                  // the root's world position
};

// The bone's local rotation for a sensor reading: the sensor's turn since calibration, applied to
// the bone's calibrated pose in `axes`. With Axes::world the bone keeps its world orientation
// relative to the sensor even when its parents move (`parent_world` is the parent's now).
glm::dquat tracked_rotation(const TrackerCalibration& calibration,
                            const glm::dquat& sensor_rotation, Axes axes,
                            const glm::dquat& parent_world);

// The root's world position for a sensor position: the calibrated root plus the sensor's move
// since calibration, times `scale` (tracker units to metres); with Axes::bone the move is read in
// the sensor's calibrated frame and applied in the bone's.
glm::dvec3 tracked_root(const TrackerCalibration& calibration, const glm::dvec3& sensor_position,
                        double scale, Axes axes);

}  // namespace live::capture

#endif  // LIVE_CAPTURE_MOTION_HPP
