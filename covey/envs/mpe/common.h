// Small formulas the MPE scenarios share, written as the reference evaluates them.
#pragma once

#include <cmath>

#include "covey/core/random.h"
#include "covey/envs/mpe/world.h"

namespace covey::mpe {

// np.sqrt(np.sum(np.square(p_a - p_b))).
inline double distance(const World& w, int a, int b) {
  const double dx = w.px[a] - w.px[b];
  const double dy = w.py[a] - w.py[b];
  return std::sqrt(dx * dx + dy * dy);
}

// Scenario.is_collision: distance below the sum of sizes.
inline bool is_collision(const World& w, int a, int b) { return distance(w, a, b) < w.size[a] + w.size[b]; }

// Entities [begin, end) at rest at p_pos ~ U(-range, +range)^2, drawn x then y per entity as
// np_random.uniform(-range, +range, dim_p) draws them.
inline void place_uniformly(World& w, int begin, int end, double range, RandomSource& random) {
  for (int i = begin; i < end; ++i) {
    w.px[i] = random.uniform(-range, +range);
    w.py[i] = random.uniform(-range, +range);
    w.vx[i] = 0.0;
    w.vy[i] = 0.0;
  }
}

// Appends to a float32 observation: the double value cast as numpy's astype(np.float32).
inline void put(float*& out, double value) { *out++ = static_cast<float>(value); }
inline void put_vel(float*& out, const World& w, int i) {
  put(out, w.vx[i]);
  put(out, w.vy[i]);
}
inline void put_pos(float*& out, const World& w, int i) {
  put(out, w.px[i]);
  put(out, w.py[i]);
}
// other.p_pos - self.p_pos
inline void put_rel(float*& out, const World& w, int other, int self) {
  put(out, w.px[other] - w.px[self]);
  put(out, w.py[other] - w.py[self]);
}

// put_rel for every entity in [begin, end): one tight loop over contiguous positions.
inline void put_rel_range(float*& out, const World& w, int begin, int end, int self) {
  const double* px = w.px.data();
  const double* py = w.py.data();
  const double x = px[self], y = py[self];
  for (int o = begin; o < end; ++o, out += 2) {
    out[0] = static_cast<float>(px[o] - x);
    out[1] = static_cast<float>(py[o] - y);
  }
}
// put for `count` contiguous doubles (a run of communication states, say).
inline void put_range(float*& out, const double* values, int count) {
  for (int k = 0; k < count; ++k) out[k] = static_cast<float>(values[k]);
  out += count;
}

// A render colour (Scenario::colours), RGB in [0, 1] as the reference's entity.color.
struct Colour {
  double r, g, b;
};
inline void set_colour(double* rgb, int entity, Colour c) {
  rgb[3 * entity] = c.r;
  rgb[3 * entity + 1] = c.g;
  rgb[3 * entity + 2] = c.b;
}

}  // namespace covey::mpe
