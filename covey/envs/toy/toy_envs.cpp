// Toy envs whose optimum is known, for testing learners in seconds.
//
// toy/bandit — a one-step bandit for `agents` independent agents (group "agent"). Observation and
// state: [1]. Discrete: `arms` actions, arm best_arm pays 1, every other arm 0. With
// continuous_actions: Box(-1, 1, (1,)), reward -(a - 0.5)^2 (best: a = 0.5). Every episode is one
// step and ends terminated. Metric best_action: the fraction of agents that took the best action
// (within 0.1 of 0.5 for Box).
//
// toy/two_step — the cooperative two-step matrix game of Rashid et al. 2018 (QMIX, Fig. 3):
// two agents (group "agent"), observation and state the one-hot of the game state (3 values).
// Step 1 (state 0): no reward; agent_0's action 0 leads to state 1 ("2A"), action 1 to state 2
// ("2B"). Step 2: in 2A every joint action pays 7; in 2B the payoff is [[0, 1], [1, 8]] indexed
// by (agent_0, agent_1). Both agents receive the payoff; the episode ends terminated after step 2.
// Optimal return 8, the "safe" one 7. Metric optimal: 1 when the episode paid 8.
//
// toy/matrix_game — a one-step cooperative game of two agents (group "agent") with 3 actions each;
// both receive payoff[a_0][a_1] and the episode ends terminated. Observation and state: [1].
// Parameter game picks the payoff matrix (rows agent_0's action):
//   monotonic       [[5, 3, 4], [3, 1, 2], [2, 0, 1]]  (additive, u[a_0] + v[a_1] with u = (3, 1, 0)
//                   and v = (2, 0, 1): every mixer represents it; optimum 5 at (0, 0))
//   climbing        [[11, -30, 0], [-30, 7, 6], [0, 0, 5]]  (Claus and Boutilier 1998; optimum 11)
//   non_monotonic   [[8, -12, -12], [-12, 0, 0], [-12, 0, 0]]  (Son et al. 2019, QTRAN; optimum 8,
//                   which no monotonic mixer of per-agent utilities represents)
// Metric optimal: 1 when the joint action was the optimum. With two_groups, each agent is a group
// of its own ("row" playing a_0, "column" a_1), so that two groups can learn with different
// algorithms (a mixed team).
//
// toy/memory — a cue to remember: one agent, two steps, Discrete(2) actions. Step 1's
// observation shows a cue (a random bit: [1, 0, 0] or [0, 1, 0]); step 2's shows only [0, 0, 1].
// The step-1 action pays nothing; the step-2 action pays 1 when it names the cue. Only a policy
// that carries the cue across the step (a recurrent one) earns more than 0.5 on average. State:
// the observation plus the cue. Metric correct: 1 when the second action named the cue.
#include <array>
#include <cmath>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/core/random.h"
#include "covey/env/registry.h"

namespace covey::toy {

namespace {

// covey robustness finds no safety rule here.
constexpr const char* kToySafety = "none: a toy task without collisions or crashes";

AgentGroup agent_group(int64_t agents, int64_t obs_size, Space actions) {
  AgentGroup g;
  g.name = "agent";
  for (int64_t i = 0; i < agents; ++i) g.agents.push_back("agent_" + std::to_string(i));
  g.obs_shape = {obs_size};
  g.obs_scale.assign(static_cast<size_t>(obs_size), 1.0f);  // cues and counters in [0, 1]
  g.action_space = std::move(actions);
  return g;
}

class Bandit final : public Env {
 public:
  explicit Bandit(const ParamValues& p)
      : agents_(p.get_int("agents")),
        arms_(p.get_int("arms")),
        best_(p.get_int("best_arm")),
        continuous_(p.get_bool("continuous_actions")),
        scale_(p.get_double("reward_scale")) {
    if (best_ >= arms_) {
      throw InputError("env toy/bandit: parameter best_arm=" + std::to_string(best_) + " must be below arms=" +
                       std::to_string(arms_));
    }
    spec_.name = "toy/bandit";
    spec_.safety.doc = kToySafety;
    spec_.groups.push_back(agent_group(agents_, 1, continuous_ ? Space::box(-1.0f, 1.0f, {1}) : Space::discrete(arms_)));
    spec_.state_shape = {1};
    spec_.episode_limit = 1;
    spec_.metrics = {{"best_action", "fraction of agents that took the best action"}};
  }
  const EnvSpec& spec() const override { return spec_; }
  void reset(uint64_t, const OutputSlot& out) override {
    metric_ = 0;
    observe(out);
  }
  void step(const ActionSlot& actions, const OutputSlot& out) override {
    const GroupOutputs& g = out.groups[0];
    int64_t best = 0;
    for (int64_t i = 0; i < agents_; ++i) {
      if (continuous_) {
        const double a = actions[0].box[i];
        g.reward[i] = -scale_ * (a - 0.5) * (a - 0.5);
        best += std::fabs(a - 0.5) < 0.1;
      } else {
        g.reward[i] = actions[0].discrete[i] == best_ ? scale_ : 0.0;
        best += actions[0].discrete[i] == best_;
      }
      g.terminated[i] = 1;
      g.truncated[i] = 0;
    }
    metric_ = static_cast<double>(best) / static_cast<double>(agents_);
    observe(out);
    *out.episode_end = 1;
  }
  void observe(const OutputSlot& out) const override {
    const GroupOutputs& g = out.groups[0];
    for (int64_t i = 0; i < agents_; ++i) {
      g.obs[i] = 1.0f;
      g.active[i] = 1;
    }
    out.state[0] = 1.0f;
    out.metrics[0] = metric_;
  }
  nlohmann::json save_state() const override { return {{"metrics", {{"best_action", metric_}}}}; }
  void load_state(const nlohmann::json& state) override {
    const auto& m = json_field(state, "metrics", "state");
    const double v = json_number(json_field(m, "best_action", "state.metrics"), "state.metrics.best_action");
    if (v < 0 || v > 1) throw InputError("state.metrics.best_action must be in [0, 1]");
    metric_ = v;
  }

 private:
  EnvSpec spec_;
  int64_t agents_, arms_, best_;
  bool continuous_;
  double scale_;
  double metric_ = 0;
};

class TwoStep final : public Env {
 public:
  TwoStep() {
    spec_.name = "toy/two_step";
    spec_.safety.doc = kToySafety;
    spec_.groups.push_back(agent_group(2, 3, Space::discrete(2)));
    spec_.state_shape = {3};
    spec_.episode_limit = 2;
    spec_.metrics = {{"optimal", "1 when the episode paid the optimal 8"}};
  }
  const EnvSpec& spec() const override { return spec_; }
  void reset(uint64_t, const OutputSlot& out) override {
    state_ = 0;
    t_ = 0;
    optimal_ = 0;
    observe(out);
  }
  void step(const ActionSlot& actions, const OutputSlot& out) override {
    static constexpr double kPayoff2B[2][2] = {{0, 1}, {1, 8}};
    const int32_t a0 = actions[0].discrete[0], a1 = actions[0].discrete[1];
    double reward = 0;
    if (t_ == 0) {
      state_ = a0 == 0 ? 1 : 2;
    } else {
      reward = state_ == 1 ? 7.0 : kPayoff2B[a0][a1];
      optimal_ = reward == 8.0 ? 1.0 : 0.0;
    }
    ++t_;
    const GroupOutputs& g = out.groups[0];
    for (int i = 0; i < 2; ++i) {
      g.reward[i] = reward;
      g.terminated[i] = t_ == 2;
      g.truncated[i] = 0;
    }
    observe(out);
    *out.episode_end = t_ == 2;
  }
  void observe(const OutputSlot& out) const override {
    const GroupOutputs& g = out.groups[0];
    for (int i = 0; i < 2; ++i) {
      for (int s = 0; s < 3; ++s) g.obs[i * 3 + s] = s == state_ ? 1.0f : 0.0f;
      g.active[i] = 1;
    }
    for (int s = 0; s < 3; ++s) out.state[s] = s == state_ ? 1.0f : 0.0f;
    out.metrics[0] = optimal_;
  }
  nlohmann::json save_state() const override {
    return {{"state", state_}, {"t", t_}, {"metrics", {{"optimal", optimal_}}}};
  }
  void load_state(const nlohmann::json& s) override {
    const int64_t state = json_integer(json_field(s, "state", "state"), "state.state");
    const int64_t t = json_integer(json_field(s, "t", "state"), "state.t");
    const double optimal = json_number(json_field(json_field(s, "metrics", "state"), "optimal", "state.metrics"),
                                       "state.metrics.optimal");
    if (state < 0 || state > 2) throw InputError("state.state must be 0, 1 or 2, got " + std::to_string(state));
    if (t < 0 || t > 1 || (t == 0) != (state == 0)) {
      throw InputError("state.t must be 0 in state 0 and 1 in states 1 and 2, got t=" + std::to_string(t));
    }
    state_ = static_cast<int>(state);
    t_ = static_cast<int>(t);
    optimal_ = optimal;
  }

 private:
  EnvSpec spec_;
  int state_ = 0, t_ = 0;
  double optimal_ = 0;
};

using Payoff = std::array<std::array<double, 3>, 3>;

Payoff matrix_payoff(const std::string& game) {
  if (game == "monotonic") return {{{5, 3, 4}, {3, 1, 2}, {2, 0, 1}}};
  if (game == "climbing") return {{{11, -30, 0}, {-30, 7, 6}, {0, 0, 5}}};
  return {{{8, -12, -12}, {-12, 0, 0}, {-12, 0, 0}}};  // non_monotonic (the ParamDef admits no other)
}

class MatrixGame final : public Env {
 public:
  explicit MatrixGame(const ParamValues& p) : payoff_(matrix_payoff(p.get_choice("game"))) {
    spec_.name = "toy/matrix_game";
    spec_.safety.doc = kToySafety;
    if (p.get_bool("two_groups")) {
      for (const char* name : {"row", "column"}) {
        spec_.groups.push_back(agent_group(1, 1, Space::discrete(3)));
        spec_.groups.back().name = name;
        spec_.groups.back().agents = {std::string(name) + "_0"};
      }
    } else {
      spec_.groups.push_back(agent_group(2, 1, Space::discrete(3)));
    }
    spec_.state_shape = {1};
    spec_.episode_limit = 1;
    spec_.metrics = {{"optimal", "1 when the joint action was the optimum"}};
    for (const auto& row : payoff_) {
      for (double v : row) best_ = std::max(best_, v);
    }
  }
  const EnvSpec& spec() const override { return spec_; }
  void reset(uint64_t, const OutputSlot& out) override {
    optimal_ = 0;
    observe(out);
  }
  void step(const ActionSlot& actions, const OutputSlot& out) override {
    const bool two = spec_.groups.size() == 2;
    const double reward = payoff_[actions[0].discrete[0]][two ? actions[1].discrete[0] : actions[0].discrete[1]];
    optimal_ = reward == best_ ? 1.0 : 0.0;
    for (size_t k = 0; k < spec_.groups.size(); ++k) {
      const GroupOutputs& g = out.groups[k];
      for (int64_t i = 0; i < spec_.groups[k].num_agents(); ++i) {
        g.reward[i] = reward;
        g.terminated[i] = 1;
        g.truncated[i] = 0;
      }
    }
    observe(out);
    *out.episode_end = 1;
  }
  void observe(const OutputSlot& out) const override {
    for (size_t k = 0; k < spec_.groups.size(); ++k) {
      const GroupOutputs& g = out.groups[k];
      for (int64_t i = 0; i < spec_.groups[k].num_agents(); ++i) {
        g.obs[i] = 1.0f;
        g.active[i] = 1;
      }
    }
    out.state[0] = 1.0f;
    out.metrics[0] = optimal_;
  }
  nlohmann::json save_state() const override { return {{"metrics", {{"optimal", optimal_}}}}; }
  void load_state(const nlohmann::json& s) override {
    const double v = json_number(json_field(json_field(s, "metrics", "state"), "optimal", "state.metrics"),
                                 "state.metrics.optimal");
    if (v != 0 && v != 1) throw InputError("state.metrics.optimal must be 0 or 1");
    optimal_ = v;
  }

 private:
  EnvSpec spec_;
  Payoff payoff_;
  double best_ = -1e300;
  double optimal_ = 0;
};

class Memory final : public Env {
 public:
  Memory() {
    spec_.name = "toy/memory";
    spec_.safety.doc = kToySafety;
    spec_.groups.push_back(agent_group(1, 3, Space::discrete(2)));
    spec_.state_shape = {4};
    spec_.episode_limit = 2;
    spec_.metrics = {{"correct", "1 when the second action named the cue"}};
  }
  const EnvSpec& spec() const override { return spec_; }
  void reset(uint64_t seed, const OutputSlot& out) override {
    FastRandom random(seed);
    cue_ = static_cast<int>(random.integer_below(2));
    t_ = 0;
    correct_ = 0;
    observe(out);
  }
  void step(const ActionSlot& actions, const OutputSlot& out) override {
    const GroupOutputs& g = out.groups[0];
    g.reward[0] = 0;
    if (t_ == 1) {
      correct_ = actions[0].discrete[0] == cue_ ? 1.0 : 0.0;
      g.reward[0] = correct_;
    }
    ++t_;
    g.terminated[0] = t_ == 2;
    g.truncated[0] = 0;
    observe(out);
    *out.episode_end = t_ == 2;
  }
  void observe(const OutputSlot& out) const override {
    const GroupOutputs& g = out.groups[0];
    g.obs[0] = t_ == 0 && cue_ == 0 ? 1.0f : 0.0f;
    g.obs[1] = t_ == 0 && cue_ == 1 ? 1.0f : 0.0f;
    g.obs[2] = t_ == 0 ? 0.0f : 1.0f;
    g.active[0] = 1;
    for (int i = 0; i < 3; ++i) out.state[i] = g.obs[i];
    out.state[3] = static_cast<float>(cue_);
    out.metrics[0] = correct_;
  }
  nlohmann::json save_state() const override {
    return {{"cue", cue_}, {"t", t_}, {"metrics", {{"correct", correct_}}}};
  }
  void load_state(const nlohmann::json& s) override {
    const int64_t cue = json_integer(json_field(s, "cue", "state"), "state.cue");
    const int64_t t = json_integer(json_field(s, "t", "state"), "state.t");
    const double correct = json_number(json_field(json_field(s, "metrics", "state"), "correct", "state.metrics"),
                                       "state.metrics.correct");
    if (cue < 0 || cue > 1) throw InputError("state.cue must be 0 or 1, got " + std::to_string(cue));
    if (t < 0 || t > 1) throw InputError("state.t must be 0 or 1, got " + std::to_string(t));
    cue_ = static_cast<int>(cue);
    t_ = static_cast<int>(t);
    correct_ = correct;
  }

 private:
  EnvSpec spec_;
  int cue_ = 0, t_ = 0;
  double correct_ = 0;
};

const EnvRegistrar registered({
    {"toy/bandit", "a one-step bandit with a known best arm (for testing learners)",
     {ParamDef::integer("agents", 1, 1, 64, "independent agents"),
      ParamDef::integer("arms", 2, 2, 64, "number of arms (Discrete)"),
      ParamDef::integer("best_arm", 1, 0, 63, "the arm that pays 1"),
      ParamDef::boolean("continuous_actions", false, "Box(-1, 1) action, reward -(a - 0.5)^2"),
      // Past float32's range the learner sees infinite rewards: how the tests drive
      // a run into the trainer's divergence stop.
      ParamDef::real("reward_scale", 1.0, 0.0, 1e300, "multiplies every reward (the best arm pays it)")},
     [](const ParamValues& p) { return std::make_unique<Bandit>(p); }},
    {"toy/matrix_game", "a one-step cooperative matrix game of two agents (monotonic, climbing or non-monotonic)",
     {ParamDef::choice("game", "monotonic", {"monotonic", "climbing", "non_monotonic"}, "the payoff matrix"),
      ParamDef::boolean("two_groups", false, "each agent a group of its own (row, column), for mixed teams")},
     [](const ParamValues& p) { return std::make_unique<MatrixGame>(p); }},
    {"toy/memory", "remember a cue across one step (only a recurrent policy solves it)", {},
     [](const ParamValues&) { return std::make_unique<Memory>(); }},
    {"toy/two_step", "the cooperative two-step matrix game of QMIX (optimal return 8)", {},
     [](const ParamValues&) { return std::make_unique<TwoStep>(); }},
});

}  // namespace
}  // namespace covey::toy
