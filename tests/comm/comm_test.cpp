// The communication layer: topologies, the channel (noise distributions, privacy accounting,
// delay, loss) and observation sharing around real envs.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "covey/comm/channel.h"
#include "covey/comm/topology.h"
#include "covey/core/error.h"
#include "covey/env/registry.h"

namespace covey::testing {
namespace {

using comm::Channel;
using comm::ChannelConfig;

TEST(CommTopology, ChainAllToAllAndAdjacencyListNeighboursInOrderWithEmptySlots) {
  const auto chain = comm::chain_topology(4, 1);
  EXPECT_EQ(chain.slots, 2);
  EXPECT_EQ(chain.senders, (std::vector<int32_t>{1, -1, 0, 2, 1, 3, 2, -1}));
  const auto two_hops = comm::chain_topology(4, 2);
  EXPECT_EQ(two_hops.slots, 4);
  EXPECT_EQ(std::vector<int32_t>(two_hops.senders.begin() + 4, two_hops.senders.begin() + 8),
            (std::vector<int32_t>{0, 2, 3, -1}));
  const auto all = comm::all_to_all_topology(3);
  EXPECT_EQ(all.senders, (std::vector<int32_t>{1, 2, 0, 2, 0, 1}));
  const auto explicit_graph = comm::adjacency_topology({{2}, {0, 2}, {}});
  EXPECT_EQ(explicit_graph.slots, 2);
  EXPECT_EQ(explicit_graph.senders, (std::vector<int32_t>{2, -1, 0, 2, -1, -1}));
  EXPECT_THROW(comm::adjacency_topology({{1}, {1}}), InputError);     // itself
  EXPECT_THROW(comm::adjacency_topology({{1, 1}, {0}}), InputError);  // twice
  EXPECT_THROW(comm::adjacency_topology({{5}, {0}}), InputError);     // out of range
}

TEST(CommTopology, AdjacencyTextListsEachReceiversNeighboursInSlotOrder) {
  const auto t = comm::parse_adjacency(" 2 ;0, 2;", 3, "comm_adjacency");
  EXPECT_EQ(t.slots, 2);
  EXPECT_EQ(t.senders, (std::vector<int32_t>{2, -1, 0, 2, -1, -1}));
  auto error_of = [](const std::string& text) {
    try {
      comm::parse_adjacency(text, 3, "comm_adjacency");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("1; 0").find("gives 2 neighbour lists"), std::string::npos) << error_of("1; 0");
  EXPECT_NE(error_of("1; x; 1").find("agent 1's list has 'x'"), std::string::npos) << error_of("1; x; 1");
  EXPECT_NE(error_of("1; 0,,2; 1").find("comm_adjacency=\"1; 0,,2; 1\""), std::string::npos);
  EXPECT_NE(error_of("1; 1; 0").find("the receiver itself"), std::string::npos) << error_of("1; 1; 0");
  EXPECT_NE(error_of("3; 0; 1").find("not an agent index"), std::string::npos) << error_of("3; 0; 1");
}

TEST(CommTopology, HopDistancesAreTheShortestPathsOnTheGraphEitherWay) {
  // A chain of 4 with one hop: |i - j|; with two hops a vehicle reaches two ahead in one.
  const auto chain = comm::hop_distances(comm::chain_topology(4, 1));
  EXPECT_EQ(chain, (std::vector<int>{0, 1, 2, 3, 1, 0, 1, 2, 2, 1, 0, 1, 3, 2, 1, 0}));
  const auto wide = comm::hop_distances(comm::chain_topology(5, 2));
  EXPECT_EQ(wide[0 * 5 + 2], 1);
  EXPECT_EQ(wide[0 * 5 + 3], 2);
  EXPECT_EQ(wide[0 * 5 + 4], 2);
  // A 2x3 grid, 0 1 2 / 3 4 5: corner to corner is 3 hops, not the index difference 5.
  const auto grid = comm::hop_distances(
      comm::parse_adjacency("1,3; 0,2,4; 1,5; 0,4; 1,3,5; 2,4", 6, "comm_adjacency"));
  EXPECT_EQ(grid[0 * 6 + 5], 3);
  EXPECT_EQ(grid[2 * 6 + 3], 3);
  EXPECT_EQ(grid[1 * 6 + 3], 2);
  // A star whose leaves hear the hub only, the hub no one: edges count both ways.
  const auto star = comm::hop_distances(comm::parse_adjacency("; 0; 0; 0", 4, "comm_adjacency"));
  EXPECT_EQ(star[0 * 4 + 3], 1);
  EXPECT_EQ(star[1 * 4 + 2], 2);
  // Two agents no path joins.
  const auto apart = comm::hop_distances(comm::parse_adjacency("1; 0; ", 3, "comm_adjacency"));
  EXPECT_EQ(apart[0 * 3 + 2], comm::kUnreachable);
  EXPECT_EQ(apart[2 * 3 + 2], 0);
}

TEST(CommTopology, RangeLimitedNeighboursAreTheNearestWithinRange) {
  const float positions[] = {0, 0, 0.3f, 0, -0.1f, 0, 5, 5};
  std::vector<int32_t> senders(4 * 2);
  std::vector<std::pair<double, int>> scratch;
  comm::range_limited_senders(positions, 4, 2, 1.0, 2, senders.data(), scratch);
  EXPECT_EQ(senders, (std::vector<int32_t>{2, 1, 0, 2, 0, 1, -1, -1}));
}

// Two agents hearing each other, messages of `d` zeros: what arrives is the noise itself.
std::vector<double> noise_samples(const ChannelConfig& config, int d, int rounds) {
  Channel channel(config, 2, d);
  channel.reset(17);
  const auto topology = comm::all_to_all_topology(2);
  std::vector<float> sent(2 * d, 0.0f), received(2 * d);
  std::vector<uint8_t> mask(2);
  std::vector<double> samples;
  for (int r = 0; r < rounds; ++r) {
    channel.transmit(sent.data(), topology.senders.data(), 1, received.data(), mask.data());
    samples.insert(samples.end(), received.begin(), received.end());
  }
  return samples;
}

TEST(CommChannel, LaplaceNoiseHasMeanAbsoluteDeviationBAndDifferentialPrivacyDerivesB) {
  ChannelConfig config;
  config.noise = ChannelConfig::Noise::kLaplace;
  config.scale = 1.5;
  const auto samples = noise_samples(config, 4, 25000);  // 200,000 draws
  double mean = 0, mad = 0;
  for (double x : samples) {
    mean += x / samples.size();
    mad += std::fabs(x) / samples.size();
  }
  // The MAD of Laplace(b) is b with standard deviation b / sqrt(N) over N draws: 5 sigma.
  EXPECT_NEAR(mad, 1.5, 5 * 1.5 / std::sqrt(samples.size()));
  EXPECT_NEAR(mean, 0.0, 5 * std::sqrt(2.0) * 1.5 / std::sqrt(samples.size()));

  ChannelConfig dp;
  dp.noise = ChannelConfig::Noise::kLaplace;
  dp.epsilon = 0.5;
  dp.clip = 2.0;
  const Channel channel(dp, 3, 5);
  EXPECT_DOUBLE_EQ(channel.laplace_scale(), 2 * 2.0 * 5 / 0.5);
  EXPECT_DOUBLE_EQ(channel.epsilon_per_release(), 0.5);
}

TEST(CommChannel, GaussianNoiseHasTheConfiguredStandardDeviation) {
  ChannelConfig config;
  config.noise = ChannelConfig::Noise::kGaussian;
  config.scale = 0.7;
  const auto samples = noise_samples(config, 4, 25000);
  double var = 0;
  for (double x : samples) var += x * x / samples.size();
  EXPECT_NEAR(std::sqrt(var), 0.7, 0.01);
}

TEST(CommChannel, ClippingBoundsEveryElementAndEpsilonComposesOverReleases) {
  ChannelConfig config;
  config.noise = ChannelConfig::Noise::kLaplace;
  config.scale = 1e-9;  // practically no noise, so the clip shows
  config.clip = 1.0;
  Channel channel(config, 3, 2);
  channel.reset(1);
  const auto topology = comm::chain_topology(3, 1);
  const float sent[] = {5, -5, 0.5f, 0.25f, -3, 2};
  std::vector<float> received(3 * 2 * 2);
  std::vector<uint8_t> mask(6);
  for (int r = 0; r < 4; ++r) channel.transmit(sent, topology.senders.data(), 2, received.data(), mask.data());
  EXPECT_NEAR(received[0], 0.5, 1e-6);   // agent 0 hears agent 1
  EXPECT_NEAR(received[2], 0.0, 1e-6);   // its empty slot: zeros, masked out
  EXPECT_EQ(mask[1], 0);
  EXPECT_NEAR(received[4], 1.0, 1e-6);   // agent 1 hears agent 0's 5, clipped
  EXPECT_NEAR(received[5], -1.0, 1e-6);
  // Agent 1 has two neighbours, so 4 rounds release its data 8 times; agents 0 and 2 four times.
  EXPECT_EQ(channel.releases(1), 8);
  EXPECT_EQ(channel.releases(0), 4);
  EXPECT_DOUBLE_EQ(channel.epsilon_spent(1), 8 * channel.epsilon_per_release());
  EXPECT_DOUBLE_EQ(channel.epsilon_per_release(), 2 * 1.0 * 2 / 1e-9);

  ChannelConfig plain;
  EXPECT_TRUE(std::isinf(Channel(plain, 2, 1).epsilon_per_release()));  // nothing private about clean copies
}

TEST(CommChannel, DelayDeliversWhatWasSentKStepsAgoAndZerosBefore) {
  ChannelConfig config;
  config.delay = 3;
  Channel channel(config, 2, 1);
  channel.reset(0);
  const auto topology = comm::all_to_all_topology(2);
  std::vector<float> received(2);
  std::vector<uint8_t> mask(2);
  for (int t = 0; t < 10; ++t) {
    const float sent[] = {static_cast<float>(t + 1), static_cast<float>(-(t + 1))};
    channel.transmit(sent, topology.senders.data(), 1, received.data(), mask.data());
    const float expected = t < 3 ? 0.0f : static_cast<float>(t - 2);
    EXPECT_EQ(received[1], expected) << t;  // agent 1 hears agent 0
    EXPECT_EQ(received[0], -expected) << t;
  }
  channel.reset(0);  // a new episode empties the links
  const float sent[] = {9, 9};
  channel.transmit(sent, topology.senders.data(), 1, received.data(), mask.data());
  EXPECT_EQ(received[0], 0.0f);
}

TEST(CommChannel, LostCopiesAreReplacedByTheLastReceivedOrByZerosAtTheConfiguredRate) {
  for (bool zeros : {false, true}) {
    ChannelConfig config;
    config.drop = 0.25;
    config.drop_to_zeros = zeros;
    Channel channel(config, 2, 1);
    channel.reset(3);
    const auto topology = comm::all_to_all_topology(2);
    std::vector<float> received(2);
    std::vector<uint8_t> mask(2);
    float last = 0;
    int lost = 0;
    const int rounds = 40000;
    for (int t = 1; t <= rounds; ++t) {
      const float sent[] = {static_cast<float>(t), 0};
      channel.transmit(sent, topology.senders.data(), 1, received.data(), mask.data());
      if (received[1] != static_cast<float>(t)) {
        ++lost;
        EXPECT_EQ(received[1], zeros ? 0.0f : last) << t;
      } else {
        last = received[1];
      }
    }
    // Binomial(40000, 0.25): standard deviation about 87 losses.
    EXPECT_NEAR(lost, rounds / 4, 5 * 87) << (zeros ? "zeros" : "last");
  }
}

TEST(CommChannel, BadConfigurationsNameTheParameter) {
  ChannelConfig c;
  c.noise = ChannelConfig::Noise::kLaplace;
  EXPECT_THROW(Channel(c, 2, 1), InputError);  // no scale
  c.epsilon = 1;
  EXPECT_THROW(Channel(c, 2, 1), InputError);  // epsilon without a clip bound
  c.noise = ChannelConfig::Noise::kGaussian;
  c.clip = 1;
  EXPECT_THROW(Channel(c, 2, 1), InputError);  // epsilon is Laplace's
}

// Observation sharing around real envs.
TEST(CommSharedObservations, EachAgentSeesItsOwnObservationCleanThenItsNeighboursNoisedThenTheMask) {
  const EnvFactory clean("cacc/catchup", {{"n_vehicle", "4"}});
  const EnvFactory shared("cacc/catchup", {{"n_vehicle", "4"},
                                           {"comm_topology", "chain"},
                                           {"comm_noise", "laplace"},
                                           {"comm_noise_scale", "4"}});
  ASSERT_EQ(shared.spec().groups[0].obs_shape, (std::vector<int64_t>{5 * 3 + 2}));
  const auto a = clean.make(), b = shared.make();
  EnvOutputs out_a(clean.spec()), out_b(shared.spec());
  EnvActions actions(clean.spec());
  a->reset(9, out_a.slot);
  b->reset(9, out_b.slot);
  double noise = 0;
  for (int t = 0; t < 50; ++t) {
    actions.discrete[0] = {3, 1, 2, 3};
    a->step(actions.slot, out_a.slot);
    b->step(actions.slot, out_b.slot);
    for (int i = 0; i < 4; ++i) {
      const float* own = out_a.groups[0].obs.data() + i * 5;
      const float* seen = out_b.groups[0].obs.data() + i * 17;
      for (int k = 0; k < 5; ++k) ASSERT_EQ(seen[k], own[k]) << "own observation is never noised";
      // Neighbours fill the slots in ascending order: slot 0 is vehicle i-1 (vehicle 1 for
      // vehicle 0), and the end vehicles' second slot is empty.
      const int first = i > 0 ? i - 1 : 1;
      for (int k = 0; k < 5; ++k) noise += std::fabs(seen[5 + k] - out_a.groups[0].obs[first * 5 + k]);
      EXPECT_EQ(seen[15], 1.0f);
      EXPECT_EQ(seen[16], i > 0 && i < 3 ? 1.0f : 0.0f);
      if (i == 0 || i == 3) {
        for (int k = 0; k < 5; ++k) EXPECT_EQ(seen[10 + k], 0.0f);
      }
      ASSERT_EQ(out_b.groups[0].reward[i], out_a.groups[0].reward[i]);
    }
    ASSERT_EQ(out_b.state, out_a.state) << "the global state stays clean";
  }
  EXPECT_NEAR(noise / (50 * 4 * 5), 4.0, 0.6);  // mean absolute deviation b, over 1000 draws
}

TEST(CommSharedObservations, PrivateChannelsReportEpsilonPerReleaseAndPerEpisode) {
  const EnvFactory factory("cacc/catchup", {{"n_vehicle", "3"},
                                            {"comm_topology", "chain"},
                                            {"comm_noise", "laplace"},
                                            {"comm_epsilon", "0.5"},
                                            {"comm_clip", "2"}});
  const auto& spec = factory.spec();
  const int release = spec.metric_index("comm_epsilon_release");
  const int episode = spec.metric_index("comm_epsilon_episode");
  ASSERT_GE(release, 0);
  const auto env = factory.make();
  EnvOutputs out(spec);
  EnvActions actions(spec);
  env->reset(2, out.slot);
  actions.discrete[0] = {3, 3, 3};
  for (int t = 0; t < 10; ++t) env->step(actions.slot, out.slot);
  EXPECT_DOUBLE_EQ(out.metrics[release], 0.5);
  // The middle vehicle's data goes to two neighbours each round: the reset's round plus 10 steps.
  EXPECT_DOUBLE_EQ(out.metrics[episode], 0.5 * 2 * 11);
}

TEST(CommSharedObservations, AnExplicitGraphFromParametersFillsTheSlotsAsListed) {
  // Vehicle 0 hears 3 then 1, vehicle 1 hears nobody, vehicle 2 hears 0, vehicle 3 hears 2.
  const EnvFactory clean("cacc/catchup", {{"n_vehicle", "4"}});
  const EnvFactory shared("cacc/catchup",
                          {{"n_vehicle", "4"}, {"comm_topology", "adjacency"}, {"comm_adjacency", "3,1;;0;2"}});
  ASSERT_EQ(shared.spec().groups[0].obs_shape, (std::vector<int64_t>{5 * 3 + 2}));
  const auto a = clean.make(), b = shared.make();
  EnvOutputs out_a(clean.spec()), out_b(shared.spec());
  a->reset(4, out_a.slot);
  b->reset(4, out_b.slot);
  const std::vector<std::vector<int>> hears = {{3, 1}, {}, {0}, {2}};
  for (int i = 0; i < 4; ++i) {
    const float* seen = out_b.groups[0].obs.data() + i * 17;
    for (int slot = 0; slot < 2; ++slot) {
      const bool filled = slot < static_cast<int>(hears[i].size());
      EXPECT_EQ(seen[15 + slot], filled ? 1.0f : 0.0f) << "vehicle " << i << " slot " << slot;
      for (int k = 0; k < 5; ++k) {
        EXPECT_EQ(seen[5 * (1 + slot) + k], filled ? out_a.groups[0].obs[hears[i][slot] * 5 + k] : 0.0f);
      }
    }
  }
}

TEST(CommSharedObservations, ConfigurationsThatDoNotFitTheEnvAreRejected) {
  EXPECT_THROW(EnvFactory("cacc/catchup", {{"n_vehicle", "4"}, {"comm_topology", "adjacency"}, {"comm_adjacency", "1;0"}}),
               InputError);  // two lists for four vehicles
  EXPECT_THROW(EnvFactory("cacc/catchup", {{"comm_topology", "chain"}, {"comm_adjacency", "1;0"}}),
               InputError);  // a graph the topology would ignore
  EXPECT_THROW(EnvFactory("cacc/catchup", {{"comm_topology", "range"}}), InputError);  // no positions
  EXPECT_THROW(EnvFactory("mpe/simple_tag", {{"comm_topology", "all"}}), InputError);   // mixed sizes
  EXPECT_THROW(EnvFactory("cacc/catchup", {{"comm_topology", "ring"}}), InputError);
  const EnvFactory range("mpe/simple_spread", {{"comm_topology", "range"}, {"comm_range", "0.8"}, {"comm_slots", "1"}});
  EXPECT_EQ(range.spec().groups[0].obs_shape[0], 18 * 2 + 1);
}

}  // namespace
}  // namespace covey::testing
