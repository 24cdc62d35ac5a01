// The MPE entity sets: each scenario's entities, read back from its flat observation by the
// observation layout its page documents (docs/envs/mpe.md), so "an entity carries nothing the
// observation does not" is checked, not claimed. Each expectation below is written from the
// observation layout, independently of the scenario's entity_layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "covey/core/random.h"
#include "tests/envs/mpe/mpe_test_support.h"

namespace covey::testing::mpe {
namespace {

// One visible entity: its kind, and per feature the observation index it equals (-1: it is 0);
// kind "hidden": a masked slot.
struct Expected {
  std::string kind;
  std::vector<int> from;
};

// Agent `agent` of group `group` shows exactly `expected` (in slot order), the slots after them
// masked and zero.
void expect_agent(const SingleEnv& env, size_t group, int64_t agent, const std::vector<Expected>& expected,
                  const std::string& where) {
  const AgentGroup& g = env.env->spec().groups[group];
  const EntitySpec& e = g.entities;
  const auto& out = env.outputs.groups[group];
  const int64_t E = e.max_entities, F = e.feature_size();
  const float* obs = out.obs.data() + agent * g.obs_size();
  const float* features = out.entities.data() + agent * E * F;
  const uint8_t* mask = out.entity_mask.data() + agent * E;
  const int32_t* kind = out.entity_kind.data() + agent * E;
  ASSERT_LE(static_cast<int64_t>(expected.size()), E) << where;
  for (int64_t s = 0; s < E; ++s) {
    SCOPED_TRACE(where + ", " + g.agents[agent] + ", entity " + std::to_string(s));
    if (s >= static_cast<int64_t>(expected.size())) {
      EXPECT_EQ(mask[s], 0);
      EXPECT_TRUE(std::all_of(features + s * F, features + (s + 1) * F, [](float x) { return x == 0.0f; }));
      continue;
    }
    const Expected& x = expected[s];
    if (x.kind == "hidden") {
      EXPECT_EQ(mask[s], 0);
      EXPECT_EQ(kind[s], 0);
      EXPECT_TRUE(std::all_of(features + s * F, features + (s + 1) * F, [](float v) { return v == 0.0f; }));
      continue;
    }
    ASSERT_EQ(static_cast<int64_t>(x.from.size()), F);
    EXPECT_EQ(mask[s], 1);
    ASSERT_GE(kind[s], 0);
    ASSERT_LT(kind[s], static_cast<int32_t>(e.kinds.size()));
    EXPECT_EQ(e.kinds[kind[s]], x.kind);
    for (int64_t f = 0; f < F; ++f) {
      const float want = x.from[f] >= 0 ? obs[x.from[f]] : 0.0f;
      EXPECT_EQ(features[s * F + f], want) << "feature " << e.features[f];
    }
  }
}

// Steps the env with random actions from several starts and checks every agent of `group`
// against `expected(agent)` after each reset and step.
template <class F>
void expect_entities_from_obs(const std::string& name, const Params& params, size_t group, F&& expected) {
  SingleEnv env(name, params);
  const EnvSpec& spec = env.env->spec();
  ASSERT_TRUE(spec.groups[group].has_entities()) << name << " group " << group;
  FastRandom random(5);
  for (uint64_t seed = 0; seed < 3; ++seed) {
    env.reset(seed);
    for (int t = 0; t <= 8; ++t) {
      for (int64_t j = 0; j < spec.groups[group].num_agents(); ++j) {
        const float* obs = env.outputs.groups[group].obs.data() + j * spec.groups[group].obs_size();
        const auto where = "seed " + std::to_string(seed) + " t " + std::to_string(t);
        if constexpr (std::is_invocable_v<F, int64_t, const float*>) {
          expect_agent(env, group, j, expected(j, obs), where);
        } else {
          expect_agent(env, group, j, expected(j), where);
        }
      }
      for (size_t g = 0; g < spec.groups.size(); ++g) {
        const Space& space = spec.groups[g].action_space;
        for (int64_t j = 0; j < spec.groups[g].num_agents(); ++j) {
          if (space.is_discrete()) {
            env.actions.discrete[g][j] = static_cast<int32_t>(random.integer_below(space.n()));
          } else {
            for (int64_t d = 0; d < space.size(); ++d) {
              env.actions.box[g][j * space.size() + d] = static_cast<float>(random.uniform(space.low()[d], space.high()[d]));
            }
          }
        }
      }
      env.env->step(env.actions.slot, env.outputs.slot);
    }
  }
}

// Observation: vel (0, 1), pos (2, 3), N landmarks relative, N-1 others relative, their c.
std::vector<Expected> spread(int n) {
  std::vector<Expected> e = {{"self", {2, 3, 0, 1, -1, -1}}};
  for (int l = 0; l < n; ++l) e.push_back({"landmark", {4 + 2 * l, 5 + 2 * l, -1, -1, -1, -1}});
  const int others = 4 + 2 * n, comm = others + 2 * (n - 1);
  for (int j = 0; j < n - 1; ++j) {
    e.push_back({"ally", {others + 2 * j, others + 2 * j + 1, -1, -1, comm + 2 * j, comm + 2 * j + 1}});
  }
  return e;
}

TEST(MpeEntities, SimpleSpreadIsItsObservationBySlot) {
  expect_entities_from_obs("mpe/simple_spread", {}, 0, [](int64_t) { return spread(3); });
  expect_entities_from_obs("mpe/simple_spread", {{"N", "5"}, {"continuous_actions", "true"}}, 0,
                           [](int64_t) { return spread(5); });
}

// Adversary obs: N landmarks rel, N good agents rel. Good obs: goal rel, N landmarks rel, the
// adversary rel, the other N-1 good agents rel.
TEST(MpeEntities, SimpleAdversaryIsItsObservationBySlot) {
  for (int n : {2, 3}) {
    const Params params = {{"N", std::to_string(n)}};
    expect_entities_from_obs("mpe/simple_adversary", params, 0, [n](int64_t) {
      std::vector<Expected> e;
      for (int l = 0; l < n; ++l) e.push_back({"landmark", {2 * l, 2 * l + 1}});
      for (int j = 0; j < n; ++j) e.push_back({"opponent", {2 * n + 2 * j, 2 * n + 2 * j + 1}});
      return e;
    });
    expect_entities_from_obs("mpe/simple_adversary", params, 1, [n](int64_t) {
      std::vector<Expected> e = {{"goal", {0, 1}}};
      for (int l = 0; l < n; ++l) e.push_back({"landmark", {2 + 2 * l, 3 + 2 * l}});
      e.push_back({"opponent", {2 + 2 * n, 3 + 2 * n}});
      for (int j = 0; j < n - 1; ++j) e.push_back({"ally", {4 + 2 * n + 2 * j, 5 + 2 * n + 2 * j}});
      return e;
    });
  }
}

// Adversary obs (8): vel, 2 landmarks rel, the good agent rel. Good obs (19): vel, goal rel, own
// colour (3), 2 landmarks rel, their colours (3 each), the adversary rel.
TEST(MpeEntities, SimplePushIsItsObservationBySlot) {
  expect_entities_from_obs("mpe/simple_push", {}, 0, [](int64_t) {
    return std::vector<Expected>{{"self", {-1, -1, 0, 1}},
                                 {"landmark", {2, 3, -1, -1}},
                                 {"landmark", {4, 5, -1, -1}},
                                 {"opponent", {6, 7, -1, -1}}};
  });
  expect_entities_from_obs("mpe/simple_push", {{"continuous_actions", "true"}}, 1, [](int64_t) {
    return std::vector<Expected>{{"self", {-1, -1, 0, 1, 4, 5, 6}},
                                 {"goal", {2, 3, -1, -1, -1, -1, -1}},
                                 {"landmark", {7, 8, -1, -1, 11, 12, 13}},
                                 {"landmark", {9, 10, -1, -1, 14, 15, 16}},
                                 {"opponent", {17, 18, -1, -1, -1, -1, -1}}};
  });
}

// Obs (21): vel, 3 landmarks rel, the goal colour (3), the other agent's c (10).
TEST(MpeEntities, SimpleReferenceIsItsObservationBySlot) {
  expect_entities_from_obs("mpe/simple_reference", {}, 0, [](int64_t) {
    auto with = [](std::vector<std::pair<int, int>> set) {
      std::vector<int> from(17, -1);
      for (auto [f, i] : set) from[f] = i;
      return from;
    };
    std::vector<Expected> e = {{"self", with({{2, 0}, {3, 1}})}};
    for (int l = 0; l < 3; ++l) e.push_back({"landmark", with({{0, 2 + 2 * l}, {1, 3 + 2 * l}})});
    e.push_back({"goal", with({{4, 8}, {5, 9}, {6, 10}})});
    std::vector<std::pair<int, int>> c;
    for (int k = 0; k < 10; ++k) c.push_back({7 + k, 11 + k});
    e.push_back({"ally", with(c)});
    return e;
  });
}

// Speaker obs (3): the goal colour. Listener obs (11): vel, 3 landmarks rel, the speaker's c.
TEST(MpeEntities, SimpleSpeakerListenerIsItsObservationBySlot) {
  expect_entities_from_obs("mpe/simple_speaker_listener", {}, 0,
                           [](int64_t) { return std::vector<Expected>{{"goal", {0, 1, 2}}}; });
  expect_entities_from_obs("mpe/simple_speaker_listener", {}, 1, [](int64_t) {
    return std::vector<Expected>{{"self", {-1, -1, 0, 1, -1, -1, -1}},
                                 {"landmark", {2, 3, -1, -1, -1, -1, -1}},
                                 {"landmark", {4, 5, -1, -1, -1, -1, -1}},
                                 {"landmark", {6, 7, -1, -1, -1, -1, -1}},
                                 {"ally", {-1, -1, -1, -1, 8, 9, 10}}};
  });
}

// Groups eve, bob, alice. Alice obs: goal colour (4), key (4); bob: key, alice's c; eve: alice's c.
TEST(MpeEntities, SimpleCryptoIsItsObservationBySlot) {
  expect_entities_from_obs("mpe/simple_crypto", {}, 0,
                           [](int64_t) { return std::vector<Expected>{{"opponent", {0, 1, 2, 3}}}; });
  expect_entities_from_obs("mpe/simple_crypto", {}, 1, [](int64_t) {
    return std::vector<Expected>{{"key", {0, 1, 2, 3}}, {"ally", {4, 5, 6, 7}}};
  });
  expect_entities_from_obs("mpe/simple_crypto", {}, 2, [](int64_t) {
    return std::vector<Expected>{{"goal", {0, 1, 2, 3}}, {"key", {4, 5, 6, 7}}};
  });
}

// Obs: vel, pos, obstacles rel, other agents rel (global order), other good agents' velocities.
std::vector<Expected> tag(int adversaries, int good, int obstacles, bool adversary) {
  const int agents = adversaries + good;
  std::vector<Expected> e = {{"self", {2, 3, 0, 1}}};
  for (int l = 0; l < obstacles; ++l) e.push_back({"landmark", {4 + 2 * l, 5 + 2 * l, -1, -1}});
  const int rel = 4 + 2 * obstacles, vel = rel + 2 * (agents - 1);
  // The first agent of the group is the one observing: adversary_0, or agent_0.
  const int self = adversary ? 0 : adversaries;
  int index = 0, v = 0;
  for (int o = 0; o < agents; ++o) {
    if (o == self) continue;
    const bool other_adversary = o < adversaries;
    const std::string kind = other_adversary == adversary ? "ally" : "opponent";
    if (other_adversary) {
      e.push_back({kind, {rel + 2 * index, rel + 2 * index + 1, -1, -1}});
    } else {
      e.push_back({kind, {rel + 2 * index, rel + 2 * index + 1, vel + 2 * v, vel + 2 * v + 1}});
      ++v;
    }
    ++index;
  }
  return e;
}

TEST(MpeEntities, SimpleTagIsItsObservationBySlot) {
  expect_entities_from_obs("mpe/simple_tag", {}, 0, [](int64_t) { return tag(3, 1, 2, true); });
  expect_entities_from_obs("mpe/simple_tag", {}, 1, [](int64_t) { return tag(3, 1, 2, false); });
  const Params two = {{"num_good", "2"}, {"num_adversaries", "2"}, {"num_obstacles", "1"}};
  expect_entities_from_obs("mpe/simple_tag", two, 0, [](int64_t) { return tag(2, 2, 1, true); });
  expect_entities_from_obs("mpe/simple_tag", two, 1, [](int64_t) { return tag(2, 2, 1, false); });
}

// Obs, adversaries: vel, pos, landmarks rel (obstacles, food, forests), other agents rel, good
// agents' velocities, in_forest flags, the leader's c (4); good agents: vel, pos, landmarks rel,
// other agents rel, in_forest flags, other good agents' velocities. A hidden agent reads [0, 0]
// (for the leader nothing is hidden).
std::vector<Expected> world_comm(int adversaries, int good, int obstacles, int food, int forests, int self,
                                 const float* obs) {
  const int agents = adversaries + good, landmarks = obstacles + food + forests;
  const bool adversary = self < adversaries;
  const int rel = 4 + 2 * landmarks, others_end = rel + 2 * (agents - 1);
  const int flags = adversary ? others_end + 2 * good : others_end;
  const int good_vel = adversary ? others_end : flags + forests;
  const int leader_c = flags + forests;
  auto with = [](int x, int vx, int inside, int c) {
    std::vector<int> from(9, -1);
    if (x >= 0) from[0] = x, from[1] = x + 1;
    if (vx >= 0) from[2] = vx, from[3] = vx + 1;
    from[4] = inside;
    for (int k = 0; c >= 0 && k < 4; ++k) from[5 + k] = c + k;
    return from;
  };
  std::vector<Expected> e = {{"self", with(2, 0, -1, self == 0 ? leader_c : -1)}};
  for (int l = 0; l < landmarks; ++l) {
    const std::string kind = l < obstacles ? "landmark" : l < obstacles + food ? "food" : "forest";
    e.push_back({kind, with(rel + 2 * l, -1, kind == "forest" ? flags + l - obstacles - food : -1, -1)});
  }
  int index = 0, v = 0;
  for (int o = 0; o < agents; ++o) {
    if (o == self) continue;
    const bool other_adversary = o < adversaries;
    const int x = rel + 2 * index++;
    const int vx = other_adversary ? -1 : good_vel + 2 * v++;
    const bool hidden = self != 0 && obs[x] == 0.0f && obs[x + 1] == 0.0f;
    if (hidden) {
      e.push_back({"hidden", {}});
    } else {
      e.push_back({other_adversary == adversary ? "ally" : "opponent", with(x, vx, -1, adversary && o == 0 ? leader_c : -1)});
    }
  }
  return e;
}

TEST(MpeEntities, SimpleWorldCommIsItsObservationBySlotWithHiddenAgentsMasked) {
  for (int64_t group = 0; group < 3; ++group) {
    const int self = group == 0 ? 0 : group == 1 ? 1 : 4;
    expect_entities_from_obs("mpe/simple_world_comm", {}, group, [self](int64_t j, const float* obs) {
      return world_comm(4, 2, 1, 2, 2, self + static_cast<int>(j), obs);
    });
  }
  expect_entities_from_obs("mpe/simple_world_comm", {{"num_good", "3"}, {"num_forests", "0"}}, 2,
                           [](int64_t j, const float* obs) { return world_comm(4, 3, 1, 2, 0, 4 + static_cast<int>(j), obs); });
}

// Observation sharing widens the observation but passes the inner env's entities through: they
// stay what the agent itself observes.
TEST(MpeEntities, ObservationSharingPassesTheEntitiesThroughUnchanged) {
  SingleEnv plain("mpe/simple_spread", {}), shared("mpe/simple_spread", {{"comm_topology", "all"}});
  ASSERT_GT(shared.env->spec().groups[0].obs_size(), plain.env->spec().groups[0].obs_size());
  plain.reset(4);
  shared.reset(4);
  for (int t = 0; t < 6; ++t) {
    const auto& a = plain.outputs.groups[0];
    const auto& b = shared.outputs.groups[0];
    ASSERT_EQ(a.entities, b.entities) << "t " << t;
    ASSERT_EQ(a.entity_mask, b.entity_mask) << "t " << t;
    ASSERT_EQ(a.entity_kind, b.entity_kind) << "t " << t;
    for (int j = 0; j < 3; ++j) plain.actions.discrete[0][j] = shared.actions.discrete[0][j] = (t + j) % 5;
    plain.env->step(plain.actions.slot, plain.outputs.slot);
    shared.env->step(shared.actions.slot, shared.outputs.slot);
  }
}

}  // namespace
}  // namespace covey::testing::mpe
