// Damped least squares on the chain's Jacobian (Levenberg-Marquardt), in the joints' limit
// parameters, with restarts from other in-limit poses when a descent ends short of the goal.
//
// Each step solves (J W J^T + damping I) y = e and moves the parameters by W J^T y: J holds one
// column per parameter (how the effector and the end bone's orientation move per unit of it), W
// the joints' weights, e the error. A step that makes the error no smaller is undone and the
// damping raised; one that does lowers it, so the solver goes from gradient-like steps far from
// the goal to Gauss-Newton steps near it. A parameter at its bound that a step would push past
// it is held (its column dropped, or for a swing at the edge of its cone, reduced to the
// direction along the edge) and the step solved again, so a joint at its limit slides along it.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ik_solver.hpp"
#include "ik_solver_internal.hpp"

namespace live::ik {

namespace {

// The largest turn one step gives a joint, radians: beyond it the linear model is a poor guide.
constexpr double kMaxStep = 0.5;
// The most steps one restart may take.
constexpr uint32_t kStepsPerRestart = 30;
// A parameter this close to its bound counts as on it.
constexpr double kBoundSlack = 1e-7;
// The rotation vector that turns unit `axis` to the direction of `to`, and its angle.
glm::dvec3 direction_error(const glm::dvec3& axis, const glm::dvec3& to, double& angle) {
  angle = 0.0;
  const double length = glm::length(to);
  if (!(length > kTiny)) return glm::dvec3(0.0);
  const glm::dvec3 d = to / length;
  const glm::dvec3 c = glm::cross(axis, d);
  const double s = glm::length(c);
  angle = std::atan2(s, glm::dot(axis, d));
  if (s > 1e-12) return (angle / s) * c;
  return angle > 1.0 ? kPi * perpendicular(axis) : glm::dvec3(0.0);
}

}  // namespace

Solver::Residual Solver::residual() const {
  Residual r;
  const uint32_t n = joint_count();
  const glm::dquat& end = world_[n - 1];
  if (goal_.aim) {
    r.angle = direction_error(glm::normalize(end * goal_.aim_axis), goal_.position - positions_[n],
                              r.angle_error);
    return r;
  }
  r.position = goal_.position - positions_[n];
  r.distance = glm::length(r.position);
  if (goal_.has_rotation) {
    r.angle = rotation_log(goal_.rotation * glm::conjugate(end));
    r.angle_error = glm::length(r.angle);
  } else if (goal_.has_direction) {
    r.angle =
        direction_error(glm::normalize(end * goal_.direction_axis), goal_.direction, r.angle_error);
  }
  return r;
}

double Solver::cost(const Residual& r) const {
  return glm::dot(r.position, r.position) +
         angle_scale_ * angle_scale_ * glm::dot(r.angle, r.angle);
}

void Solver::read_params() {
  for (uint32_t j = 0; j < joint_count(); ++j) {
    params_[j] = glm::dvec3(0.0);
    if (!limits_[j].limited()) continue;
    params_[j] =
        limits_[j].from_rotation(glm::conjugate(chain_.joints[j].rest_rotation) * local_[j]);
    limits_[j].clamp(params_[j]);
  }
}

// The Jacobian's columns at the current pose, and each joint's parent rotation for the step.
void Solver::jacobian() {
  const uint32_t n = joint_count();
  const glm::dvec3 effector = positions_[n];
  const glm::dquat& end = world_[n - 1];
  const bool position_rows = !goal_.aim;
  const bool angle_rows = goal_.aim || goal_.has_rotation || goal_.has_direction;
  glm::dvec3 axis(0.0), to_point(0.0);
  double to_distance = 0.0;
  if (goal_.aim) {
    axis = glm::normalize(end * goal_.aim_axis);
    to_point = goal_.position - effector;
    to_distance = glm::length(to_point);
    if (to_distance > kTiny) to_point /= to_distance;
  } else if (goal_.has_direction) {
    axis = glm::normalize(end * goal_.direction_axis);
  }
  for (uint32_t j = 0; j < n; ++j) {
    frames_[j] = parent_world(j);
    glm::dvec3* w = &axes_[3 * j];
    if (limits_[j].limited()) {
      limits_[j].axes(params_[j], frames_[j] * chain_.joints[j].rest_rotation, w);
    } else {
      w[0] = glm::dvec3(1, 0, 0);
      w[1] = glm::dvec3(0, 1, 0);
      w[2] = glm::dvec3(0, 0, 1);
    }
    const glm::dvec3 lever = effector - positions_[j];
    for (int k = 0; k < 3; ++k) {
      double* column = columns_[3 * j + k].v;
      const glm::dvec3 moved = position_rows ? glm::cross(w[k], lever) : glm::dvec3(0.0);
      glm::dvec3 turned(0.0);
      if (goal_.has_rotation) {
        turned = angle_scale_ * w[k];
      } else if (angle_rows) {
        // An axis turns by the part of the rotation across it; an aim also sees its point move
        // across its view as the eye is carried round.
        glm::dvec3 across = w[k] - glm::dot(w[k], axis) * axis;
        if (goal_.aim && to_distance > kTiny)
          across += glm::cross(to_point, glm::cross(w[k], lever)) / to_distance;
        turned = angle_scale_ * across;
      }
      for (int i = 0; i < 3; ++i) {
        column[i] = moved[i];
        column[3 + i] = turned[i];
      }
    }
  }
}

namespace {

// a (m x m, lower triangle) += w c c^T, for the M rows of c.
template <int M>
void add_outer(double* a, const double* c, double w) {
  for (int i = 0; i < M; ++i) {
    const double wc = w * c[i];
    for (int l = 0; l <= i; ++l)
      a[i * M + l] += wc * c[l];
  }
}

template <int M>
double dot_rows(const double* c, const double* y) {
  double s = 0.0;
  for (int i = 0; i < M; ++i)
    s += c[i] * y[i];
  return s;
}

}  // namespace

// One damped least-squares step from the current Jacobian into step_; false when none exists.
bool Solver::dls_step(const Residual& r, double damping) {
  const bool position_rows = !goal_.aim;
  const bool angle_rows = goal_.aim || goal_.has_rotation || goal_.has_direction;
  return position_rows && angle_rows ? dls_step_rows<6>(r, damping, 0)
                                     : dls_step_rows<3>(r, damping, position_rows ? 0 : 3);
}

// The columns of joint j as a step may use them: a held parameter's column is dropped; a swing
// held at its cone's edge keeps only the direction along the edge.
template <int M>
void Solver::held_columns(uint32_t j, int first, double out[3][6]) const {
  for (int k = 0; k < 3; ++k) {
    if (blocked_[3 * j + k] == 1) {
      std::fill(out[k], out[k] + M, 0.0);
    } else {
      std::copy(columns_[3 * j + k].v + first, columns_[3 * j + k].v + first + M, out[k]);
    }
  }
  if (blocked_[3 * j] == 2) {
    const glm::dvec3& p = params_[j];
    const double s = std::sqrt(p.x * p.x + p.y * p.y);
    const double tu = s > kTiny ? -p.y / s : 0.0, tv = s > kTiny ? p.x / s : 0.0;
    for (int i = 0; i < M; ++i) {
      const double along = tu * out[0][i] + tv * out[1][i];
      out[0][i] = tu * along;
      out[1][i] = tv * along;
    }
  }
}

// Holds the parameters of joint j that sit on a bound the step pushes past; returns whether it
// held any it did not hold before.
bool Solver::hold_pushed(uint32_t j) {
  const LimitParams& limit = limits_[j];
  if (!limit.limited()) return false;
  bool newly_held = false;
  for (int k = 0; k < 3; ++k) {
    if (blocked_[3 * j + k] != 0 || limit.is_swing(k)) continue;
    const int bound = limit.at_bound(params_[j], k, kBoundSlack);
    if (bound != 0 && bound * step_[j][k] > 0.0) {
      blocked_[3 * j + k] = 1;
      newly_held = true;
    }
  }
  const glm::dvec3& p = params_[j];
  if (blocked_[3 * j] == 0 && limit.swing_at_bound(p, kBoundSlack) &&
      p.x * step_[j].x + p.y * step_[j].y > 0.0) {
    blocked_[3 * j] = blocked_[3 * j + 1] = 2;
    newly_held = true;
  }
  return newly_held;
}

template <int M>
bool Solver::dls_step_rows(const Residual& r, double damping, int first) {
  const uint32_t n = joint_count();
  double e[6];
  for (int i = 0; i < 3; ++i) {
    e[i] = r.position[i];
    e[3 + i] = angle_scale_ * r.angle[i];
  }
  const double* error = e + first;
  if (limited_) std::fill(blocked_.begin(), blocked_.end(), uint8_t{0});
  auto held = [&](uint32_t j) {
    return limited_ && (blocked_[3 * j] | blocked_[3 * j + 1] | blocked_[3 * j + 2]) != 0;
  };
  double effective[3][6];
  double y[M];
  for (int pass = 0; pass < 4; ++pass) {
    double a[M * M] = {};
    for (int i = 0; i < M; ++i) {
      a[i * M + i] = damping;
      y[i] = error[i];
    }
    for (uint32_t j = 0; j < n; ++j) {
      const double w = chain_.joints[j].weight;
      if (w <= 0.0) continue;
      if (held(j)) held_columns<M>(j, first, effective);
      for (int k = 0; k < 3; ++k)
        add_outer<M>(a, held(j) ? effective[k] : columns_[3 * j + k].v + first, w);
    }
    for (int i = 0; i < M; ++i)
      for (int l = 0; l < i; ++l)
        a[l * M + i] = a[i * M + l];
    if (!solve_spd(a, y, M)) return false;
    bool newly_held = false;
    for (uint32_t j = 0; j < n; ++j) {
      const double w = chain_.joints[j].weight;
      step_[j] = glm::dvec3(0.0);
      if (w <= 0.0) continue;
      if (held(j)) held_columns<M>(j, first, effective);
      for (int k = 0; k < 3; ++k)
        step_[j][k] = w * dot_rows<M>(held(j) ? effective[k] : columns_[3 * j + k].v + first, y);
      newly_held = hold_pushed(j) || newly_held;
    }
    if (!newly_held) break;
  }
  // The linear model's residual after the whole step is damping * y.
  step_rows_ = M;
  for (int i = 0; i < M; ++i) {
    step_error_[i] = error[i];
    step_model_[i] = damping * y[i];
  }
  return true;
}

// The saved pose moved by `scale` times the step, each limited joint clamped into its limit.
void Solver::apply_step(double scale) {
  const uint32_t n = joint_count();
  for (uint32_t j = 0; j < n; ++j) {
    const ChainJoint& joint = chain_.joints[j];
    if (joint.weight <= 0.0) continue;
    if (limits_[j].limited()) {
      params_[j] = saved_params_[j] + scale * step_[j];
      limits_[j].clamp(params_[j]);
      local_[j] = unit_or_identity(joint.rest_rotation * limits_[j].to_rotation(params_[j]));
    } else {
      // A world turn, brought into the parent's frame; to first order (the half-angle quaternion
      // (1, v / 2) normalised): the step is a linear model's guess, checked before it is kept.
      const glm::dvec3 turn = glm::conjugate(frames_[j]) * (0.5 * scale * step_[j]);
      local_[j] = glm::normalize(glm::dquat(1.0, turn.x, turn.y, turn.z) * saved_locals_[j]);
    }
  }
  forward_from(0);
}

void Solver::save_pose(std::vector<glm::dvec3>& params, std::vector<glm::dquat>& locals) const {
  std::copy(params_.begin(), params_.end(), params.begin());
  std::copy(local_.begin(), local_.end(), locals.begin());
}

void Solver::load_pose(const std::vector<glm::dvec3>& params,
                       const std::vector<glm::dquat>& locals) {
  std::copy(params.begin(), params.end(), params_.begin());
  std::copy(locals.begin(), locals.begin() + joint_count(), local_.begin());
  forward_from(0);
}

void Solver::dls_descent(uint32_t max_steps) {
  read_params();
  Residual r = residual();
  double current = cost(r);
  const double scale2 = length_ * length_ + kTiny;
  const double floor = 1e-5 * scale2, ceiling = 1e6 * scale2;
  double damping = 1e-3 * scale2, growth = 2.0;
  // A step must bring the effector this much nearer (in metres) to be kept: below it the solve
  // has settled, and smaller steps would only creep along a valley from frame to frame.
  const double settled = std::min(1e-5 * length_, 0.01 * settings_.threshold) + 1e-15;
  uint32_t used = 0;
  while (!met(goal_.aim ? 0.0 : r.distance, r.angle_error) && used < max_steps) {
    jacobian();
    save_pose(saved_params_, saved_locals_);
    bool accepted = false, settle = false;
    while (used < max_steps) {
      ++used;
      ++iteration_;
      // A step beyond what the linear model can be trusted with is damped more, not just cut
      // short: cutting a nearly singular step keeps its worst direction.
      double largest = 0.0;
      bool solved = false;
      for (int tries = 0; tries < 8; ++tries) {
        solved = dls_step(r, damping);
        if (!solved) break;
        largest = 0.0;
        for (uint32_t j = 0; j < joint_count(); ++j)
          largest = std::max(largest, glm::length(step_[j]));
        if (largest <= kMaxStep || damping > ceiling) break;
        damping *= 4.0;
      }
      if (!solved || !(largest > 1e-12)) break;  // nothing left to move
      apply_step(largest > kMaxStep ? kMaxStep / largest : 1.0);
      notify(joint_count());
      const Residual trial = residual();
      const double trial_cost = cost(trial);
#ifdef LIVE_IK_TRACE
      std::fprintf(stderr, "  it %u cost %.6f trial %.6f damping %.3g largest %.4f\n", iteration_,
                   std::sqrt(current), std::sqrt(trial_cost), damping, largest);
      for (uint32_t j = 0; j < joint_count(); ++j)
        std::fprintf(stderr, "    j%u p %.3f %.3f %.3f step %.4f %.4f %.4f blk %d%d%d\n", j,
                     params_[j].x, params_[j].y, params_[j].z, step_[j].x, step_[j].y, step_[j].z,
                     blocked_[3 * j], blocked_[3 * j + 1], blocked_[3 * j + 2]);
#endif
      if (trial_cost < current) {
        if (current - trial_cost <= 2.0 * std::sqrt(current) * settled) {
          settle = true;  // a local minimum: an unreachable goal, or limits that pin the chain
          break;
        }
        // How well the linear model foresaw the gain sets the next damping (Nielsen 1999).
        const double scale = largest > kMaxStep ? kMaxStep / largest : 1.0;
        double predicted = 0.0;
        for (int i = 0; i < step_rows_; ++i) {
          const double left = step_error_[i] - scale * (step_error_[i] - step_model_[i]);
          predicted += left * left;
        }
        const double rho = (current - trial_cost) / std::max(current - predicted, 1e-300);
        const double t = 2.0 * rho - 1.0;
        damping = std::max(floor, damping * std::max(1.0 / 3.0, 1.0 - t * t * t));
        growth = 2.0;
        r = trial;
        current = trial_cost;
        accepted = true;
        break;
      }
      damping *= growth;
      growth *= 2.0;
      if (damping > ceiling) break;
    }
    if (!accepted || settle) {
      load_pose(saved_params_, saved_locals_);
      break;
    }
  }
}

// Bends a chain that stopped with a joint held straight at its limit (an elbow or a knee at its
// stop) or with the whole chain straight, short of a goal nearer than its tip: there no column
// of the Jacobian shortens the chain, since folding only pays at second order, so the descent
// would never bend it. The inner joint with the most room to bend across the chain turns a
// little into that room. Returns whether anything moved.
bool Solver::dls_bend() {
  const uint32_t n = joint_count();
  const glm::dvec3 root = positions_[0], end = positions_[n];
  const double span = glm::length(end - root);
  if (!(span > kTiny) || glm::length(goal_.position - root) >= span) return false;
  double straight = 0.0;
  for (uint32_t j = 0; j < n; ++j)
    straight += glm::length(positions_[j + 1] - positions_[j]);
  const bool chain_straight = span >= (1.0 - 1e-3) * straight;
  double best = 0.0;
  uint32_t best_joint = n;
  int best_param = 0;
  double best_turn = 0.0;
  for (uint32_t j = 1; j < n; ++j) {
    if (chain_.joints[j].weight <= 0.0) continue;
    if (!limits_[j].limited()) {
      if (chain_straight && best_joint == n) best_joint = j, best_param = -1;
      continue;
    }
    glm::dvec3 w[3];
    limits_[j].axes(params_[j], parent_world(j) * chain_.joints[j].rest_rotation, w);
    const glm::dvec3 to_end = end - positions_[j];
    if (glm::length(to_end) < kTiny) continue;
    const glm::dvec3 line = glm::normalize(to_end);
    const JointLimit& limit = chain_.joints[j].limit;
    for (int k = 0; k < 3; ++k) {
      if (limits_[j].is_swing(k)) continue;  // a cone bends either way: no stop to be held at
      const int bound = limits_[j].at_bound(params_[j], k, 1e-6);
      if (bound == 0 && !chain_straight) continue;
      const double leverage = glm::length(glm::cross(glm::normalize(w[k]), line));
      const double low =
          limit.kind == JointLimit::Kind::euler ? limit.euler_min[k] : limit.twist_min;
      const double high =
          limit.kind == JointLimit::Kind::euler ? limit.euler_max[k] : limit.twist_max;
      const double up = high - params_[j][k], down = params_[j][k] - low;
      const double room = bound > 0 ? down : bound < 0 ? up : std::max(up, down);
      if (room * leverage > best) {
        best = room * leverage;
        best_joint = j;
        best_param = k;
        const bool upwards = bound < 0 || (bound == 0 && up >= down);
        best_turn = (upwards ? 1.0 : -1.0) * std::min(kBendAngle, 0.5 * room);
      }
    }
  }
  if (best_joint == n || (best_param >= 0 && !(best > 1e-3))) return false;
  if (best_param < 0) {
    const glm::dvec3 line = glm::normalize(end - root);
    local_[best_joint] =
        unit_or_identity(glm::conjugate(parent_world(best_joint)) *
                         axis_angle(perpendicular(line), kBendAngle) * world_[best_joint]);
  } else {
    params_[best_joint][best_param] += best_turn;
    limits_[best_joint].clamp(params_[best_joint]);
    local_[best_joint] = unit_or_identity(chain_.joints[best_joint].rest_rotation *
                                          limits_[best_joint].to_rotation(params_[best_joint]));
  }
  forward_from(0);
  notify(best_joint);
  return true;
}

// A descent, and up to two more from a bent chain when one stopped with a joint held straight;
// a bend that does not end nearer the goal is undone.
void Solver::descend(uint32_t max_steps) {
  const uint32_t first = iteration_;
  dls_descent(max_steps);
  for (int bend = 0; bend < 2; ++bend) {
    const Residual r = residual();
    if (goal_.aim || met(r.distance, r.angle_error) || iteration_ - first >= max_steps) return;
    const double before = cost(r);
    read_params();
    save_pose(saved_params_, saved_locals_);
    if (!dls_bend()) return;
    dls_descent(max_steps - (iteration_ - first));
    if (!(cost(residual()) < before)) {
      load_pose(saved_params_, saved_locals_);
      return;
    }
  }
}

// Whether the pose now is nearer the goal than the best kept by a quarter of the threshold: less
// is the same answer found again, and taking it would move a settled chain from frame to frame.
bool Solver::restart_better(double best_cost) {
  return std::sqrt(cost(residual())) < std::sqrt(best_cost) - 0.25 * settings_.threshold;
}

// Start `start` of the restarts. For a position goal the first two swivel the best pose so far
// about the line from the root to the effector, a third of a turn each way: the effector stays
// where it was, and the inner joints go round to where other bends (an elbow out, an elbow down)
// may reach what the first could not (a swivel turns the end bone too, so it does not help an
// orientation). Then the rest pose stretched towards a goal beyond the chain's length, the rest
// pose, and quasi-random poses within the limits. The same start gives the same pose every time.
void Solver::seed(uint32_t start) {
  const uint32_t n = joint_count();
  const bool oriented = goal_.aim || goal_.has_rotation || goal_.has_direction;
  if (start < 2 && !oriented) {
    load_pose(best_params_, best_locals_);
    const glm::dvec3 line = positions_[n] - positions_[0];
    if (glm::length(line) > kTiny && chain_.joints[0].weight > 0.0) {
      const double turn = (start == 0 ? 2.0 : -2.0) * kPi / 3.0;
      set_world_rotation(0, axis_angle(glm::normalize(line), turn) * world_[0]);
      return;
    }
  }
  const bool far = !goal_.aim && glm::length(target_ - base_.position) >= length_;
  const bool stretched = start == 2 && far;
  const bool rest = start == 3 || stretched;
  Uniform uniform(0x1D5EEDull * (start + 1));
  for (uint32_t j = 0; j < n; ++j) {
    const ChainJoint& joint = chain_.joints[j];
    if (joint.weight <= 0.0) continue;  // a held joint stays where the caller put it
    glm::dvec3 p(0.0);
    if (!rest) {
      const double r1 = uniform.next(), r2 = uniform.next(), r3 = uniform.next();
      p = limits_[j].sample(r1, r2, r3);
    }
    limits_[j].clamp(p);
    local_[j] = unit_or_identity(joint.rest_rotation * limits_[j].to_rotation(p));
  }
  forward_from(0);
  if (stretched) {
    stretch();
    orient_end();
  }
}

SolveResult Solver::dls() {
  // The first descent may take half the budget (or 30 steps, of a small one), the restarts
  // share what it leaves.
  const uint32_t first_steps =
      std::min(settings_.max_iterations, std::max(settings_.max_iterations / 2, kStepsPerRestart));
  descend(first_steps);
  SolveResult result = result_now(iteration_);
  if (result.reached || iteration_ >= settings_.max_iterations) return result;
  read_params();
  save_pose(best_params_, best_locals_);
  double best = cost(residual());
  auto keep_if_better = [&] {
    if (!restart_better(best)) return false;
    best = cost(residual());
    read_params();
    save_pose(best_params_, best_locals_);
    return result_now(iteration_).reached;
  };
  if (!goal_.aim && glm::length(target_ - positions_[0]) >= reach()) {
    // Beyond the chain's reach: the chain stretched straight towards the goal is the nearest an
    // unlimited chain comes, which a descent only approaches. Stretching the descent's answer
    // finishes it when that comes nearer (a limited chain's answer it only spoils), and
    // stretching a straight chain changes nothing, so a settled chain stays where it is.
    ++iteration_;
    const double before = cost(residual());
    stretch();
    orient_end();
    if (cost(residual()) <= before) {
      best = cost(residual());
      read_params();
      save_pose(best_params_, best_locals_);
      if (result_now(iteration_).reached) return result_now(iteration_);
    } else {
      load_pose(best_params_, best_locals_);
    }
  }
  for (uint32_t start = 0; start < settings_.restarts && iteration_ < settings_.max_iterations;
       ++start) {
    load_pose(best_params_, best_locals_);
    seed(start);
    // A start that is going to reach mostly does so within a few dozen steps; one that is not
    // would spend the whole budget creeping, which other starts use better.
    descend(std::min<uint32_t>(settings_.max_iterations - iteration_, kStepsPerRestart));
    if (keep_if_better()) break;
  }
  load_pose(best_params_, best_locals_);
  return result_now(iteration_);
}

}  // namespace live::ik
