// The contract of covey/env/env.h and covey/env/vector_env.h, checked for every registered env
// under a few parameter sets each, so that every env (every one added later too) passes the same
// checks: the spec is consistent and the env writes exactly the buffers it describes, with legal
// values; inactive slots are zero; one seed gives one episode; a state saved mid-episode and
// loaded continues that episode exactly; a bad state is rejected and changes nothing; VectorEnv's
// same-step auto-reset keeps the final step; and no buffer depends on the thread count. Actions
// are random and legal, drawn from seeded generators. The registry itself must list exactly the
// expected envs, so a family that fails to register (or that the linker drops) is caught.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <ostream>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/random.h"
#include "covey/env/actions.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"
#include "tests/env/vector_env_support.h"

namespace covey {
namespace {

// Families register themselves from objects nothing references; one the linker dropped, or one
// that failed to register, is missing here.
TEST(EnvRegistry, ListsEveryFamilysEnvsSortedByName) {
  std::vector<std::string> names;
  for (const EnvEntry& entry : env_registry()) names.push_back(entry.name);
  const std::vector<std::string> expected = {
      "cacc/catchup",      "cacc/slowdown",        "drive/bottleneck",            "drive/intersection",
      "drive/roundabout",  "mpe/simple_adversary", "mpe/simple_crypto",
      "mpe/simple_push",   "mpe/simple_reference", "mpe/simple_speaker_listener", "mpe/simple_spread",
      "mpe/simple_tag",    "mpe/simple_world_comm", "rescue/grid",                "toy/arrivals",
      "toy/bandit",        "toy/matrix_game",       "toy/memory",                 "toy/two_step",
  };
  EXPECT_EQ(names, expected);
}

TEST(EnvRegistry, ANameRegisteredTwiceIsAProgrammingError) {
  const EnvEntry again = find_env("toy/bandit");
  EXPECT_THROW(EnvRegistrar({again}), std::logic_error);
  EXPECT_EQ(env_registry().size(), 19u);
}

// What `covey envs` lists for every env besides its own parameters: strict_actions, then the
// parameters of each registered wrapper (observation sharing's comm_*), none lost or repeated.
TEST(EnvRegistry, FrameworkParametersAreStrictActionsThenEveryWrappers) {
  std::vector<std::string> wrappers;
  for (const EnvWrapperEntry& w : env_wrappers()) wrappers.push_back(w.name);
  EXPECT_EQ(wrappers, (std::vector<std::string>{"entity_observations", "shared_observations"}));
  std::vector<std::string> names;
  for (const ParamDef& p : framework_params()) names.push_back(p.name);
  const std::vector<std::string> expected = {
      "strict_actions", "observation", "comm_topology", "comm_adjacency", "comm_hops",  "comm_range", "comm_slots",    "comm_noise",
      "comm_noise_scale", "comm_epsilon", "comm_clip",     "comm_delay", "comm_drop",  "comm_drop_fill",
  };
  EXPECT_EQ(names, expected);
  EXPECT_THROW(EnvWrapperRegistrar({"shared_observations", 0, {}, nullptr}), std::logic_error);
  EXPECT_THROW(EnvWrapperRegistrar({"another", 0, {ParamDef::boolean("comm_drop", false, "again")}, nullptr}),
               std::logic_error);
  EXPECT_EQ(framework_params().size(), expected.size());
}

// ---------------------------------------------------------------------------------------------
// The cases: every env with its defaults; with continuous actions where it has that parameter;
// sharing observations over a noisy, delayed, lossy channel where its groups have one
// observation size; and the extra cases below.

struct ContractCase {
  std::string env;
  std::map<std::string, std::string> params;
  std::string label;  // part of the test's name
};

// Other sizes, and the options that change an env's shape, its rewards or how its episodes end.
const std::vector<ContractCase> kExtraCases = {
    {"cacc/catchup",
     {{"n_vehicle", "3"}, {"comm_topology", "chain"}, {"comm_noise", "laplace"}, {"comm_epsilon", "2"}, {"comm_clip", "40"}},
     "three_vehicles_private_channel"},
    {"cacc/slowdown",
     {{"n_vehicle", "5"},
      {"train_reward", "true"},
      {"collision_ends_episode", "true"},
      {"comm_topology", "all"},
      {"comm_noise", "gaussian"},
      {"comm_noise_scale", "0.3"},
      {"comm_delay", "2"},
      {"comm_drop", "0.2"}},
     "five_vehicles_train_reward_collisions_end_shared"},
    {"mpe/simple_spread",
     {{"N", "5"}, {"local_ratio", "0.2"}, {"max_cycles", "40"}, {"reference_seeding", "true"}},
     "five_agents_reference_seeding"},
    {"mpe/simple_spread",
     {{"comm_topology", "adjacency"}, {"comm_adjacency", "1,2; ; 0"}, {"comm_drop", "0.5"}, {"comm_drop_fill", "zeros"}},
     "listed_graph_lossy_channel"},
    {"mpe/simple_tag",
     {{"num_good", "2"}, {"num_adversaries", "2"}, {"num_obstacles", "0"}, {"continuous_actions", "true"}},
     "two_on_two_continuous"},
    {"mpe/simple_world_comm", {{"num_good", "3"}, {"num_forests", "0"}}, "three_good_no_forests"},
    {"drive/intersection",
     {{"observe_neighbours", "true"}, {"max_neighbours", "4"}, {"neighbour_radius", "20"}, {"num_agents", "12"},
      {"horizon", "60"}, {"metadrive_version", "0.2.5"}, {"dynamics", "dynamic"}},
     "twelve_vehicles_neighbours_v025_dynamic"},
    {"drive/bottleneck", {{"num_agents", "6"}, {"horizon", "40"}, {"delay_done", "5"}}, "six_vehicles_short"},
    {"mpe/simple_adversary", {{"N", "3"}, {"max_cycles", "7"}}, "three_good_short"},
    {"rescue/grid",
     {{"agents", "2"}, {"team_ends", "false"}, {"noop_action", "true"}, {"normalize_obs", "true"},
      {"explore_reward_reading", "per_cell"}, {"width", "6"}, {"height", "4"}},
     "two_drones_alone_noop_normalised"},
    {"rescue/grid", {{"share_maps", "false"}, {"agents", "1"}, {"max_steps", "30"}}, "one_drone_truncated"},
    {"rescue/grid",
     {{"agents", "4"}, {"observe_neighbours", "true"}, {"team_ends", "false"}, {"comm_delay", "1"}, {"comm_drop", "0.3"},
      {"comm_noise", "laplace"}, {"comm_noise_scale", "0.4"}},
     "four_drones_neighbours_lossy_maps"},
    {"toy/bandit", {{"agents", "3"}, {"arms", "4"}, {"best_arm", "2"}}, "three_agents_four_arms"},
    // Entity sets as the observation: two groups with sets (simple_tag), drones hidden out of
    // range (rescue), neighbours only and no self slot (drive), and shared between neighbours.
    {"mpe/simple_tag", {{"observation", "entities"}}, "entity_observations"},
    {"rescue/grid",
     {{"agents", "3"}, {"comm_radius", "2"}, {"observe_neighbours", "true"}, {"observation", "entities"}},
     "entity_observations"},
    {"drive/roundabout",
     {{"observe_neighbours", "true"}, {"max_neighbours", "3"}, {"num_agents", "6"}, {"horizon", "40"},
      {"observation", "entities"}},
     "entity_observations_neighbours"},
    {"mpe/simple_spread", {{"observation", "entities"}, {"comm_topology", "chain"}, {"comm_delay", "1"}},
     "entity_observations_shared"},
    {"toy/matrix_game", {{"game", "non_monotonic"}}, "non_monotonic"},
};

bool one_obs_size(const EnvSpec& spec) {
  return std::all_of(spec.groups.begin(), spec.groups.end(),
                     [&](const AgentGroup& g) { return g.obs_size() == spec.groups[0].obs_size(); });
}

std::vector<ContractCase> contract_cases() {
  std::vector<ContractCase> cases;
  for (const EnvEntry& entry : env_registry()) {
    cases.push_back({entry.name, {}, "defaults"});
    const bool continuous = std::any_of(entry.params.begin(), entry.params.end(),
                                        [](const ParamDef& p) { return p.name == "continuous_actions"; });
    if (continuous) cases.push_back({entry.name, {{"continuous_actions", "true"}}, "continuous"});
    const EnvSpec spec = EnvFactory(entry.name, {}).spec();
    if (one_obs_size(spec)) {
      std::map<std::string, std::string> channel = {
          {"comm_noise", "gaussian"}, {"comm_noise_scale", "0.1"}, {"comm_delay", "2"}, {"comm_drop", "0.25"}};
      if (spec.position_dim > 0) {
        channel["comm_topology"] = "range";
        channel["comm_range"] = "0.8";
        // A few neighbours each: with one slot per other agent, the saved channel of tens of
        // vehicles is millions of numbers and the state round trips take minutes.
        if (spec.num_agents() > 8) channel["comm_slots"] = "3";
        // The channel also keeps a link per ordered pair of agents, each with its delay queue:
        // 41 vehicles' saved channel is 617k numbers, and its round trips took 25 s a test
        // (minutes under the sanitizers). The channel's contract needs no more than a few
        // neighbours; a scenario that sets its vehicle count runs this case with 8.
        const bool sets_vehicles = std::any_of(entry.params.begin(), entry.params.end(),
                                               [](const ParamDef& p) { return p.name == "num_agents"; });
        if (spec.num_agents() > 8 && sets_vehicles) channel["num_agents"] = "8";
      } else {
        channel["comm_topology"] = "chain";
      }
      cases.push_back({entry.name, channel, "noisy_channel"});
    }
  }
  cases.insert(cases.end(), kExtraCases.begin(), kExtraCases.end());
  return cases;
}

// gtest prints a case in the names of failing tests.
void PrintTo(const ContractCase& c, std::ostream* os) {
  *os << c.env;
  for (const auto& [key, value] : c.params) *os << " " << key << "=" << value;
}

std::string case_name(const ::testing::TestParamInfo<ContractCase>& info) {
  std::string name = info.param.env + "_" + info.param.label;
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return name;
}

// ---------------------------------------------------------------------------------------------
// Buffers for one env with guard elements past each array, all set to a sentinel (NaN, or 0xAB
// for bytes) before every call: what the env left at the sentinel it did not write, and a guard
// that changed was written past the array's end.

constexpr size_t kGuard = 8;

template <class T>
struct Guarded {
  static constexpr bool kReal = std::is_floating_point_v<T>;
  static T sentinel() {
    if constexpr (kReal) {
      return std::numeric_limits<T>::quiet_NaN();
    } else {
      return T{0xAB};
    }
  }
  static bool is_sentinel(T v) {
    if constexpr (kReal) {
      return std::isnan(v);
    } else {
      return v == T{0xAB};
    }
  }

  explicit Guarded(size_t n = 0) : size(n), v(n + kGuard, sentinel()) {}
  T* data() { return v.data(); }
  const T* data() const { return v.data(); }
  void poison() { std::fill(v.begin(), v.end(), sentinel()); }
  bool guards_intact() const { return std::all_of(v.begin() + size, v.end(), is_sentinel); }
  // The first element the env did not write, or -1.
  long unwritten() const {
    const auto it = std::find_if(v.begin(), v.begin() + size, is_sentinel);
    return it == v.begin() + size ? -1 : static_cast<long>(it - v.begin());
  }
  bool untouched() const { return std::all_of(v.begin(), v.begin() + size, is_sentinel); }
  // Elements equal to a batch's row k, bit for bit.
  bool same_as_row(const std::vector<T>& batch, int64_t k) const {
    return size == 0 || std::memcmp(batch.data() + k * size, v.data(), size * sizeof(T)) == 0;
  }
  bool operator==(const Guarded& o) const {
    return size == o.size && std::memcmp(v.data(), o.v.data(), size * sizeof(T)) == 0;
  }

  size_t size;
  std::vector<T> v;
};

// What one call left in an env's outputs: copyable, without the slot that points into it.
struct Buffers {
  struct Group {
    Guarded<float> obs;
    Guarded<double> reward;
    Guarded<uint8_t> terminated, truncated, active, action_mask;
    Guarded<float> entities;
    Guarded<uint8_t> entity_mask;
    Guarded<int32_t> entity_kind;
  };

  explicit Buffers(const EnvSpec& s)
      : state(s.state_size()), metrics(s.num_metrics()), positions(s.num_agents() * s.position_dim), episode_end(1) {
    for (const AgentGroup& g : s.groups) {
      const auto agents = static_cast<size_t>(g.num_agents());
      groups.push_back({Guarded<float>(agents * g.obs_size()), Guarded<double>(agents), Guarded<uint8_t>(agents),
                        Guarded<uint8_t>(agents), Guarded<uint8_t>(agents),
                        Guarded<uint8_t>(g.has_action_mask ? agents * g.action_space.n() : 0),
                        Guarded<float>(agents * g.entities.max_entities * g.entities.feature_size()),
                        Guarded<uint8_t>(agents * g.entities.max_entities),
                        Guarded<int32_t>(agents * g.entities.max_entities)});
    }
  }
  void poison() {
    for (Group& b : groups) {
      b.obs.poison();
      b.reward.poison();
      b.terminated.poison();
      b.truncated.poison();
      b.active.poison();
      b.action_mask.poison();
      b.entities.poison();
      b.entity_mask.poison();
      b.entity_kind.poison();
    }
    state.poison();
    metrics.poison();
    positions.poison();
    episode_end.poison();
  }
  bool ended() const { return episode_end.v[0] == 1; }

  std::vector<Group> groups;
  Guarded<float> state;
  Guarded<double> metrics;
  Guarded<float> positions;
  Guarded<uint8_t> episode_end;
};

// f(name, a's buffer, b's buffer, written_by_reset) for every buffer the spec has: reset() and
// observe() write those marked, step() writes them all.
template <class F>
void each_buffer(const EnvSpec& spec, const Buffers& a, const Buffers& b, F&& f) {
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const std::string& n = spec.groups[g].name;
    f(n + ".obs", a.groups[g].obs, b.groups[g].obs, true);
    f(n + ".reward", a.groups[g].reward, b.groups[g].reward, false);
    f(n + ".terminated", a.groups[g].terminated, b.groups[g].terminated, false);
    f(n + ".truncated", a.groups[g].truncated, b.groups[g].truncated, false);
    f(n + ".active", a.groups[g].active, b.groups[g].active, true);
    if (spec.groups[g].has_action_mask) f(n + ".action_mask", a.groups[g].action_mask, b.groups[g].action_mask, true);
    if (spec.groups[g].has_entities()) {
      f(n + ".entities", a.groups[g].entities, b.groups[g].entities, true);
      f(n + ".entity_mask", a.groups[g].entity_mask, b.groups[g].entity_mask, true);
      f(n + ".entity_kind", a.groups[g].entity_kind, b.groups[g].entity_kind, true);
    }
  }
  f(std::string("state"), a.state, b.state, true);
  f(std::string("metrics"), a.metrics, b.metrics, true);
  if (spec.position_dim > 0) f(std::string("positions"), a.positions, b.positions, true);
  f(std::string("episode_end"), a.episode_end, b.episode_end, false);
}

// Buffers with an OutputSlot pointing into them, for one env's calls.
struct GuardedOutputs : Buffers {
  explicit GuardedOutputs(const EnvSpec& s) : Buffers(s), spec(s) {
    for (size_t g = 0; g < groups.size(); ++g) {
      Group& b = groups[g];
      slot.groups.push_back({b.obs.data(), b.reward.data(), b.terminated.data(), b.truncated.data(), b.active.data(),
                             s.groups[g].has_action_mask ? b.action_mask.data() : nullptr});
      if (s.groups[g].has_entities()) {
        slot.groups[g].entities = b.entities.data();
        slot.groups[g].entity_mask = b.entity_mask.data();
        slot.groups[g].entity_kind = b.entity_kind.data();
      }
    }
    slot.state = state.data();
    slot.metrics = metrics.data();
    slot.positions = s.position_dim > 0 ? positions.data() : nullptr;
    slot.episode_end = episode_end.data();
  }
  GuardedOutputs(const GuardedOutputs&) = delete;
  GuardedOutputs& operator=(const GuardedOutputs&) = delete;

  const EnvSpec spec;
  OutputSlot slot;
};

// Whether a call wrote what the contract says (after reset or observe: stepped = false): every
// element it must write, nothing past any array, and, after reset or observe, no reward, flag or
// episode_end (so a same-step auto-reset keeps the finished step's).
::testing::AssertionResult wrote_as_the_contract_says(const GuardedOutputs& out, bool stepped) {
  std::string problems;
  each_buffer(out.spec, out, out, [&](const std::string& name, const auto& b, const auto&, bool on_reset) {
    if (!b.guards_intact()) problems += " " + name + " written past its end;";
    if (stepped || on_reset) {
      const long at = b.unwritten();
      if (at >= 0) problems += " " + name + "[" + std::to_string(at) + "] not written (or NaN);";
    } else if (!b.untouched()) {
      problems += " " + name + " written by reset or observe;";
    }
  });
  if (problems.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << (stepped ? "step:" : "reset/observe:") << problems;
}

// What is wrong with the entity outputs of `envs` envs' worth of a group's agents (empty: nothing):
// finite features, a 0/1 mask, kinds the spec names, masked entities all zero (features and
// kind), and an inactive agent's entities all masked.
std::string legal_entities(const AgentGroup& group, const float* features, const uint8_t* mask, const int32_t* kind,
                           const uint8_t* active, int64_t envs) {
  const int64_t E = group.entities.max_entities;
  const int64_t F = group.entities.feature_size();
  const auto kinds = static_cast<int32_t>(group.entities.kinds.size());
  for (int64_t i = 0; i < envs * group.num_agents(); ++i) {
    const std::string agent = group.agents[i % group.num_agents()];
    for (int64_t e = 0; e < E; ++e) {
      const int64_t at = i * E + e;
      const float* f = features + at * F;
      if (!std::all_of(f, f + F, [](float x) { return std::isfinite(x); })) return agent + " entity features not finite";
      if (mask[at] > 1) return agent + " entity_mask not 0/1";
      if (kind[at] < 0 || kind[at] >= kinds) return agent + " entity_kind out of range";
      if (!mask[at] && (kind[at] != 0 || std::any_of(f, f + F, [](float x) { return x != 0.0f; }))) {
        return agent + " masked entity " + std::to_string(e) + " is not all zero";
      }
      if (!active[i] && mask[at]) return "inactive " + agent + " has a visible entity";
    }
  }
  return "";
}

// Values the contract allows: finite numbers, 0/1 flags, a legal action for every agent, zero
// inactive slots, and an episode end only when every active agent is terminated or truncated.
::testing::AssertionResult legal_values(const GuardedOutputs& out, bool stepped) {
  const EnvSpec& spec = out.spec;
  auto finite = [](const auto& b) { return std::all_of(b.v.begin(), b.v.begin() + b.size, [](auto x) { return std::isfinite(x); }); };
  auto binary = [](const Guarded<uint8_t>& b) { return std::all_of(b.v.begin(), b.v.begin() + b.size, [](uint8_t x) { return x <= 1; }); };
  if (!finite(out.state)) return ::testing::AssertionFailure() << "state not finite";
  if (!finite(out.metrics)) return ::testing::AssertionFailure() << "metrics not finite";
  if (!finite(out.positions)) return ::testing::AssertionFailure() << "positions not finite";
  bool all_done = true, any_active = false;
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const AgentGroup& group = spec.groups[g];
    const GuardedOutputs::Group& b = out.groups[g];
    if (!finite(b.obs)) return ::testing::AssertionFailure() << group.name << ".obs not finite";
    if (!binary(b.active)) return ::testing::AssertionFailure() << group.name << ".active not 0/1";
    if (stepped && (!finite(b.reward) || !binary(b.terminated) || !binary(b.truncated))) {
      return ::testing::AssertionFailure() << group.name << " rewards not finite or flags not 0/1";
    }
    if (group.has_entities()) {
      const auto why = legal_entities(group, b.entities.data(), b.entity_mask.data(), b.entity_kind.data(), b.active.data(), 1);
      if (!why.empty()) return ::testing::AssertionFailure() << why;
    }
    const int64_t obs = group.obs_size();
    for (int64_t i = 0; i < group.num_agents(); ++i) {
      if (group.has_action_mask) {
        const int64_t n = group.action_space.n();
        const uint8_t* mask = b.action_mask.data() + i * n;
        if (!std::all_of(mask, mask + n, [](uint8_t x) { return x <= 1; }) || std::count(mask, mask + n, 1) == 0) {
          return ::testing::AssertionFailure() << group.agents[i] << " has no legal action, or a mask not 0/1";
        }
      }
      if (b.active.v[i]) {
        any_active = true;
        if (stepped) all_done = all_done && (b.terminated.v[i] || b.truncated.v[i]);
        continue;
      }
      const float* o = b.obs.data() + i * obs;
      if (std::any_of(o, o + obs, [](float x) { return x != 0.0f; })) {
        return ::testing::AssertionFailure() << "inactive " << group.agents[i] << " has a non-zero observation";
      }
      if (stepped && (b.reward.v[i] != 0.0 || b.terminated.v[i] || b.truncated.v[i])) {
        return ::testing::AssertionFailure() << "inactive " << group.agents[i] << " has a reward or a flag";
      }
    }
  }
  if (stepped && out.episode_end.v[0] > 1) return ::testing::AssertionFailure() << "episode_end not 0/1";
  if (stepped && out.ended() && any_active && !all_done) {
    return ::testing::AssertionFailure() << "the episode ended while an active agent was neither terminated nor truncated";
  }
  return ::testing::AssertionSuccess();
}

// Everything two outputs hold, bit for bit (only what reset writes, if asked); the failure names
// the first buffer that differs.
::testing::AssertionResult same(const EnvSpec& spec, const Buffers& a, const Buffers& b, bool reset_buffers_only = false) {
  std::string differs;
  each_buffer(spec, a, b, [&](const std::string& name, const auto& x, const auto& y, bool on_reset) {
    if (differs.empty() && (on_reset || !reset_buffers_only) && !(x == y)) differs = name;
  });
  if (differs.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << differs << " differs";
}

// ---------------------------------------------------------------------------------------------
// Random legal actions.

// One env's actions for `group`: a Discrete action uniform over the legal ones (the env's last
// mask, [agents, n], or all n), a Box action uniform within its bounds.
void draw_actions(const AgentGroup& group, const uint8_t* mask, FastRandom& random, int32_t* discrete, float* box) {
  const int64_t agents = group.num_agents();
  const Space& space = group.action_space;
  if (space.is_discrete()) {
    const int64_t n = space.n();
    for (int64_t i = 0; i < agents; ++i) {
      if (!mask) {
        discrete[i] = static_cast<int32_t>(random.integer_below(n));
        continue;
      }
      const uint8_t* legal = mask + i * n;
      int64_t pick = random.integer_below(std::max<int64_t>(1, std::count(legal, legal + n, 1)));
      discrete[i] = 0;
      for (int64_t a = 0; a < n; ++a) {
        if (legal[a] && pick-- == 0) discrete[i] = static_cast<int32_t>(a);
      }
    }
    return;
  }
  const int64_t d = space.size();
  for (int64_t i = 0; i < agents; ++i) {
    for (int64_t j = 0; j < d; ++j) {
      const double low = std::max(-1e3, static_cast<double>(space.low()[j]));
      const double high = std::min(1e3, static_cast<double>(space.high()[j]));
      box[i * d + j] = std::clamp(static_cast<float>(random.uniform(low, high)), space.low()[j], space.high()[j]);
    }
  }
}

// One env made by the factory, with guarded buffers, stepped with random legal actions.
struct Runner {
  Runner(const EnvFactory& factory, uint64_t action_seed)
      : env(factory.make()), out(factory.spec()), actions(factory.spec()), random(action_seed) {}

  void reset(uint64_t seed) {
    out.poison();
    env->reset(seed, out.slot);
  }
  void draw() {
    const EnvSpec& spec = out.spec;
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      draw_actions(spec.groups[g], out.slot.groups[g].action_mask, random, actions.discrete[g].data(),
                   actions.box[g].data());
    }
  }
  // Draws actions (checked as VectorEnv checks them) and steps.
  void step() {
    draw();
    check_env_actions(out.spec, actions, out.slot, /*strict=*/true);
    out.poison();
    env->step(actions.slot, out.slot);
  }
  std::string state() const { return env->save_state().dump(); }

  std::unique_ptr<Env> env;
  GuardedOutputs out;
  EnvActions actions;
  FastRandom random;
};

class EnvContract : public ::testing::TestWithParam<ContractCase> {
 protected:
  void SetUp() override { factory_ = std::make_unique<EnvFactory>(GetParam().env, GetParam().params); }
  const EnvSpec& spec() const { return factory_->spec(); }
  // Steps that see the first episodes end: twice the limit, for envs whose limit is short enough
  // to test (give an env with a longer one a parameter set with a shorter limit).
  int64_t episode_steps() const { return std::min<int64_t>(2 * spec().episode_limit + 2, 5000); }

  std::unique_ptr<EnvFactory> factory_;
};

TEST_P(EnvContract, SpecIsConsistent) {
  const EnvSpec& s = spec();
  EXPECT_EQ(s.name, GetParam().env);
  ASSERT_FALSE(s.groups.empty());
  std::set<std::string> agents, groups, metrics;
  for (const AgentGroup& g : s.groups) {
    EXPECT_TRUE(groups.insert(g.name).second) << "group " << g.name << " twice";
    EXPECT_FALSE(g.agents.empty()) << g.name;
    for (const auto& a : g.agents) EXPECT_TRUE(agents.insert(a).second) << "agent " << a << " twice";
    EXPECT_FALSE(g.obs_shape.empty()) << g.name;
    for (int64_t d : g.obs_shape) EXPECT_GT(d, 0) << g.name << " obs_shape";
    if (g.action_space.is_discrete()) {
      EXPECT_GE(g.action_space.n(), 1) << g.name;
    } else {
      EXPECT_FALSE(g.has_action_mask) << g.name << ": action masks are for Discrete spaces";
      EXPECT_EQ(static_cast<int64_t>(g.action_space.low().size()), g.action_space.size()) << g.name;
      EXPECT_EQ(static_cast<int64_t>(g.action_space.high().size()), g.action_space.size()) << g.name;
    }
    // Every element's scale for covey robustness, finite and not negative, some above 0.
    ASSERT_EQ(static_cast<int64_t>(g.obs_scale.size()), g.obs_size()) << g.name << ": one obs_scale an element";
    for (float v : g.obs_scale) EXPECT_TRUE(std::isfinite(v) && v >= 0) << g.name << " obs_scale " << v;
    EXPECT_TRUE(std::any_of(g.obs_scale.begin(), g.obs_scale.end(), [](float v) { return v > 0; })) << g.name;
    const EntitySpec& e = g.entities;
    EXPECT_GE(e.max_entities, 0) << g.name;
    if (e.enabled()) {
      EXPECT_GE(e.feature_size(), 1) << g.name << ": an entity set needs features";
      EXPECT_FALSE(e.kinds.empty()) << g.name << ": an entity set needs kinds";
      EXPECT_FALSE(e.doc.empty()) << g.name << ": an entity set documents its slots";
      std::set<std::string> names(e.features.begin(), e.features.end()), kinds(e.kinds.begin(), e.kinds.end());
      EXPECT_EQ(names.size(), e.features.size()) << g.name << ": a feature name twice";
      EXPECT_EQ(kinds.size(), e.kinds.size()) << g.name << ": a kind twice";
      ASSERT_EQ(static_cast<int64_t>(e.feature_scale.size()), e.feature_size()) << g.name << ": one scale a feature";
      for (float v : e.feature_scale) EXPECT_TRUE(std::isfinite(v) && v >= 0) << g.name << " feature_scale " << v;
    } else {
      EXPECT_TRUE(e.features.empty() && e.kinds.empty()) << g.name << ": features or kinds without entities";
    }
  }
  for (int64_t d : s.state_shape) EXPECT_GT(d, 0) << "state_shape";
  EXPECT_GE(s.episode_limit, 1);
  EXPECT_GE(s.position_dim, 0);
  for (const MetricDef& m : s.metrics) {
    EXPECT_FALSE(m.name.empty());
    EXPECT_FALSE(m.doc.empty()) << m.name;
    EXPECT_TRUE(metrics.insert(m.name).second) << "metric " << m.name << " twice";
  }
  // A safety rule names episode metrics the env reports; an env without one says why.
  EXPECT_FALSE(s.safety.doc.empty()) << "the safety rule (or its absence) is documented";
  for (const std::string& m : s.safety.unsafe_metrics) EXPECT_TRUE(metrics.count(m)) << "unsafe metric " << m;
  for (const ParamDef& p : find_env(s.name).params) {
    for (const ParamDef& f : framework_params()) EXPECT_NE(p.name, f.name) << "an env parameter hides a framework one";
  }
  // Every env the factory makes has the factory's spec.
  const auto made = factory_->make();
  EXPECT_EQ(made->spec().agent_names(), s.agent_names());
  for (size_t g = 0; g < s.groups.size(); ++g) {
    EXPECT_EQ(made->spec().groups[g].obs_shape, s.groups[g].obs_shape);
    EXPECT_TRUE(made->spec().groups[g].action_space == s.groups[g].action_space);
    EXPECT_EQ(made->spec().groups[g].entities.max_entities, s.groups[g].entities.max_entities);
    EXPECT_EQ(made->spec().groups[g].entities.features, s.groups[g].entities.features);
  }
  EXPECT_EQ(made->spec().state_shape, s.state_shape);
  EXPECT_EQ(made->spec().num_metrics(), s.num_metrics());
}

// Every call writes exactly the buffers the contract names, with legal values; observe() writes
// what the last reset or step wrote; every episode ends by its limit.
TEST_P(EnvContract, WritesEveryBufferItsSpecDescribesWithLegalValues) {
  Runner env(*factory_, 1);
  GuardedOutputs observed(spec());
  uint64_t seed = 100;
  env.reset(seed);
  bool stepped = false;
  int64_t t = 0, episodes = 0;
  for (int64_t step = 0; step < episode_steps(); ++step) {
    ASSERT_TRUE(wrote_as_the_contract_says(env.out, stepped)) << "step " << step;
    ASSERT_TRUE(legal_values(env.out, stepped)) << "step " << step;
    observed.poison();
    env.env->observe(observed.slot);
    ASSERT_TRUE(wrote_as_the_contract_says(observed, false)) << "observe() at step " << step;
    ASSERT_TRUE(same(spec(), observed, env.out, /*reset_buffers_only=*/true)) << "observe() at step " << step;
    if (stepped && env.out.ended()) {
      ++episodes;
      t = 0;
      env.reset(++seed);
      stepped = false;
      continue;
    }
    ASSERT_LT(t, spec().episode_limit) << "the episode outlived its episode_limit";
    env.step();
    stepped = true;
    ++t;
  }
  EXPECT_GE(episodes, 1);
}

TEST_P(EnvContract, TheSameSeedGivesTheSameEpisode) {
  Runner a(*factory_, 2), b(*factory_, 2);
  uint64_t seed = 7;
  a.reset(seed);
  b.reset(seed);
  bool stepped = false;
  for (int64_t step = 0; step < episode_steps(); ++step) {
    ASSERT_TRUE(same(spec(), a.out, b.out)) << "step " << step;
    if (!stepped || step % 16 == 0 || a.out.ended()) {
      ASSERT_EQ(a.state(), b.state()) << "step " << step;
    }
    if (stepped && a.out.ended()) {
      a.reset(++seed);
      b.reset(seed);
      stepped = false;
    } else {
      a.step();
      b.step();
      stepped = true;
    }
  }
}

// `steps` steps into an episode: the first one to last that long (random actions may end one
// sooner). False if none did.
bool step_into_an_episode(Runner& env, int64_t steps, uint64_t seed) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    env.reset(seed + attempt);
    bool ended = false;
    for (int64_t t = 0; t < steps && !ended; ++t) {
      env.step();
      ended = env.out.ended();
    }
    if (!ended) return true;
  }
  return false;
}

// Steps to the end of the episode (or `cap` steps), recording every step's outputs.
std::vector<Buffers> continue_episode(Runner& env, uint64_t action_seed, int64_t cap) {
  env.random = FastRandom(action_seed);
  std::vector<Buffers> steps;
  for (int64_t t = 0; t < cap; ++t) {
    env.step();
    steps.push_back(env.out);
    if (env.out.ended()) break;
  }
  return steps;
}

TEST_P(EnvContract, AStateSavedMidEpisodeContinuesTheSameEpisode) {
  Runner a(*factory_, 3);
  const int64_t into = std::min<int64_t>(5, spec().episode_limit - 1);
  ASSERT_TRUE(step_into_an_episode(a, into, 30));
  // Through text, as a replay file carries it.
  const nlohmann::json saved = nlohmann::json::parse(a.env->save_state().dump());
  GuardedOutputs at_save(spec());
  a.env->observe(at_save.slot);
  const std::vector<Buffers> expected = continue_episode(a, 4, episode_steps());
  ASSERT_FALSE(expected.empty());

  // Into a fresh env, and into the one that saved it and has moved on: neither stale buffers nor
  // the env's own past may matter.
  Runner fresh(*factory_, 0);
  for (Runner* env : {&fresh, &a}) {
    SCOPED_TRACE(env == &a ? "loaded into the env that saved it" : "loaded into a fresh env");
    env->env->load_state(saved);
    EXPECT_EQ(nlohmann::json::parse(env->state()), saved);
    env->out.poison();
    env->env->observe(env->out.slot);
    EXPECT_TRUE(same(spec(), env->out, at_save, /*reset_buffers_only=*/true)) << "observe() after load_state";
    const std::vector<Buffers> got = continue_episode(*env, 4, episode_steps());
    ASSERT_EQ(got.size(), expected.size());
    for (size_t t = 0; t < got.size(); ++t) ASSERT_TRUE(same(spec(), got[t], expected[t])) << "step " << t << " after load";
  }
}

// ---------------------------------------------------------------------------------------------
// Bad states: every field of a saved state replaced by a value of the wrong type, every number
// by NaN, every array one element longer and one shorter (recursing into each array's first and
// last elements), and states that are not objects.

// A corruption is visited as (what, field, state): `what` for messages ("NaN at
// entities[0].p_pos[1]"), `field` the innermost key on the path, which the error must name ("" for
// none), and the corrupted state. The corruptions are made one at a time in a single working copy,
// each undone before the next: a copy of the whole state per corruption made the drive scenarios'
// states (dozens of vehicles) the slowest test of the suite.
using CorruptionVisitor = std::function<void(const std::string& what, const std::string& field, const nlohmann::json& state)>;

void corrupt(nlohmann::json& whole, const nlohmann::json::json_pointer& at, const std::string& path,
             const std::string& field, const CorruptionVisitor& visit) {
  auto with = [&](const std::string& what, nlohmann::json value) {
    nlohmann::json& slot = whole.at(at);
    std::swap(slot, value);
    visit(what + " at " + path, field, whole);
    std::swap(whole.at(at), value);
  };
  const nlohmann::json& v = whole.at(at);
  if (v.is_number()) {
    with("NaN", std::numeric_limits<double>::quiet_NaN());
    with("a string", "x");
  } else if (v.is_string()) {
    with("a number", 7);
  } else if (v.is_boolean()) {
    with("a string", "x");
  } else if (v.is_array()) {
    with("a string", "x");
    nlohmann::json longer = v;
    longer.push_back(v.empty() ? nlohmann::json(0) : v.back());
    with("one element more", std::move(longer));
    const size_t size = whole.at(at).size();
    if (size > 0) {
      nlohmann::json shorter = whole.at(at);
      shorter.erase(size - 1);
      with("one element less", std::move(shorter));
      std::set<size_t> ends = {0, size - 1};
      for (size_t k : ends) corrupt(whole, at / k, path + "[" + std::to_string(k) + "]", field, visit);
    }
  } else if (v.is_object()) {
    if (!path.empty()) with("a string", "x");
    std::vector<std::string> keys;
    for (auto it = whole.at(at).begin(); it != whole.at(at).end(); ++it) keys.push_back(it.key());
    for (const auto& key : keys) corrupt(whole, at / key, path.empty() ? key : path + "." + key, key, visit);
  }
}

// Every field of `good` replaced by a value of the wrong type, every number by NaN, every array
// one element longer and one shorter (recursing into each array's first and last elements), and
// states that are not objects.
void for_each_corruption(const nlohmann::json& good, const CorruptionVisitor& visit) {
  visit("a string for the state", "", "x");
  visit("a number for the state", "", 3);
  visit("an array for the state", "", nlohmann::json::array({good}));
  nlohmann::json working = good;
  corrupt(working, nlohmann::json::json_pointer(), "", "", visit);
}

// Each top-level field removed: an optional one may be, so a removal is either rejected, changing
// nothing, or accepted. (The message need not name the field: a wrapper's state without its own
// part reads as the wrapped env's.)
void for_each_removal(const nlohmann::json& good, const CorruptionVisitor& visit) {
  if (!good.is_object()) return;
  for (auto it = good.begin(); it != good.end(); ++it) {
    nlohmann::json s = good;
    s.erase(it.key());
    visit("without " + it.key(), "", s);
  }
}

TEST_P(EnvContract, ABadStateIsRejectedAndLeavesTheEnvUnchanged) {
  Runner env(*factory_, 5), untouched(*factory_, 5), elsewhere(*factory_, 6);
  const int64_t into = std::min<int64_t>(4, spec().episode_limit - 1);
  ASSERT_TRUE(step_into_an_episode(env, into, 50));
  ASSERT_TRUE(step_into_an_episode(untouched, into, 50));
  // The bad states are corruptions of another episode's state, so that a load that commits its
  // valid part before it finds the bad one shows.
  ASSERT_TRUE(step_into_an_episode(elsewhere, into, 70));
  const nlohmann::json good = nlohmann::json::parse(elsewhere.state());
  const std::string before = env.state();
  int rejected = 0;
  auto attempt = [&](bool must_reject, const std::string& what, const std::string& field, const nlohmann::json& state) {
    try {
      env.env->load_state(state);
    } catch (const InputError& e) {
      ++rejected;
      const std::string message = e.what();
      EXPECT_NE(message.find(field), std::string::npos) << what << ": the error does not name " << field << ": " << message;
      EXPECT_EQ(env.state(), before) << what << ": a rejected load changed the env";
      return;
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": threw " << e.what() << ", not an InputError";
      return;
    }
    if (must_reject) ADD_FAILURE() << what << ": accepted";
    env.env->load_state(nlohmann::json::parse(before));  // an optional field's removal was accepted
  };
  for_each_corruption(good, [&](const std::string& what, const std::string& field, const nlohmann::json& state) {
    attempt(true, what, field, state);
  });
  for_each_removal(good, [&](const std::string& what, const std::string& field, const nlohmann::json& state) {
    attempt(false, what, field, state);
  });
  EXPECT_GT(rejected, 3);
  // Unchanged means the next steps equal those of an env that never saw a bad state.
  env.random = FastRandom(6);
  untouched.random = FastRandom(6);
  for (int t = 0; t < 3 && !(t > 0 && env.out.ended()); ++t) {
    env.step();
    untouched.step();
    ASSERT_TRUE(same(spec(), env.out, untouched.out)) << "step " << t << " after the rejected loads";
  }
  env.env->load_state(good);
  EXPECT_EQ(env.state(), elsewhere.state()) << "the state the corruptions came from loads";
}

// ---------------------------------------------------------------------------------------------
// VectorEnv.

// Random legal actions for every env of a batch, each from its own env's current masks.
void draw_batch_actions(VectorEnv& venv, FastRandom& random) {
  const EnvSpec& spec = venv.spec();
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    const AgentGroup& group = spec.groups[g];
    const int64_t agents = group.num_agents();
    const auto& b = venv.group(static_cast<int>(g));
    for (int64_t k = 0; k < venv.num_envs(); ++k) {
      const uint8_t* mask = group.has_action_mask ? b.action_mask.data() + k * agents * group.action_space.n() : nullptr;
      int32_t* discrete = group.action_space.is_discrete() ? venv.discrete_actions(static_cast<int>(g)) + k * agents : nullptr;
      float* box = group.action_space.is_box() ? venv.box_actions(static_cast<int>(g)) + k * agents * group.action_size() : nullptr;
      draw_actions(group, mask, random, discrete, box);
    }
  }
}

// Env k of a batch against one env stepped alongside it with the same actions: at every step the
// batch holds the finished step's rewards and flags; where the episode ended, the final_* rows
// hold its last observations, state, active mask and metrics, episode_ended is set, and obs,
// state, ... already hold the next episode's start from derive_seed(seed, k, episode).
TEST_P(EnvContract, VectorEnvAutoResetKeepsTheFinalStepAndStartsTheNextEpisode) {
  const int64_t num_envs = 3;
  const uint64_t seed = 17;
  VectorEnv venv(*factory_, num_envs, seed, 2, VectorEnv::SeedScheme::kPerEnv, {}, /*entities=*/true);
  std::vector<std::unique_ptr<Runner>> shadows;
  for (int64_t k = 0; k < num_envs; ++k) {
    shadows.push_back(std::make_unique<Runner>(*factory_, 0));
    shadows[k]->reset(derive_seed(seed, k, 0));
  }
  const EnvSpec& s = spec();
  FastRandom random(8);
  std::vector<int64_t> ended(num_envs, 0);
  for (int64_t step = 1; step <= episode_steps(); ++step) {
    draw_batch_actions(venv, random);
    venv.step();
    for (int64_t k = 0; k < num_envs; ++k) {
      SCOPED_TRACE("env " + std::to_string(k) + " step " + std::to_string(step));
      Runner& shadow = *shadows[k];
      for (size_t g = 0; g < s.groups.size(); ++g) {
        const auto& b = venv.group(static_cast<int>(g));
        const int64_t agents = s.groups[g].num_agents();
        if (s.groups[g].action_space.is_discrete()) {
          std::copy_n(b.discrete_actions.data() + k * agents, agents, shadow.actions.discrete[g].data());
        } else {
          const int64_t n = agents * s.groups[g].action_size();
          std::copy_n(b.box_actions.data() + k * n, n, shadow.actions.box[g].data());
        }
      }
      shadow.out.poison();
      shadow.env->step(shadow.actions.slot, shadow.out.slot);
      const bool end = shadow.out.ended();
      ASSERT_EQ(venv.episode_ended()[k], end);
      for (size_t g = 0; g < s.groups.size(); ++g) {
        const auto& b = venv.group(static_cast<int>(g));
        const auto& o = shadow.out.groups[g];
        ASSERT_TRUE(o.reward.same_as_row(b.reward, k)) << "reward";
        ASSERT_TRUE(o.terminated.same_as_row(b.terminated, k)) << "terminated";
        ASSERT_TRUE(o.truncated.same_as_row(b.truncated, k)) << "truncated";
        ASSERT_TRUE(o.obs.same_as_row(end ? b.final_obs : b.obs, k)) << (end ? "final_obs" : "obs");
        if (end) {
          ASSERT_TRUE(o.active.same_as_row(b.final_active, k)) << "final_active";
        }
        if (s.groups[g].has_entities()) {
          ASSERT_TRUE(venv.has_entities(static_cast<int>(g)));
          ASSERT_TRUE(o.entities.same_as_row(end ? b.final_entities : b.entities, k)) << "entities";
          ASSERT_TRUE(o.entity_mask.same_as_row(end ? b.final_entity_mask : b.entity_mask, k)) << "entity_mask";
          ASSERT_TRUE(o.entity_kind.same_as_row(end ? b.final_entity_kind : b.entity_kind, k)) << "entity_kind";
        }
      }
      if (end) {
        ASSERT_TRUE(shadow.out.state.same_as_row(venv.final_state(), k)) << "final_state";
        ASSERT_TRUE(shadow.out.metrics.same_as_row(venv.final_metrics(), k)) << "final_metrics";
        ++ended[k];
        ASSERT_EQ(venv.episodes_started(k), ended[k] + 1);
        shadow.reset(derive_seed(seed, k, ended[k]));
      }
      for (size_t g = 0; g < s.groups.size(); ++g) {
        const auto& b = venv.group(static_cast<int>(g));
        const auto& o = shadow.out.groups[g];
        ASSERT_TRUE(o.obs.same_as_row(b.obs, k)) << "obs";
        ASSERT_TRUE(o.active.same_as_row(b.active, k)) << "active";
        ASSERT_TRUE(o.action_mask.same_as_row(b.action_mask, k)) << "action_mask";
        ASSERT_TRUE(o.entities.same_as_row(b.entities, k)) << "entities";
        ASSERT_TRUE(o.entity_mask.same_as_row(b.entity_mask, k)) << "entity_mask";
        ASSERT_TRUE(o.entity_kind.same_as_row(b.entity_kind, k)) << "entity_kind";
      }
      ASSERT_TRUE(shadow.out.state.same_as_row(venv.state(), k)) << "state";
      ASSERT_TRUE(shadow.out.metrics.same_as_row(venv.metrics(), k)) << "metrics";
      ASSERT_TRUE(shadow.out.positions.same_as_row(venv.positions(), k)) << "positions";
    }
  }
  for (int64_t k = 0; k < num_envs; ++k) EXPECT_GE(ended[k], 1) << "env " << k << ": no episode ended";
}

// The batch buffers a learner reads: inactive slots zero, in the final rows too.
TEST_P(EnvContract, InactiveSlotsAreZeroInTheBatch) {
  const int64_t num_envs = 4;
  VectorEnv venv(*factory_, num_envs, 23, 1, VectorEnv::SeedScheme::kPerEnv, {}, /*entities=*/true);
  FastRandom random(9);
  const EnvSpec& s = spec();
  for (int64_t step = 0; step < episode_steps(); ++step) {
    draw_batch_actions(venv, random);
    venv.step();
    for (size_t g = 0; g < s.groups.size(); ++g) {
      const auto& b = venv.group(static_cast<int>(g));
      const int64_t obs = s.groups[g].obs_size();
      for (size_t i = 0; i < b.active.size(); ++i) {
        const bool ended = venv.episode_ended()[i / s.groups[g].num_agents()] != 0;
        if (!b.active[i]) {
          ASSERT_EQ(b.reward[i], 0.0) << s.groups[g].agents[i % s.groups[g].num_agents()];
          ASSERT_TRUE(std::all_of(b.obs.begin() + i * obs, b.obs.begin() + (i + 1) * obs, [](float x) { return x == 0; }));
        }
        if (ended && !b.final_active[i]) {
          ASSERT_TRUE(std::all_of(b.final_obs.begin() + i * obs, b.final_obs.begin() + (i + 1) * obs,
                                  [](float x) { return x == 0; }));
        }
      }
      if (s.groups[g].has_entities()) {
        // Inactive agents' entities (in the final rows too) are all masked, masked ones all zero.
        const AgentGroup& group = s.groups[g];
        ASSERT_EQ(legal_entities(group, b.entities.data(), b.entity_mask.data(), b.entity_kind.data(), b.active.data(),
                                 num_envs),
                  "");
        for (int64_t k = 0; k < num_envs; ++k) {
          if (!venv.episode_ended()[k]) continue;
          const int64_t rows = group.num_agents() * group.entities.max_entities;
          ASSERT_EQ(legal_entities(group, b.final_entities.data() + k * rows * group.entities.feature_size(),
                                   b.final_entity_mask.data() + k * rows, b.final_entity_kind.data() + k * rows,
                                   b.final_active.data() + k * group.num_agents(), 1),
                    "");
        }
      }
    }
  }
}

TEST_P(EnvContract, NoBufferDependsOnTheThreadCount) {
  const int64_t num_envs = 5;
  const auto scheme = VectorEnv::SeedScheme::kPerEnv;
  VectorEnv one(*factory_, num_envs, 31, 1, scheme, {}, true), two(*factory_, num_envs, 31, 2, scheme, {}, true),
      three(*factory_, num_envs, 31, 3, scheme, {}, true);
  ASSERT_TRUE(testing::same_outputs(one, two));
  ASSERT_TRUE(testing::same_outputs(one, three));
  FastRandom random(10);
  int64_t ended = 0;
  for (int64_t step = 0; step < episode_steps(); ++step) {
    draw_batch_actions(one, random);
    testing::copy_actions(one, two);
    testing::copy_actions(one, three);
    one.step();
    two.step();
    three.step();
    ASSERT_TRUE(testing::same_outputs(one, two)) << "2 threads, step " << step;
    ASSERT_TRUE(testing::same_outputs(one, three)) << "3 threads, step " << step;
    for (uint8_t e : one.episode_ended()) ended += e;
  }
  EXPECT_GE(ended, num_envs) << "auto-reset must be exercised";
}

// Entities are a view a consumer asks for: without the request the batch has no entity buffers,
// hands the envs none, and every other buffer is what it is with them.
TEST_P(EnvContract, EntitiesAreWrittenOnlyWhenAskedForAndChangeNothingElse) {
  const int64_t num_envs = 3;
  const auto scheme = VectorEnv::SeedScheme::kPerEnv;
  VectorEnv with(*factory_, num_envs, 41, 1, scheme, {}, true), without(*factory_, num_envs, 41, 1);
  const EnvSpec& s = spec();
  for (size_t g = 0; g < s.groups.size(); ++g) {
    EXPECT_EQ(with.has_entities(static_cast<int>(g)), s.groups[g].has_entities());
    EXPECT_FALSE(without.has_entities(static_cast<int>(g)));
    const auto& b = without.group(static_cast<int>(g));
    EXPECT_TRUE(b.entities.empty() && b.final_entities.empty() && b.entity_mask.empty() && b.entity_kind.empty());
  }
  FastRandom random(12);
  for (int64_t step = 0; step < std::min<int64_t>(episode_steps(), 60); ++step) {
    draw_batch_actions(with, random);
    testing::copy_actions(with, without);
    with.step();
    without.step();
    ASSERT_TRUE(testing::same_outputs(with, without, /*entities=*/false)) << "step " << step;
  }
}

// A set encoder takes slot 0 for the agent itself wherever a set's first kind is "self"
// (covey/algos/on_policy.cpp, for_group): every active agent's slot 0 then holds a visible self.
TEST_P(EnvContract, AnEntitySetWhoseFirstKindIsSelfHoldsTheAgentInSlotZero) {
  VectorEnv env(*factory_, 2, 43, 1, VectorEnv::SeedScheme::kPerEnv, {}, true);
  const EnvSpec& s = spec();
  FastRandom random(13);
  for (int64_t step = 0; step < std::min<int64_t>(episode_steps(), 30); ++step) {
    for (size_t g = 0; g < s.groups.size(); ++g) {
      const EntitySpec& set = s.groups[g].entities;
      if (!set.enabled() || set.kinds.empty() || set.kinds[0] != "self") continue;
      const auto& b = env.group(static_cast<int>(g));
      for (size_t a = 0; a < b.active.size(); ++a) {
        if (!b.active[a]) continue;
        const size_t slot0 = a * static_cast<size_t>(set.max_entities);
        ASSERT_EQ(b.entity_mask[slot0], 1) << s.groups[g].name << " agent " << a << " step " << step;
        ASSERT_EQ(b.entity_kind[slot0], 0) << s.groups[g].name << " agent " << a << " step " << step;
        for (int64_t e = 1; e < set.max_entities; ++e) {
          ASSERT_NE(b.entity_mask[slot0 + e] ? b.entity_kind[slot0 + e] : 1, 0) << "a second self at slot " << e;
        }
      }
    }
    draw_batch_actions(env, random);
    env.step();
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredEnv, EnvContract, ::testing::ValuesIn(contract_cases()), case_name);

}  // namespace
}  // namespace covey
