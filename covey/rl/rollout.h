// GroupRollout: T collected steps of one learning group over B envs, as an update consumes them.
//
// Every tensor is preallocated once (outside InferenceMode, so an update may backpropagate through
// what is computed from them) and filled with copy_ step by step. Layout [T, B, A, ...]:
//   actor_in          what the actor saw (normalised observation, agent id)
//   last_actor_in     [B, A, ...]: what the actor sees after the last step
//   final_actor_in    what the actor would see at the final observation of an agent truncated
//                     at t (a learner that bootstraps from the team's next actions samples them)
//   critic_in         [T + 1, ...]: what the critic sees at each step, index T after the last step
//   final_critic_in   the critic's input for the final observation of an agent truncated at t:
//                     the episode's final observation where the episode ended, else the step's
//   action_mask       [T, B, A, n] uint8 for a masked Discrete group, else undefined
//   actions           int64 [T, B, A] (Discrete) or float32 [T, B, A, d] (Box, unclipped sample)
//   log_probs         log-probability of the action under the acting policy
//   rewards           the env's rewards (float32, not normalised)
//   active            1 where the agent acted at t (VectorEnv's acting; 0 for an inactive slot or
//                     an agent whose flight ended before t: masked out of losses)
//   continues         1 where the agent acts at t + 1 in the same episode
//   truncated         1 where the agent acted at t and was truncated there, by the episode's time
//                     limit or by its own while the episode goes on (bootstrap from
//                     final_critic_in[t]); a terminated agent has continues = truncated = 0
// Recurrent models only, [.., B, A, hidden]:
//   actor_h, critic_h the hidden states each network started step t with (critic_h: T + 1)
//   final_critic_h    the critic's state after step t, before the reset, for final_critic_in[t]
#pragma once

#include <cstdint>

#include <torch/torch.h>

#include "covey/env/spec.h"
#include "covey/nn/actor_critic.h"

namespace covey::rl {

struct GroupRollout {
  GroupRollout(const AgentGroup& group, const nn::GroupActorCritic& model, int64_t steps,
               int64_t num_envs, torch::Device device);

  int64_t steps() const { return rewards.size(0); }

  torch::Tensor actor_in, last_actor_in, final_actor_in, critic_in, final_critic_in, action_mask, actions, log_probs, rewards,
      active, continues, truncated;
  torch::Tensor actor_h, critic_h, final_critic_h;
};

}  // namespace covey::rl
