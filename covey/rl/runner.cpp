#include "covey/rl/runner.h"

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/policy/acting.h"

namespace covey::rl {

OnPolicyRunner::OnPolicyRunner(const EnvFactory& factory, int64_t num_envs, int threads, uint64_t seed,
                               std::vector<GroupControl> control, torch::Device device)
    : envs_(factory, num_envs, threads, seed, std::move(control)), env_(envs_.env()), device_(device) {}

void OnPolicyRunner::collect(std::vector<nn::GroupActorCritic>& models, std::vector<GroupRollout>& rollouts) {
  const auto& spec = env_.spec();
  const int64_t steps = rollouts.empty() ? 0 : rollouts[0].steps();
  for (int64_t t = 0; t < steps; ++t) {
    size_t learner = 0;
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      ProfileScope acting(profile_, "collect: acting");
      if (!envs_.control()[g].learns) {
        envs_.act_scripted(static_cast<int>(g));
        continue;
      }
      auto& model = models[learner];
      auto& r = rollouts[learner];
      ++learner;
      auto obs = policy::obs_tensor(env_, static_cast<int>(g), device_);
      auto state = policy::state_tensor(env_, device_);
      auto mask = policy::action_mask_tensor(env_, static_cast<int>(g), device_);
      model->update_input_stats(obs, state);
      torch::InferenceMode inference;
      auto actor_in = model->actor_input(obs);
      r.actor_in[t].copy_(actor_in);
      r.critic_in[t].copy_(model->critic_input(obs, state));
      if (mask.defined()) r.action_mask[t].copy_(mask);
      if (model->recurrent()) ensure_hidden(learner - 1, model);
      torch::Tensor actor_h_next;
      auto dist = model->recurrent() ? model->policy(actor_in, mask, actor_h_[learner - 1], &actor_h_next)
                                     : model->policy(actor_in, mask);
      if (model->recurrent()) {
        // The critic steps too, so its state is where acting left it.
        r.actor_h[t].copy_(actor_h_[learner - 1]);
        r.critic_h[t].copy_(critic_h_[learner - 1]);
        torch::Tensor critic_h_next;
        model->value(r.critic_in[t], critic_h_[learner - 1], &critic_h_next);
        actor_h_[learner - 1] = actor_h_next;
        critic_h_[learner - 1] = critic_h_next;
      }
      auto actions = dist.sample();
      r.actions[t].copy_(actions);
      r.log_probs[t].copy_(dist.log_prob(actions));
      r.active[t].copy_(policy::acting_tensor(env_, static_cast<int>(g)));
      policy::write_actions(env_, static_cast<int>(g), actions);
    }

    {
      ProfileScope stepping(profile_, "collect: env step");
      envs_.step();
    }

    ProfileScope storing(profile_, "collect: storing");
    auto ended = policy::episode_ended_tensor(env_).to(torch::kFloat32).to(device_).unsqueeze(1);
    const bool any_ended = ended.any().item<bool>();
    learner = 0;
    for (size_t g = 0; g < spec.groups.size(); ++g) {
      if (!envs_.control()[g].learns) continue;
      auto& model = models[learner];
      auto& r = rollouts[learner];
      ++learner;
      torch::InferenceMode inference;
      r.rewards[t].copy_(policy::reward_tensor(env_, static_cast<int>(g)));
      auto terminated = policy::terminated_tensor(env_, static_cast<int>(g)).to(torch::kFloat32).to(device_);
      auto truncated = policy::truncated_tensor(env_, static_cast<int>(g)).to(torch::kFloat32).to(device_);
      auto acting_next = policy::acting_tensor(env_, static_cast<int>(g)).to(torch::kFloat32).to(device_);
      // acting_next is 0 for an agent that ended at this step (terminated, or truncated while the
      // episode goes on), so it continues only where it acts on in the same episode.
      r.continues[t].copy_((1.0 - ended) * acting_next);
      // Its bootstrap is the final observation: the episode's (final_obs) where the episode ended,
      // its own (obs, shown once more) where only it was truncated.
      r.truncated[t].copy_(torch::maximum(ended, truncated) * (1.0 - terminated) * r.active[t]);
      if (any_ended || env_.any_own_truncation()) {
        auto final_obs = policy::obs_tensor(env_, static_cast<int>(g), device_);
        auto final_state = policy::state_tensor(env_, device_);
        if (any_ended) {
          final_obs = torch::where(ended.unsqueeze(-1).gt(0), policy::final_obs_tensor(env_, static_cast<int>(g), device_),
                                   final_obs);
          final_state = torch::where(ended.gt(0), policy::final_state_tensor(env_, device_), final_state);
        }
        r.final_actor_in[t].copy_(model->actor_input(final_obs));
        r.final_critic_in[t].copy_(model->critic_input(final_obs, final_state));
      }
      if (model->recurrent()) {
        // Zeroed where the agent does not go on, and where it did not act (a new agent in a freed
        // slot starts from zero, not from what a forward pass over the empty slot left there).
        const size_t i = learner - 1;
        r.final_critic_h[t].copy_(critic_h_[i]);
        auto keep = (r.continues[t] * r.active[t]).unsqueeze(-1);
        actor_h_[i] = actor_h_[i] * keep;
        critic_h_[i] = critic_h_[i] * keep;
      }
    }
  }
  // The critic's input after the last step, for bootstrapping.
  size_t learner = 0;
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    if (!envs_.control()[g].learns) continue;
    torch::InferenceMode inference;
    auto obs = policy::obs_tensor(env_, static_cast<int>(g), device_);
    rollouts[learner].last_actor_in.copy_(models[learner]->actor_input(obs));
    rollouts[learner].critic_in[steps].copy_(models[learner]->critic_input(obs, policy::state_tensor(env_, device_)));
    if (models[learner]->recurrent()) rollouts[learner].critic_h[steps].copy_(critic_h_[learner]);
    ++learner;
  }
}

void OnPolicyRunner::ensure_hidden(size_t learner, const nn::GroupActorCritic& model) {
  if (actor_h_.size() <= learner) {
    actor_h_.resize(learner + 1);
    critic_h_.resize(learner + 1);
  }
  if (actor_h_[learner].defined()) return;
  const auto shape = std::vector<int64_t>{env_.num_envs(), model->options().num_agents, model->hidden_size()};
  actor_h_[learner] = torch::zeros(shape, torch::TensorOptions().device(device_));
  critic_h_[learner] = torch::zeros(shape, torch::TensorOptions().device(device_));
}

EpisodeStats OnPolicyRunner::take_episode_stats() { return envs_.take_episode_stats(); }

nlohmann::json OnPolicyRunner::hidden_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 0; i < actor_h_.size(); ++i) {
    if (!actor_h_[i].defined()) {
      out.push_back(nullptr);
      continue;
    }
    auto flat = [](const torch::Tensor& t) {
      auto c = t.to(torch::kCPU).contiguous();
      return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    };
    out.push_back({{"shape", actor_h_[i].sizes().vec()}, {"actor", flat(actor_h_[i])}, {"critic", flat(critic_h_[i])}});
  }
  return out;
}

void OnPolicyRunner::load_hidden(const nlohmann::json& hidden, const std::string& where) {
  const auto& list = json_array(hidden, where);
  std::vector<torch::Tensor> actor(list.size()), critic(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    if (list[i].is_null()) continue;
    const std::string w = where + "[" + std::to_string(i) + "]";
    std::vector<int64_t> shape;
    for (const auto& d : json_array(json_field(list[i], "shape", w), w + ".shape")) shape.push_back(json_integer(d, w + ".shape"));
    if (shape.size() != 3 || shape[0] != env_.num_envs()) throw InputError(w + ".shape must be [num_envs, agents, hidden]");
    const long n = static_cast<long>(shape[0] * shape[1] * shape[2]);
    auto tensor = [&](const char* key) {
      const auto values = json_numbers(json_field(list[i], key, w), w + "." + key, n);
      std::vector<float> f(values.begin(), values.end());
      return torch::tensor(f).reshape(shape).to(device_);
    };
    actor[i] = tensor("actor");
    critic[i] = tensor("critic");
  }
  actor_h_ = actor;
  critic_h_ = critic;
}

nlohmann::json OnPolicyRunner::save_state() const {
  nlohmann::json out = {{"hidden", hidden_json()}};
  envs_.save_json(out);
  return out;
}

void OnPolicyRunner::load_state(const nlohmann::json& state) {
  const std::string where = "runner state";
  if (const auto* hidden = json_optional_field(state, "hidden", where)) load_hidden(*hidden, where + ".hidden");
  envs_.load_json(state, where);
}

}  // namespace covey::rl
