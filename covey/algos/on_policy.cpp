#include "covey/algos/on_policy.h"

#include <algorithm>
#include <cmath>

#include "covey/core/error.h"
#include "covey/rl/adam_kernel.h"
#include "covey/rl/losses.h"

namespace covey::algos {

const std::vector<std::string>& reward_norm_choices() {
  static const std::vector<std::string> names = {"none", "standardise", "scale"};
  return names;
}

RewardNorm parse_reward_norm(const std::string& name) {
  if (name == "standardise") return RewardNorm::kStandardise;
  if (name == "scale") return RewardNorm::kScale;
  if (name == "none") return RewardNorm::kNone;
  throw InputError("reward_norm '" + name + "' is not one of none|standardise|scale");
}

const ParamTable<OnPolicyModelParams>& on_policy_model_table(bool centralised_critic) {
  auto make = [](bool centralised) {
    using M = OnPolicyModelParams;
    const M d;
    ParamTable<M> t;
    t.integer("hidden", &M::hidden, d.hidden, 1, 65536, "units per hidden layer (MAPPO hidden_size 64)")
        .integer("layers", &M::layers, d.layers, 0, 64, "hidden layers (MAPPO: fc1 plus layer_N 1 = 2)")
        .choice("activation", &M::activation, d.activation, {"relu", "tanh"}, "hidden activation (MAPPO use_ReLU True)")
        .boolean("layer_norm", &M::layer_norm, d.layer_norm,
                 "LayerNorm on the network inputs (MAPPO use_feature_normalization True)")
        .boolean("share_parameters", &M::share_parameters, d.share_parameters,
                 "one network for every agent of a group instead of one per agent (MAPPO share_policy True)")
        .boolean("agent_id", &M::agent_id, d.agent_id,
                 "append the agent's one-hot id to the actor's input (EPyMARL obs_agent_id)");
    if (centralised) {
      t.boolean("critic_agent_id", &M::critic_agent_id, d.critic_agent_id,
                "append the agent's one-hot id to the global state the critic reads");
    }
    t.real("init_log_std", &M::init_log_std, d.init_log_std, -20.0, 5.0,
           "Box actions: initial log standard deviation, log(0.5)")
        .boolean("input_norm", &M::input_norm, d.input_norm,
                 "running mean/std normalisation of observations and state")
        .boolean("recurrent", &M::recurrent, d.recurrent,
                 "MLP -> GRU -> head actor and critic with hidden states carried across steps "
                 "(MAPPO use_recurrent_policy)");
    add_encoder_rows(t);
    return t;
  };
  static const ParamTable<OnPolicyModelParams> local = make(false), centralised = make(true);
  return centralised_critic ? centralised : local;
}

nn::ActorCriticOptions on_policy_model(const ParamValues& model, bool centralised_critic, bool value_norm) {
  const OnPolicyModelParams m = on_policy_model_table(centralised_critic).resolve(model);
  nn::ActorCriticOptions o;
  set_network_body(m, o);
  o.centralised_critic = centralised_critic;
  o.critic_agent_id = m.critic_agent_id;
  o.init_log_std = m.init_log_std;
  o.input_norm = m.input_norm;
  o.value_norm = value_norm;
  o.recurrent = m.recurrent;
  return o;
}

nn::ActorCriticOptions for_group(nn::ActorCriticOptions model, const EnvSpec& spec, const AgentGroup& group) {
  model.num_agents = group.num_agents();
  model.obs_size = group.obs_size();
  model.state_size = spec.state_size();
  model.action_space = group.action_space;
  if (model.encoder.enabled()) {
    const EntitySpec& set = group.entities;
    if (!group.has_entities() || group.obs_shape != std::vector<int64_t>{set.max_entities, set.feature_size() + 2}) {
      throw InputError("model.encoder = \"" + model.encoder.kind + "\" reads group " + group.name + "'s entity set, " +
                       (group.has_entities() ? "but the group observes its flat observation: set [env.params] "
                                               "observation = \"entities\""
                                             : std::string("but ") + spec.name + " gives the group none"));
    }
    model.encoder.entities = set.max_entities;
    model.encoder.features = set.feature_size();
    model.encoder.kinds = static_cast<int64_t>(set.kinds.size());
    // Entity sets whose first kind is "self" hold the agent in slot 0 (every env's layout does).
    model.encoder.self_slot = !set.kinds.empty() && set.kinds[0] == "self";
  }
  return model;
}

OnPolicyLearner::OnPolicyLearner(const LearnerSetup& setup, const nn::ActorCriticOptions& model,
                                 RewardNorm reward_norm, double gamma)
    : setup_(setup), pool_(setup.learner_threads) {
  for (int g : setup.learning_groups) {
    models_.push_back(nn::GroupActorCritic(for_group(model, setup.spec, setup.spec.groups[g])));
    models_.back()->to(setup.device);
  }
  for (size_t i = 0; i < models_.size(); ++i) {
    const int64_t agents = setup.spec.groups[setup.learning_groups[i]].num_agents();
    if (reward_norm == RewardNorm::kStandardise) {
      reward_stats_.push_back(extra_.register_module("reward_stats/" + group_name(i),
                                                     nn::RunningMeanStd(std::vector<int64_t>{})));
    } else if (reward_norm == RewardNorm::kScale) {
      return_scalers_.push_back(extra_.register_module(
          "return_scaler/" + group_name(i), nn::ReturnScaler(std::vector<int64_t>{setup.num_envs, agents}, gamma)));
    }
  }
  extra_.to(setup.device);
}

std::vector<std::string> OnPolicyLearner::per_group(std::initializer_list<const char*> stats) const {
  std::vector<std::string> names;
  for (size_t i = 0; i < models_.size(); ++i) {
    for (const char* s : stats) names.push_back(std::string(s) + "/" + group_name(i));
  }
  return names;
}

double OnPolicyLearner::descend(torch::optim::Optimizer& optimizer, const torch::Tensor& loss,
                                const std::vector<torch::Tensor>& params, double max_grad_norm) {
  {
    ProfileScope backward(profile_, "update: backward");
    optimizer.zero_grad();
    loss.backward();
  }
  return apply_gradients(optimizer, params, max_grad_norm);
}

double OnPolicyLearner::apply_gradients(torch::optim::Optimizer& optimizer, const std::vector<torch::Tensor>& params,
                                        double max_grad_norm, bool by_hand) {
  double norm;
  {
    ProfileScope clip(profile_, "update: gradient clip");
    norm = by_hand ? rl::clip_grad_norm_kernel(params, max_grad_norm) : rl::clip_grad_norm(params, max_grad_norm);
  }
  ProfileScope step(profile_, "update: optimiser step");
  auto* adam = by_hand ? dynamic_cast<torch::optim::Adam*>(&optimizer) : nullptr;
  if (adam) {
    rl::adam_step_kernel(*adam);
  } else {
    optimizer.step();
  }
  return norm;
}

nn::ActionDistribution OnPolicyLearner::rollout_policy(size_t i, const rl::GroupRollout& r) {
  const auto shape = r.actor_in.sizes();
  auto mask = r.action_mask.defined() ? r.action_mask.reshape({shape[0] * shape[1], shape[2], -1}) : torch::Tensor();
  return models_[i]->policy(r.actor_in.reshape({shape[0] * shape[1], shape[2], shape[3]}), mask);
}

StepwiseActorCritic::StepwiseActorCritic(const LearnerSetup& setup, const nn::ActorCriticOptions& model,
                                         RewardNorm reward_norm, double gamma, int64_t rollout_steps)
    : OnPolicyLearner(setup, model, reward_norm, gamma), rollout_steps_(rollout_steps) {
  updates_ = extra_.register_buffer("updates", torch::zeros({}, torch::kInt64));
}

namespace {
// Each statistic a stepwise learner reports, named once.
constexpr std::pair<const char*, double StepwiseActorCritic::StepStats::*> kStepStats[] = {
    {"policy_loss", &StepwiseActorCritic::StepStats::policy_loss},
    {"value_loss", &StepwiseActorCritic::StepStats::value_loss},
    {"entropy", &StepwiseActorCritic::StepStats::entropy},
    {"actor_grad_norm", &StepwiseActorCritic::StepStats::actor_grad_norm},
    {"critic_grad_norm", &StepwiseActorCritic::StepStats::critic_grad_norm}};
}  // namespace

std::vector<std::string> StepwiseActorCritic::stat_names() const {
  std::vector<std::string> names;
  for (size_t i = 0; i < models_.size(); ++i) {
    for (const auto& [name, field] : kStepStats) names.push_back(std::string(name) + "/" + group_name(i));
  }
  return names;
}

std::map<std::string, double> StepwiseActorCritic::update(std::vector<rl::GroupRollout>& rollouts) {
  std::map<std::string, double> stats;
  updates_ += 1;
  for (size_t i = 0; i < models_.size(); ++i) {
    const StepStats s = update_group(i, rollouts[i]);
    for (const auto& [name, field] : kStepStats) stats[std::string(name) + "/" + group_name(i)] = s.*field;
  }
  return stats;
}

bool StepwiseActorCritic::target_due(double target_update, double* tau) const {
  *tau = target_update <= 1.0 ? target_update : 1.0;
  return target_update <= 1.0 || updates() % static_cast<int64_t>(target_update) == 0;
}

torch::Tensor OnPolicyLearner::normalized_rewards(size_t i, const rl::GroupRollout& rollout) {
  torch::NoGradGuard no_grad;
  if (!reward_stats_.empty()) {
    auto& stats = reward_stats_[i];
    stats->update(rollout.rewards.masked_select(rollout.active.gt(0)));
    return ((rollout.rewards.to(torch::kFloat64) - stats->mean()) / torch::sqrt(stats->var() + 1e-8))
        .to(torch::kFloat32);
  }
  if (!return_scalers_.empty()) {
    auto out = torch::empty_like(rollout.rewards);
    for (int64_t t = 0; t < rollout.steps(); ++t) {
      out[t].copy_(return_scalers_[i]->scale(rollout.rewards[t], 1.0 - rollout.continues[t]));
    }
    return out;
  }
  return rollout.rewards;
}

torch::Tensor OnPolicyLearner::critic_values(nn::GroupActorCritic& model, const torch::Tensor& critic_in,
                                             const torch::Tensor& h) {
  const auto shape = critic_in.sizes();
  auto flat = critic_in.reshape({shape[0] * shape[1], shape[2], shape[3]});
  if (!model->recurrent()) return model->value(flat).reshape({shape[0], shape[1], shape[2]});
  torch::Tensor unused;
  auto flat_h = h.reshape({shape[0] * shape[1], shape[2], h.size(-1)});
  return model->value(flat, flat_h, &unused).reshape({shape[0], shape[1], shape[2]});
}

void OnPolicyLearner::save(torch::serialize::OutputArchive& archive) {
  for (size_t i = 0; i < models_.size(); ++i) {
    const std::string name = group_name(i);
    torch::serialize::OutputArchive model, actor_opt, critic_opt;
    models_[i]->save(model);
    actor_optimizers_[i]->save(actor_opt);
    critic_optimizers_[i]->save(critic_opt);
    archive.write("model/" + name, model);
    archive.write("actor_optimizer/" + name, actor_opt);
    archive.write("critic_optimizer/" + name, critic_opt);
  }
  torch::serialize::OutputArchive extra;
  extra_.save(extra);
  archive.write("learner_state", extra);
}

void OnPolicyLearner::load(torch::serialize::InputArchive& archive) {
  for (size_t i = 0; i < models_.size(); ++i) {
    const std::string name = group_name(i);
    torch::serialize::InputArchive model, actor_opt, critic_opt;
    archive.read("model/" + name, model);
    archive.read("actor_optimizer/" + name, actor_opt);
    archive.read("critic_optimizer/" + name, critic_opt);
    models_[i]->load(model);
    actor_optimizers_[i]->load(actor_opt);
    critic_optimizers_[i]->load(critic_opt);
  }
  torch::serialize::InputArchive extra;
  archive.read("learner_state", extra);
  extra_.load(extra);
}

}  // namespace covey::algos
