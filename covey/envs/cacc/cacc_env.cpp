// cacc/catchup and cacc/slowdown: the CACC platoons of deeprl_network (platoon.h has the physics)
// as covey Envs.
//
// One group "vehicle" of n_vehicle agents (vehicle_0 follows the external leader, vehicle_i
// follows vehicle_{i-1}); Discrete(4) actions, the (alpha, beta) pairs (0,0), (0.5,0), (0,0.5),
// (0.5,0.5); each vehicle observes its own 5-tuple (the reference's `ma2c` observation: what its
// neighbours see reaches it through covey/comm, not through the env). The global state is every
// vehicle's 5-tuple in order. Each vehicle's reward is its own r_i: the evaluation variant, or
// with train_reward=true the training variant with the close-headway term (the reference trains
// on that and evaluates on the other). Spatial discounting over the chain is the learner's.
// Entity set: one entity, the vehicle itself, whose features are its 5-tuple: a vehicle observes
// no other vehicle, so there is nothing else to show (observation sharing passes it through).
//
// Episodes: 600 steps of 0.1 s. After a collision the state stays frozen and every step pays
// -1000 per vehicle until t is a multiple of 60, where the episode ends terminated (the reference's
// `done`); reaching t = 600 without a collision ends it truncated.
//
// reset(seed) draws one uniform number: from FastRandom(seed), or with reference_seeding=true
// the reference's np.random.seed(seed); np.random.rand() (seeds above 2^32 - 1, which numpy
// rejects, use their low 32 bits), so seed s gives the reference's start for test seed s.
//
// Metrics, each over the episode so far: collision (1 if it collided), r_bar (the mean per-step
// global reward of the evaluation variant: the reference's per-episode R_bar), mean_headway_m
// (the followers' mean headway, vehicles 1..n-1, as the reference's avg_headway_m), mean_speed_mps
// and mean_abs_accel_mps2 (all vehicles); the means run over every recorded time point from t = 0,
// frozen ones included, as the reference's traffic log does.
//
// State JSON: {"headway_m":[n], "velocity_mps":[n], "accel_mps2":[n], "leader_velocity_mps":[601],
// "t", "collision", "episode_stats"}; the last three are optional (a recorded start is at t = 0,
// not collided, and its statistics start from it).
#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/core/numpy_random.h"
#include "covey/core/random.h"
#include "covey/env/entities.h"
#include "covey/env/registry.h"
#include "covey/envs/cacc/platoon.h"

namespace covey::cacc {

namespace {

enum Metric { kCollision, kRBar, kMeanHeadway, kMeanSpeed, kMeanAbsAccel, kNumMetrics };

// Running sums behind the episode metrics.
struct EpisodeStats {
  int64_t points = 0;        // time points recorded (t = 0 and every step)
  double headway = 0;        // sum over points of the followers' mean headway
  double speed = 0;          // sum over points of the mean speed
  double abs_accel = 0;      // sum over points of the mean |acceleration|
  int64_t steps = 0;
  double eval_reward = 0;    // sum over steps of the evaluation variant's global reward

  void record(const Platoon& p) {
    const int n = p.n();
    double h = 0, v = 0, u = 0;
    for (int i = 0; i < n; ++i) {
      if (i) h += p.headway[i];
      v += p.velocity[i];
      u += std::fabs(p.accel[i]);
    }
    headway += h / (n - 1);
    speed += v / n;
    abs_accel += u / n;
    ++points;
  }
};

void require_non_negative(const std::vector<double>& speeds, const std::string& field) {
  for (size_t k = 0; k < speeds.size(); ++k) {
    if (speeds[k] < 0) {
      throw InputError(field + "[" + std::to_string(k) + "] is " + std::to_string(speeds[k]) +
                       ": speeds cannot be negative");
    }
  }
}

class CaccEnv final : public Env {
 public:
  CaccEnv(const std::string& name, Scenario scenario, const ParamValues& params)
      : scenario_(scenario),
        n_(static_cast<int>(params.get_int("n_vehicle"))),
        train_reward_(params.get_bool("train_reward")),
        reference_seeding_(params.get_bool("reference_seeding")),
        collision_ends_episode_(params.get_bool("collision_ends_episode")) {
    spec_.name = name;
    AgentGroup g;
    g.name = "vehicle";
    for (int i = 0; i < n_; ++i) g.agents.push_back("vehicle_" + std::to_string(i));
    g.obs_shape = {kObsSize};
    // The reference's observation is normalised (each term divided by its typical size): 1 each.
    g.obs_scale.assign(kObsSize, 1.0f);
    g.action_space = Space::discrete(kNumActions);
    g.entities = entities_.spec_with_scales(g.obs_scale);
    spec_.groups.push_back(std::move(g));
    spec_.safety = {{"collision"}, "no vehicle collided (a headway under 1 m) during the episode"};
    spec_.state_shape = {static_cast<int64_t>(n_) * kObsSize};
    spec_.episode_limit = kEpisodeSteps;
    spec_.metrics = metrics_by_enum(kNumMetrics, {
        {kCollision, {"collision", "1 if the episode ended in a collision"}},
        {kRBar, {"r_bar", "mean per-step global reward, evaluation variant (the reference's R_bar of one episode)"}},
        {kMeanHeadway, {"mean_headway_m", "mean headway of vehicles 1..n-1 over the episode's time points"}},
        {kMeanSpeed, {"mean_speed_mps", "mean speed of all vehicles over the episode's time points"}},
        {kMeanAbsAccel, {"mean_abs_accel_mps2", "mean |acceleration| of all vehicles over the episode's time points"}},
    });
    platoon_ = initial_platoon(scenario_, n_, 0.0);
    eval_reward_.assign(n_, 0.0);
    train_reward_values_.assign(n_, 0.0);
    stats_.record(platoon_);
  }

  const EnvSpec& spec() const override { return spec_; }

  void reset(uint64_t seed, const OutputSlot& out) override {
    const double draw = reference_seeding_ ? numpy_legacy_first_rand(static_cast<uint32_t>(seed))
                                           : FastRandom(seed).next_double();
    platoon_ = initial_platoon(scenario_, n_, draw);
    stats_ = EpisodeStats{};
    stats_.record(platoon_);
    observe(out);
  }

  void step(const ActionSlot& actions, const OutputSlot& out) override {
    cacc::step(platoon_, actions[0].discrete, scratch_, eval_reward_.data(), train_reward_values_.data());
    stats_.record(platoon_);
    ++stats_.steps;
    stats_.eval_reward += numpy_sum(eval_reward_.data(), n_);
    const bool terminated = collision_ends_episode_ ? platoon_.collision : platoon_.collision_done();
    const bool truncated = !terminated && platoon_.done();
    const double* reward = train_reward_ ? train_reward_values_.data() : eval_reward_.data();
    const GroupOutputs& g = out.groups[0];
    for (int i = 0; i < n_; ++i) {
      g.reward[i] = reward[i];
      g.terminated[i] = terminated;
      g.truncated[i] = truncated;
    }
    *out.episode_end = terminated || truncated;
    observe(out);
  }

  void observe(const OutputSlot& out) const override {
    const GroupOutputs& g = out.groups[0];
    double tuple[kObsSize];
    for (int i = 0; i < n_; ++i) {
      cacc::observe(platoon_, i, tuple);
      for (int k = 0; k < kObsSize; ++k) {
        g.obs[i * kObsSize + k] = static_cast<float>(tuple[k]);
        out.state[i * kObsSize + k] = static_cast<float>(tuple[k]);
      }
      g.active[i] = 1;
    }
    if (g.entities) entities_.write_group(g, n_, kObsSize);
    out.metrics[kCollision] = platoon_.collision ? 1.0 : 0.0;
    out.metrics[kRBar] = stats_.steps ? stats_.eval_reward / static_cast<double>(stats_.steps) : 0.0;
    const double points = static_cast<double>(stats_.points);
    out.metrics[kMeanHeadway] = stats_.headway / points;
    out.metrics[kMeanSpeed] = stats_.speed / points;
    out.metrics[kMeanAbsAccel] = stats_.abs_accel / points;
  }

  bool observe_f64(size_t group, double* out) const override {
    if (group != 0) return false;
    for (int i = 0; i < n_; ++i) cacc::observe(platoon_, i, out + i * kObsSize);
    return true;
  }

  nlohmann::json step_facts() const override {
    return {{"collision", platoon_.collision}, {"done", platoon_.done()}};
  }

  // What covey/envs/cacc/draw.js draws: the state without the leader's whole profile (601 numbers
  // a frame), only its speed now; save_state() adds the profile and the running statistics.
  nlohmann::json frame() const override {
    return {{"t", platoon_.t},
            {"collision", platoon_.collision},
            {"headway_m", platoon_.headway},
            {"velocity_mps", platoon_.velocity},
            {"accel_mps2", platoon_.accel},
            {"leader_velocity_mps", platoon_.leader_velocity[static_cast<size_t>(platoon_.t)]}};
  }

  nlohmann::json save_state() const override {
    nlohmann::json state = frame();
    state["leader_velocity_mps"] = platoon_.leader_velocity;
    state["episode_stats"] = {{"points", stats_.points},
                              {"headway", stats_.headway},
                              {"speed", stats_.speed},
                              {"abs_accel", stats_.abs_accel},
                              {"steps", stats_.steps},
                              {"eval_reward", stats_.eval_reward}};
    return state;
  }

  void load_state(const nlohmann::json& state) override {
    if (!state.is_object()) throw InputError("the state must be a JSON object, got " + state.dump().substr(0, 60));
    Platoon p;
    p.headway = json_numbers(json_field(state, "headway_m", ""), "headway_m", n_);
    p.velocity = json_numbers(json_field(state, "velocity_mps", ""), "velocity_mps", n_);
    p.accel = json_numbers(json_field(state, "accel_mps2", ""), "accel_mps2", n_);
    p.leader_velocity = json_numbers(json_field(state, "leader_velocity_mps", ""), "leader_velocity_mps",
                                     kEpisodeSteps + 1);
    require_non_negative(p.velocity, "velocity_mps");
    require_non_negative(p.leader_velocity, "leader_velocity_mps");
    if (const auto* t = json_optional_field(state, "t", "")) {
      const int64_t value = json_integer(*t, "t");
      if (value < 0 || value >= kEpisodeSteps) {
        throw InputError("t must be an integer in [0, 600), got " + t->dump());
      }
      p.t = value;
    }
    if (const auto* c = json_optional_field(state, "collision", "")) {
      p.collision = json_bool(*c, "collision");
    }
    EpisodeStats stats;
    if (const auto* s = json_optional_field(state, "episode_stats", "")) {
      if (!s->is_object()) throw InputError("episode_stats must be an object, got " + s->dump().substr(0, 60));
      stats.points = json_integer(json_field(*s, "points", "episode_stats"), "episode_stats.points");
      stats.headway = json_number(json_field(*s, "headway", "episode_stats"), "episode_stats.headway");
      stats.speed = json_number(json_field(*s, "speed", "episode_stats"), "episode_stats.speed");
      stats.abs_accel = json_number(json_field(*s, "abs_accel", "episode_stats"), "episode_stats.abs_accel");
      stats.steps = json_integer(json_field(*s, "steps", "episode_stats"), "episode_stats.steps");
      stats.eval_reward = json_number(json_field(*s, "eval_reward", "episode_stats"), "episode_stats.eval_reward");
      if (stats.points < 1 || stats.steps < 0 || stats.steps >= stats.points) {
        throw InputError("episode_stats: points must be at least 1 and steps in [0, points), got points=" +
                         std::to_string(stats.points) + " steps=" + std::to_string(stats.steps));
      }
    } else {
      stats.record(p);
    }
    p.refresh_desired_speed();
    platoon_ = std::move(p);
    stats_ = stats;
  }

 private:
  static EntityLayout self_entity() {
    EntityLayout layout(1, {"speed", "lead_speed_gap", "headway_speed_gap", "headway", "accel"}, {"self"},
                        "the vehicle itself: its observation tuple");
    layout.add(0, {0, 1, 2, 3, 4});
    return layout;
  }

  Scenario scenario_;
  int n_;
  bool train_reward_;
  bool reference_seeding_;
  bool collision_ends_episode_;
  EntityLayout entities_ = self_entity();
  EnvSpec spec_;
  Platoon platoon_;
  EpisodeStats stats_;
  StepScratch scratch_;
  std::vector<double> eval_reward_, train_reward_values_;
};

std::vector<ParamDef> cacc_params() {
  return {
      ParamDef::integer("n_vehicle", 8, 2, 64, "vehicles in the platoon (the reference's configs: 8)"),
      ParamDef::boolean("train_reward", false,
                        "add the training-only close-headway term -5*min(h-10, 0)^2 to each reward"),
      ParamDef::boolean("reference_seeding", false,
                        "reset(seed) draws np.random.seed(seed); np.random.rand() as the reference does, "
                        "giving its start for that seed"),
      ParamDef::boolean("collision_ends_episode", false,
                        "a collision terminates the episode at once, instead of the reference's frozen steps of "
                        "-1000 per vehicle until t is a multiple of 60 (a training departure: the frozen steps "
                        "carry no decision; keep it off for R_bar)"),
  };
}

const EnvRegistrar registered({
    {"cacc/catchup", "a platoon closes a long gap to its leader (deeprl_network CACC catch-up)", cacc_params(),
     [](const ParamValues& p) { return std::make_unique<CaccEnv>("cacc/catchup", Scenario::kCatchup, p); }},
    {"cacc/slowdown", "a fast platoon follows its leader slowing to 15 m/s (deeprl_network CACC slow-down)",
     cacc_params(),
     [](const ParamValues& p) { return std::make_unique<CaccEnv>("cacc/slowdown", Scenario::kSlowdown, p); }},
});

}  // namespace
}  // namespace covey::cacc
