// Rule-based sides for the mixed MPE tasks, acting on observations only (what an agent of the
// group sees, in the layout the scenario headers give), as `policy = "scripted:<name>"`:
//
//   chase              mpe/simple_tag, adversary: head straight for the nearest good agent.
//   flee               mpe/simple_tag, agent: move away from the adversaries, each pushing with
//                      1 / distance (the sum of rel / |rel|^2, negated), and from the arena's
//                      edges at +-1, each pushing with 2 / distance (the task penalises a good
//                      agent beyond 0.9).
//   centroid_landmark  mpe/simple_adversary, adversary: head for the landmark nearest the good
//                      agents' centroid (its guess of the goal, which it does not observe).
//   goal               mpe/simple_adversary, agent: head straight for the goal.
//
// A move is a direction (dx, dy). A Discrete agent takes the one of its four moves nearest it:
// right or left when |dx| >= |dy|, else up or down (no-op for a zero direction). A Box agent
// pushes along both axes, the larger one at full strength: a[2] - a[1] = dx / m, a[4] - a[3] =
// dy / m, m = max(|dx|, |dy|). Near a target, the simple_adversary sides push less (kNearTarget). None draws random numbers, so each acts the same in training and
// evaluation.
#include <algorithm>
#include <cmath>
#include <limits>

#include "covey/core/error.h"
#include "covey/env/scripted_policy.h"

namespace covey::mpe {

namespace {

int group_size(const EnvSpec& spec, const std::string& name) {
  for (const auto& g : spec.groups) {
    if (g.name == name) return static_cast<int>(g.num_agents());
  }
  throw InputError(spec.name + " has no group " + name);
}

// Where the target is near: a Box agent's push weakens in proportion within `slow`, a Discrete
// agent stops pushing within `stop` (0: full strength always).
struct Approach {
  double slow = 0, stop = 0;
};

void write_move(VectorEnv& env, int group, int64_t row, double dx, double dy, Approach near) {
  const auto& g = env.spec().groups[group];
  const double m = std::max(std::fabs(dx), std::fabs(dy)), distance = std::hypot(dx, dy);
  const double strength = near.slow > 0 ? std::min(1.0, distance / near.slow) : 1.0;
  if (g.action_space.is_discrete()) {
    int32_t action = 0;
    if (m > 0 && distance >= near.stop) action = std::fabs(dx) >= std::fabs(dy) ? (dx > 0 ? 2 : 1) : (dy > 0 ? 4 : 3);
    env.discrete_actions(group)[row] = action;
    return;
  }
  const int64_t d = g.action_size();
  float* a = env.box_actions(group) + row * d;
  std::fill(a, a + d, 0.0f);
  if (m == 0) return;
  a[1] = static_cast<float>(strength * std::max(-dx, 0.0) / m);
  a[2] = static_cast<float>(strength * std::max(dx, 0.0) / m);
  a[3] = static_cast<float>(strength * std::max(-dy, 0.0) / m);
  a[4] = static_cast<float>(strength * std::max(dy, 0.0) / m);
}

// The one of `count` relative positions (x, y pairs) nearest the point (cx, cy), written to
// (*dx, *dy): the way to it from the agent.
void head_for_nearest(const float* rel, int count, double cx, double cy, double* dx, double* dy) {
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j < count; ++j) {
    const double d = std::hypot(rel[2 * j] - cx, rel[2 * j + 1] - cy);
    if (d < best) {
      best = d;
      *dx = rel[2 * j];
      *dy = rel[2 * j + 1];
    }
  }
}

// A policy computing each agent's move from its observation row.
class ObservationPolicy : public ScriptedPolicy {
 public:
  ObservationPolicy(std::string name, Approach near) : name_(std::move(name)), near_(near) {}
  const std::string& name() const override { return name_; }
  void act(VectorEnv& env, int group, std::span<FastRandom> /*rngs*/) const override {
    const auto& g = env.spec().groups[group];
    const int64_t rows = env.num_envs() * g.num_agents(), obs = g.obs_size();
    const float* all = env.group(group).obs.data();
    for (int64_t r = 0; r < rows; ++r) {
      double dx = 0, dy = 0;
      move(env.spec(), all + r * obs, obs, &dx, &dy);
      write_move(env, group, r, dx, dy, near_);
    }
  }

 protected:
  virtual void move(const EnvSpec& spec, const float* o, int64_t obs_size, double* dx, double* dy) const = 0;

 private:
  std::string name_;
  Approach near_;
};

// simple_tag's layout: vel (2), pos (2), obstacles (2L), other agents in order (2(n - 1)), other
// good agents' velocities; adversaries come first among the agents.
struct TagLayout {
  int adversaries, good, obstacles;
  TagLayout(const EnvSpec& spec, int64_t obs_size, bool good_agent)
      : adversaries(group_size(spec, "adversary")), good(group_size(spec, "agent")) {
    const int64_t others = adversaries + good - 1, good_vels = good - (good_agent ? 1 : 0);
    obstacles = static_cast<int>((obs_size - 4 - 2 * others - 2 * good_vels) / 2);
  }
  int64_t others_at() const { return 4 + 2 * obstacles; }
};

class Chase final : public ObservationPolicy {
 public:
  Chase() : ObservationPolicy("scripted:chase", {}) {}

 protected:
  void move(const EnvSpec& spec, const float* o, int64_t obs_size, double* dx, double* dy) const override {
    const TagLayout l(spec, obs_size, false);
    // An adversary's others: the other adversaries, then every good agent.
    head_for_nearest(o + l.others_at() + 2 * (l.adversaries - 1), l.good, 0.0, 0.0, dx, dy);
  }
};

class Flee final : public ObservationPolicy {
 public:
  Flee() : ObservationPolicy("scripted:flee", {}) {}

 protected:
  void move(const EnvSpec& spec, const float* o, int64_t obs_size, double* dx, double* dy) const override {
    const TagLayout l(spec, obs_size, true);
    const float* adversary = o + l.others_at();  // a good agent's others start with every adversary
    for (int a = 0; a < l.adversaries; ++a) {
      const double x = adversary[2 * a], y = adversary[2 * a + 1];
      const double d2 = std::max(x * x + y * y, 1e-6);
      *dx -= x / d2;
      *dy -= y / d2;
    }
    // The arena's edges at +-1 push back with 1 / distance too.
    for (int axis = 0; axis < 2; ++axis) {
      const double p = o[2 + axis];
      double& d = axis == 0 ? *dx : *dy;
      d += 2.0 * (1.0 / std::max(1.0 + p, 0.05) - 1.0 / std::max(1.0 - p, 0.05));
    }
  }
};

// simple_adversary observes no velocities, so a push at full strength overshoots (an agent at its
// top speed coasts about 0.6 after it stops pushing). A Box agent's push weakens within 0.6 of the
// target; a Discrete agent stops pushing within 0.2 (measured on seeded episodes, 2026-12-18:
// these settle best among 0.2, 0.4 and 0.6; a Discrete mover without velocity still oscillates).
constexpr Approach kNearTarget{0.6, 0.2};

// simple_adversary's layout: adversary: landmarks (2L), then every good agent (2N), with L = N;
// good agent: the goal (2), then as the adversary's with the other agents.
class CentroidLandmark final : public ObservationPolicy {
 public:
  CentroidLandmark() : ObservationPolicy("scripted:centroid_landmark", kNearTarget) {}

 protected:
  void move(const EnvSpec& spec, const float* o, int64_t /*obs_size*/, double* dx, double* dy) const override {
    const int good = group_size(spec, "agent");
    const float* landmarks = o;
    const float* agents = o + 2 * good;
    double cx = 0, cy = 0;
    for (int j = 0; j < good; ++j) {
      cx += agents[2 * j] / good;
      cy += agents[2 * j + 1] / good;
    }
    head_for_nearest(landmarks, good, cx, cy, dx, dy);
  }
};

class Goal final : public ObservationPolicy {
 public:
  Goal() : ObservationPolicy("scripted:goal", kNearTarget) {}

 protected:
  void move(const EnvSpec&, const float* o, int64_t, double* dx, double* dy) const override {
    *dx = o[0];
    *dy = o[1];
  }
};

const ScriptedPolicyRegistrar registered_scripted_policies({
    {"chase", "head straight for the nearest good agent", "mpe/simple_tag", "adversary",
     [] { return std::make_shared<Chase>(); }},
    {"flee", "move away from the adversaries (1 / distance each), staying inside |x|, |y| <= 0.7",
     "mpe/simple_tag", "agent", [] { return std::make_shared<Flee>(); }},
    {"centroid_landmark", "head for the landmark nearest the good agents' centroid", "mpe/simple_adversary",
     "adversary", [] { return std::make_shared<CentroidLandmark>(); }},
    {"goal", "head straight for the goal", "mpe/simple_adversary", "agent", [] { return std::make_shared<Goal>(); }},
});

}  // namespace

}  // namespace covey::mpe
