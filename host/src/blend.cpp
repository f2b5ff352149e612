#include "live/host/blend.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace live {

std::optional<BlendMode> parse_blend_mode(std::string_view name) {
  if (name == "quaternion") return BlendMode::quaternion;
  if (name == "euler") return BlendMode::euler;
  return std::nullopt;
}

const char* blend_mode_name(BlendMode mode) {
  return mode == BlendMode::euler ? "euler" : "quaternion";
}

BoneTaskMap BoneTaskMap::build(uint32_t bone_count,
                               std::span<const std::vector<uint32_t>> task_bones,
                               std::span<const uint8_t> priorities) {
  BoneTaskMap map;
  map.task_count = static_cast<uint32_t>(task_bones.size());
  map.offsets.assign(bone_count + 1, 0);
  for (const std::vector<uint32_t>& bones : task_bones) {
    for (uint32_t bone : bones)
      ++map.offsets[bone + 1];
  }
  for (uint32_t b = 0; b < bone_count; ++b)
    map.offsets[b + 1] += map.offsets[b];
  map.entries.resize(map.offsets[bone_count]);
  std::vector<uint32_t> cursor(map.offsets.begin(), map.offsets.end() - 1);
  for (uint32_t task = 0; task < task_bones.size(); ++task) {
    for (uint32_t slot = 0; slot < task_bones[task].size(); ++slot) {
      map.entries[cursor[task_bones[task][slot]]++] = Entry{task, slot};
    }
  }
  // Ascending priority within each bone; among equals, the order the tasks were added.
  for (uint32_t b = 0; b < bone_count; ++b) {
    std::stable_sort(
        map.entries.begin() + map.offsets[b], map.entries.begin() + map.offsets[b + 1],
        [&](const Entry& x, const Entry& y) { return priorities[x.task] < priorities[y.task]; });
  }
  // The runs (see the header).
  const auto count_of = [&](uint32_t b) { return map.offsets[b + 1] - map.offsets[b]; };
  const auto continues = [&](uint32_t begin, uint32_t b) {
    if (count_of(b) != count_of(begin)) return false;
    for (uint32_t k = 0; k < count_of(b); ++k) {
      const Entry& first = map.entries[map.offsets[begin] + k];
      const Entry& here = map.entries[map.offsets[b] + k];
      if (here.task != first.task || here.slot != first.slot + (b - begin)) return false;
    }
    return true;
  };
  for (uint32_t b = 1; b < bone_count;) {
    const Entry* e = map.entries.data() + map.offsets[b];
    bool eligible = count_of(b) >= 3;
    for (uint32_t k = 1; eligible && k < count_of(b); ++k)
      eligible = priorities[e[k].task] == priorities[e[0].task];
    if (!eligible) {
      ++b;
      continue;
    }
    uint32_t end = b + 1;
    while (end < bone_count && continues(b, end))
      ++end;
    map.runs.push_back(Run{b, end});
    b = end;
  }
  return map;
}

bool ResolveJob::validate() const {
  if (map == nullptr || map->offsets.empty()) return false;
  const size_t bones = map->offsets.size() - 1;
  return floor_levels.size() >= bones && tasks.size() >= map->task_count &&
         task_drives.size() >= tasks.size();
}

bool ResolveJob::run() const {
  if (!validate()) return false;
  std::fill(task_drives.begin(), task_drives.begin() + tasks.size(), 0);
  const uint32_t bones = static_cast<uint32_t>(map->offsets.size() - 1);
  const BoneTaskMap::Entry* entries = map->entries.data();
  const BoneTaskMap::Run* next_run = map->runs.data();
  const BoneTaskMap::Run* runs_end = next_run + map->runs.size();
  for (uint32_t b = 0; b < bones; ++b) {
    const uint32_t begin = map->offsets[b];
    const uint32_t end = map->offsets[b + 1];
    if (next_run != runs_end && next_run->begin == b) {
      // A run whose tasks (of one priority) are all active and fully faded in: that priority is
      // the floor of each of its bones, and every one of its tasks drives.
      const BoneTaskMap::Run& here = *next_run++;
      bool all_full = true;
      for (uint32_t i = begin; all_full && i < end; ++i) {
        const TaskFrame& task = tasks[entries[i].task];
        all_full = task.active && task.fade >= 1.0f;
      }
      if (all_full) {
        std::fill(floor_levels.begin() + here.begin, floor_levels.begin() + here.end,
                  static_cast<int8_t>(tasks[entries[begin].task].priority));
        for (uint32_t i = begin; i < end; ++i)
          task_drives[entries[i].task] = 1;
        b = here.end - 1;
        continue;
      }
    }
    int floor = -1;
    // Entries ascend in priority, so the last fully faded-in one gives the floor.
    for (uint32_t i = end; i > begin; --i) {
      const TaskFrame& task = tasks[entries[i - 1].task];
      if (task.active && task.fade >= 1.0f) {
        floor = task.priority;
        break;
      }
    }
    floor_levels[b] = static_cast<int8_t>(floor);
    for (uint32_t i = begin; i < end; ++i) {
      const TaskFrame& task = tasks[entries[i].task];
      if (task.active && static_cast<int>(task.priority) >= floor) task_drives[entries[i].task] = 1;
    }
  }
  return true;
}

namespace {

inline live_quat negated(const live_quat& q) {
  return live_quat{-q.x, -q.y, -q.z, -q.w};
}

// The tasks of one priority level that drive one bone, gathered for blending.
struct Level {
  uint32_t count = 0;
  float fade = 0.0f;       // the level's coverage: its most faded-in task
  bool use_fades = false;  // every weight is zero: fall back to the fades as weights
  float weight_sum = 0.0f;
  uint32_t root_count = 0;
  float root_weight_sum = 0.0f;

  static float weight_of(const TaskFrame& task, bool use_fades) {
    return use_fades ? task.fade : task.weight * task.fade;
  }
};

// Scans the entries of one level starting at `e`; returns one past its last entry.
const BoneTaskMap::Entry* gather_level(const BoneTaskMap::Entry* e, const BoneTaskMap::Entry* end,
                                       std::span<const TaskFrame> tasks, int floor, Level& level) {
  const uint8_t priority = tasks[e->task].priority;
  const BoneTaskMap::Entry* first = e;
  float fade_sum = 0.0f;
  for (; e != end && tasks[e->task].priority == priority; ++e) {
    const TaskFrame& task = tasks[e->task];
    if (!task.active || static_cast<int>(priority) < floor || task.fade <= 0.0f) continue;
    ++level.count;
    level.fade = std::max(level.fade, task.fade);
    level.weight_sum += task.weight * task.fade;
    fade_sum += task.fade;
  }
  if (level.weight_sum <= 0.0f) {
    level.use_fades = true;
    level.weight_sum = fade_sum;
  }
  for (const BoneTaskMap::Entry* i = first; i != e; ++i) {
    const TaskFrame& task = tasks[i->task];
    if (!task.active || static_cast<int>(priority) < floor || task.fade <= 0.0f) continue;
    if (task.root_translation != nullptr) {
      ++level.root_count;
      level.root_weight_sum += Level::weight_of(task, level.use_fades);
    }
  }
  return e;
}

template <class Visit>
void for_each_contributor(const BoneTaskMap::Entry* begin, const BoneTaskMap::Entry* end,
                          std::span<const TaskFrame> tasks, int floor, Visit&& visit) {
  for (const BoneTaskMap::Entry* i = begin; i != end; ++i) {
    const TaskFrame& task = tasks[i->task];
    if (!task.active || static_cast<int>(task.priority) < floor || task.fade <= 0.0f) continue;
    visit(task, i->slot);
  }
}

// The weighted mean of the level's root translations.
glm::vec3 level_root(const BoneTaskMap::Entry* begin, const BoneTaskMap::Entry* end,
                     std::span<const TaskFrame> tasks, int floor, const Level& level) {
  glm::vec3 sum(0.0f);
  if (level.root_weight_sum <= 0.0f) return sum;
  for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t) {
    if (task.root_translation != nullptr) {
      sum += Level::weight_of(task, level.use_fades) * *task.root_translation;
    }
  });
  return sum / level.root_weight_sum;
}

live_quat level_quaternion(const BoneTaskMap::Entry* begin, const BoneTaskMap::Entry* end,
                           std::span<const TaskFrame> tasks, int floor, const Level& level) {
  if (level.count == 1) {
    live_quat only{};
    for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t slot) {
      only = task.rotations[slot];
    });
    return only;
  }
  if (level.count == 2) {
    // Exact for two inputs: the slerp at the weight ratio.
    live_quat q[2]{};
    float w[2]{};
    uint32_t k = 0;
    for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t slot) {
      q[k] = task.rotations[slot];
      w[k] = Level::weight_of(task, level.use_fades);
      ++k;
    });
    return slerp(q[0], q[1], w[1] / (w[0] + w[1]));
  }
  // Several inputs: the normalised sum of the inputs aligned with the first one's hemisphere.
  live_quat reference{};
  live_quat sum{0.0f, 0.0f, 0.0f, 0.0f};
  bool first = true;
  for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t slot) {
    live_quat q = task.rotations[slot];
    if (first) {
      reference = q;
      first = false;
    } else if (dot(reference, q) < 0.0f) {
      q = negated(q);
    }
    const float w = Level::weight_of(task, level.use_fades);
    sum.x += w * q.x;
    sum.y += w * q.y;
    sum.z += w * q.z;
    sum.w += w * q.w;
  });
  return normalize(sum);
}

glm::dvec3 level_euler(const BoneTaskMap::Entry* begin, const BoneTaskMap::Entry* end,
                       std::span<const TaskFrame> tasks, int floor, const Level& level,
                       EulerOrder order) {
  glm::dvec3 sum(0.0);
  for_each_contributor(begin, end, tasks, floor, [&](const TaskFrame& task, uint32_t slot) {
    sum += static_cast<double>(Level::weight_of(task, level.use_fades)) *
           quat_to_euler(task.rotations[slot], order);
  });
  return sum / static_cast<double>(level.weight_sum);
}

}  // namespace

void BlendScratch::resize(uint32_t bone_count) {
  bones.resize(bone_count);
  for (int k = 0; k < 4; ++k) {
    from[k].resize(bone_count);
    to[k].resize(bone_count);
  }
  t.resize(bone_count);
  from_share.resize(bone_count);
  to_share.resize(bone_count);
  sum_bones.resize(bone_count);
  for (std::vector<float>& v : sum)
    v.resize(bone_count);
}

namespace {

// Eberly's series sin(t a) / sin(a) = t (1 + b1 (1 + b2 (1 + ...))), b_i = (t^2 - i^2) /
// (i (2i + 1)) (cos(a) - 1), truncated after kSlerpTerms terms with the last coefficient scaled
// by kSlerpTail to absorb the rest. 16 terms keep the error under 1e-7 over a sign-aligned pair's
// whole range (a in [0, pi/2]).
constexpr int kSlerpTerms = 16;
constexpr double kSlerpTail = 1.917;

struct SlerpSeries {
  float u[kSlerpTerms];
  float v[kSlerpTerms];
};

constexpr SlerpSeries make_slerp_series() {
  SlerpSeries series{};
  for (int i = 1; i <= kSlerpTerms; ++i) {
    const double scale = i == kSlerpTerms ? kSlerpTail : 1.0;
    series.u[i - 1] = static_cast<float>(scale / (i * (2.0 * i + 1.0)));
    series.v[i - 1] = static_cast<float>(scale * i / (2.0 * i + 1.0));
  }
  return series;
}

constexpr SlerpSeries kSlerpSeries = make_slerp_series();

// 1 + b1 (1 + b2 (1 + ... (1 + b16))), unrolled at compile time so that the loop calling it is
// straight-line code.
template <int... K>
inline float slerp_series_of(float t2, float cos_minus_one, std::integer_sequence<int, K...>) {
  float r = 1.0f;
  ((r = 1.0f + (kSlerpSeries.u[kSlerpTerms - 1 - K] * t2 - kSlerpSeries.v[kSlerpTerms - 1 - K]) *
                   cos_minus_one * r),
   ...);
  return r;
}

inline float slerp_series(float t2, float cos_minus_one) {
  return slerp_series_of(t2, cos_minus_one, std::make_integer_sequence<int, kSlerpTerms>());
}

}  // namespace

namespace {

// The slerp coefficients of `count` pairs: straight-line float code over arrays, which the
// compiler runs four pairs at a time. (The pointers are parameters because GCC only trusts
// __restrict there.)
void slerp_coefficients(const float* __restrict ax, const float* __restrict ay,
                        const float* __restrict az, const float* __restrict aw,
                        const float* __restrict bx, const float* __restrict by,
                        const float* __restrict bz, const float* __restrict bw,
                        const float* __restrict ts, float* __restrict ca, float* __restrict cb,
                        uint32_t count) {
  for (uint32_t i = 0; i < count; ++i) {
    const float cosine = ax[i] * bx[i] + ay[i] * by[i] + az[i] * bz[i] + aw[i] * bw[i];
    // q and -q are the same rotation: take the shorter arc.
    const float sign = std::copysign(1.0f, cosine);
    // Rounding may take cos a hair above 1; the series stays exact there, so no clamp (and no
    // branch) is needed.
    const float cos_minus_one = cosine * sign - 1.0f;
    const float t = ts[i];
    const float u = 1.0f - t;
    ca[i] = u * slerp_series(u * u, cos_minus_one);
    cb[i] = t * slerp_series(t * t, cos_minus_one) * sign;
  }
}

}  // namespace

void slerp_pairs(BlendScratch& scratch, uint32_t count, std::span<live_quat> rotations) {
  slerp_coefficients(scratch.from[0].data(), scratch.from[1].data(), scratch.from[2].data(),
                     scratch.from[3].data(), scratch.to[0].data(), scratch.to[1].data(),
                     scratch.to[2].data(), scratch.to[3].data(), scratch.t.data(),
                     scratch.from_share.data(), scratch.to_share.data(), count);
  for (uint32_t i = 0; i < count; ++i) {
    const float ca = scratch.from_share[i];
    const float cb = scratch.to_share[i];
    rotations[scratch.bones[i]] = live_quat{ca * scratch.from[0][i] + cb * scratch.to[0][i],
                                            ca * scratch.from[1][i] + cb * scratch.to[1][i],
                                            ca * scratch.from[2][i] + cb * scratch.to[2][i],
                                            ca * scratch.from[3][i] + cb * scratch.to[3][i]};
  }
}

void normalize_sums(BlendScratch& scratch, uint32_t count, std::span<live_quat> rotations) {
  float* x = scratch.sum[0].data();
  float* y = scratch.sum[1].data();
  float* z = scratch.sum[2].data();
  float* w = scratch.sum[3].data();
  uint32_t i = 0;
#if defined(__SSE2__)
  // By hand, because without -fno-math-errno the compiler keeps std::sqrt scalar. sqrtps and
  // divps round as sqrtss and divss do, so the lanes equal normalize() bit for bit.
  const __m128 tiny = _mm_set1_ps(1e-24f);
  const __m128 one = _mm_set1_ps(1.0f);
  for (; i + 4 <= count; i += 4) {
    const __m128 vx = _mm_loadu_ps(x + i), vy = _mm_loadu_ps(y + i);
    const __m128 vz = _mm_loadu_ps(z + i), vw = _mm_loadu_ps(w + i);
    const __m128 length_squared = _mm_add_ps(
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, vx), _mm_mul_ps(vy, vy)), _mm_mul_ps(vz, vz)),
        _mm_mul_ps(vw, vw));
    const __m128 usable = _mm_cmpgt_ps(length_squared, tiny);
    const __m128 safe = _mm_or_ps(_mm_and_ps(usable, length_squared), _mm_andnot_ps(usable, one));
    const __m128 inverse = _mm_div_ps(one, _mm_sqrt_ps(safe));
    _mm_storeu_ps(x + i, _mm_and_ps(usable, _mm_mul_ps(vx, inverse)));
    _mm_storeu_ps(y + i, _mm_and_ps(usable, _mm_mul_ps(vy, inverse)));
    _mm_storeu_ps(z + i, _mm_and_ps(usable, _mm_mul_ps(vz, inverse)));
    _mm_storeu_ps(
        w + i, _mm_or_ps(_mm_and_ps(usable, _mm_mul_ps(vw, inverse)), _mm_andnot_ps(usable, one)));
  }
#endif
  for (; i < count; ++i) {
    const live_quat q = normalize(live_quat{x[i], y[i], z[i], w[i]});
    x[i] = q.x;
    y[i] = q.y;
    z[i] = q.z;
    w[i] = q.w;
  }
  for (uint32_t k = 0; k < count; ++k) {
    rotations[scratch.sum_bones[k]] = live_quat{x[k], y[k], z[k], w[k]};
  }
}

size_t normalize_rotations(std::span<live_quat> rotations) {
  // Written as a count rather than an early exit, so that the loop has no branch and vectorises;
  // a NaN fails the comparison and is counted.
  uint32_t off_unit = 0;
  for (const live_quat& q : rotations) {
    const float length_squared = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    off_unit += !(std::fabs(length_squared - 1.0f) <= 1e-6f);
  }
  if (off_unit == 0) return rotations.size();
  for (size_t i = 0; i < rotations.size(); ++i) {
    live_quat& q = rotations[i];
    const float length_squared = dot(q, q);
    if (!std::isfinite(length_squared) || length_squared < 1e-12f) return i;
    if (!(std::fabs(length_squared - 1.0f) <= 1e-6f)) q = normalize(q);
  }
  return rotations.size();
}

namespace {

// sum += w q (q turned onto reference's side) over `count` bones: straight-line code over the
// tasks' buffers, which the compiler runs several bones at a time.
void accumulate_aligned(const live_quat* __restrict q, const live_quat* __restrict reference,
                        float w, float* __restrict x, float* __restrict y, float* __restrict z,
                        float* __restrict s, uint32_t count) {
  for (uint32_t j = 0; j < count; ++j) {
    const float d = reference[j].x * q[j].x + reference[j].y * q[j].y + reference[j].z * q[j].z +
                    reference[j].w * q[j].w;
    const float signed_w = d < 0.0f ? -w : w;
    x[j] += signed_w * q[j].x;
    y[j] += signed_w * q[j].y;
    z[j] += signed_w * q[j].z;
    s[j] += signed_w * q[j].w;
  }
}

}  // namespace

bool BlendJob::blend_run(const BoneTaskMap::Run& run, uint32_t& sum_count) const {
  const BoneTaskMap::Entry* e = map->entries.data() + map->offsets[run.begin];
  const uint32_t count = map->offsets[run.begin + 1] - map->offsets[run.begin];
  float weight_sum = 0.0f;
  for (uint32_t k = 0; k < count; ++k) {
    const TaskFrame& task = tasks[e[k].task];
    if (!task.active || task.fade < 1.0f) return false;
    weight_sum += task.weight * task.fade;
  }
  // As the per-bone path (level_quaternion()): the same floats in the same order.
  const bool use_fades = weight_sum <= 0.0f;
  const uint32_t length = run.end - run.begin;
  const live_quat* reference = tasks[e[0].task].rotations + e[0].slot;
  const float w0 = Level::weight_of(tasks[e[0].task], use_fades);
  uint32_t j = 0;
#if defined(__SSE2__)
  // Four bones at a time from the tasks' buffers straight to the output: the sums, their
  // normalisation (normalize_sums()'s arithmetic) and the store in one pass, without the
  // scratch's round trip.
  const __m128 zero = _mm_setzero_ps(), sign_bit = _mm_set1_ps(-0.0f);
  const __m128 tiny = _mm_set1_ps(1e-24f), one = _mm_set1_ps(1.0f);
  // A run of four bones or more ends with four bones that overlap the ones before: those are
  // blended twice, to the same floats, instead of the last length % 4 going the scalar way.
  for (; length >= 4 && j < length; j += 4) {
    if (j + 4 > length) j = length - 4;
    __m128 rx = _mm_loadu_ps(&reference[j].x), ry = _mm_loadu_ps(&reference[j + 1].x);
    __m128 rz = _mm_loadu_ps(&reference[j + 2].x), rw = _mm_loadu_ps(&reference[j + 3].x);
    _MM_TRANSPOSE4_PS(rx, ry, rz, rw);
    const __m128 first = _mm_set1_ps(w0);
    __m128 x = _mm_mul_ps(first, rx), y = _mm_mul_ps(first, ry);
    __m128 z = _mm_mul_ps(first, rz), w = _mm_mul_ps(first, rw);
    for (uint32_t k = 1; k < count; ++k) {
      const TaskFrame& task = tasks[e[k].task];
      const live_quat* q = task.rotations + e[k].slot + j;
      __m128 qx = _mm_loadu_ps(&q[0].x), qy = _mm_loadu_ps(&q[1].x);
      __m128 qz = _mm_loadu_ps(&q[2].x), qw = _mm_loadu_ps(&q[3].x);
      _MM_TRANSPOSE4_PS(qx, qy, qz, qw);
      const __m128 d = _mm_add_ps(
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(rx, qx), _mm_mul_ps(ry, qy)), _mm_mul_ps(rz, qz)),
          _mm_mul_ps(rw, qw));
      // -w where q is on the other side of the reference (a NaN compares false, as d < 0 does).
      const __m128 signed_w = _mm_xor_ps(_mm_set1_ps(Level::weight_of(task, use_fades)),
                                         _mm_and_ps(_mm_cmplt_ps(d, zero), sign_bit));
      x = _mm_add_ps(x, _mm_mul_ps(signed_w, qx));
      y = _mm_add_ps(y, _mm_mul_ps(signed_w, qy));
      z = _mm_add_ps(z, _mm_mul_ps(signed_w, qz));
      w = _mm_add_ps(w, _mm_mul_ps(signed_w, qw));
    }
    const __m128 length_squared =
        _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(z, z)),
                   _mm_mul_ps(w, w));
    const __m128 usable = _mm_cmpgt_ps(length_squared, tiny);
    const __m128 safe = _mm_or_ps(_mm_and_ps(usable, length_squared), _mm_andnot_ps(usable, one));
    const __m128 inverse = _mm_div_ps(one, _mm_sqrt_ps(safe));
    x = _mm_and_ps(usable, _mm_mul_ps(x, inverse));
    y = _mm_and_ps(usable, _mm_mul_ps(y, inverse));
    z = _mm_and_ps(usable, _mm_mul_ps(z, inverse));
    w = _mm_or_ps(_mm_and_ps(usable, _mm_mul_ps(w, inverse)), _mm_andnot_ps(usable, one));
    _MM_TRANSPOSE4_PS(x, y, z, w);  // now x = bone j's quaternion, ...
    live_quat* out = &rotations[run.begin + j];
    _mm_storeu_ps(&out[0].x, x);
    _mm_storeu_ps(&out[1].x, y);
    _mm_storeu_ps(&out[2].x, z);
    _mm_storeu_ps(&out[3].x, w);
  }
#endif
  // The rest of the run: sums to the scratch, normalised with the others at the end.
  const uint32_t rest = length - j;
  if (rest == 0) return true;
  BlendScratch& out = *scratch;
  float* x = out.sum[0].data() + sum_count;
  float* y = out.sum[1].data() + sum_count;
  float* z = out.sum[2].data() + sum_count;
  float* w = out.sum[3].data() + sum_count;
  reference += j;
  for (uint32_t i = 0; i < rest; ++i) {
    x[i] = w0 * reference[i].x;
    y[i] = w0 * reference[i].y;
    z[i] = w0 * reference[i].z;
    w[i] = w0 * reference[i].w;
    out.sum_bones[sum_count + i] = run.begin + j + i;
  }
  for (uint32_t k = 1; k < count; ++k) {
    const TaskFrame& task = tasks[e[k].task];
    accumulate_aligned(task.rotations + e[k].slot + j, reference, Level::weight_of(task, use_fades),
                       x, y, z, w, rest);
  }
  sum_count += rest;
  return true;
}

bool BlendJob::validate() const {
  if (map == nullptr || map->offsets.empty()) return false;
  const size_t bones = map->offsets.size() - 1;
  if (rotations.size() < bones || rest_rotations.size() < bones || floor_levels.size() < bones) {
    return false;
  }
  if (scratch == nullptr || scratch->capacity() < bones) return false;
  // Each task's buffer is its own business: a task without bones may have none.
  return root_translation != nullptr && tasks.size() >= map->task_count;
}

bool BlendJob::run() const {
  if (!validate()) return false;
  const uint32_t bones = static_cast<uint32_t>(map->offsets.size() - 1);
  const BoneTaskMap::Entry* entries = map->entries.data();
  BlendScratch& pairs = *scratch;
  uint32_t pair_count = 0, sum_count = 0;
  *root_translation = rest_root_translation;
  const BoneTaskMap::Run* next_run = map->runs.data();
  const BoneTaskMap::Run* runs_end = next_run + map->runs.size();
  for (uint32_t b = 0; b < bones; ++b) {
    if (next_run != runs_end && next_run->begin == b) {
      const BoneTaskMap::Run& here = *next_run++;
      if (mode == BlendMode::quaternion && blend_run(here, sum_count)) {
        b = here.end - 1;
        continue;
      }
    }
    const BoneTaskMap::Entry* e = entries + map->offsets[b];
    const BoneTaskMap::Entry* end = entries + map->offsets[b + 1];
    const int floor = floor_levels[b];

    // Most bones have one task (co-operation) or two fully faded-in tasks of one priority
    // (concurrency): recognise those first. Two fully faded-in contributors are necessarily of
    // the same priority, since the higher one would hide the other.
    // Up to kGathered contributors are remembered (count goes one past when there are more).
    constexpr uint32_t kGathered = 8;
    const TaskFrame* gathered[kGathered];
    uint32_t slots[kGathered];
    uint32_t count = 0;
    bool all_full = true;
    for (const BoneTaskMap::Entry* i = e; i != end && count <= kGathered; ++i) {
      const TaskFrame& task = tasks[i->task];
      if (!task.active || static_cast<int>(task.priority) < floor || task.fade <= 0.0f) continue;
      if (count < kGathered) {
        gathered[count] = &task;
        slots[count] = i->slot;
      }
      ++count;
      all_full = all_full && task.fade >= 1.0f;
    }
    const TaskFrame* first = count > 0 ? gathered[0] : nullptr;
    const TaskFrame* second = count > 1 ? gathered[1] : nullptr;
    const uint32_t first_slot = count > 0 ? slots[0] : 0;
    const uint32_t second_slot = count > 1 ? slots[1] : 0;
    if (count == 0) {
      rotations[b] = rest_rotations[b];
      continue;
    }
    if (count == 1 && all_full) {
      rotations[b] = first->rotations[first_slot];
      if (b == 0 && first->root_translation != nullptr)
        *root_translation = *first->root_translation;
      continue;
    }
    if (count == 2 && all_full && mode == BlendMode::quaternion) {
      const float weights = first->weight + second->weight;
      const float t = weights > 0.0f ? second->weight / weights : 0.5f;
      const live_quat& q0 = first->rotations[first_slot];
      const live_quat& q1 = second->rotations[second_slot];
      pairs.bones[pair_count] = b;
      pairs.from[0][pair_count] = q0.x;
      pairs.from[1][pair_count] = q0.y;
      pairs.from[2][pair_count] = q0.z;
      pairs.from[3][pair_count] = q0.w;
      pairs.to[0][pair_count] = q1.x;
      pairs.to[1][pair_count] = q1.y;
      pairs.to[2][pair_count] = q1.z;
      pairs.to[3][pair_count] = q1.w;
      pairs.t[pair_count] = t;
      ++pair_count;
      if (b == 0 && first->root_translation != nullptr && second->root_translation != nullptr) {
        *root_translation = glm::mix(*first->root_translation, *second->root_translation, t);
      }
      continue;
    }
    if (count >= 3 && count <= kGathered && all_full && mode == BlendMode::quaternion && b != 0) {
      // One level of fully faded-in tasks (see above): level_quaternion()'s sign-aligned
      // weighted sum, in the same order and so the same floats, normalised with the others at
      // the end. (Bone 0 takes the general path below, which also averages the root.)
      float weight_sum = 0.0f;
      for (uint32_t k = 0; k < count; ++k)
        weight_sum += gathered[k]->weight * gathered[k]->fade;
      const bool use_fades = weight_sum <= 0.0f;
      const live_quat reference = gathered[0]->rotations[slots[0]];
      live_quat sum{0.0f, 0.0f, 0.0f, 0.0f};
      for (uint32_t k = 0; k < count; ++k) {
        live_quat q = gathered[k]->rotations[slots[k]];
        if (k > 0 && dot(reference, q) < 0.0f) q = negated(q);
        const float w = Level::weight_of(*gathered[k], use_fades);
        sum.x += w * q.x;
        sum.y += w * q.y;
        sum.z += w * q.z;
        sum.w += w * q.w;
      }
      pairs.sum_bones[sum_count] = b;
      pairs.sum[0][sum_count] = sum.x;
      pairs.sum[1][sum_count] = sum.y;
      pairs.sum[2][sum_count] = sum.z;
      pairs.sum[3][sum_count] = sum.w;
      ++sum_count;
      continue;
    }

    // Everything else: levels from the floor up, each fading over the result below it.
    live_quat result = rest_rotations[b];
    glm::vec3 root = rest_root_translation;
    // The euler mode keeps its running result as angles, so that a fade mixes angles as the
    // paper's formula does; `angles_valid` says whether `angles` matches `result`.
    glm::dvec3 angles(0.0);
    bool angles_valid = false;
    while (e != end) {
      Level level;
      const BoneTaskMap::Entry* level_end = gather_level(e, end, tasks, floor, level);
      if (level.count > 0) {
        if (mode == BlendMode::quaternion) {
          const live_quat q = level_quaternion(e, level_end, tasks, floor, level);
          result = level.fade >= 1.0f ? q : slerp(result, q, level.fade);
        } else if (level.count == 1 && level.fade >= 1.0f) {
          result = level_quaternion(e, level_end, tasks, floor, level);  // passed through
          angles_valid = false;
        } else {
          const glm::dvec3 level_angles =
              level_euler(e, level_end, tasks, floor, level, euler_order);
          if (!angles_valid) angles = quat_to_euler(result, euler_order);
          angles = glm::mix(angles, level_angles, static_cast<double>(level.fade));
          angles_valid = true;
          result = euler_to_quat(angles, euler_order);
        }
        if (b == 0 && level.root_count > 0) {
          root = glm::mix(root, level_root(e, level_end, tasks, floor, level), level.fade);
        }
      }
      e = level_end;
    }
    rotations[b] = result;
    if (b == 0) *root_translation = root;
  }
  slerp_pairs(pairs, pair_count, rotations);
  normalize_sums(pairs, sum_count, rotations);
  return true;
}

}  // namespace live
