// Entity observations (covey/env/entity_observations.h): a wrapped env observes exactly the entity
// sets the plain env writes, packed [E, F + 2], with the same rewards and episodes; an env without
// entity sets is refused by name.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "covey/core/error.h"
#include "covey/env/entity_observations.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"

namespace covey {
namespace {

// Steps a plain and a wrapped batch of `env` side by side with the same legal actions and checks
// every packed row against the plain env's entity buffers (final observations included).
void expect_packed_sets(const std::string& env, std::map<std::string, std::string> params, int steps) {
  const EnvFactory plain_factory(env, params);
  params["observation"] = "entities";
  const EnvFactory packed_factory(env, params);
  VectorEnv plain(plain_factory, 3, 17, 1, VectorEnv::SeedScheme::kPerEnv, {}, /*entities=*/true);
  VectorEnv packed(packed_factory, 3, 17, 2);
  const EnvSpec& spec = plain.spec();
  int checked_hidden = 0;
  for (int t = 0; t <= steps; ++t) {
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      const AgentGroup& group = spec.groups[g];
      const auto& p = plain.group(static_cast<int>(g));
      const auto& w = packed.group(static_cast<int>(g));
      EXPECT_EQ(w.reward, p.reward) << env << " step " << t;
      if (!group.has_entities()) {
        EXPECT_EQ(w.obs, p.obs);
        continue;
      }
      const int64_t e = group.entities.max_entities, f = group.entities.feature_size();
      EXPECT_EQ(packed.spec().groups[g].obs_shape, (std::vector<int64_t>{e, f + kEntityExtraColumns}));
      const int64_t slots = plain.num_envs() * group.num_agents() * e;
      ASSERT_EQ(static_cast<int64_t>(w.obs.size()), slots * (f + 2));
      for (int64_t k = 0; k < slots; ++k) {
        const float* row = w.obs.data() + k * (f + 2);
        for (int64_t i = 0; i < f; ++i) {
          ASSERT_EQ(row[i], p.entities[k * f + i]) << env << " step " << t << " slot " << k;
          ASSERT_EQ(w.final_obs[k * (f + 2) + i], p.final_entities[k * f + i]);
        }
        ASSERT_EQ(row[f + kEntityMaskColumn], p.entity_mask[k]);
        ASSERT_EQ(row[f + kEntityKindColumn], static_cast<float>(p.entity_kind[k]));
        checked_hidden += p.entity_mask[k] == 0;
      }
    }
    EXPECT_EQ(packed.episode_ended(), plain.episode_ended());
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      const AgentGroup& group = spec.groups[g];
      const auto& p = plain.group(static_cast<int>(g));
      for (int64_t a = 0; a < plain.num_envs() * group.num_agents(); ++a) {
        const int64_t n = group.action_space.n();
        int32_t act = static_cast<int32_t>((t * 7 + a * 3) % n);
        if (group.has_action_mask) {
          while (!p.action_mask[a * n + act]) act = static_cast<int32_t>((act + 1) % n);
        }
        plain.discrete_actions(static_cast<int>(g))[a] = act;
        packed.discrete_actions(static_cast<int>(g))[a] = act;
      }
    }
    plain.step();
    packed.step();
  }
  if (env == "rescue/grid") {
    EXPECT_GT(checked_hidden, 0) << "no drone was ever out of range";
  }
}

TEST(EntityObservations, PackTheEntitySetsThePlainEnvWrites) {
  expect_packed_sets("mpe/simple_spread", {{"N", "3"}, {"max_cycles", "10"}}, 25);
  expect_packed_sets("mpe/simple_tag", {{"max_cycles", "10"}}, 12);
  expect_packed_sets("rescue/grid", {{"agents", "3"}, {"comm_radius", "1"}, {"observe_neighbours", "true"}}, 30);
}

TEST(EntityObservations, AnEnvWithoutEntitySetsIsRefusedByName) {
  try {
    EnvFactory("toy/bandit", {{"observation", "entities"}}).make();
    FAIL() << "toy/bandit has no entity set";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("toy/bandit has no entity set"), std::string::npos) << e.what();
  }
  EXPECT_THROW(EnvFactory("mpe/simple_spread", {{"observation", "sets"}}), InputError);
}

}  // namespace
}  // namespace covey
