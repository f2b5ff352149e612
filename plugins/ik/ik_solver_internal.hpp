// Constants and small numeric helpers shared by the solver's source files (not installed, not
// part of the solver's interface).
#ifndef LIVE_PLUGINS_IK_IK_SOLVER_INTERNAL_HPP
#define LIVE_PLUGINS_IK_IK_SOLVER_INTERNAL_HPP

#include <cmath>
#include <cstdint>

namespace live::ik {

// Lengths below this are no length: a zero-length bone, a goal on a joint.
inline constexpr double kTiny = 1e-9;
// A step that turns less than this (radians) changes nothing.
inline constexpr double kNoTurn = 1e-12;
// How far a chain lying straight on the line to a nearer goal is bent to get CCD going.
inline constexpr double kBendAngle = 0.3;

// Solves A x = b for a symmetric positive definite A of size m <= 6 (row-major, m x m) by
// Cholesky; A is overwritten. Returns false when A is not positive definite.
inline bool solve_spd(double* a, double* b, int m) {
  for (int j = 0; j < m; ++j) {
    double d = a[j * m + j];
    for (int k = 0; k < j; ++k)
      d -= a[j * m + k] * a[j * m + k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a[j * m + j] = d;
    for (int i = j + 1; i < m; ++i) {
      double s = a[i * m + j];
      for (int k = 0; k < j; ++k)
        s -= a[i * m + k] * a[j * m + k];
      a[i * m + j] = s / d;
    }
  }
  for (int i = 0; i < m; ++i) {  // L y = b
    double s = b[i];
    for (int k = 0; k < i; ++k)
      s -= a[i * m + k] * b[k];
    b[i] = s / a[i * m + i];
  }
  for (int i = m; i-- > 0;) {  // L^T x = y
    double s = b[i];
    for (int k = i + 1; k < m; ++k)
      s -= a[k * m + i] * b[k];
    b[i] = s / a[i * m + i];
  }
  return true;
}

// A deterministic stream of numbers in [0, 1) (splitmix64), for the solver's restart poses.
class Uniform {
 public:
  explicit Uniform(uint64_t seed) : state_(seed) {}
  double next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }

 private:
  uint64_t state_;
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_IK_SOLVER_INTERNAL_HPP
