// The off-policy family as a TrainingAlgorithm: one vector step per iterate(), stored in each
// learner's TransitionReplay, then the updates each learner owes (covey/algos/off_policy.h).
#include <cmath>
#include <map>
#include <stdexcept>

#include "covey/algos/maddpg.h"
#include "covey/algos/off_policy.h"
#include "covey/algos/training_algorithm.h"
#include "covey/algos/value_based.h"
#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey::algos {

namespace {

// One learner of the team with its replay, which stores `stored` (spec group indices) while the
// learner's models act for `trains`.
struct Part {
  std::unique_ptr<OffPolicyLearner> learner;
  std::vector<int> stored, trains;
  std::unique_ptr<rl::TransitionReplay> replay;
  double owed_updates = 0;  // updates_per_step accumulated and not yet made
};

class OffPolicyTraining final : public TrainingAlgorithm {
 public:
  OffPolicyTraining(std::vector<Part> parts, const TrainingSetup& setup)
      : parts_(std::move(parts)),
        envs_(*setup.factory, setup.learner.num_envs, setup.threads, setup.seed, setup.control),
        device_(setup.learner.device),
        learning_groups_(setup.learner.learning_groups) {
    for (auto& part : parts_) {
      part.replay = std::make_unique<rl::TransitionReplay>(setup.learner.spec, part.stored, setup.learner.num_envs,
                                                           part.learner->schedule().buffer_size, device_);
    }
    // The acting networks in spec order, whichever learner trains them.
    std::map<int, nn::GroupActorCritic> by_group;
    for (auto& part : parts_) {
      for (size_t k = 0; k < part.trains.size(); ++k) by_group.emplace(part.trains[k], part.learner->model(k));
    }
    for (int g : learning_groups_) {
      if (!by_group.count(g)) throw std::logic_error("a learning group has no learner");
      models_.push_back(by_group.at(g));
    }
  }

  int64_t env_steps() const override { return envs_.env_steps(); }
  int64_t gradient_updates() const override { return gradient_updates_; }

  std::map<std::string, double> iterate() override {
    VectorEnv& env = envs_.env();
    for (auto& part : parts_) part.replay->begin_step(env);
    std::map<int, torch::Tensor> actions;  // by spec group
    for (auto& part : parts_) {
      const auto acted = part.learner->explore(env, envs_.env_steps());
      for (size_t k = 0; k < acted.size(); ++k) actions[part.trains[k]] = acted[k];
    }
    for (size_t g = 0; g < envs_.control().size(); ++g) {
      if (!envs_.control()[g].learns) envs_.act_scripted(static_cast<int>(g));
    }
    envs_.step();
    for (auto& part : parts_) {
      std::vector<torch::Tensor> stored;
      for (int g : part.stored) stored.push_back(actions.at(g));
      part.replay->end_step(env, stored);
    }

    std::map<std::string, double> stats;
    for (auto& part : parts_) {
      const ReplaySchedule& s = part.learner->schedule();
      if (part.replay->size() < s.learning_starts) continue;
      part.owed_updates += s.updates_per_step;
      std::map<std::string, double> sums;
      int64_t updates = 0;
      while (part.owed_updates >= 1.0) {
        for (const auto& [k, v] : part.learner->update(*part.replay)) sums[k] += v;
        part.owed_updates -= 1.0;
        ++updates;
        ++gradient_updates_;
      }
      for (const auto& [k, v] : sums) stats[k] = v / static_cast<double>(updates);
    }
    return stats;
  }

  std::vector<std::string> stat_names() const override {
    std::vector<std::string> names;
    for (const auto& part : parts_) {
      for (auto& n : part.learner->stat_names()) names.push_back(std::move(n));
    }
    return names;
  }
  rl::EpisodeStats take_episode_stats() override { return envs_.take_episode_stats(); }
  int64_t pending_episodes() const override { return envs_.pending_episodes(); }

  std::vector<std::shared_ptr<policy::Actor>> actors() override { return group_actors(envs_.control(), models_, device_); }

  std::string non_finite_parameter() override {
    return first_non_finite_parameter(models_, envs_.env().spec(), learning_groups_);
  }

  nlohmann::json model_json(size_t i) override { return nn::options_to_json(models_[i]->options()); }

  // One learner writes into the archive itself. Several write into "learner/<k>" each, and the
  // acting networks are copied to "model/<group>", where policy loading reads them.
  void save(torch::serialize::OutputArchive& archive) override {
    if (parts_.size() == 1) {
      save_part(parts_[0], archive);
      return;
    }
    for (size_t k = 0; k < parts_.size(); ++k) {
      torch::serialize::OutputArchive a;
      save_part(parts_[k], a);
      archive.write("learner/" + std::to_string(k), a);
    }
    const EnvSpec& spec = envs_.env().spec();
    for (size_t i = 0; i < models_.size(); ++i) {
      torch::serialize::OutputArchive a;
      models_[i]->save(a);
      archive.write("model/" + spec.groups[learning_groups_[i]].name, a);
    }
  }
  void load(torch::serialize::InputArchive& archive) override {
    if (parts_.size() == 1) {
      load_part(parts_[0], archive);
      return;
    }
    for (size_t k = 0; k < parts_.size(); ++k) {
      torch::serialize::InputArchive a;
      archive.read("learner/" + std::to_string(k), a);
      load_part(parts_[k], a);
    }
  }

  // owed_updates: a number with one learner, one per learner with several.
  nlohmann::json save_state() const override {
    nlohmann::json owed = nlohmann::json::array();
    for (const auto& part : parts_) owed.push_back(part.owed_updates);
    nlohmann::json out = {{"owed_updates", parts_.size() == 1 ? owed[0] : owed}, {"gradient_updates", gradient_updates_}};
    envs_.save_json(out);
    return out;
  }
  void load_state(const nlohmann::json& state) override {
    const std::string where = "runner state";
    const nlohmann::json& owed_json = json_field(state, "owed_updates", where);
    std::vector<double> owed;
    if (parts_.size() == 1) {
      owed.push_back(json_number(owed_json, where + ".owed_updates"));
    } else {
      const auto& list = json_array(owed_json, where + ".owed_updates");
      if (list.size() != parts_.size()) {
        throw InputError(where + ".owed_updates: " + std::to_string(list.size()) + " entries for " +
                         std::to_string(parts_.size()) + " learners");
      }
      for (size_t k = 0; k < list.size(); ++k) owed.push_back(json_number(list[k], where + ".owed_updates[]"));
    }
    const int64_t made = json_integer(json_field(state, "gradient_updates", where), where + ".gradient_updates");
    envs_.load_json(state, where);
    for (size_t k = 0; k < parts_.size(); ++k) parts_[k].owed_updates = owed[k];
    gradient_updates_ = made;
  }

 private:
  static void save_part(Part& part, torch::serialize::OutputArchive& archive) {
    part.learner->save(archive);
    if (part.learner->schedule().checkpoint_replay) part.replay->save(archive);
  }
  static void load_part(Part& part, torch::serialize::InputArchive& archive) {
    part.learner->load(archive);
    if (part.learner->schedule().checkpoint_replay) part.replay->load(archive);
  }

  std::vector<Part> parts_;
  rl::TrainingEnvs envs_;
  torch::Device device_;
  std::vector<int> learning_groups_;
  std::vector<nn::GroupActorCritic> models_;  // the acting networks per learning group (shared modules)
  int64_t gradient_updates_ = 0;
};

}  // namespace

std::unique_ptr<TrainingAlgorithm> off_policy_training(const std::string& algo, const TrainingSetup& setup) {
  const LearnerSetup& team = setup.learner;
  // Each learning group's algorithm, and the team's value-based and MADDPG-family groups.
  auto algo_of = [&](size_t i) { return i < team.group_algos.size() ? team.group_algos[i] : algo; };
  auto params_of = [&](size_t i) { return i < team.group_params.size() ? team.group_params[i] : team.params; };
  std::vector<size_t> value_based, actor_critic;
  for (size_t i = 0; i < team.learning_groups.size(); ++i) {
    (is_maddpg_family(algo_of(i)) ? actor_critic : value_based).push_back(i);
  }
  std::vector<Part> parts;
  if (!value_based.empty()) {
    // One learner, one mixer, over the value-based groups (config validation gives them one
    // algorithm and one [algo_params]).
    LearnerSetup s = team;
    s.learning_groups.clear();
    s.group_algos.clear();
    s.group_params.clear();
    for (size_t i : value_based) s.learning_groups.push_back(team.learning_groups[i]);
    s.params = params_of(value_based[0]);
    Part part;
    part.learner = make_value_based(s, parse_mixer(algo_of(value_based[0])));
    part.stored = part.trains = s.learning_groups;
    parts.push_back(std::move(part));
  }
  if (!actor_critic.empty()) {
    LearnerSetup s = team;
    s.params = params_of(actor_critic[0]);
    Part part;
    part.learner = make_maddpg_family(s, parse_maddpg_variant(algo_of(actor_critic[0])),
                                      parts.empty() ? nullptr : parts[0].learner.get());
    part.stored = team.learning_groups;
    for (size_t i : actor_critic) part.trains.push_back(team.learning_groups[i]);
    parts.push_back(std::move(part));
  }
  return std::make_unique<OffPolicyTraining>(std::move(parts), setup);
}

}  // namespace covey::algos
