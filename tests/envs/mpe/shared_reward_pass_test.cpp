// The one-pass rewards() of simple_spread and simple_tag (what MpeEnv steps with) must give, bit
// for bit, what global_reward, reward and update_metrics give term by term, on random states
// crowded enough that collisions, covered landmarks and boundary penalties all occur.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "covey/core/params.h"
#include "covey/core/random.h"
#include "covey/envs/mpe/mpe_env.h"
#include "covey/envs/mpe/simple_spread.h"
#include "covey/envs/mpe/simple_tag.h"

namespace covey::mpe {
namespace {

template <class Scenario>
void expect_same_as_term_by_term(const std::map<std::string, std::string>& given, double spread,
                                 bool can_collide = true) {
  std::vector<ParamDef> defs = Scenario::params();
  for (auto& p : common_params()) defs.push_back(p);
  const Scenario scenario(resolve_params("test", defs, given));
  World world;
  scenario.build(world);
  world.finalize();
  const int agents = world.num_agents;
  const size_t metrics = scenario.metrics().size();
  FastRandom random(17);
  int collisions = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    for (int i = 0; i < world.num_entities(); ++i) {
      world.px[i] = random.uniform(-spread, spread);
      world.py[i] = random.uniform(-spread, spread);
      world.vx[i] = random.uniform(-1, 1);
      world.vy[i] = random.uniform(-1, 1);
    }
    std::vector<double> own(agents), expected_own(agents);
    std::vector<double> got_metrics(metrics, 1.5), expected_metrics(metrics, 1.5);  // running sums
    const double global = scenario.rewards(world, own.data(), got_metrics.data());
    const double expected_global = scenario.local_ratio() >= 0 ? scenario.global_reward(world) : 0.0;
    for (int a = 0; a < agents; ++a) expected_own[a] = scenario.reward(world, a);
    scenario.update_metrics(world, expected_metrics.data());
    ASSERT_EQ(std::memcmp(&global, &expected_global, sizeof(double)), 0) << "trial " << trial;
    ASSERT_EQ(std::memcmp(own.data(), expected_own.data(), agents * sizeof(double)), 0) << "trial " << trial;
    ASSERT_EQ(std::memcmp(got_metrics.data(), expected_metrics.data(), metrics * sizeof(double)), 0)
        << "trial " << trial;
    for (double r : expected_own) collisions += r <= -1.0;
  }
  if (can_collide) {
    EXPECT_GT(collisions, 100) << "the states must be crowded enough to collide";
  }
}

TEST(MpeSharedRewardPass, SimpleSpreadMatchesTermByTerm) {
  expect_same_as_term_by_term<SimpleSpread>({}, 0.4);
  expect_same_as_term_by_term<SimpleSpread>({{"N", "1"}}, 0.2, /*can_collide=*/false);
  expect_same_as_term_by_term<SimpleSpread>({{"N", "6"}, {"local_ratio", "0.3"}}, 0.6);
}

TEST(MpeSharedRewardPass, SimpleTagMatchesTermByTerm) {
  expect_same_as_term_by_term<SimpleTag>({}, 1.2);  // beyond 0.9: boundary penalties too
  expect_same_as_term_by_term<SimpleTag>({{"num_good", "3"}, {"num_adversaries", "4"}}, 1.1);
}

}  // namespace
}  // namespace covey::mpe
