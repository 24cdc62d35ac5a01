// The on-policy family as a TrainingAlgorithm: OnPolicyRunner collects into GroupRollouts with
// the learner's models, then the learner updates once.
#include <cmath>

#include "covey/train/algorithm.h"

namespace covey::train {

namespace {

class OnPolicyTraining final : public TrainingAlgorithm {
 public:
  OnPolicyTraining(std::unique_ptr<algos::OnPolicyLearner> learner, const TrainingSetup& setup)
      : learner_(std::move(learner)), control_(setup.control) {
    const auto& s = setup.learner;
    for (size_t i = 0; i < learner_->num_models(); ++i) {
      rollouts_.emplace_back(s.spec.groups[s.learning_groups[i]], learner_->model(i), learner_->rollout_steps(),
                             s.num_envs, s.device);
      models_.push_back(learner_->model(i));
    }
    runner_ = std::make_unique<OnPolicyRunner>(*setup.factory, s.num_envs, setup.threads, setup.seed, control_, s.device);
  }

  int64_t env_steps() const override { return runner_->env_steps(); }
  std::map<std::string, double> iterate() override {
    runner_->collect(models_, rollouts_);
    return learner_->update(rollouts_);
  }
  std::vector<std::string> stat_names() const override { return learner_->stat_names(); }
  EpisodeStats take_episode_stats() override { return runner_->take_episode_stats(); }

  std::vector<eval::GroupActor> actors() override {
    std::vector<eval::GroupActor> out(control_.size());
    size_t learner = 0;
    for (size_t g = 0; g < control_.size(); ++g) {
      if (control_[g].learns) {
        out[g].model = learner_->model(learner++);
      } else {
        out[g].fixed = control_[g].fixed;
      }
    }
    return out;
  }

  std::string non_finite_parameter() override {
    for (size_t i = 0; i < learner_->num_models(); ++i) {
      for (const auto& p : learner_->model(i)->named_parameters()) {
        if (!torch::isfinite(p.value()).all().item<bool>()) {
          return p.key() + " of group " + runner_->env().spec().groups[learner_->learning_groups()[i]].name;
        }
      }
    }
    return "";
  }

  nlohmann::json model_json(size_t i) override { return nn::options_to_json(learner_->model(i)->options()); }
  void save(torch::serialize::OutputArchive& archive) override { learner_->save(archive); }
  void load(torch::serialize::InputArchive& archive) override { learner_->load(archive); }
  nlohmann::json save_state() const override { return runner_->save_state(); }
  void load_state(const nlohmann::json& state) override { runner_->load_state(state); }

 private:
  std::unique_ptr<algos::OnPolicyLearner> learner_;
  std::vector<GroupControl> control_;
  std::vector<GroupRollout> rollouts_;
  std::vector<nn::GroupActorCritic> models_;
  std::unique_ptr<OnPolicyRunner> runner_;
};

}  // namespace

std::unique_ptr<TrainingAlgorithm> on_policy_training(std::unique_ptr<algos::OnPolicyLearner> learner,
                                                      const TrainingSetup& setup) {
  return std::make_unique<OnPolicyTraining>(std::move(learner), setup);
}

}  // namespace covey::train
