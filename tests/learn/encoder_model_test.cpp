// Set encoders in the on-policy networks (covey/nn/actor_critic.h, options.encoder): the actor
// and a local critic read the packed entity set through an encoder each, independent of the
// order of the other entities; the model entry of policy.json carries the encoder and is
// validated; a config that names an encoder without a packed set is refused naming the group;
// a trained policy loads and evaluates as the trainer's did, and on other team sizes where its
// networks read any (refused, with the reason, where they do not).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/algos/on_policy.h"
#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/eval/evaluate.h"
#include "covey/nn/actor_critic.h"
#include "covey/nn/model_options.h"
#include "covey/policy/policy.h"
#include "tests/cli_support.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

namespace fs = std::filesystem;

nn::ActorCriticOptions spread_model(const std::string& encoder, bool shared = true) {
  const ParamValues model = resolve_params("model", algos::on_policy_model_table(false).defs(), {});
  nn::ActorCriticOptions o = algos::on_policy_model(model, false, false);
  o.encoder.kind = encoder;
  o.input_layer_norm = false;
  o.hidden = 16;
  o.encoder.embed = 8;
  o.share_parameters = shared;
  const EnvFactory factory("mpe/simple_spread", {{"N", "3"}, {"observation", "entities"}});
  return algos::for_group(o, factory.spec(), factory.spec().groups[0]);
}

TEST(EncoderModel, ActorAndLocalCriticIgnoreTheOrderOfTheOtherEntities) {
  for (const char* kind : {"mean", "are", "gat"}) {
    torch::manual_seed(4);
    const nn::ActorCriticOptions o = spread_model(kind);
    EXPECT_EQ(o.encoder.entities, 6);  // self, 3 landmarks, 2 others
    EXPECT_EQ(o.encoder.features, 6);
    EXPECT_EQ(o.encoder.kinds, 3);
    EXPECT_TRUE(o.encoder.self_slot);
    nn::GroupActorCritic model(o);
    EXPECT_TRUE(model->has_encoder());
    // Packed sets for 4 rows of 3 agents: self visible, kinds as the env gives them.
    auto set = torch::randn({4, 3, 6, 8});
    set.select(-1, 6).fill_(1.0);
    set.select(-1, 7).copy_(torch::tensor({0, 1, 1, 1, 2, 2}, torch::kFloat32).expand({4, 3, 6}));
    set.select(2, 5).zero_();  // the last other agent out of sight: a masked, zero row
    auto obs = set.reshape({4, 3, 48});
    auto order = torch::tensor({0, 4, 2, 5, 1, 3}, torch::kLong);
    auto permuted = set.index_select(2, order).reshape({4, 3, 48});
    auto probs = model->policy(model->actor_input(obs)).probs();
    EXPECT_TRUE(torch::allclose(probs, model->policy(model->actor_input(permuted)).probs(), 1e-5, 1e-6)) << kind;
    auto values = model->value(model->critic_input(obs, torch::zeros({4, 1})));
    EXPECT_TRUE(torch::allclose(values, model->value(model->critic_input(permuted, torch::zeros({4, 1}))), 1e-5, 1e-6))
        << kind;
    // The encoders are trained: their weights are among the actor's and the critic's.
    probs.sum().backward();
    int64_t with_grad = 0;
    for (auto& p : model->actor_parameters()) with_grad += p.grad().defined() && p.grad().abs().sum().item<float>() > 0;
    EXPECT_GT(static_cast<size_t>(with_grad), model->actor()->parameters().size()) << kind;
    EXPECT_GT(model->critic_parameters().size(), model->critic()->parameters().size()) << kind;
  }
}

TEST(EncoderModel, ThePolicyFileCarriesTheEncoderAndIsValidated) {
  for (bool shared : {true, false}) {
    const nn::ActorCriticOptions o = spread_model("are", shared);
    const auto json = nn::options_to_json(o);
    const nn::ActorCriticOptions back = nn::options_from_json(json, "model");
    EXPECT_EQ(nn::options_to_json(back), json);
    EXPECT_EQ(back.encoder.kind, "are");
  }
  auto json = nn::options_to_json(spread_model("gat"));
  auto expect_error = [&](nlohmann::json bad, const std::string& says) {
    try {
      nn::options_from_json(bad, "model");
      ADD_FAILURE() << "accepted " << bad.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  auto bad = json;
  bad["encoder"]["kind"] = "transformer";
  expect_error(bad, "model.encoder.kind 'transformer'");
  bad = json;
  bad["encoder"]["entities"] = 5;
  expect_error(bad, "pack into 40 observation values, but obs_size is 48");
  bad = json;
  bad["encoder"]["heads"] = 3;
  expect_error(bad, "model.encoder.heads 3 does not divide embed 8");
  bad = json;
  bad["encoder"].erase("self_slot");
  expect_error(bad, "self_slot");
  // An entry from before encoders has none.
  bad = json;
  bad.erase("encoder");
  bad["obs_size"] = 18;
  EXPECT_FALSE(nn::options_from_json(bad, "model").encoder.enabled());
}

const char* kSpreadAre = R"(
name = "encoder"
seed = 3
algo = "mappo"
[env]
name = "mpe/simple_spread"
num_envs = 4
[env.params]
observation = "entities"
[algo_params]
rollout_steps = 25
epochs = 2
minibatches = 2
[model]
hidden = 16
encoder = "are"
encoder_embed = 8
[train]
total_env_steps = 600
log_every = 200
eval_every = 0
checkpoint_every = 600
final_eval_episodes = 10
torch_threads = 1
)";

TEST(EncoderModel, AConfigWithoutAPackedSetIsRefusedNamingTheGroup) {
  EXPECT_NE(train_input_error(kSpreadAre, {"env.params.observation=flat"})
                .find("model.encoder = \"are\" reads group agent's entity set, but the group observes its flat "
                      "observation: set [env.params] observation = \"entities\""),
            std::string::npos);
  EXPECT_NE(train_input_error(kSpreadAre, {"model.agent_id=true"}).find("cannot be combined with agent_id"),
            std::string::npos);
  EXPECT_NE(train_input_error(kSpreadAre, {"model.encoder=gat", "model.encoder_heads=3"})
                .find("model.encoder_heads = 3 does not divide encoder_embed = 8"),
            std::string::npos);
  EXPECT_NE(train_input_error(kSpreadAre, {"model.encoder=attention"}).find("encoder=attention is not one of none|concat|mean|are|gat"),
            std::string::npos);
}

TEST(EncoderModel, ATrainedPolicyLoadsAndEvaluatesAsTheTrainersDid) {
  const std::string dir = temp_dir("encoder_policy");
  const auto summary = train_toml(kSpreadAre, {}, dir);
  const auto policy = policy::Policy::load(dir);
  eval::EvalOptions o;
  o.episodes = 10;
  o.num_envs = 3;
  const EnvFactory factory(policy.env_name(), policy.env_params());
  EXPECT_EQ(factory.spec().groups[0].obs_shape, (std::vector<int64_t>{6, 8}));
  const auto report = eval::eval_report(factory.spec(), eval::evaluate(factory, policy.actors(), o), o);
  EXPECT_EQ(report["groups"].dump(), summary.final_eval["groups"].dump());
  fs::remove_all(dir);
}

TEST(EncoderModel, APolicyThatReadsAnyTeamSizeActsInALargerTeam) {
  const std::string dir = temp_dir("encoder_sizes");
  train_toml(kSpreadAre, {}, dir);
  const auto policy = policy::Policy::load(dir);
  const EnvFactory six("mpe/simple_spread", {{"N", "6"}, {"observation", "entities"}});
  EXPECT_EQ(policy.unfit_reason(six.spec()), "");
  eval::EvalOptions o;
  o.episodes = 4;
  o.num_envs = 2;
  const auto report = eval::eval_report(six.spec(), eval::evaluate(six, policy.actors(), o), o);
  EXPECT_TRUE(std::isfinite(report["groups"]["agent"]["return_mean"].get<double>()));
  // 6 agents, 12 entities (self, 6 landmarks, 5 others) of 6 features: [M, 6, 12 * 8].
  auto actions = policy.act(0, torch::zeros({2, 6, 96}));
  EXPECT_EQ(actions.sizes(), (std::vector<int64_t>{2, 6}));
  EXPECT_THROW(policy.act(0, torch::zeros({2, 6, 95})), InputError);
  // Still flat: the packed observation is what the encoder reads.
  EXPECT_NE(policy.unfit_reason(EnvFactory("mpe/simple_spread", {{"N", "6"}}).spec())
                .find("must observe packed entity sets of 6 features and 3 kinds"),
            std::string::npos);
  fs::remove_all(dir);
  // Networks tied to the trained team say why.
  const std::vector<std::pair<std::vector<std::string>, std::string>> tied = {
      {{"env.params.observation=flat", "model.encoder=none"}, "reads a flat observation"},
      {{"model.encoder=concat"}, "concatenation reads a fixed number of entities"},
      {{"model.share_parameters=false"}, "one network per agent"}};
  for (const auto& [overrides, says] : tied) {
    const std::string run = temp_dir("encoder_tied");
    train_toml(kSpreadAre, overrides, run);
    const std::string why = policy::Policy::load(run).unfit_reason(six.spec());
    EXPECT_NE(why.find(says), std::string::npos) << why;
    EXPECT_NE(why.find("trained: 3 agents"), std::string::npos) << why;
    fs::remove_all(run);
  }
}

class EncoderCli : public CliTest {};

TEST_F(EncoderCli, EvalTakesAnotherTeamSizeWhereThePolicyReadsAny) {
  auto path = [&](const std::string& name) { return (dir_ / name).string(); };
  const std::string config = write("are.toml", std::string(kSpreadAre)), run = path("run");
  ASSERT_EQ(covey("train " + config + " --run-dir " + run + " --quiet").code, 0);
  auto r = covey("eval " + run + " --param N=5 --episodes 4 --out " + path("five.json"));
  EXPECT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(covey("train " + config + " --run-dir " + path("flat") +
                  " --set env.params.observation=flat --set model.encoder=none --quiet")
                .code,
            0);
  r = covey("eval " + path("flat") + " --param N=5 --episodes 4 --out " + path("flat.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("group agent reads a flat observation"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("flat.json")));
}

}  // namespace
}  // namespace covey::testing
