// The on-policy actor-critic family (IPPO, MAPPO, IA2C, MAA2C, COMA) as the trainer sees it.
//
// OnPolicyLearner owns, for every learning group, a GroupActorCritic and its actor and critic
// optimisers (Adam). The trainer collects `rollout_steps()` steps into GroupRollouts with the
// models as they are, then calls update() once; update() returns the statistics named by
// stat_names() (losses, entropy, gradient norms), averaged over its gradient steps.
//
// Each algorithm is one file (ppo.cpp, a2c.cpp, coma.cpp) holding its hyperparameters (a typed
// struct and its ParamTable, with the reference defaults and their sources) and its update,
// readable top to bottom. One that makes a single critic step and a single actor step per batch
// derives from StepwiseActorCritic (A2C, COMA), which loops over the groups and counts updates.
// The family's networks are configured by [model] (OnPolicyModelParams, below); COMA's critic is
// its own (covey/algos/coma.cpp).
//
// save()/load() write and read every tensor the learner owns (networks, normalisers, optimiser
// moments, step counters) into a torch archive, so a resumed run continues the same run.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "covey/core/error.h"
#include "covey/core/param_table.h"
#include "covey/core/params.h"
#include "covey/core/profile.h"
#include "covey/core/thread_pool.h"
#include "covey/env/spec.h"
#include "covey/nn/actor_critic.h"
#include "covey/rl/rollout.h"

namespace covey::algos {

// What the trainer hands every algorithm family. params and model are the config's [algo_params]
// and [model], resolved against the registry entry's ParamDefs; the family reads them into its
// typed structs once, when it is built.
struct LearnerSetup {
  EnvSpec spec;
  std::vector<int> learning_groups;  // spec group indices, ascending
  ParamValues params;                // [algo_params]
  ParamValues model;                 // [model]
  // Per learning group (learning_groups' order): the algorithm it learns with and its
  // [algo_params] (the run's algo and params unless [groups.<g>] names others; only a per-group
  // family, covey/config/algorithm_schema.h, gets others).
  std::vector<std::string> group_algos;
  std::vector<ParamValues> group_params;
  torch::Device device = torch::kCPU;
  int64_t num_envs = 1;
  // train.learner_threads: threads an update may run its independent networks on (1 or 2).
  int learner_threads = 1;
};

// [model] for the on-policy family: nn::ActorCriticOptions less the sizes and spaces, which come
// from each group. Defaults from MAPPO's reference code (onpolicy/config.py).
struct OnPolicyModelParams {
  int64_t hidden = 64;
  int64_t layers = 2;
  std::string activation = "relu";
  bool layer_norm = true;
  bool share_parameters = true;
  bool agent_id = false;
  bool critic_agent_id = true;
  double init_log_std = -0.6931471805599453;  // log(0.5)
  bool input_norm = false;
  bool recurrent = false;
  std::string encoder = "none";
  int64_t encoder_embed = 64;
  std::string encoder_attention = "scalar";
  int64_t encoder_heads = 1;
};
// critic_agent_id is a row only with a centralised critic: a local critic reads no state to
// append the id to.
const ParamTable<OnPolicyModelParams>& on_policy_model_table(bool centralised_critic);
// The networks' options from a resolved [model] (value_norm is the algorithm's choice).
nn::ActorCriticOptions on_policy_model(const ParamValues& model, bool centralised_critic, bool value_norm);

// The [model] rows of a set encoder (covey/nn/set_encoder.h; docs/encoders.md), for every family
// whose networks are GroupActorCritics: encoder, encoder_embed, encoder_attention, encoder_heads.
template <class ModelParams>
void add_encoder_rows(ParamTable<ModelParams>& t) {
  using M = ModelParams;
  const M d;
  t.choice("encoder", &M::encoder, d.encoder, {"none", "concat", "mean", "are", "gat"},
           "a set encoder before the actor (and a local critic), reading the packed entity set (env "
           "parameter observation = \"entities\"): concatenation, mean embedding, ARE, graph attention")
      .integer("encoder_embed", &M::encoder_embed, d.encoder_embed, 1, 65536,
               "the encoder's embedding width (e^f, e^c; the paper gives none: the hidden width's default)")
      .choice("encoder_attention", &M::encoder_attention, d.encoder_attention, {"scalar", "vector"},
              "ARE: one attention weight per entity, or one per embedding feature")
      .integer("encoder_heads", &M::encoder_heads, d.encoder_heads, 1, 64,
               "GAT: attention heads, each encoder_embed / heads wide");
}

// What every family's [model] struct shares (hidden, layers, activation, layer_norm,
// share_parameters, agent_id, the encoder), copied into the networks' options; InputError when
// the GAT heads do not divide the embedding.
template <class ModelParams>
void set_network_body(const ModelParams& m, nn::ActorCriticOptions& o) {
  o.hidden = m.hidden;
  o.layers = m.layers;
  o.activation = nn::parse_activation(m.activation);
  o.input_layer_norm = m.layer_norm;
  o.share_parameters = m.share_parameters;
  o.agent_id = m.agent_id;
  o.encoder.kind = m.encoder;
  o.encoder.embed = m.encoder_embed;
  o.encoder.vector_attention = m.encoder_attention == "vector";
  o.encoder.heads = m.encoder_heads;
  if (o.encoder.enabled() && m.encoder_embed % m.encoder_heads != 0) {
    throw InputError("model.encoder_heads = " + std::to_string(m.encoder_heads) + " does not divide encoder_embed = " +
                     std::to_string(m.encoder_embed));
  }
}
// `model` with one group's sizes and spaces (its agents, observation, action space, the state)
// and, with a set encoder, its entity set's sizes; InputError naming the group when the encoder
// has no packed entity set to read (the env parameter observation = "entities").
nn::ActorCriticOptions for_group(nn::ActorCriticOptions model, const EnvSpec& spec, const AgentGroup& group);

// reward_norm, shared by PPO and A2C: "none", "standardise" (EPyMARL's standardise_rewards:
// (r - mean) / std over every reward seen) or "scale" (r / std of the running discounted return
// per env and agent).
enum class RewardNorm { kNone, kStandardise, kScale };
const std::vector<std::string>& reward_norm_choices();  // their names, for the ParamTables
RewardNorm parse_reward_norm(const std::string& name);

class OnPolicyLearner {
 public:
  // `model` gives every group's networks but their sizes and spaces; gamma discounts the returns
  // that RewardNorm::kScale divides by.
  OnPolicyLearner(const LearnerSetup& setup, const nn::ActorCriticOptions& model, RewardNorm reward_norm,
                  double gamma);
  virtual ~OnPolicyLearner() = default;

  virtual int64_t rollout_steps() const = 0;
  virtual int64_t gradient_steps_per_update() const = 0;  // optimiser steps one update() makes
  virtual std::vector<std::string> stat_names() const = 0;  // per learning group: "<stat>/<group>"
  virtual std::map<std::string, double> update(std::vector<rl::GroupRollout>& rollouts) = 0;

  const std::vector<int>& learning_groups() const { return setup_.learning_groups; }
  nn::GroupActorCritic& model(size_t i) { return models_[i]; }  // i-th learning group
  size_t num_models() const { return models_.size(); }

  void save(torch::serialize::OutputArchive& archive);
  void load(torch::serialize::InputArchive& archive);
  // update()'s parts ("update: ...") into `profile` (null: none).
  void profile_into(Profile* profile) { profile_ = profile; }

 protected:
  const std::string& group_name(size_t i) const { return setup_.spec.groups[setup_.learning_groups[i]].name; }
  // "<stat>/<group>" for every statistic and learning group: what stat_names() returns.
  std::vector<std::string> per_group(std::initializer_list<const char*> stats) const;
  // One optimiser step on loss over params, their gradient norm clipped to max_grad_norm (0: not
  // clipped); returns the norm before clipping. Profiled as "update: backward", "update: gradient
  // clip" and "update: optimiser step".
  double descend(torch::optim::Optimizer& optimizer, const torch::Tensor& loss, const std::vector<torch::Tensor>& params,
                 double max_grad_norm);
  // descend()'s last two parts, for gradients already in params' grad() (written by hand); with
  // by_hand, the clip and an Adam step as loops over the floats (covey/rl/adam_kernel.h).
  double apply_gradients(torch::optim::Optimizer& optimizer, const std::vector<torch::Tensor>& params,
                         double max_grad_norm, bool by_hand = false);
  // Calls first() and second(), work on networks that share no parameter and no graph (an
  // actor's step and its critic's), side by side on the learner's two threads when
  // train.learner_threads is 2, else one after the other. Each must write only its own results;
  // either way they compute exactly the same. An exception from either is rethrown here once
  // both are done.
  template <class First, class Second>
  void side_by_side(First&& first, Second&& second) {
    pool_.run(2, [&](int64_t begin, int64_t end) {
      for (int64_t k = begin; k < end; ++k) {
        if (k == 0) {
          first();
        } else {
          second();
        }
      }
    });
  }
  // Group i's policy over every collected step of its rollout, as rows [T * B, A].
  nn::ActionDistribution rollout_policy(size_t i, const rl::GroupRollout& rollout);

  // The rollout's rewards as the losses use them, by the learner's RewardNorm.
  torch::Tensor normalized_rewards(size_t i, const rl::GroupRollout& rollout);
  // Critic outputs for a [T', B, A, cin] input, as [T', B, A]; a recurrent critic reads the
  // stored hidden states h [T', B, A, hidden] (each step is then independent of the others).
  static torch::Tensor critic_values(nn::GroupActorCritic& model, const torch::Tensor& critic_in,
                                     const torch::Tensor& h = {});

  LearnerSetup setup_;
  std::vector<nn::GroupActorCritic> models_;
  std::vector<std::unique_ptr<torch::optim::Adam>> actor_optimizers_, critic_optimizers_;
  // Every tensor update() keeps between calls besides the models and optimisers (target
  // critics, reward normalisers, counters) lives in this module, so save()/load() cover it.
  torch::nn::Module extra_;
  std::vector<nn::RunningMeanStd> reward_stats_;
  std::vector<nn::ReturnScaler> return_scalers_;
  Profile* profile_ = nullptr;

 private:
  ThreadPool pool_;
};

// A learner that makes one critic step and one actor step per learning group and batch (A2C,
// COMA): it counts its updates (for hard target copies), reports what each group's steps give,
// and collects rollout_steps steps per update.
class StepwiseActorCritic : public OnPolicyLearner {
 public:
  StepwiseActorCritic(const LearnerSetup& setup, const nn::ActorCriticOptions& model, RewardNorm reward_norm,
                      double gamma, int64_t rollout_steps);

  int64_t rollout_steps() const override { return rollout_steps_; }
  int64_t gradient_steps_per_update() const override { return 1; }
  std::vector<std::string> stat_names() const override;
  std::map<std::string, double> update(std::vector<rl::GroupRollout>& rollouts) override;

  // What one group's critic and actor steps report.
  struct StepStats {
    double policy_loss, value_loss, entropy, actor_grad_norm, critic_grad_norm;
  };

 protected:
  // Group i's critic and actor steps on its rollout.
  virtual StepStats update_group(size_t i, rl::GroupRollout& rollout) = 0;
  // Updates made, the running one included.
  int64_t updates() const { return updates_.item<int64_t>(); }
  // Whether the target networks move after this update, and by how much: target_update <= 1 is
  // a Polyak tau after every update, above 1 a hard copy every target_update updates.
  bool target_due(double target_update, double* tau) const;

 private:
  int64_t rollout_steps_;
  torch::Tensor updates_;
};

}  // namespace covey::algos
