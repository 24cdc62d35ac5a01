// Acting on a VectorEnv: its batch buffers as tensors, actions written back.
//
// The env's buffers live on the CPU; obs_tensor() and friends wrap them without a copy
// (torch::from_blob) and move them to `device` (a no-op on the CPU). The wrapped tensors alias the
// VectorEnv's memory, so they are valid until its next step().
#pragma once

#include <cstdint>
#include <string>

#include <torch/torch.h>

#include "covey/env/vector_env.h"

namespace covey::policy {

torch::Tensor obs_tensor(const VectorEnv& env, int group, torch::Device device);        // [B, A, obs]
torch::Tensor final_obs_tensor(const VectorEnv& env, int group, torch::Device device);  // [B, A, obs]
torch::Tensor state_tensor(const VectorEnv& env, torch::Device device);                 // [B, S]
torch::Tensor final_state_tensor(const VectorEnv& env, torch::Device device);           // [B, S]
// [B, A, n] uint8, or an undefined tensor when the group has no action mask.
torch::Tensor action_mask_tensor(const VectorEnv& env, int group, torch::Device device);
torch::Tensor active_tensor(const VectorEnv& env, int group);                           // [B, A] uint8 (CPU)
// Who acts at the next step (VectorEnv: agents that end while their episode goes on).
torch::Tensor acting_tensor(const VectorEnv& env, int group);                           // [B, A] uint8 (CPU)
torch::Tensor reward_tensor(const VectorEnv& env, int group);                           // [B, A] float64 (CPU)
torch::Tensor terminated_tensor(const VectorEnv& env, int group);                       // [B, A] uint8 (CPU)
torch::Tensor truncated_tensor(const VectorEnv& env, int group);                        // [B, A] uint8 (CPU)
torch::Tensor episode_ended_tensor(const VectorEnv& env);                               // [B] uint8 (CPU)

// A group's entity set (covey/env/spec.h, EntitySpec), for a VectorEnv made with entities
// requested: features [B, A, E, F] float32, mask [B, A, E] uint8, kind [B, A, E] int32.
// InputError naming the group when its entity buffers are not filled.
struct EntityTensors {
  torch::Tensor features, mask, kind;
};
EntityTensors entity_tensors(const VectorEnv& env, int group, torch::Device device);
EntityTensors final_entity_tensors(const VectorEnv& env, int group, torch::Device device);

// Writes a group's actions (int64 [B, A] for Discrete, float [B, A, d] for Box, any device) into
// the env's action buffer.
void write_actions(VectorEnv& env, int group, const torch::Tensor& actions);

}  // namespace covey::policy
