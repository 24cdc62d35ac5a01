#include "covey/policy/acting.h"

#include <algorithm>

#include "covey/core/error.h"

namespace covey::policy {

namespace {

template <class T>
torch::Tensor wrap(const std::vector<T>& data, std::vector<int64_t> shape, torch::ScalarType type) {
  return torch::from_blob(const_cast<T*>(data.data()), shape, torch::TensorOptions().dtype(type));
}

}  // namespace

namespace {

EntityTensors wrap_entities(const VectorEnv& env, int group, torch::Device device, bool final) {
  const auto& g = env.spec().groups[group];
  if (!env.has_entities(group)) {
    throw InputError("group " + g.name + " of " + env.spec().name +
                     (g.has_entities() ? " has an entity set, but this batch of envs was made without entities"
                                       : " has no entity set"));
  }
  const auto& buffers = env.group(group);
  const int64_t b = env.num_envs(), a = g.num_agents(), e = g.entities.max_entities;
  return {wrap(final ? buffers.final_entities : buffers.entities, {b, a, e, g.entities.feature_size()}, torch::kFloat32)
              .to(device),
          wrap(final ? buffers.final_entity_mask : buffers.entity_mask, {b, a, e}, torch::kUInt8).to(device),
          wrap(final ? buffers.final_entity_kind : buffers.entity_kind, {b, a, e}, torch::kInt32).to(device)};
}

}  // namespace

EntityTensors entity_tensors(const VectorEnv& env, int group, torch::Device device) {
  return wrap_entities(env, group, device, false);
}

EntityTensors final_entity_tensors(const VectorEnv& env, int group, torch::Device device) {
  return wrap_entities(env, group, device, true);
}

torch::Tensor obs_tensor(const VectorEnv& env, int group, torch::Device device) {
  const auto& g = env.spec().groups[group];
  return wrap(env.group(group).obs, {env.num_envs(), g.num_agents(), g.obs_size()}, torch::kFloat32).to(device);
}

torch::Tensor final_obs_tensor(const VectorEnv& env, int group, torch::Device device) {
  const auto& g = env.spec().groups[group];
  return wrap(env.group(group).final_obs, {env.num_envs(), g.num_agents(), g.obs_size()}, torch::kFloat32)
      .to(device);
}

torch::Tensor state_tensor(const VectorEnv& env, torch::Device device) {
  return wrap(env.state(), {env.num_envs(), env.spec().state_size()}, torch::kFloat32).to(device);
}

torch::Tensor final_state_tensor(const VectorEnv& env, torch::Device device) {
  return wrap(env.final_state(), {env.num_envs(), env.spec().state_size()}, torch::kFloat32).to(device);
}

torch::Tensor action_mask_tensor(const VectorEnv& env, int group, torch::Device device) {
  const auto& g = env.spec().groups[group];
  if (!g.has_action_mask) return {};
  return wrap(env.group(group).action_mask, {env.num_envs(), g.num_agents(), g.action_space.n()}, torch::kUInt8)
      .to(device);
}

torch::Tensor active_tensor(const VectorEnv& env, int group) {
  return wrap(env.group(group).active, {env.num_envs(), env.spec().groups[group].num_agents()}, torch::kUInt8);
}

torch::Tensor acting_tensor(const VectorEnv& env, int group) {
  return wrap(env.group(group).acting, {env.num_envs(), env.spec().groups[group].num_agents()}, torch::kUInt8);
}

torch::Tensor reward_tensor(const VectorEnv& env, int group) {
  return wrap(env.group(group).reward, {env.num_envs(), env.spec().groups[group].num_agents()}, torch::kFloat64);
}

torch::Tensor terminated_tensor(const VectorEnv& env, int group) {
  return wrap(env.group(group).terminated, {env.num_envs(), env.spec().groups[group].num_agents()},
              torch::kUInt8);
}

torch::Tensor truncated_tensor(const VectorEnv& env, int group) {
  return wrap(env.group(group).truncated, {env.num_envs(), env.spec().groups[group].num_agents()},
              torch::kUInt8);
}

torch::Tensor episode_ended_tensor(const VectorEnv& env) {
  return wrap(env.episode_ended(), {env.num_envs()}, torch::kUInt8);
}

void write_actions(VectorEnv& env, int group, const torch::Tensor& actions) {
  const auto& g = env.spec().groups[group];
  const int64_t b = env.num_envs(), a = g.num_agents();
  if (g.action_space.is_discrete()) {
    torch::from_blob(env.discrete_actions(group), {b, a}, torch::kInt32).copy_(actions);
  } else {
    torch::from_blob(env.box_actions(group), {b, a, g.action_size()}, torch::kFloat32).copy_(actions);
  }
}

}  // namespace covey::policy
