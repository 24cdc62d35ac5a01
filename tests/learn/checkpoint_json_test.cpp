// The JSON around a checkpoint's networks, as its readers validate it before LibTorch reads a byte:
// state.json's loop counters (covey/train/loop_state.h), policy.json's model entries
// (covey/nn/model_options.h, covey/policy/networked_options.h) and groups
// (covey/policy/policy_manifest.h), and an exported policy file's sizes (covey/policy/policy_file.h).
// Valid entries read back what was written; a damaged one is an InputError naming its field, never
// a hang, an overflow or a network of terabytes.
#include <cstdint>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/nn/model_options.h"
#include "covey/policy/networked_options.h"
#include "covey/policy/policy_file.h"
#include "covey/policy/policy_manifest.h"
#include "covey/train/loop_state.h"
#include "tests/test_support.h"

namespace covey::testing {
namespace {

TEST(CheckpointJson, LoopCountersRoundTripAndRefuseNegativeOrHugeCounters) {
  train::LoopState state = train::LoopState::starting(50, 100, 1000);
  state.updates = 7;
  state.stat_sums = {{"entropy", 1.5}};
  state.stat_count = 3;
  state.best_steps = 600;
  state.best_score = -12.5;
  train::LoopState back;
  back.from_json(state.to_json(), "counters");
  EXPECT_EQ(back.to_json(), state.to_json());

  // A next_log of -9e18 made the interval arithmetic step 9e18 / every times (a hang).
  nlohmann::json bad = state.to_json();
  bad["next_log"] = -9'000'000'000'000'000'000LL;
  EXPECT_NE(input_error_of([&] { train::LoopState().from_json(bad, "state.json.counters"); })
                .find("state.json.counters.next_log"),
            std::string::npos);
  bad = state.to_json();
  bad["train_seconds"] = -1.0;
  EXPECT_NE(input_error_of([&] { train::LoopState().from_json(bad, "c"); }).find("c.train_seconds"), std::string::npos);
  bad = state.to_json();
  bad["next_eval"] = -1;  // never evaluates: valid
  EXPECT_EQ(input_error_of([&] { train::LoopState().from_json(bad, "c"); }), "");
  EXPECT_NE(input_error_of([&] { train::LoopState().from_json(nlohmann::json::array(), "c"); }), "");
}

TEST(CheckpointJson, NextBoundaryIsTheFirstMultiplePastTheSteps) {
  EXPECT_EQ(train::next_boundary(100, 50, 100), 100);   // not reached yet
  EXPECT_EQ(train::next_boundary(100, 100, 100), 200);  // reached
  EXPECT_EQ(train::next_boundary(100, 450, 100), 500);  // crossed several: one boundary owed
  EXPECT_EQ(train::next_boundary(0, int64_t{1} << 50, 3), ((int64_t{1} << 50) / 3 + 1) * 3);  // at once, no loop
}

TEST(CheckpointJson, ActorCriticModelEntriesRoundTripAndAreBounded) {
  nn::ActorCriticOptions o;
  o.num_agents = 3;
  o.obs_size = 18;
  o.action_space = Space::box(-1.0f, 1.0f, {5});
  o.recurrent = true;
  const nlohmann::json j = nn::options_to_json(o);
  EXPECT_EQ(nn::options_to_json(nn::options_from_json(j, "model")), j);

  nlohmann::json bad = j;
  bad["hidden"] = int64_t{1} << 40;  // a network of 2^40 units per layer: refused before any allocation
  EXPECT_NE(input_error_of([&] { nn::options_from_json(bad, "groups.agent.model"); }).find("groups.agent.model.hidden"),
            std::string::npos);
  bad = j;
  bad["layers"] = 1000;
  EXPECT_NE(input_error_of([&] { nn::options_from_json(bad, "m"); }).find("m.layers"), std::string::npos);
  bad = j;
  bad["action_space"]["shape"] = {int64_t{1} << 40, int64_t{1} << 40};
  EXPECT_NE(input_error_of([&] { nn::options_from_json(bad, "m"); }).find("m.action_space"), std::string::npos);
  bad = j;
  bad["num_agents"] = nlohmann::json(std::numeric_limits<uint64_t>::max());  // no int64_t holds it
  EXPECT_NE(input_error_of([&] { nn::options_from_json(bad, "m"); }).find("m.num_agents"), std::string::npos);
}

TEST(CheckpointJson, NetworkedModelEntriesRoundTripAndNameTheirField) {
  policy::NetworkedModelOptions o;
  o.variant = policy::NetVariant::kDial;
  o.agents = 8;
  o.slots = 2;
  o.obs_size = 15;
  o.actions = 4;
  const nlohmann::json j = policy::networked_options_to_json(o);
  EXPECT_TRUE(policy::is_networked_model(j));
  EXPECT_FALSE(policy::is_networked_model(nn::options_to_json(nn::ActorCriticOptions{})));
  EXPECT_EQ(policy::networked_options_to_json(policy::networked_options_from_json(j, "model")), j);

  nlohmann::json bad = j;
  bad["networked"] = "qmix";
  EXPECT_NE(input_error_of([&] { policy::networked_options_from_json(bad, "m"); }).find("m.networked"), std::string::npos);
  bad = j;
  bad["fc"] = 0;
  EXPECT_NE(input_error_of([&] { policy::networked_options_from_json(bad, "m"); }).find("m.fc"), std::string::npos);
}

TEST(CheckpointJson, PolicyManifestChecksItsGroupsAndTheirModels) {
  const nlohmann::json model = nn::options_to_json(nn::ActorCriticOptions{});
  nlohmann::json policy = {{"env", "mpe/simple_tag"},
                           {"env_params", {{"num_good", "1"}}},
                           {"env_steps", 400},
                           {"groups",
                            {{{"name", "adversary"}, {"policy", "learn"}, {"model", model}},
                             {{"name", "agent"}, {"policy", "random"}}}}};
  const policy::PolicyManifest m = policy::parse_policy_manifest(policy, "policy.json");
  EXPECT_EQ(m.env, "mpe/simple_tag");
  EXPECT_EQ(m.env_steps, 400);
  EXPECT_EQ(m.env_params.at("num_good"), "1");
  ASSERT_EQ(m.groups.size(), 2u);
  EXPECT_EQ(m.groups[0].model, model);
  EXPECT_TRUE(m.groups[1].model.is_null());
  EXPECT_EQ(m.blas_kernels, "openblas");  // absent: the default
  nlohmann::json avx512 = policy;
  avx512["blas_kernels"] = "avx512";
  EXPECT_EQ(policy::parse_policy_manifest(avx512, "p").blas_kernels, "avx512");

  nlohmann::json bad = policy;
  bad["groups"][1]["name"] = "adversary";
  EXPECT_NE(input_error_of([&] { policy::parse_policy_manifest(bad, "p"); }).find("listed twice"), std::string::npos);
  bad = policy;
  bad["groups"][0]["model"]["obs_size"] = 0;
  EXPECT_NE(input_error_of([&] { policy::parse_policy_manifest(bad, "p"); }).find("p.groups.adversary.model.obs_size"),
            std::string::npos);
  bad = policy;
  bad["groups"][0].erase("model");
  EXPECT_NE(input_error_of([&] { policy::parse_policy_manifest(bad, "p"); }).find("model"), std::string::npos);
  bad = policy;
  bad["env_steps"] = -1;
  EXPECT_NE(input_error_of([&] { policy::parse_policy_manifest(bad, "p"); }).find("p.env_steps"), std::string::npos);
  bad = policy;
  bad["blas_kernels"] = "sse2";
  EXPECT_NE(input_error_of([&] { policy::parse_policy_manifest(bad, "p"); }).find("p.blas_kernels = 'sse2'"),
            std::string::npos);
}

TEST(CheckpointJson, APolicyFileWhoseSizesWrapAroundIsRefused) {
  // policy_bytes + model_bytes = 2^64 + 5 wraps to the payload's 5 bytes: once taken for a match,
  // then a read past the payload's end.
  const std::string payload = "{}abc";
  const nlohmann::json manifest = {{"policy_bytes", std::numeric_limits<uint64_t>::max()}, {"model_bytes", 6},
                                   {"crc32", "00000000"}};
  const std::string file = "covey-policy 1\n" + manifest.dump() + "\n" + payload;
  EXPECT_NE(input_error_of([&] { policy::parse_policy_file(file, "policy file team.covey"); }).find("truncated or padded"),
            std::string::npos);
}

}  // namespace
}  // namespace covey::testing
