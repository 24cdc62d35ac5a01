// Policy: a trained team's policies, loaded from a checkpoint, acting on raw observations with no
// trainer, optimiser or env attached (what a deployment needs).
//
// Policy::load(path) takes an exported policy file (covey/policy/policy_file.h), a checkpoint
// directory or a run directory (its checkpoints/best/ when the run chose a policy by validation,
// else its newest checkpoint), and reads policy.json (the env's name and parameters, each group's
// policy and model options) and the networks (learner.pt in a checkpoint); bad or missing files are
// InputErrors naming the file. save(file) writes the policy file: policy.json and the learned
// groups' networks, without the trainer's state (optimisers, replay, critics of the off-policy
// families).
//
// act(group, obs) maps one env's observations of a group, [agents * obs_size] floats, to its
// greedy actions (argmax, or the Gaussian mean clipped to the Box): ints for a Discrete group,
// [agents * action_size] floats for a Box group. Groups that did not learn (policy random or noop)
// have no network: act() on them throws. The batched form takes [M, agents, obs] tensors; for a
// network that reads any team size (a set encoder over packed entity sets, docs/encoders.md) it
// takes another team's [M, agents', entities' * (features + 2)] too.
// A recurrent policy keeps a hidden state per env: start it with initial_hidden(group, M), pass
// it to every act(), and zero its rows where an episode starts; the single-env forms refuse a
// recurrent policy. A stateful team (a networked one, covey/policy/networked_team.h) carries LSTM states,
// fingerprints and channels: act() on it throws; team_actor(group, M, seed) gives its deployment
// form (TeamActor: act on [M, agents, obs], then stepped(ended)), and covey eval acts through
// actors(). Each algorithm family's loader (covey/policy/loader.h) reads its own groups.
// Thread safety: a Policy does not change after load(), so threads may call act() and the one-env
// forms at once, each on its own observations and hidden state; a TeamActor is one thread's.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "covey/nn/actor_critic.h"
#include "covey/policy/actor.h"

namespace covey::policy {

class Policy {
 public:
  static Policy load(const std::string& path, torch::Device device = torch::kCPU);

  void save(const std::string& file) const;

  // The checkpoint directory or policy file it was loaded from.
  const std::string& checkpoint() const { return checkpoint_; }
  const std::string& env_name() const { return env_name_; }
  const std::map<std::string, std::string>& env_params() const { return env_params_; }
  int64_t env_steps() const { return env_steps_; }
  // The BLAS kernels it was trained with, "openblas" or "avx512" (covey/train/process_setup.h): a
  // program that evaluates it selects them first to reproduce the run's own evaluations exactly.
  const std::string& blas_kernels() const { return blas_kernels_; }
  size_t num_groups() const { return groups_.size(); }
  const std::string& group_name(size_t g) const { return groups_[g].name; }
  bool learned(size_t g) const { return groups_[g].model || groups_[g].team; }

  std::vector<int64_t> act_discrete(size_t group, std::span<const float> obs,
                                    std::span<const uint8_t> action_mask = {}) const;
  std::vector<float> act_box(size_t group, std::span<const float> obs) const;
  // obs [M, agents, obs_size] -> int64 [M, agents] or float [M, agents, d] (clipped to the Box).
  // sample: a draw from the policy's distribution (torch's default generator, as
  // torch::manual_seed seeds it) instead of its mode.
  torch::Tensor act(size_t group, const torch::Tensor& obs, const torch::Tensor& action_mask = {},
                    torch::Tensor* hidden = nullptr, bool sample = false) const;
  // A learned group's network (InputError for a team or a group that did not learn).
  nn::GroupActorCritic model(size_t group) const { return learned_group(group).model; }
  bool recurrent(size_t group) const { return groups_[group].model && groups_[group].model->recurrent(); }
  // zeros [rows, agents, hidden]; agents 0: the trained team's count.
  torch::Tensor initial_hidden(size_t group, int64_t rows, int64_t agents = 0) const;

  // Why this policy cannot act in `env` (the trained env with other parameters), or "" when it
  // can: the same groups with the same action spaces, each group with its trained agents and
  // observation size, or a learned group whose network reads any team size
  // (GroupActorCritic::reads_any_team_size) observing packed entity sets of its feature size.
  std::string unfit_reason(const EnvSpec& env) const;

  bool networked(size_t group) const { return group < groups_.size() && groups_[group].team != nullptr; }
  // A team group acting on M envs; InputError for any other group.
  std::unique_ptr<TeamActor> team_actor(size_t group, int64_t envs, uint64_t seed = 0) const;

  // How each group acts in an evaluation (covey eval), one fresh actor per group.
  std::vector<std::shared_ptr<Actor>> actors() const;

 private:
  struct Group {
    std::string name;
    std::string policy;  // learn | random | noop
    nn::GroupActorCritic model{nullptr};
    std::shared_ptr<TeamPolicy> team;  // a stateful team (acts through team_actor() and actors())
    std::shared_ptr<torch::nn::Module> network;  // what save() writes: the model's or the team's
    std::shared_ptr<const ScriptedPolicy> scripted;  // a group that did not learn
  };
  // policy.json's content and the networks' archive, from either kind of source (`where` names it).
  static Policy from_parts(std::string source, nlohmann::json manifest, torch::serialize::InputArchive& archive,
                           torch::Device device, const std::string& where);
  const Group& learned_group(size_t g) const;
  // One env's observations of a group as a [1, agents, obs_size] view; InputError on a wrong size.
  static torch::Tensor one_env_obs(const Group& g, std::span<const float> obs);

  std::string checkpoint_;
  nlohmann::json manifest_;  // policy.json
  std::string env_name_;
  std::map<std::string, std::string> env_params_;
  int64_t env_steps_ = 0;
  std::string blas_kernels_ = "openblas";
  torch::Device device_ = torch::kCPU;
  std::vector<Group> groups_;
};

}  // namespace covey::policy
