#include "covey/envs/mpe/world.h"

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
      pairs_.push_back({a, b, dist_min, (dist_min + kFarGap) * (dist_min + kFarGap)});
    }
  }
}

int World::action_size(int agent, bool continuous) const {
  int dim = movable[agent] ? 2 * 2 + 1 : (continuous ? 0 : 1);
  if (!silent[agent]) dim = continuous ? dim + dim_c : dim * dim_c;
  return dim;
}

void World::set_discrete_action(int agent, int32_t action) {
  double ux_unit = 0.0, uy_unit = 0.0;
  if (movable[agent]) {
    switch (action % kMoveActions) {
      case 1: ux_unit = -1.0; break;
      case 2: ux_unit = +1.0; break;
      case 3: uy_unit = -1.0; break;
      case 4: uy_unit = +1.0; break;
      default: break;
    }
    action /= kMoveActions;
  }
  ux[agent] = ux_unit * sensitivity[agent];
  uy[agent] = uy_unit * sensitivity[agent];
  if (!silent[agent]) {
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
  const int n = num_entities();
  for (int i = 0; i < n; ++i) {
    fx_[i] = i < num_agents ? ux[i] : 0.0;
    fy_[i] = i < num_agents ? uy[i] : 0.0;
  }
  for (const Pair& p : pairs_) {
    const double dx = px[p.a] - px[p.b];
    const double dy = py[p.a] - py[p.b];
    const double dist2 = dx * dx + dy * dy;
    if (dist2 > p.far2) continue;
    const double dist = std::sqrt(dist2);
    const double penetration = logaddexp0(-(dist - p.dist_min) / kContactMargin) * kContactMargin;
    const double fx = kContactForce * dx / dist * penetration;
    const double fy = kContactForce * dy / dist * penetration;
    // core.py adds f + p_force; IEEE addition is commutative, so += is exact.
    if (movable[p.a]) {
      fx_[p.a] += fx;
      fy_[p.a] += fy;
    }
    if (movable[p.b]) {
      fx_[p.b] += -fx;
      fy_[p.b] += -fy;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!movable[i]) continue;
    px[i] += vx[i] * kDt;
    py[i] += vy[i] * kDt;
    vx[i] = vx[i] * (1 - kDamping);
    vy[i] = vy[i] * (1 - kDamping);
    vx[i] += fx_[i] * kDt;  // (force / mass) * dt with mass 1.0
    vy[i] += fy_[i] * kDt;
    if (max_speed[i] >= 0) {
      const double speed = std::sqrt(vx[i] * vx[i] + vy[i] * vy[i]);
      if (speed > max_speed[i]) {
        vx[i] = vx[i] / speed * max_speed[i];
        vy[i] = vy[i] / speed * max_speed[i];
      }
    }
  }
  for (int i = 0; i < num_agents; ++i) {
    double* ci = &c[static_cast<size_t>(i) * dim_c];
    const double* ai = &action_c[static_cast<size_t>(i) * dim_c];
    for (int k = 0; k < dim_c; ++k) ci[k] = silent[i] ? 0.0 : ai[k];
  }
}

}  // namespace covey::mpe
