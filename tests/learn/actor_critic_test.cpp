// GroupActorCritic: layouts, independent copies, and recurrent unrolling equal to stepping.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "covey/nn/actor_critic.h"

namespace covey::nn {
namespace {

ActorCriticOptions options(bool shared, bool recurrent) {
  ActorCriticOptions o;
  o.num_agents = 2;
  o.obs_size = 4;
  o.state_size = 6;
  o.action_space = Space::discrete(3);
  o.hidden = 8;
  o.share_parameters = shared;
  o.recurrent = recurrent;
  return o;
}

TEST(ActorCritic, IndependentCopiesActLikeSeparateNetworks) {
  torch::manual_seed(1);
  GroupActorCritic model(options(/*shared=*/false, false));
  auto obs = torch::randn({5, 2, 4});
  auto logits = model->policy(obs).probs();
  // Swapping the agents' observations must not swap their action distributions: agent 0 and 1
  // have their own weights.
  auto swapped = model->policy(obs.flip(1)).probs();
  EXPECT_FALSE(torch::allclose(logits.flip(1), swapped));
  // A shared network gives swapped results for swapped inputs.
  GroupActorCritic shared(options(true, false));
  EXPECT_TRUE(torch::allclose(shared->policy(obs).probs().flip(1), shared->policy(obs.flip(1)).probs()));
}

TEST(ActorCritic, SequencesAndRowsKeepEveryStep) {
  for (bool shared : {true, false}) {
    GroupActorCritic model(options(shared, true));
    auto x = torch::arange(6 * 3 * 2).reshape({6, 3, 2}).to(torch::kFloat32);  // [T, B, A]
    auto seq = model->as_sequences(x, 3);
    ASSERT_EQ(seq.size(0), 3);
    // Sequence s holds consecutive steps of one (env, agent) or env.
    EXPECT_FLOAT_EQ(seq[1][0][0].item<float>() - seq[0][0][0].item<float>(), 6.0f);  // one step = B * A
    EXPECT_EQ(model->as_rows(x).size(0), shared ? 36 : 18);
  }
}

TEST(ActorCritic, UnrollEqualsSteppingWithResets) {
  for (bool shared : {true, false}) {
    torch::manual_seed(2);
    GroupActorCritic model(options(shared, true));
    const int64_t steps = 4, rows = 3;
    auto in = torch::randn({steps, rows, 2, 4});
    auto continues = torch::ones({steps, rows, 2});
    continues[1][0].zero_();  // row 0's episode ends after step 1
    auto h = torch::zeros({rows, 2, 8});
    std::vector<torch::Tensor> stepped;
    for (int64_t t = 0; t < steps; ++t) {
      torch::Tensor next;
      stepped.push_back(model->policy(in[t], {}, h, &next).probs());
      h = next * continues[t].unsqueeze(-1);
    }
    auto unrolled = model->unroll_policy(in, {}, torch::zeros({rows, 2, 8}), continues).probs();
    EXPECT_TRUE(torch::allclose(unrolled, torch::stack(stepped), 1e-6, 1e-6));
    // The reset matters: without it row 0's step 2 would differ.
    auto no_reset = model->unroll_policy(in, {}, torch::zeros({rows, 2, 8}), torch::ones({steps, rows, 2})).probs();
    EXPECT_FALSE(torch::allclose(no_reset[2][0], unrolled[2][0]));
    EXPECT_TRUE(torch::allclose(no_reset[2][1], unrolled[2][1]));
  }
}

TEST(ActorCritic, MaskedActionsAreNeverChosen) {
  GroupActorCritic model(options(true, false));
  auto obs = torch::randn({50, 2, 4});
  auto mask = torch::ones({50, 2, 3}, torch::kUInt8);
  mask.select(2, 1).zero_();
  auto dist = model->policy(obs, mask);
  EXPECT_EQ(dist.sample().eq(1).sum().item<int64_t>(), 0);
  EXPECT_FLOAT_EQ(dist.probs().select(2, 1).sum().item<float>(), 0.0f);
  EXPECT_TRUE(torch::isfinite(dist.entropy()).all().item<bool>());
}

}  // namespace
}  // namespace covey::nn
