#include "covey/train/evaluator.h"

#include <chrono>

#include "covey/eval/evaluate.h"

namespace covey::train {

Evaluator::Evaluator(const config::RunConfig& config, const EnvSpec& spec, std::vector<int> learning_groups)
    : factory_(config.env_name, config.resolved_eval_env_params()),
      spec_(spec),
      learning_groups_(std::move(learning_groups)),
      validation_from_(config.train.get_int("validation_seeds_from")),
      validation_step_(config.train.get_int("validation_seeds_step")),
      eval_from_(config.train.get_int("eval_seeds_from")),
      eval_step_(config.train.get_int("eval_seeds_step")),
      seed_(static_cast<uint64_t>(config.train.get_int("eval_seed"))),
      num_envs_(config.train.get_int("eval_num_envs")),
      threads_(static_cast<int>(config.env.get_int("threads"))) {}

nlohmann::ordered_json Evaluator::evaluate(algos::TrainingAlgorithm& algorithm, int64_t episodes, When when,
                                           LoopState& state) const {
  const auto start = std::chrono::steady_clock::now();
  const auto actors = algorithm.actors();
  eval::EvalOptions o;
  o.episodes = episodes;
  const bool held_out = when == When::kDuringTraining && validation_from_ >= 0;
  const int64_t from = held_out ? validation_from_ : eval_from_;
  const int64_t step = held_out ? validation_step_ : eval_step_;
  if (from >= 0) {
    for (int64_t j = 0; j < episodes; ++j) o.episode_seeds.push_back(static_cast<uint64_t>(from + j * step));
  }
  o.seed = seed_;
  o.num_envs = num_envs_;
  o.threads = threads_;
  auto report = eval::eval_report(spec_, eval::evaluate(factory_, actors, o), o);
  state.eval_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

double Evaluator::team_return(const nlohmann::ordered_json& report) const {
  double sum = 0;
  for (int g : learning_groups_) sum += report["groups"][spec_.groups[g].name]["return_mean"].get<double>();
  return sum / static_cast<double>(learning_groups_.size());
}

}  // namespace covey::train
