#include "covey/envs/mpe/world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace covey::mpe {

int World::add_agent(std::string name, double entity_size, bool collides, bool is_silent, bool is_movable,
                     double accel, double speed_limit) {
  if (num_landmarks > 0) throw std::logic_error("MPE agents must be added before landmarks");
  names.push_back(std::move(name));
  size.push_back(entity_size);
  movable.push_back(is_movable);
  collide.push_back(collides);
  max_speed.push_back(speed_limit);
  silent.push_back(is_silent);
  sensitivity.push_back(accel >= 0 ? accel : kDefaultSensitivity);
  return num_agents++;
}

int World::add_landmark(std::string name, double entity_size, bool collides) {
  names.push_back(std::move(name));
  size.push_back(entity_size);
  movable.push_back(0);
  collide.push_back(collides);
  max_speed.push_back(-1);
  return num_agents + num_landmarks++;
}

void World::finalize() {
  const int n = num_entities();
  px.assign(n, 0.0);
  py.assign(n, 0.0);
  vx.assign(n, 0.0);
  vy.assign(n, 0.0);
  fx_.assign(n, 0.0);
  fy_.assign(n, 0.0);
  c.assign(static_cast<size_t>(num_agents) * dim_c, 0.0);
  action_c.assign(c.size(), 0.0);
  ux.assign(num_agents, 0.0);
  uy.assign(num_agents, 0.0);
  pairs_.clear();
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      // A pair of which neither side moves contributes nothing.
      if (!collide[a] || !collide[b] || (!movable[a] && !movable[b])) continue;
      const double dist_min = size[a] + size[b];
      pairs_.push_back({a, b, dist_min, (dist_min + kFarGap) * (dist_min + kFarGap), movable[a] != 0, movable[b] != 0});
    }
  }
  movers_.clear();
  for (int i = 0; i < n; ++i) {
    if (movable[i]) movers_.push_back({i, max_speed[i]});
  }
  silent_c_.clear();
  speakers_.clear();
  for (int i = 0; i < num_agents; ++i) {
    if (!silent[i]) {
      speakers_.push_back(i);
    } else if (!silent_c_.empty() && silent_c_.back().begin + silent_c_.back().count == i * dim_c) {
      silent_c_.back().count += dim_c;
    } else {
      silent_c_.push_back({i * dim_c, dim_c});
    }
  }
}

int World::action_size(int agent, bool continuous) const {
  int dim = movable[agent] ? 2 * 2 + 1 : (continuous ? 0 : 1);
  if (!silent[agent]) dim = continuous ? dim + dim_c : dim * dim_c;
  return dim;
}

void World::set_discrete_action(int agent, int32_t action) {
  // The unit move of actions 0..4: no-op, left, right, down, up.
  static constexpr double kUnitX[kMoveActions] = {0.0, -1.0, +1.0, 0.0, 0.0};
  static constexpr double kUnitY[kMoveActions] = {0.0, 0.0, 0.0, -1.0, +1.0};
  const bool speaks = !silent[agent];
  int move = 0;
  if (movable[agent]) {
    // A silent agent's action is the move itself (validated < 5): no division on the common path.
    move = speaks ? action % kMoveActions : action;
    if (speaks) action /= kMoveActions;
  }
  ux[agent] = kUnitX[move] * sensitivity[agent];
  uy[agent] = kUnitY[move] * sensitivity[agent];
  if (speaks) {
    double* ac = &action_c[static_cast<size_t>(agent) * dim_c];
    for (int k = 0; k < dim_c; ++k) ac[k] = 0.0;
    ac[action] = 1.0;
  }
}

void World::set_box_action(int agent, const float* action) {
  double ux_value = 0.0, uy_value = 0.0;
  if (movable[agent]) {
    // The differences are taken in float32 and then widened, as numpy does with float32 actions.
    const float dx = action[2] - action[1];
    const float dy = action[4] - action[3];
    ux_value += static_cast<double>(dx);
    uy_value += static_cast<double>(dy);
    action += kMoveActions;
  }
  ux[agent] = ux_value * sensitivity[agent];
  uy[agent] = uy_value * sensitivity[agent];
  if (!silent[agent]) {
    double* ac = &action_c[static_cast<size_t>(agent) * dim_c];
    for (int k = 0; k < dim_c; ++k) ac[k] = static_cast<double>(action[k]);
  }
}

double logaddexp0(double y) {
  // numpy npy_logaddexp(x, y) with x = 0.
  if (y == 0.0) return 0.0 + M_LN2;
  const double tmp = 0.0 - y;
  if (tmp > 0) return 0.0 + std::log1p(std::exp(-tmp));
  if (tmp <= 0) return y + std::log1p(std::exp(tmp));
  return tmp;  // NaN
}

void World::step() {
  // Local restrict pointers: the force scratch never aliases the state, so the compiler need not
  // reload positions after every force update.
  double* __restrict fx = fx_.data();
  double* __restrict fy = fy_.data();
  double* __restrict x = px.data();
  double* __restrict y = py.data();
  double* __restrict vxs = vx.data();
  double* __restrict vys = vy.data();
  // Only movable entities' forces are ever read; contacts add to them only.
  for (const Mover& m : movers_) {
    fx[m.index] = m.index < num_agents ? ux[m.index] : 0.0;
    fy[m.index] = m.index < num_agents ? uy[m.index] : 0.0;
  }
  for (const Pair& p : pairs_) {
    const double dx = x[p.a] - x[p.b];
    const double dy = y[p.a] - y[p.b];
    const double dist2 = dx * dx + dy * dy;
    if (dist2 > p.far2) continue;
    const double dist = std::sqrt(dist2);
    const double penetration = logaddexp0(-(dist - p.dist_min) / kContactMargin) * kContactMargin;
    const double f_x = kContactForce * dx / dist * penetration;
    const double f_y = kContactForce * dy / dist * penetration;
    // core.py adds f + p_force; IEEE addition is commutative, so += is exact.
    if (p.move_a) {
      fx[p.a] += f_x;
      fy[p.a] += f_y;
    }
    if (p.move_b) {
      fx[p.b] += -f_x;
      fy[p.b] += -f_y;
    }
  }
  for (const Mover& m : movers_) {
    const int i = m.index;
    x[i] += vxs[i] * kDt;
    y[i] += vys[i] * kDt;
    double v_x = vxs[i] * (1 - kDamping);
    double v_y = vys[i] * (1 - kDamping);
    v_x += fx[i] * kDt;  // (force / mass) * dt with mass 1.0
    v_y += fy[i] * kDt;
    if (m.max_speed >= 0) {
      const double speed = std::sqrt(v_x * v_x + v_y * v_y);
      if (speed > m.max_speed) {
        v_x = v_x / speed * m.max_speed;
        v_y = v_y / speed * m.max_speed;
      }
    }
    vxs[i] = v_x;
    vys[i] = v_y;
  }
  // A silent agent's c becomes zeros, a speaker's the action's c.
  for (const Run& r : silent_c_) std::fill_n(c.data() + r.begin, r.count, 0.0);
  for (int i : speakers_) {
    std::copy_n(action_c.data() + static_cast<size_t>(i) * dim_c, dim_c, c.data() + static_cast<size_t>(i) * dim_c);
  }
}

}  // namespace covey::mpe
