// The on-policy family as a TrainingAlgorithm: rl::OnPolicyRunner collects into GroupRollouts with
// the learner's models, then the learner updates once.
#include <cmath>

#include "covey/algos/training_algorithm.h"

namespace covey::algos {

namespace {

class OnPolicyTraining final : public TrainingAlgorithm {
 public:
  OnPolicyTraining(std::unique_ptr<OnPolicyLearner> learner, const TrainingSetup& setup)
      : learner_(std::move(learner)), control_(setup.control), device_(setup.learner.device) {
    const auto& s = setup.learner;
    for (size_t i = 0; i < learner_->num_models(); ++i) {
      rollouts_.emplace_back(s.spec.groups[s.learning_groups[i]], learner_->model(i), learner_->rollout_steps(),
                             s.num_envs, s.device);
      models_.push_back(learner_->model(i));
    }
    runner_ = std::make_unique<rl::OnPolicyRunner>(*setup.factory, s.num_envs, setup.threads, setup.seed, control_, s.device);
  }

  int64_t env_steps() const override { return runner_->env_steps(); }
  // Every iteration collects the same number of env-steps.
  int64_t gradient_updates() const override {
    return runner_->env_steps() / (runner_->env().num_envs() * learner_->rollout_steps()) *
           learner_->gradient_steps_per_update();
  }
  std::map<std::string, double> iterate() override {
    runner_->collect(models_, rollouts_);
    return learner_->update(rollouts_);
  }
  std::vector<std::string> stat_names() const override { return learner_->stat_names(); }
  void profile_into(Profile* profile) override {
    runner_->profile_into(profile);
    learner_->profile_into(profile);
  }
  rl::EpisodeStats take_episode_stats() override { return runner_->take_episode_stats(); }
  int64_t pending_episodes() const override { return runner_->pending_episodes(); }

  std::vector<std::shared_ptr<policy::Actor>> actors() override { return group_actors(control_, models_, device_); }

  std::string non_finite_parameter() override {
    return first_non_finite_parameter(models_, runner_->env().spec(), learner_->learning_groups());
  }

  nlohmann::json model_json(size_t i) override { return nn::options_to_json(learner_->model(i)->options()); }
  void save(torch::serialize::OutputArchive& archive) override { learner_->save(archive); }
  void load(torch::serialize::InputArchive& archive) override { learner_->load(archive); }
  nlohmann::json save_state() const override { return runner_->save_state(); }
  void load_state(const nlohmann::json& state) override { runner_->load_state(state); }

 private:
  std::unique_ptr<OnPolicyLearner> learner_;
  std::vector<rl::GroupControl> control_;
  torch::Device device_;
  std::vector<rl::GroupRollout> rollouts_;
  std::vector<nn::GroupActorCritic> models_;
  std::unique_ptr<rl::OnPolicyRunner> runner_;
};

}  // namespace

std::unique_ptr<TrainingAlgorithm> on_policy_training(std::unique_ptr<OnPolicyLearner> learner,
                                                      const TrainingSetup& setup) {
  return std::make_unique<OnPolicyTraining>(std::move(learner), setup);
}

}  // namespace covey::algos
