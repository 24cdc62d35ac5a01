#include "covey/rl/rollout.h"

namespace covey::rl {

GroupRollout::GroupRollout(const AgentGroup& group, const nn::GroupActorCritic& model, int64_t steps,
                           int64_t num_envs, torch::Device device) {
  const int64_t a = group.num_agents();
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32).device(device);
  // Probe the input widths with one empty row, so they always match the model's own layout.
  auto probe_obs = torch::zeros({1, a, group.obs_size()}, f32);
  auto probe_state = torch::zeros({1, model->options().state_size}, f32);
  const int64_t ain = model->actor_input(probe_obs).size(-1);
  const int64_t cin = model->critic_input(probe_obs, probe_state).size(-1);
  actor_in = torch::zeros({steps, num_envs, a, ain}, f32);
  last_actor_in = torch::zeros({num_envs, a, ain}, f32);
  final_actor_in = torch::zeros({steps, num_envs, a, ain}, f32);
  critic_in = torch::zeros({steps + 1, num_envs, a, cin}, f32);
  final_critic_in = torch::zeros({steps, num_envs, a, cin}, f32);
  if (group.has_action_mask) {
    action_mask = torch::ones({steps, num_envs, a, group.action_space.n()}, f32.dtype(torch::kUInt8));
  }
  if (group.action_space.is_discrete()) {
    actions = torch::zeros({steps, num_envs, a}, f32.dtype(torch::kInt64));
  } else {
    actions = torch::zeros({steps, num_envs, a, group.action_space.size()}, f32);
  }
  log_probs = torch::zeros({steps, num_envs, a}, f32);
  rewards = torch::zeros({steps, num_envs, a}, f32);
  active = torch::zeros({steps, num_envs, a}, f32);
  continues = torch::zeros({steps, num_envs, a}, f32);
  truncated = torch::zeros({steps, num_envs, a}, f32);
  if (model->recurrent()) {
    const int64_t h = model->hidden_size();
    actor_h = torch::zeros({steps, num_envs, a, h}, f32);
    critic_h = torch::zeros({steps + 1, num_envs, a, h}, f32);
    final_critic_h = torch::zeros({steps, num_envs, a, h}, f32);
  }
}

}  // namespace covey::rl
