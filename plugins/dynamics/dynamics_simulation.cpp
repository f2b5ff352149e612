#include "dynamics_simulation.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace live::dynamics {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Collision groups: the bodies touch the ground, never each other (self-collision is off too).
constexpr int kBodyGroup = 1 << 6;
constexpr int kGroundGroup = 1 << 7;
constexpr double kFriction = 0.8;
// A joint's own oscillation (sqrt(k / I) for its solid alone) is kept within half a radian per
// substep, well inside the semi-implicit Euler integrator's limit of 2.
constexpr double kStiffnessCap = 0.25;
// The base's acceleration is a finite difference of the kinematic pose: a pose that jumps would
// give a spike that no body could take, so it is bounded (20 g).
constexpr double kMaxBaseAcceleration = 200.0;
// The dampers' conjugate gradient (Simulation::damp()): at most this many steps, fewer once the
// residual's (preconditioned) square norm is this fraction of the first.
constexpr int kDampingIterations = 8;
constexpr double kDampingTolerance = 1e-6;

btVector3 bt(const glm::dvec3& v) {
  return btVector3(v.x, v.y, v.z);
}
btQuaternion bt(const glm::dquat& q) {
  return btQuaternion(q.x, q.y, q.z, q.w);
}
glm::dvec3 to_glm(const btVector3& v) {
  return glm::dvec3(v.x(), v.y(), v.z());
}
glm::dquat to_glm(const btQuaternion& q) {
  return glm::dquat(q.w(), q.x(), q.y(), q.z());
}

glm::dquat unit_or_identity(const glm::dquat& q) {
  const double length = glm::length(q);
  if (!(length > 1e-12) || !std::isfinite(length)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  return q / length;
}

// The rotation vector (axis times angle, angle in [0, pi]) of a unit quaternion.
glm::dvec3 rotation_vector(glm::dquat q) {
  if (q.w < 0.0) q = -q;
  const glm::dvec3 v(q.x, q.y, q.z);
  const double s = glm::length(v);
  if (s < 1e-12) return 2.0 * v;  // the small-angle limit
  return v * (2.0 * std::atan2(s, q.w) / s);
}

glm::dquat rotation_between(const glm::dvec3& from, const glm::dvec3& to) {
  const glm::dvec3 a = glm::normalize(from), b = glm::normalize(to);
  const double d = glm::dot(a, b);
  if (d > 1.0 - 1e-12) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  if (d < -1.0 + 1e-12) {
    const glm::dvec3 side = std::fabs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 axis = glm::normalize(glm::cross(a, side));
    return glm::dquat(0.0, axis.x, axis.y, axis.z);
  }
  const glm::dvec3 c = glm::cross(a, b);
  return glm::normalize(glm::dquat(1.0 + d, c.x, c.y, c.z));
}

glm::dquat to_dquat(const live_quat& q) {
  return unit_or_identity(glm::dquat(q.w, q.x, q.y, q.z));
}
glm::dvec3 to_dvec3(const live_vec3& v) {
  return glm::dvec3(v.x, v.y, v.z);
}

}  // namespace

CharacterBody character_body(const live_skeleton& skeleton,
                             const live_bone_properties* properties) {
  CharacterBody body;
  body.bones.resize(skeleton.bone_count);
  for (uint32_t b = 0; b < skeleton.bone_count; ++b) {
    body.names.push_back(skeleton.bone_names[b] != nullptr ? skeleton.bone_names[b] : "");
    BoneBody& bone = body.bones[b];
    bone.parent = skeleton.parents[b];
    bone.offset = to_dvec3(skeleton.rest_offsets[b]);
    bone.rest_rotation = to_dquat(skeleton.rest_rotations[b]);
    if (properties != nullptr) {
      const live_bone_properties& p = properties[b];
      bone.mass = p.mass > 0.0f && std::isfinite(p.mass) ? p.mass : 1.0;
      bone.stiffness = std::max(0.0, static_cast<double>(p.stiffness));
      bone.damping = std::max(0.0, static_cast<double>(p.damping));
      bone.limit = live::ik::limit_from(p);
      bone.shape = p.shape == LIVE_SHAPE_BOX ? LIVE_SHAPE_BOX : LIVE_SHAPE_CAPSULE;
      bone.shape_size = glm::max(to_dvec3(p.shape_size), glm::dvec3(0.0));
      bone.shape_center = to_dvec3(p.shape_center);
      const glm::dvec3 axis = to_dvec3(p.twist_axis);
      bone.shape_axis = glm::length(axis) > 1e-9 ? glm::normalize(axis) : glm::dvec3(0, 1, 0);
      if (bone.shape == LIVE_SHAPE_CAPSULE && !(bone.shape_size.x > 0.0)) bone.shape_size.x = 0.02;
      if (bone.shape == LIVE_SHAPE_BOX)
        bone.shape_size = glm::max(bone.shape_size, glm::dvec3(0.01));
      continue;
    }
    // Without the host's properties: a thin capsule from the joint to the first child.
    glm::dvec3 child(0.0, 0.1, 0.0);
    for (uint32_t c = b + 1; c < skeleton.bone_count; ++c) {
      if (skeleton.parents[c] == static_cast<int32_t>(b)) {
        const glm::dvec3 offset = to_dvec3(skeleton.rest_offsets[c]);
        if (glm::length(offset) > 1e-6) child = offset;
        break;
      }
    }
    const double length = glm::length(child);
    bone.mass = 1.0;
    bone.stiffness = 30.0 + 20.0 * bone.mass;
    bone.damping = 0.1 * bone.stiffness;
    bone.shape = LIVE_SHAPE_CAPSULE;
    const double radius = std::min(0.04, 0.25 * length);
    bone.shape_size = glm::dvec3(radius, std::max(0.0, length - 2.0 * radius), 0.0);
    bone.shape_center = 0.5 * child;
    bone.shape_axis = child / length;
  }
  return body;
}

glm::dvec3 bone_inertia(const BoneBody& bone) {
  const double m = bone.mass;
  if (bone.shape == LIVE_SHAPE_BOX) {
    const glm::dvec3 s = bone.shape_size * bone.shape_size;
    return m / 12.0 * glm::dvec3(s.y + s.z, s.x + s.z, s.x + s.y);
  }
  // A capsule: a cylinder of length h and two hemispheres of radius r, mass shared by volume.
  const double r = bone.shape_size.x, h = bone.shape_size.y;
  const double cylinder = kPi * r * r * h, sphere = 4.0 / 3.0 * kPi * r * r * r;
  const double mc = m * cylinder / (cylinder + sphere), ms = m - mc;
  const double along = mc * r * r / 2.0 + ms * 2.0 * r * r / 5.0;
  const double across = mc * (r * r / 4.0 + h * h / 12.0) +
                        ms * (2.0 * r * r / 5.0 + h * h / 4.0 + 3.0 * h * r / 8.0);
  // I = across (E - a a^T) + along a a^T, its diagonal.
  const glm::dvec3 a = bone.shape_axis;
  return across * (glm::dvec3(1.0) - a * a) + along * a * a;
}

constexpr int kSolverIterations = 4;

struct Simulation::World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btStaticPlaneShape ground_shape;
  btCollisionObject ground;
  btAlignedObjectArray<btQuaternion> scratch_rotations;
  btAlignedObjectArray<btVector3> scratch_origins;

  explicit World(double ground_height) : ground_shape(btVector3(0, 1, 0), ground_height) {
    world.setGravity(btVector3(0, 0, 0));  // each bone gets its own gravity (BoneDrive)
    // Bullet's default of 10 solver sweeps per step costs most of the time; at 240 Hz the
    // joints' dampers and the ground contacts converge in a few (tests/dynamics checks the
    // pendulum, the settling arm and a minute of the whole body at this count).
    world.getSolverInfo().m_numIterations = kSolverIterations;
    ground.setCollisionShape(&ground_shape);
    ground.setFriction(kFriction);
    world.addCollisionObject(&ground, kGroundGroup, kBodyGroup);
  }
  ~World() { world.removeCollisionObject(&ground); }
};

struct Simulation::Island {
  btMultiBodyDynamicsWorld* world = nullptr;
  uint32_t root = 0;       // the active subtree's root bone
  int32_t base_bone = -1;  // its kinematic parent, or -1 when the root bone is the floating base
  std::unique_ptr<btMultiBody> body;
  std::vector<uint32_t> link_bone;   // per link
  std::vector<uint8_t> link_active;  // per link: a spherical joint (1) or a fixed kinematic one (0)
  // Per link and axis: the inertia its joint turns (see set_active()), and what it bounds.
  std::vector<glm::dvec3> joint_inertia, stiffness_cap, limit_stiffness, stop_damping;
  std::vector<std::unique_ptr<btCollisionShape>> child_shapes;
  std::vector<std::unique_ptr<btCompoundShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // links, then the base
  mutable std::vector<btVector3> scratch_omega, scratch_velocity;   // for energy()
  // The dampers' implicit solve (Simulation::damp()), per degree of freedom: the damping (with
  // the springs' h K) and its root, the preconditioner, the joint velocity, the conjugate
  // gradient's vectors; `force` and `response` hold a generalised force and M^-1 of it (6 + dofs,
  // the base's first). Sized when the island is built: a substep allocates nothing.
  std::vector<double> damping, root_damping, preconditioner, velocity, solution, residual,
      direction, product, preconditioned, torque;
  btAlignedObjectArray<btScalar> force, response, scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  std::vector<btVector3> link_force;  // per link: the force given this substep, world axes
  btVector3 base_force{0, 0, 0};      // a floating base's
  bool in_world = false;
  bool failed = false;

  void remove() {
    if (!in_world) return;
    for (auto& collider : colliders)
      world->removeCollisionObject(collider.get());
    world->removeMultiBody(body.get());
    in_world = false;
  }
  ~Island() { remove(); }
};

Simulation::Simulation(CharacterBody body, SimulationSettings settings)
    : body_(std::move(body)), settings_(settings) {
  const uint32_t n = body_.bone_count();
  active_.assign(n, 0);
  drives_.assign(n, BoneDrive{});
  for (uint32_t b = 0; b < n; ++b)
    drives_[b].target = body_.bones[b].rest_rotation;
  island_of_.assign(n, -1);
  link_of_.assign(n, -1);
  pending_impulse_.assign(n, glm::dvec3(0.0));
  kinematic_local_.resize(n);
  for (uint32_t b = 0; b < n; ++b)
    kinematic_local_[b] = body_.bones[b].rest_rotation;
  world_rotation_now_.assign(n, glm::dquat(1.0, 0.0, 0.0, 0.0));
  joint_now_.assign(n, glm::dvec3(0.0));
  joint_velocity_.assign(n, glm::dvec3(0.0));
  joint_acceleration_.assign(n, glm::dvec3(0.0));
  world_ = std::make_unique<World>(settings_.ground_height);
  std::vector<glm::dquat> rest(kinematic_local_);
  forward_kinematics(KinematicPose{rest, glm::dvec3(0.0)});
  world_rotation_before_ = world_rotation_now_;
  joint_before_ = joint_now_;
}

Simulation::~Simulation() {
  islands_.clear();  // out of the world before the world goes
}

void Simulation::set_substep_rate(double rate) {
  if (rate == settings_.substep_rate) return;
  settings_.substep_rate = rate;
  time_ = 0.0;
  substeps_ = 0;
}

uint32_t Simulation::active_count() const {
  return static_cast<uint32_t>(std::count(active_.begin(), active_.end(), uint8_t{1}));
}

void Simulation::forward_kinematics(const KinematicPose& pose) {
  const uint32_t n = body_.bone_count();
  root_now_ = pose.root_translation;
  for (uint32_t b = 0; b < n; ++b) {
    kinematic_local_[b] =
        b < pose.local_rotations.size() ? pose.local_rotations[b] : body_.bones[b].rest_rotation;
    const int32_t p = body_.bones[b].parent;
    if (p < 0) {
      world_rotation_now_[b] = kinematic_local_[b];
      joint_now_[b] = root_now_;
    } else {
      world_rotation_now_[b] = world_rotation_now_[p] * kinematic_local_[b];
      joint_now_[b] = joint_now_[p] + world_rotation_now_[p] * body_.bones[b].offset;
    }
  }
}

double Simulation::bone_stiffness(uint32_t bone) const {
  return body_.bones[bone].stiffness * drives_[bone].stiffness_scale;
}

void Simulation::set_active(std::span<const uint8_t> active, const KinematicPose& pose) {
  const uint32_t n = body_.bone_count();
  // What the active bones keep: their joint's rotation and velocity, or the floating base's.
  std::vector<glm::dquat> kept_rotation(n);
  std::vector<glm::dvec3> kept_velocity(n, glm::dvec3(0.0));
  std::vector<uint8_t> kept(n, 0);
  btTransform base_transform;
  btVector3 base_velocity(0, 0, 0), base_omega(0, 0, 0);
  bool kept_base = false;
  for (const auto& island : islands_) {
    if (island->failed) continue;
    btMultiBody& mb = *island->body;
    for (size_t i = 0; i < island->link_bone.size(); ++i) {
      if (!island->link_active[i]) continue;
      const uint32_t bone = island->link_bone[i];
      const btScalar* q = mb.getJointPosMultiDof(static_cast<int>(i));
      const btScalar* w = mb.getJointVelMultiDof(static_cast<int>(i));
      kept_rotation[bone] = glm::dquat(q[3], q[0], q[1], q[2]);
      kept_velocity[bone] = glm::dvec3(w[0], w[1], w[2]);
      kept[bone] = 1;
    }
    if (island->base_bone < 0) {
      base_transform = mb.getBaseWorldTransform();
      base_velocity = mb.getBaseVel();
      base_omega = mb.getBaseOmega();
      kept_base = true;
    }
  }
  islands_.clear();
  for (uint32_t b = 0; b < n; ++b)
    active_[b] = b < active.size() && active[b] ? 1 : 0;
  if (!kept_base) kept[0] = 0;
  // The kinematic pose is the caller's; its history (velocities) goes on from the last step, or,
  // before the first step, starts here at rest.
  if (last_dt_ == 0.0) {
    forward_kinematics(pose);
    world_rotation_before_ = world_rotation_now_;
    joint_before_ = joint_now_;
    std::fill(joint_velocity_.begin(), joint_velocity_.end(), glm::dvec3(0.0));
  }
  for (uint32_t b = 0; b < n; ++b)
    kinematic_local_[b] =
        b < pose.local_rotations.size() ? pose.local_rotations[b] : body_.bones[b].rest_rotation;
  std::fill(island_of_.begin(), island_of_.end(), -1);
  std::fill(link_of_.begin(), link_of_.end(), -1);
  std::fill(pending_impulse_.begin(), pending_impulse_.end(), glm::dvec3(0.0));
  failure_.clear();

  // Islands: each active bone without an active ancestor roots one; every bone below it, active
  // or not, belongs to it.
  std::vector<int32_t> owner(n, -1);
  std::vector<uint32_t> roots;
  for (uint32_t b = 0; b < n; ++b) {
    const int32_t p = body_.bones[b].parent;
    if (p >= 0 && owner[p] >= 0) {
      owner[b] = owner[p];
    } else if (active_[b]) {
      owner[b] = static_cast<int32_t>(roots.size());
      roots.push_back(b);
    }
  }
  btMultiBodyDynamicsWorld& world = world_->world;
  for (size_t r = 0; r < roots.size(); ++r) {
    auto island = std::make_unique<Island>();
    island->world = &world;
    island->root = roots[r];
    island->base_bone = body_.bones[roots[r]].parent;
    const bool floating = island->base_bone < 0;
    for (uint32_t b = 0; b < n; ++b) {
      if (owner[b] != static_cast<int32_t>(r) || (floating && b == island->root)) continue;
      link_of_[b] = static_cast<int32_t>(island->link_bone.size());
      island->link_bone.push_back(b);
      island->link_active.push_back(active_[b]);
    }
    for (uint32_t b = 0; b < n; ++b)
      if (owner[b] == static_cast<int32_t>(r)) island_of_[b] = static_cast<int32_t>(r);
    const int links = static_cast<int>(island->link_bone.size());
    const BoneBody& root = body_.bones[island->root];
    island->body =
        floating
            ? std::make_unique<btMultiBody>(links, root.mass, bt(bone_inertia(root)), false, false)
            : std::make_unique<btMultiBody>(links, 1.0, btVector3(1, 1, 1), true, false);
    btMultiBody& mb = *island->body;
    const double h = 1.0 / settings_.substep_rate;
    for (int i = 0; i < links; ++i) {
      const uint32_t b = island->link_bone[i];
      const BoneBody& bone = body_.bones[b];
      const int32_t p = bone.parent;
      const bool parent_is_base =
          p == island->base_bone || (floating && p == int32_t(island->root));
      const int parent_link = parent_is_base ? -1 : link_of_[p];
      // The base of a hanging island is the parent's joint frame; any other parent is its centre
      // of mass.
      const glm::dvec3 parent_com =
          (parent_is_base && !floating) ? glm::dvec3(0.0) : body_.bones[p].shape_center;
      const glm::dvec3 inertia = bone_inertia(bone);
      if (island->link_active[i]) {
        mb.setupSpherical(i, bone.mass, bt(inertia), parent_link,
                          bt(glm::conjugate(bone.rest_rotation)), bt(bone.offset - parent_com),
                          bt(bone.shape_center), true);
      } else {
        mb.setupFixed(i, bone.mass, bt(inertia), parent_link,
                      bt(glm::conjugate(kinematic_local_[b])), bt(bone.offset - parent_com),
                      bt(bone.shape_center), true);
      }
      // The inertia the joint turns, per axis: the solid's own about its joint (parallel axes),
      // in series with its parent's about the same point when the parent moves too (a heavy head
      // on a light neck turns the neck as much as the head).
      const glm::dvec3 d = bone.shape_center;
      glm::dvec3 about_joint = inertia + bone.mass * (glm::dvec3(glm::dot(d, d)) - d * d);
      if (!(parent_is_base && !floating)) {
        const BoneBody& parent = body_.bones[p];
        const glm::dvec3 e = bone.offset - parent.shape_center;
        const glm::dvec3 parent_about =
            bone_inertia(parent) + parent.mass * (glm::dvec3(glm::dot(e, e)) - e * e);
        about_joint = about_joint * parent_about / (about_joint + parent_about);
      }
      island->joint_inertia.push_back(about_joint);
      island->stiffness_cap.push_back(kStiffnessCap * about_joint / (h * h));
      island->limit_stiffness.push_back(kStiffnessCap * about_joint / (h * h));
      island->stop_damping.push_back(about_joint / h);
    }
    mb.finalizeMultiDof();
    mb.setLinearDamping(0);
    mb.setAngularDamping(0);
    mb.setUseGyroTerm(true);
    mb.setMaxCoordinateVelocity(btScalar(1e4));  // the blow-up check bounds speeds instead
    mb.setHasSelfCollision(false);
    mb.setCanSleep(false);
    // The starting state.
    if (floating) {
      if (kept_base) {
        mb.setBaseWorldTransform(base_transform);
        mb.setBaseVel(base_velocity);
        mb.setBaseOmega(base_omega);
      } else {
        const glm::dquat rotation = kinematic_local_[island->root];
        btTransform tr;
        tr.setRotation(bt(rotation));
        tr.setOrigin(bt(pose.root_translation + rotation * root.shape_center));
        mb.setBaseWorldTransform(tr);
      }
    } else {
      btTransform tr;
      tr.setRotation(bt(world_rotation_now_[island->base_bone]));
      tr.setOrigin(bt(joint_now_[island->base_bone]));
      mb.setBaseWorldTransform(tr);
    }
    for (int i = 0; i < links; ++i) {
      if (!island->link_active[i]) continue;
      const uint32_t b = island->link_bone[i];
      const glm::dquat q = kept[b] ? kept_rotation[b]
                                   : unit_or_identity(glm::conjugate(body_.bones[b].rest_rotation) *
                                                      kinematic_local_[b]);
      const double position[4] = {q.x, q.y, q.z, q.w};
      const double velocity[3] = {kept_velocity[b].x, kept_velocity[b].y, kept_velocity[b].z};
      mb.setJointPosMultiDof(i, position);
      mb.setJointVelMultiDof(i, velocity);
    }
    world.addMultiBody(&mb, kBodyGroup, kGroundGroup);
    // Colliders: each link and a floating base touch the ground through one.
    auto add_collider = [&](int link, uint32_t b) {
      const BoneBody& bone = body_.bones[b];
      std::unique_ptr<btCollisionShape> child;
      glm::dquat turn(1.0, 0.0, 0.0, 0.0);
      if (bone.shape == LIVE_SHAPE_BOX) {
        child = std::make_unique<btBoxShape>(bt(0.5 * bone.shape_size));
      } else {
        child = std::make_unique<btCapsuleShape>(bone.shape_size.x, bone.shape_size.y);
        turn = rotation_between(glm::dvec3(0, 1, 0), bone.shape_axis);
      }
      auto compound = std::make_unique<btCompoundShape>(false, 1);
      compound->addChildShape(btTransform(bt(turn)), child.get());
      auto collider = std::make_unique<btMultiBodyLinkCollider>(&mb, link);
      collider->setCollisionShape(compound.get());
      collider->setFriction(kFriction);
      const int mask = drives_[b].ground ? kGroundGroup : 0;
      world.addCollisionObject(collider.get(), kBodyGroup, mask);
      if (link < 0) {
        mb.setBaseCollider(collider.get());
      } else {
        mb.getLink(link).m_collider = collider.get();
      }
      island->child_shapes.push_back(std::move(child));
      island->shapes.push_back(std::move(compound));
      island->colliders.push_back(std::move(collider));
    };
    for (int i = 0; i < links; ++i)
      add_collider(i, island->link_bone[i]);
    if (floating) add_collider(-1, island->root);
    const size_t dofs = static_cast<size_t>(mb.getNumDofs());
    for (std::vector<double>* v :
         {&island->damping, &island->root_damping, &island->preconditioner, &island->velocity,
          &island->solution, &island->residual, &island->direction, &island->product,
          &island->preconditioned, &island->torque})
      v->assign(dofs, 0.0);
    island->link_force.assign(links, btVector3(0, 0, 0));
    island->force.resize(static_cast<int>(6 + dofs), 0.0);
    island->response.resize(static_cast<int>(6 + dofs), 0.0);
    // The largest sizes Bullet gives its scratch space, so that a substep never allocates.
    island->scratch_r.resize(static_cast<int>(2 * dofs + 7), 0.0);
    island->scratch_v.resize(8 * links + 6, btVector3(0, 0, 0));
    island->scratch_m.resize(4 * links + 4, btMatrix3x3::getIdentity());
    island->in_world = true;
    island->scratch_omega.assign(links + 1, btVector3(0, 0, 0));
    island->scratch_velocity.assign(links + 1, btVector3(0, 0, 0));
    mb.forwardKinematics(world_->scratch_rotations, world_->scratch_origins);
    mb.updateCollisionObjectWorldTransforms(world_->scratch_rotations, world_->scratch_origins);
    // The articulated inertias that damp() uses are Bullet's from its last forward dynamics; a
    // pass of no time computes them for the first substep without moving anything.
    mb.clearForcesAndTorques();
    mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(
        0.0, island->scratch_r, island->scratch_v, island->scratch_m, false, false, false);
    islands_.push_back(std::move(island));
  }
}

void Simulation::place_bases(double s) {
  for (const auto& island : islands_) {
    if (island->failed) continue;
    btMultiBody& mb = *island->body;
    if (island->base_bone >= 0) {
      const uint32_t p = static_cast<uint32_t>(island->base_bone);
      btTransform tr;
      tr.setRotation(bt(glm::slerp(world_rotation_before_[p], world_rotation_now_[p], s)));
      tr.setOrigin(bt(glm::mix(joint_before_[p], joint_now_[p], s)));
      mb.setBaseWorldTransform(tr);
    }
    for (size_t i = 0; i < island->link_bone.size(); ++i) {
      if (island->link_active[i]) continue;
      mb.getLink(static_cast<int>(i)).m_zeroRotParentToThis =
          bt(glm::conjugate(kinematic_local_[island->link_bone[i]]));
    }
  }
}

void Simulation::substep() {
  const double h = 1.0 / settings_.substep_rate;
  for (const auto& island : islands_) {
    if (island->failed) continue;
    btMultiBody& mb = *island->body;
    mb.clearForcesAndTorques();
    const BoneDrive& root_drive = drives_[island->root];
    const glm::dvec3 base_acceleration =
        island->base_bone >= 0 ? joint_acceleration_[island->base_bone] : glm::dvec3(0.0);
    if (island->base_bone < 0) {
      const uint32_t b = island->root;
      island->base_force = bt(body_.bones[b].mass * drives_[b].gravity + pending_impulse_[b] / h);
      mb.addBaseForce(island->base_force);
      pending_impulse_[b] = glm::dvec3(0.0);
    }
    for (size_t k = 0; k < island->link_bone.size(); ++k) {
      const int i = static_cast<int>(k);
      const uint32_t b = island->link_bone[k];
      const BoneBody& bone = body_.bones[b];
      const BoneDrive& drive = island->link_active[k] ? drives_[b] : root_drive;
      island->link_force[k] =
          bt(bone.mass * (drive.gravity - base_acceleration) + pending_impulse_[b] / h);
      mb.addLinkForce(i, island->link_force[k]);
      pending_impulse_[b] = glm::dvec3(0.0);
      if (!island->link_active[k]) continue;
      const btScalar* qp = mb.getJointPosMultiDof(i);
      const btScalar* wp = mb.getJointVelMultiDof(i);
      const glm::dquat q = unit_or_identity(glm::dquat(qp[3], qp[0], qp[1], qp[2]));
      const glm::dvec3 w(wp[0], wp[1], wp[2]);
      // The muscle: a spring towards the target, in the bone's frame (the joint's axes).
      const glm::dquat target = unit_or_identity(glm::conjugate(bone.rest_rotation) * drive.target);
      const glm::dvec3 stiffness =
          glm::min(glm::dvec3(bone_stiffness(b)), island->stiffness_cap[k]);
      glm::dvec3 torque = stiffness * rotation_vector(glm::conjugate(q) * target);
      glm::dvec3 damping(bone.damping * drive.damping_scale);
      glm::dvec3 spring = stiffness;
      // The limit: a stiff spring back inside it, critically damped while the joint is outside.
      const glm::dquat allowed = live::ik::clamp_to_limit(bone.limit, q);
      const glm::dvec3 over = rotation_vector(glm::conjugate(q) * allowed);
      if (glm::dot(over, over) > 1e-18) {
        torque += island->limit_stiffness[k] * over;
        damping += island->stop_damping[k];
        spring += island->limit_stiffness[k];
      }
      // The springs are stiff for the step too: their pull over the substep, -K h w', is taken
      // with the dampers at the end velocity (see damp()), so a stiff arm cannot overshoot.
      damping += h * spring;
      const size_t dof = static_cast<size_t>(mb.getLink(i).m_dofOffset);
      for (int a = 0; a < 3; ++a) {
        island->damping[dof + a] = damping[a];
        island->velocity[dof + a] = w[a];
        island->preconditioner[dof + a] =
            1.0 / (1.0 + damping[a] * h / island->joint_inertia[k][a]);
        island->torque[dof + a] = torque[a];
      }
    }
    // The dampers' torques add to the springs'. Bullet's addJointTorqueMultiDof(link, array)
    // replaces the joint's torque rather than adding to it: one call per joint, with the sum.
    damp(*island, h);
    for (size_t k = 0; k < island->link_bone.size(); ++k) {
      if (!island->link_active[k]) continue;
      const int i = static_cast<int>(k);
      mb.addJointTorqueMultiDof(i, &island->torque[static_cast<size_t>(mb.getLink(i).m_dofOffset)]);
    }
  }
  world_->world.stepSimulation(h, 0, h);
  for (const auto& island : islands_)
    if (!island->failed) check_island(*island);
}

void Simulation::damp(Island& island, double h) {
  // The dampers, implicit and coupled: the torques tau = -C w' of the damping C (diagonal, per
  // joint axis, with h K of the springs K added: "stable PD") at the end velocity of the substep
  // w' = w + h M^-1 (springs + tau), for the whole body at once, so a damper much stiffer than its
  // joint's inertia allows at this step (the hand's 3.9 N m s/rad on a twist inertia of
  // 0.0003 kg m^2 is 50 times that at 240 Hz) stops the joint instead of reversing it, and the
  // joints of a chain do not throw each other (a stiff shoulder whipping a light hand). With
  // tau = S z, S = C^1/2, it is (1 + h S M^-1 S) z = -S w'': symmetric positive definite, solved
  // by a few conjugate gradient steps (preconditioned by each joint's own inertia), each one
  // product with M^-1 that Bullet computes in O(links) from the inertias of its last forward
  // dynamics. Gravity and the contacts are left out of w' (the contacts come after, in the
  // solver). This replaces a motor constraint per joint, whose three solver rows cost one such
  // product each, plus the solver's sweeps.
  btMultiBody& mb = *island.body;
  const size_t n = island.damping.size();
  std::vector<double>& x = island.solution;
  std::vector<double>& r = island.residual;
  std::vector<double>& p = island.direction;
  std::vector<double>& ap = island.product;
  std::vector<double>& z = island.preconditioned;
  // The velocity the springs and the forces on the links (gravity, pushes) would give at the end
  // of the substep: the forces as generalised forces (on each joint, the moment about it of the
  // forces on the links it carries, in its link's axes), so that a body held still by its springs
  // against gravity feels no damping.
  for (int d = 0; d < 6; ++d)
    island.force[d] = 0.0;
  for (size_t d = 0; d < n; ++d)
    island.force[static_cast<int>(6 + d)] = island.torque[d];
  const bool floating = island.base_bone < 0;
  btVector3 base_torque(0, 0, 0), base_force = floating ? island.base_force : btVector3(0, 0, 0);
  for (int j = 0; j < mb.getNumLinks(); ++j) {
    const btVector3& f = island.link_force[static_cast<size_t>(j)];
    const btVector3 at = mb.getLink(j).m_collider->getWorldTransform().getOrigin();
    for (int i = j; i >= 0; i = mb.getParent(i)) {
      const btMultibodyLink& link = mb.getLink(i);
      if (link.m_dofCount == 0) continue;
      const btTransform& frame = link.m_collider->getWorldTransform();
      const btVector3 pivot = frame.getOrigin() - frame.getBasis() * link.m_dVector;
      const btVector3 moment = frame.getBasis().transpose() * (at - pivot).cross(f);
      for (int a = 0; a < 3; ++a)
        island.force[6 + link.m_dofOffset + a] += moment[a];
    }
    if (floating) {
      base_torque += (at - mb.getBasePos()).cross(f);
      base_force += f;
    }
  }
  for (int a = 0; floating && a < 3; ++a) {
    island.force[a] = base_torque[a];
    island.force[3 + a] = base_force[a];
  }
  mb.calcAccelerationDeltasMultiDof(&island.force[0], &island.response[0], island.scratch_r,
                                    island.scratch_v);
  double rz = 0.0, first = 0.0;
  for (size_t d = 0; d < n; ++d) {
    island.root_damping[d] = std::sqrt(island.damping[d]);
    x[d] = 0.0;
    r[d] = -island.root_damping[d] *
           (island.velocity[d] + h * island.response[static_cast<int>(6 + d)]);
    z[d] = island.preconditioner[d] * r[d];
    p[d] = z[d];
    rz += r[d] * z[d];
  }
  first = rz;
  for (int iteration = 0;
       iteration < kDampingIterations && rz > kDampingTolerance * first && rz > 1e-30;
       ++iteration) {
    for (int d = 0; d < 6; ++d)
      island.force[d] = 0.0;
    for (size_t d = 0; d < n; ++d)
      island.force[static_cast<int>(6 + d)] = island.root_damping[d] * p[d];
    mb.calcAccelerationDeltasMultiDof(&island.force[0], &island.response[0], island.scratch_r,
                                      island.scratch_v);
    double pap = 0.0;
    for (size_t d = 0; d < n; ++d) {
      ap[d] = p[d] + h * island.root_damping[d] * island.response[static_cast<int>(6 + d)];
      pap += p[d] * ap[d];
    }
    if (!(pap > 0.0)) break;
    const double alpha = rz / pap;
    double next = 0.0;
    for (size_t d = 0; d < n; ++d) {
      x[d] += alpha * p[d];
      r[d] -= alpha * ap[d];
      z[d] = island.preconditioner[d] * r[d];
      next += r[d] * z[d];
    }
    const double beta = next / rz;
    rz = next;
    for (size_t d = 0; d < n; ++d)
      p[d] = z[d] + beta * p[d];
  }
  for (size_t d = 0; d < n; ++d)
    island.torque[d] += island.root_damping[d] * x[d];
}

void Simulation::check_island(Island& island) {
  btMultiBody& mb = *island.body;
  const char* why = nullptr;
  uint32_t where = island.root;
  double value = 0.0;
  if (island.base_bone < 0) {
    const btVector3 p = mb.getBasePos(), v = mb.getBaseVel(), w = mb.getBaseOmega();
    const double speed = v.length(), spin = w.length();
    if (!std::isfinite(p.x() + p.y() + p.z()) || !std::isfinite(speed) || !std::isfinite(spin)) {
      why = "a non-finite position or velocity";
    } else if (speed > settings_.max_base_speed) {
      why = "a speed of %.4g m/s";
      value = speed;
    } else if (spin > settings_.max_joint_speed) {
      why = "a turning speed of %.4g rad/s";
      value = spin;
    }
  }
  for (size_t k = 0; why == nullptr && k < island.link_bone.size(); ++k) {
    if (!island.link_active[k]) continue;
    const btScalar* q = mb.getJointPosMultiDof(static_cast<int>(k));
    const btScalar* w = mb.getJointVelMultiDof(static_cast<int>(k));
    const double speed = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    where = island.link_bone[k];
    if (!std::isfinite(q[0] + q[1] + q[2] + q[3]) || !std::isfinite(speed)) {
      why = "a non-finite rotation or velocity";
    } else if (speed > settings_.max_joint_speed) {
      why = "a joint speed of %.4g rad/s";
      value = speed;
    }
  }
  if (why == nullptr) return;
  island.failed = true;
  island.remove();
  char text[160];
  std::snprintf(text, sizeof text, why, value);
  // Written once per blow-up, which ends the tasks involved: not a per-frame cost.
  auto name = [&](uint32_t bone) {
    return bone < body_.names.size() && !body_.names[bone].empty() ? "'" + body_.names[bone] + "'"
                                                                   : std::to_string(bone);
  };
  char limits[96];
  std::snprintf(limits, sizeof limits, " (the limits: %.4g rad/s, %.4g m/s)",
                settings_.max_joint_speed, settings_.max_base_speed);
  failure_ = "the body from bone " + name(island.root) + " blew up: bone " + name(where) +
             " reached " + text + limits + "; its bones are kinematic again";
}

void Simulation::step(double dt, const KinematicPose& pose) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    forward_kinematics(pose);
    return;
  }
  world_rotation_before_.swap(world_rotation_now_);
  joint_before_.swap(joint_now_);
  forward_kinematics(pose);
  for (uint32_t b = 0; b < body_.bone_count(); ++b) {
    const glm::dvec3 velocity = (joint_now_[b] - joint_before_[b]) / dt;
    glm::dvec3 acceleration = (velocity - joint_velocity_[b]) / dt;
    const double magnitude = glm::length(acceleration);
    if (magnitude > kMaxBaseAcceleration) acceleration *= kMaxBaseAcceleration / magnitude;
    joint_velocity_[b] = velocity;
    // The first step has no velocity before it: no acceleration either.
    joint_acceleration_[b] = last_dt_ == 0.0 ? glm::dvec3(0.0) : acceleration;
  }
  last_dt_ = dt;
  const double rate = settings_.substep_rate;
  const uint64_t target = static_cast<uint64_t>(std::floor((time_ + dt) * rate + 1e-7));
  uint64_t count = target > substeps_ ? target - substeps_ : 0;
  const uint64_t most = static_cast<uint64_t>(std::ceil(settings_.max_step * rate));
  if (count > most) count = most;  // a long gap: the rest is skipped, not simulated
  for (uint64_t k = 0; k < count; ++k) {
    place_bases(static_cast<double>(k + 1) / static_cast<double>(count));
    substep();
  }
  total_substeps_ += count;
  substeps_ = target;
  time_ += dt;
}

void Simulation::push(uint32_t bone, const glm::dvec3& impulse) {
  if (bone < body_.bone_count() && active_[bone]) pending_impulse_[bone] += impulse;
}

bool Simulation::failed(uint32_t bone) const {
  const int32_t island = island_of_[bone];
  return island >= 0 && islands_[island]->failed;
}

glm::dquat Simulation::local_rotation(uint32_t bone) const {
  const int32_t i = island_of_[bone];
  if (!active_[bone] || i < 0 || islands_[i]->failed) return kinematic_local_[bone];
  const btMultiBody& mb = *islands_[i]->body;
  const int32_t link = link_of_[bone];
  if (link < 0) return unit_or_identity(to_glm(mb.getWorldToBaseRot().inverse()));
  const btScalar* q = mb.getJointPosMultiDof(link);
  return unit_or_identity(body_.bones[bone].rest_rotation * glm::dquat(q[3], q[0], q[1], q[2]));
}

glm::dvec3 Simulation::root_translation() const {
  const int32_t i = island_of_[0];
  if (body_.bone_count() == 0 || !active_[0] || i < 0 || islands_[i]->failed) return root_now_;
  const btMultiBody& mb = *islands_[i]->body;
  return to_glm(mb.getBasePos()) -
         to_glm(mb.getWorldToBaseRot().inverse()) * body_.bones[0].shape_center;
}

glm::dquat Simulation::world_rotation(uint32_t bone) const {
  const int32_t i = island_of_[bone];
  if (i < 0 || islands_[i]->failed) return world_rotation_now_[bone];
  const btMultiBody& mb = *islands_[i]->body;
  const int32_t link = link_of_[bone];
  if (link < 0) return unit_or_identity(to_glm(mb.getWorldToBaseRot().inverse()));
  return unit_or_identity(to_glm(mb.getLink(link).m_collider->getWorldTransform().getRotation()));
}

glm::dvec3 Simulation::center_of_mass(uint32_t bone) const {
  const int32_t i = island_of_[bone];
  if (i < 0 || islands_[i]->failed)
    return joint_now_[bone] + world_rotation_now_[bone] * body_.bones[bone].shape_center;
  const btMultiBody& mb = *islands_[i]->body;
  const int32_t link = link_of_[bone];
  if (link < 0) return to_glm(mb.getBasePos());
  return to_glm(mb.getLink(link).m_collider->getWorldTransform().getOrigin());
}

glm::dvec3 Simulation::joint_position(uint32_t bone) const {
  return center_of_mass(bone) - world_rotation(bone) * body_.bones[bone].shape_center;
}

double Simulation::energy() const {
  double total = 0.0;
  for (const auto& island : islands_) {
    if (island->failed) continue;
    const btMultiBody& mb = *island->body;
    std::vector<btVector3>& omega = island->scratch_omega;
    std::vector<btVector3>& velocity = island->scratch_velocity;
    mb.compTreeLinkVelocities(omega.data(), velocity.data());
    // Velocities come in each body's own frame, where its inertia is diagonal.
    auto kinetic = [&](uint32_t bone, size_t index) {
      const BoneBody& b = body_.bones[bone];
      const glm::dvec3 w = to_glm(omega[index]), v = to_glm(velocity[index]);
      return 0.5 * b.mass * glm::dot(v, v) + 0.5 * glm::dot(bone_inertia(b) * w, w);
    };
    auto potential = [&](uint32_t bone, const BoneDrive& drive) {
      return -body_.bones[bone].mass * glm::dot(drive.gravity, center_of_mass(bone));
    };
    if (island->base_bone < 0) {
      total += kinetic(island->root, 0) + potential(island->root, drives_[island->root]);
    }
    for (size_t k = 0; k < island->link_bone.size(); ++k) {
      const uint32_t b = island->link_bone[k];
      const BoneDrive& drive = island->link_active[k] ? drives_[b] : drives_[island->root];
      total += kinetic(b, k + 1) + potential(b, drive);
      if (!island->link_active[k]) continue;
      const btScalar* qp = mb.getJointPosMultiDof(static_cast<int>(k));
      const glm::dquat q = unit_or_identity(glm::dquat(qp[3], qp[0], qp[1], qp[2]));
      const BoneBody& bone = body_.bones[b];
      const glm::dquat target = unit_or_identity(glm::conjugate(bone.rest_rotation) * drive.target);
      const glm::dvec3 stiffness =
          glm::min(glm::dvec3(bone_stiffness(b)), island->stiffness_cap[k]);
      const glm::dvec3 e = rotation_vector(glm::conjugate(q) * target);
      total += 0.5 * glm::dot(stiffness * e, e);
      const glm::dvec3 over =
          rotation_vector(glm::conjugate(q) * live::ik::clamp_to_limit(bone.limit, q));
      total += 0.5 * glm::dot(island->limit_stiffness[k] * over, over);
    }
  }
  return total;
}

}  // namespace live::dynamics
