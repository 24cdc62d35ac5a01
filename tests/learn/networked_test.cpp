// The networked family: the tensor channel (the float channel's twin, differentiable, replayable),
// the stacked LSTM, spatial discounting, the consensus step, and whole runs (every algorithm
// trains, resumes exactly, evaluates on listed seeds; bad setups are clear errors).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "covey/policy/networked_model.h"
#include "covey/algos/networked/networked.h"
#include "covey/comm/channel.h"
#include "covey/comm/topology.h"
#include "covey/core/error.h"
#include "covey/eval/evaluate.h"
#include "covey/nn/lstm.h"
#include "covey/nn/tensor_channel.h"
#include "covey/train/checkpoint.h"
#include "covey/policy/policy.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

namespace fs = std::filesystem;
using comm::ChannelConfig;

// Sends a fixed sequence through the float channel and the tensor channel with one seed: they
// must deliver the same values, step by step.
void expect_twins(const ChannelConfig& config) {
  const int agents = 4, size = 3, steps = 40;
  const auto topology = comm::chain_topology(agents, 1);
  comm::Channel floats(config, agents, size);
  nn::TensorChannel tensors(config, topology, 1, size, torch::kCPU);
  floats.reset(77);
  tensors.restart(0, 77);
  std::vector<float> received(static_cast<size_t>(agents * topology.slots * size));
  std::vector<uint8_t> mask(static_cast<size_t>(agents * topology.slots));
  for (int t = 0; t < steps; ++t) {
    auto sent = torch::arange(agents * size, torch::kFloat32).reshape({1, agents, size}) * 0.37 - 2.0 + t * 0.11;
    floats.transmit(sent.data_ptr<float>(), topology.senders.data(), topology.slots, received.data(), mask.data());
    auto out = tensors.transmit(sent, tensors.draw()).contiguous();
    for (size_t e = 0; e < received.size(); ++e) {
      ASSERT_NEAR(out.data_ptr<float>()[e], received[e], 1e-5) << "step " << t << " element " << e;
    }
  }
}

TEST(TensorChannel, DeliversWhatTheFloatChannelDeliversForTheSameSeed) {
  ChannelConfig clean;
  expect_twins(clean);
  ChannelConfig noisy;
  noisy.noise = ChannelConfig::Noise::kLaplace;
  noisy.scale = 0.7;
  noisy.clip = 1.5;
  expect_twins(noisy);
  ChannelConfig late;
  late.noise = ChannelConfig::Noise::kGaussian;
  late.scale = 0.3;
  late.delay = 3;
  late.drop = 0.3;
  expect_twins(late);
  late.drop_to_zeros = true;
  expect_twins(late);
}

TEST(TensorChannel, GradientsFlowThroughDelayAndReplayReproducesActing) {
  ChannelConfig config;
  config.noise = ChannelConfig::Noise::kLaplace;
  config.scale = 1.0;
  config.delay = 2;
  config.drop = 0.25;
  const auto topology = comm::chain_topology(3, 1);
  nn::TensorChannel acting(config, topology, 2, 4, torch::kCPU);
  acting.restart(0, 5);
  acting.restart(1, 6);
  const auto start = acting.state();
  std::vector<nn::ChannelDraw> draws;
  std::vector<torch::Tensor> sent, seen;
  for (int t = 0; t < 12; ++t) {
    sent.push_back(torch::randn({2, 3, 4}).requires_grad_(true));
    draws.push_back(acting.draw());
    seen.push_back(acting.transmit(sent.back(), draws.back()).detach());
  }
  // Replaying the recorded draws from the starting state gives what acting received.
  nn::TensorChannel replay(config, topology, 2, 4, torch::kCPU);
  replay.set_state(start);
  torch::Tensor last;
  for (int t = 0; t < 12; ++t) {
    last = replay.transmit(sent[t], draws[t]);
    EXPECT_TRUE(torch::equal(last, seen[t])) << "step " << t;
  }
  // What arrives at step 11 was sent at step 9 (delay 2) where it was kept: its gradient is 1 on
  // the sender's elements and nothing reaches the other steps' messages through a kept copy.
  last.sum().backward();
  auto kept = draws[11].kept;  // [B, A, K, 1]
  ASSERT_TRUE(sent[9].grad().defined());
  // Agent 1 receives from 0 and 2; agent 0 from 1; agent 2 from 1: agent 1's message reaches two
  // receivers, so its gradient counts the slots that kept it.
  const float to_agent1 = kept[0][0][0][0].item<float>() + kept[0][2][0][0].item<float>();
  EXPECT_FLOAT_EQ(sent[9].grad()[0][1][0].item<float>(), to_agent1);
  EXPECT_FLOAT_EQ(sent[9].grad()[0][0][2].item<float>(), kept[0][1][0][0].item<float>());
}

TEST(StackedLstm, EachCopyFollowsTheReferenceGateOrder) {
  torch::manual_seed(3);
  nn::StackedLstm lstm(2, 3, 4, 1.0);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : lstm->parameters()) p.uniform_(-0.5, 0.5);
  }
  auto x = torch::randn({2, 5, 3}), h = torch::randn({2, 5, 4}), c = torch::randn({2, 5, 4});
  auto [h1, c1] = lstm->forward(x, h, c);
  auto p = lstm->lstm_parameters();  // wx [2, 3, 16], wh [2, 4, 16], b [2, 1, 16]
  for (int64_t k = 0; k < 2; ++k) {
    auto z = x[k].matmul(p[0][k]) + h[k].matmul(p[1][k]) + p[2][k];
    auto i = torch::sigmoid(z.slice(1, 0, 4)), f = torch::sigmoid(z.slice(1, 4, 8));
    auto o = torch::sigmoid(z.slice(1, 8, 12)), u = torch::tanh(z.slice(1, 12, 16));
    auto c_ref = f * c[k] + i * u;
    EXPECT_TRUE(torch::allclose(c1[k], c_ref, 1e-5, 1e-6));
    EXPECT_TRUE(torch::allclose(h1[k], o * torch::tanh(c_ref), 1e-5, 1e-6));
  }
}

TEST(Networked, SpatialDiscountWeighsNeighboursByAlphaToTheirHopDistance) {
  // Rewards of a 4-vehicle chain; alpha 0.5: vehicle 1 gets r1 + 0.5 (r0 + r2) + 0.25 r3.
  const auto chain = comm::chain_topology(4, 1);
  auto r = torch::tensor({1.0f, 10.0f, 100.0f, 1000.0f}).reshape({1, 4});
  auto discounted = torch::matmul(r, algos::spatial_discount_matrix(chain, 0.5));
  EXPECT_FLOAT_EQ(discounted[0][0].item<float>(), 1 + 5 + 25 + 125);
  EXPECT_FLOAT_EQ(discounted[0][1].item<float>(), 10 + 0.5f * 101 + 250);
  EXPECT_FLOAT_EQ(discounted[0][3].item<float>(), 1000 + 50 + 2.5f + 0.125f);
  // alpha 1: everyone learns the global reward; alpha 0: its own.
  EXPECT_TRUE(torch::allclose(torch::matmul(r, algos::spatial_discount_matrix(chain, 1.0)), torch::full({1, 4}, 1111.0f)));
  EXPECT_TRUE(torch::allclose(torch::matmul(r, algos::spatial_discount_matrix(chain, 0.0)), r));
}

TEST(Networked, OnAChainTheSpatialDiscountIsAlphaToTheIndexDistanceBitForBit) {
  // The matrix the family used before it measured hops on the graph: alpha^|i - j|.
  for (double alpha : {0.5, 0.8, 0.9}) {
    auto old = torch::empty({8, 8});
    for (int64_t j = 0; j < 8; ++j) {
      for (int64_t i = 0; i < 8; ++i) old[j][i] = std::pow(alpha, static_cast<double>(std::llabs(i - j)));
    }
    EXPECT_TRUE(torch::equal(algos::spatial_discount_matrix(comm::chain_topology(8, 1), alpha), old)) << alpha;
  }
}

TEST(Networked, OnAGridOrStarTheSpatialDiscountCountsHopsNotIndices) {
  // A 2x3 grid 0 1 2 / 3 4 5 and alpha 0.5: agent 0 is one hop from 1 and 3, two from 2 and 4,
  // three from 5 (index distance 5).
  const auto grid = comm::parse_adjacency("1,3; 0,2,4; 1,5; 0,4; 1,3,5; 2,4", 6, "comm_adjacency");
  auto w = algos::spatial_discount_matrix(grid, 0.5);
  const std::vector<float> from_agent_0 = {1, 0.5f, 0.25f, 0.5f, 0.25f, 0.125f};
  for (int64_t i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(w[0][i].item<float>(), from_agent_0[i]) << i;
  // A star around agent 0: every leaf is two hops from every other.
  auto star = algos::spatial_discount_matrix(comm::parse_adjacency("1,2,3; 0; 0; 0", 4, "comm_adjacency"), 0.5);
  EXPECT_FLOAT_EQ(star[1][3].item<float>(), 0.25f);
  EXPECT_FLOAT_EQ(star[0][3].item<float>(), 0.5f);
  // Agents no path joins share nothing, except the global reward of alpha 1.
  const auto apart = comm::parse_adjacency("1; 0; ", 3, "comm_adjacency");
  EXPECT_FLOAT_EQ(algos::spatial_discount_matrix(apart, 0.5)[0][2].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(algos::spatial_discount_matrix(apart, 1.0)[0][2].item<float>(), 1.0f);
}

TEST(Networked, ConsensusAveragesEachAgentWithItsNeighboursAtOnce) {
  // Chain of 3: w0 <- (w0 + w1) / 2, w1 <- (w0 + w1 + w2) / 3, w2 <- (w1 + w2) / 2, all from the
  // weights before the step (Jacobi, the TensorFlow version's simultaneous assigns).
  const auto topology = comm::chain_topology(3, 1);
  nn::TensorChannel clean(ChannelConfig{}, topology, 1, 2, torch::kCPU);
  auto w = torch::tensor({0.0f, 3.0f, 6.0f, 9.0f, 12.0f, 15.0f}).reshape({3, 2});
  auto received = clean.transmit(w.unsqueeze(0), clean.draw())[0];
  auto averaged = algos::consensus_average(w, received, clean.slot_mask().squeeze(-1));
  auto expected = torch::tensor({3.0f, 6.0f, 6.0f, 9.0f, 9.0f, 12.0f}).reshape({3, 2});
  EXPECT_TRUE(torch::allclose(averaged, expected)) << averaged;
}

const char* kPlatoon = R"(
name = "networked"
seed = 4
algo = "net_ia2c"
[env]
name = "cacc/catchup"
num_envs = 2
[env.params]
n_vehicle = 4
train_reward = true
comm_topology = "chain"
[env.eval_params]
train_reward = false
reference_seeding = true
[model]
hidden = 16
fc = 16
[train]
total_env_steps = 1200
log_every = 120
eval_every = 600
eval_episodes = 3
eval_num_envs = 3
eval_seeds_from = 2000
eval_seeds_step = 10
checkpoint_every = 600
final_eval_episodes = 4
torch_threads = 1
)";

std::string csv_without_timing(const std::string& path) {
  std::stringstream in(read_text(path)), out;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (int col = 0; std::getline(cells, cell, ','); ++col) {
      if (col < 3 || col > 5) out << cell << ",";  // wall_s, eval_wall_s, steps_per_s vary
    }
    out << "\n";
  }
  return out.str();
}

// Loads a checkpoint's team networks into a model of the same options.
policy::NetworkedModel load_model(const std::string& checkpoint, const policy::NetworkedModelOptions& o) {
  torch::serialize::InputArchive archive, model;
  train::read_archive(checkpoint + "/learner.pt", archive);
  archive.read("model/vehicle", model);
  policy::NetworkedModel m(o);
  m->load(model);
  return m;
}

// The options of kPlatoon's team (4 vehicles, chain observations, 16 units).
policy::NetworkedModelOptions platoon_team(policy::NetVariant variant) {
  policy::NetworkedModelOptions o;
  o.variant = variant;
  o.agents = 4;
  o.slots = 2;
  o.obs_size = 5 + 2 * 5 + 2;
  o.actions = 4;
  o.fc = 16;
  o.hidden = 16;
  return o;
}

// With lr = 0 the update changes nothing, so after one update every weight in the consensus's
// scope is its neighbourhood's mean of the initial weights, and every other weight is as
// initialised.
void expect_consensus_of(const std::string& scope) {
  const std::string dir = temp_dir("consensus");
  train_toml(kPlatoon,
             {"algo=consensusnet", "algo_params.lr=0", "algo_params.consensus_channel=clean",
              "algo_params.consensus_scope=" + scope, "train.total_env_steps=120", "train.eval_every=0",
              "train.final_eval_episodes=0"},
             dir);
  const auto o = platoon_team(policy::NetVariant::kConsensus);
  torch::manual_seed(4);  // the trainer seeds torch with the run's seed before building the model
  policy::NetworkedModel initial(o);
  auto trained = load_model(train::list_checkpoints(dir).back(), o);
  const auto topology = comm::chain_topology(4, 1);
  nn::TensorChannel clean(ChannelConfig{}, topology, 1, 1, torch::kCPU);
  auto before = initial->named_parameters(), after = trained->named_parameters();
  for (const auto& p : before) {
    const auto& a = after[p.key()];
    if (scope == "all" || p.key().rfind("lstm.", 0) == 0) {
      auto flat = p.value().reshape({4, -1});
      auto received = torch::stack({torch::stack({flat[1], torch::zeros_like(flat[0])}),
                                    torch::stack({flat[0], flat[2]}), torch::stack({flat[1], flat[3]}),
                                    torch::stack({flat[2], torch::zeros_like(flat[0])})});
      auto expected = algos::consensus_average(flat, received, clean.slot_mask().squeeze(-1));
      EXPECT_TRUE(torch::allclose(a.reshape({4, -1}), expected, 1e-5, 1e-6)) << scope << ": " << p.key();
      if (!torch::equal(flat, flat[0].expand_as(flat))) {  // agents that differed have moved
        EXPECT_FALSE(torch::allclose(a, p.value())) << scope << ": " << p.key() << " was not averaged";
      }
    } else {
      EXPECT_TRUE(torch::equal(a, p.value())) << scope << ": " << p.key() << " changed";
    }
  }
  fs::remove_all(dir);
}

TEST(Networked, ConsensusNetAveragesExactlyTheLstmWeightsAfterItsUpdate) { expect_consensus_of("lstm"); }

TEST(Networked, ConsensusOfEveryWeightAveragesTheInputLayersAndHeadsToo) { expect_consensus_of("all"); }

TEST(Networked, SharedParametersStayEqualAcrossAgentsWhileTheyLearn) {
  const std::string dir = temp_dir("shared");
  train_toml(kPlatoon,
             {"algo=net_ia2c", "model.share_parameters=true", "train.total_env_steps=480", "train.eval_every=0",
              "train.final_eval_episodes=0"},
             dir);
  const auto o = platoon_team(policy::NetVariant::kIa2c);
  torch::manual_seed(4);
  policy::NetworkedModel initial(o);
  auto trained = load_model(train::list_checkpoints(dir).back(), o);
  auto before = initial->named_parameters();
  bool learned = false;
  for (const auto& p : trained->named_parameters()) {
    const auto& w = p.value();
    EXPECT_TRUE(torch::equal(w, w[0].unsqueeze(0).expand_as(w))) << p.key() << " differs between agents";
    learned = learned || !torch::allclose(w[0], before[p.key()][0]);
  }
  EXPECT_TRUE(learned) << "no weight changed in 4 updates";
  fs::remove_all(dir);
}

class NetworkedResume : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(NetworkedResume, EveryAlgorithmTrainsAndAResumedRunWritesTheSameRows) {
  const std::string whole = temp_dir("net_whole"), parts = temp_dir("net_parts");
  auto first_half = GetParam();
  first_half.push_back("train.total_env_steps=600");
  auto a = train_toml(kPlatoon, GetParam(), whole);
  train_toml(kPlatoon, first_half, parts);
  train::TrainOptions options;
  options.run_dir = parts;
  options.resume = true;
  auto b = train::train(train::load_resume_config(parts, {"train.total_env_steps=1200"}), options);
  EXPECT_EQ(csv_without_timing(whole + "/metrics.csv"), csv_without_timing(parts + "/metrics.csv"));
  // The final evaluation ran the listed reference seeds with the evaluation reward.
  EXPECT_EQ(a.final_eval["episode_seeds"], (nlohmann::json{2000, 2010, 2020, 2030}));
  EXPECT_EQ(a.final_eval["metrics"]["r_bar"], b.final_eval["metrics"]["r_bar"]);
  EXPECT_TRUE(std::isfinite(a.final_eval["metrics"]["r_bar"]["mean"].get<double>()));
  fs::remove_all(whole);
  fs::remove_all(parts);
}

// Every algorithm, over a noisy, delayed, lossy channel (whose state the checkpoint carries).
const std::vector<std::string> kRough = {"env.params.comm_noise=laplace", "env.params.comm_noise_scale=0.5",
                                         "env.params.comm_delay=2", "env.params.comm_drop=0.2"};
std::vector<std::string> with(std::vector<std::string> v, const std::string& algo) {
  v.push_back("algo=" + algo);
  return v;
}
INSTANTIATE_TEST_SUITE_P(Algorithms, NetworkedResume,
                         ::testing::Values(with(kRough, "net_ia2c"), with(kRough, "net_ia2c_fp"),
                                           with(kRough, "consensusnet"), with(kRough, "neurcomm"),
                                           with(kRough, "commnet"), with(kRough, "dial"),
                                           std::vector<std::string>{"algo=consensusnet", "env.params.comm_topology=none",
                                                                    "algo_params.consensus_scope=all"},
                                           std::vector<std::string>{"algo=dial", "env.params.comm_topology=all"},
                                           // An explicit graph: vehicle 0 hears 3 and 1, 1 hears 0, 2 hears 1 and 3, 3 hears 2.
                                           std::vector<std::string>{"algo=neurcomm", "env.params.comm_topology=adjacency",
                                                                    "env.params.comm_adjacency=3,1;0;1,3;2"},
                                           // Every departure option (ValueNorm's statistics are
                                           // checkpointed too).
                                           std::vector<std::string>{"algo=net_ia2c", "algo_params.gae_lambda=0.9",
                                                                    "algo_params.normalize_advantages=true",
                                                                    "algo_params.terminal_value=last_reward",
                                                                    "algo_params.value_norm=true",
                                                                    "model.share_parameters=true",
                                                                    "algo_params.epochs=3", "algo_params.clip=0.2",
                                                                    "env.params.collision_ends_episode=true"}));

// Evaluates a loaded kPlatoon team as its trainer's final evaluation did: the same 4 reference
// seeds, 3 envs, the evaluation reward.
nlohmann::json evaluate_as_the_trainer(const policy::Policy& policy) {
  std::map<std::string, std::string> params = policy.env_params();
  params["train_reward"] = "false";
  params["reference_seeding"] = "true";
  eval::EvalOptions o;
  o.episodes = 4;
  o.num_envs = 3;  // as the trainer: with another count, batched-product rounding can flip a rare argmax
  o.episode_seeds = {2000, 2010, 2020, 2030};
  const EnvFactory factory(policy.env_name(), params);
  return eval::eval_report(factory.spec(), eval::evaluate(factory, policy.actors(), o), o);
}

TEST(Networked, ALoadedTeamReproducesTheTrainersEvaluationAndReportsItsActions) {
  const std::string dir = temp_dir("net_policy");
  auto summary = train_toml(kPlatoon, {"algo=neurcomm", "train.eval_every=0"}, dir);
  const auto policy = policy::Policy::load(dir);
  ASSERT_TRUE(policy.learned(0));
  EXPECT_THROW(policy.act(0, torch::zeros({1, 4, 17})), InputError);
  auto report = evaluate_as_the_trainer(policy);
  EXPECT_EQ(report["metrics"]["r_bar"], summary.final_eval["metrics"]["r_bar"]);
  double total = 0;
  for (double f : report["action_histogram"]["vehicle"]) total += f;
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(report["action_histogram"], summary.final_eval["action_histogram"]);
  fs::remove_all(dir);
}

TEST(Networked, DialWithoutItsOwnActionInputIgnoresItsPreviousGreedyAction) {
  // One step of the LSTM core from the same inputs but two own fingerprints whose argmaxes
  // differ: the reference's input (the one-hot of that argmax) tells them apart; without it the
  // step does not depend on the fingerprint at all.
  auto step_difference = [](bool own_action_input) {
    torch::manual_seed(3);
    auto o = platoon_team(policy::NetVariant::kDial);
    o.own_action_input = own_action_input;
    policy::NetworkedModel model(o);
    EXPECT_EQ(model->uses_own_fingerprint(), own_action_input);
    const auto obs = torch::randn({1, o.agents, o.obs_size});
    const auto messages = torch::rand({1, o.agents, o.slots, model->message_size()});
    const auto mask = torch::ones({o.agents, o.slots, 1});
    const auto h = torch::randn({1, o.agents, o.hidden}), c = torch::randn({1, o.agents, o.hidden});
    const auto first = torch::tensor({0.7f, 0.1f, 0.1f, 0.1f}).expand({1, o.agents, 4});
    const auto second = torch::tensor({0.1f, 0.1f, 0.1f, 0.7f}).expand({1, o.agents, 4});
    torch::NoGradGuard no_grad;
    auto a = model->core(obs, {}, first, messages, mask, h, c).first;
    auto b = model->core(obs, {}, second, messages, mask, h, c).first;
    return (a - b).abs().max().item<double>();
  };
  EXPECT_GT(step_difference(true), 1e-4) << "the reference's DIAL ignored its own previous action";
  EXPECT_EQ(step_difference(false), 0.0) << "own_action_input = false still read the fingerprint";
}

TEST(Networked, ALoadedDialTeamKeepsItsInputsAndReproducesTheTrainersEvaluation) {
  // The checkpoint records own_action_input: a team trained without the input is evaluated
  // without it (with it, the loaded networks would see a one-hot they never trained on).
  const std::string dir = temp_dir("net_dial_policy");
  auto summary = train_toml(kPlatoon, {"algo=dial", "algo_params.own_action_input=false", "train.eval_every=0"}, dir);
  auto report = evaluate_as_the_trainer(policy::Policy::load(dir));
  EXPECT_EQ(report["metrics"]["r_bar"], summary.final_eval["metrics"]["r_bar"]);
  EXPECT_EQ(report["action_histogram"], summary.final_eval["action_histogram"]);
  fs::remove_all(dir);
}

TEST(Networked, ATeamActorFedTheEnvsObservationsPlaysTheEvaluationsEpisodes) {
  // Deployment: the loaded team acting on raw observations, three envs stepped by hand, scores what
  // covey eval scores over three envs on the same seeds (an episode's channels follow its number).
  const std::string dir = temp_dir("net_actor");
  train_toml(kPlatoon, {"algo=dial", "env.params.comm_noise=laplace", "env.params.comm_noise_scale=0.5",
                        "env.params.comm_delay=1", "train.eval_every=0", "train.final_eval_episodes=0"},
             dir);
  const auto policy = policy::Policy::load(dir);
  ASSERT_TRUE(policy.networked(0));
  std::map<std::string, std::string> params = policy.env_params();
  params["train_reward"] = "false";
  params["reference_seeding"] = "true";
  const EnvFactory factory(policy.env_name(), params);
  const std::vector<uint64_t> seeds = {2000, 2010, 2020};
  eval::EvalOptions o;
  o.episodes = 3;
  o.num_envs = 3;
  o.episode_seeds = seeds;
  auto report = eval::eval_report(factory.spec(), eval::evaluate(factory, policy.actors(), o), o);

  auto actor = policy.team_actor(0, 3, o.seed);
  EXPECT_EQ(actor->agents(), 4);
  std::vector<std::unique_ptr<Env>> envs;
  std::vector<std::unique_ptr<EnvOutputs>> out_of;
  EnvActions actions(factory.spec());
  for (size_t k = 0; k < 3; ++k) {
    envs.push_back(factory.make());
    out_of.push_back(std::make_unique<EnvOutputs>(factory.spec()));
    envs[k]->reset(seeds[k], out_of[k]->slot);
  }
  const int64_t obs_size = actor->obs_size();
  std::vector<double> r_bar(3, std::nan(""));
  for (int step = 0; step < 700 && std::isnan(r_bar[0] + r_bar[1] + r_bar[2]); ++step) {
    auto obs = torch::empty({3, 4, obs_size});
    for (int64_t k = 0; k < 3; ++k) {
      std::memcpy(obs[k].data_ptr<float>(), out_of[k]->groups[0].obs.data(), sizeof(float) * 4 * obs_size);
    }
    auto chosen = actor->act(obs);
    auto ended = torch::zeros({3}, torch::kUInt8);
    for (int64_t k = 0; k < 3; ++k) {
      for (int i = 0; i < 4; ++i) actions.discrete[0][i] = chosen[k][i].item<int64_t>();
      EnvOutputs& out = *out_of[k];
      envs[k]->step(actions.slot, out.slot);
      if (out.episode_end) {
        ended[k] = 1;
        if (std::isnan(r_bar[k])) r_bar[k] = out.metrics[factory.spec().metric_index("r_bar")];
        envs[k]->reset(seeds[k], out.slot);  // goes on; only the first episode counts
      }
    }
    actor->stepped(ended);
  }
  EXPECT_DOUBLE_EQ((r_bar[0] + r_bar[1] + r_bar[2]) / 3, report["metrics"]["r_bar"]["mean"].get<double>());
  // Out of order, or the wrong shape: named errors.
  EXPECT_THROW(actor->stepped(torch::zeros({3})), InputError);
  EXPECT_THROW(actor->act(torch::zeros({2, 4, obs_size})), InputError);
  actor->act(torch::zeros({3, 4, obs_size}));
  EXPECT_THROW(actor->act(torch::zeros({3, 4, obs_size})), InputError);
  EXPECT_THROW(actor->stepped(torch::zeros({2})), InputError);
  EXPECT_THROW(policy::Policy::load(dir).act(0, torch::zeros({1, 4, obs_size})), InputError);
  fs::remove_all(dir);
}

TEST(Networked, AnEvaluationCountsTheEpsilonTheTeamsExchangesSpend) {
  // epsilon 1 per release for every message size; the chain's middle vehicles are heard by two.
  // The env spends 2 per step on shared observations, plus the reset's round; DIAL's messages 2
  // per step; NeurComm's messages and fingerprints 4.
  const std::vector<std::string> fixed = {"env.params.comm_noise=laplace", "env.params.comm_epsilon=1",
                                          "env.params.comm_clip=2", "train.eval_every=0"};
  for (const auto& [algo, per_step] : std::vector<std::pair<std::string, double>>{{"dial", 2}, {"neurcomm", 4}}) {
    auto overrides = fixed;
    overrides.push_back("algo=" + algo);
    auto summary = train_toml(kPlatoon, overrides);
    const auto& m = summary.final_eval["metrics"];
    ASSERT_TRUE(m.contains("team_epsilon_episode")) << algo;
    const double env_epsilon = m["comm_epsilon_episode"]["mean"].get<double>();
    EXPECT_NEAR(m["team_epsilon_episode"]["mean"].get<double>(), per_step / 2 * (env_epsilon - 2), 1e-9) << algo;
    EXPECT_GT(env_epsilon, 2.0);
  }
  // Without privacy (no clip bound) there is nothing to count.
  auto open = train_toml(kPlatoon, {"algo=dial", "env.params.comm_noise=laplace", "env.params.comm_noise_scale=1",
                                    "train.eval_every=0"});
  EXPECT_FALSE(open.final_eval["metrics"].contains("team_epsilon_episode"));
}

TEST(Networked, SetupsThatDoNotFitAreInputErrorsNamingTheProblem) {
  auto message = [](const std::vector<std::string>& overrides) {
    try {
      train_toml(kPlatoon, overrides);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  try {
    train_toml("algo = \"dial\"\n[env]\nname = \"mpe/simple_tag\"\n[train]\ntotal_env_steps = 100\n");
    ADD_FAILURE() << "simple_tag's two groups were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("one learning group"), std::string::npos) << e.what();
  }
  try {  // one group, but of Box actions
    train_toml("algo = \"net_ia2c\"\n[env]\nname = \"mpe/simple_spread\"\nparams = { continuous_actions = true }\n"
               "[train]\ntotal_env_steps = 100\n");
    ADD_FAILURE() << "Box actions were accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("of Discrete agents"), std::string::npos) << what;
    EXPECT_NE(what.find("mpe/simple_spread"), std::string::npos) << what;
    EXPECT_NE(what.find("Box("), std::string::npos) << what;
  }
  EXPECT_NE(message({"env.params.comm_topology=range"}).find("comm_topology"), std::string::npos);
  EXPECT_NE(message({"env.eval_params.n_vehicle=8"}).find("eval_params"), std::string::npos);
  EXPECT_NE(message({"algo_params.spatial_discount=1.5"}).find("spatial_discount"), std::string::npos);
}

}  // namespace
}  // namespace covey::testing
