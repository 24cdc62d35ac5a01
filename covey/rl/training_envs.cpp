#include "covey/rl/training_envs.h"

#include <limits>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey::rl {

TrainingEnvs::TrainingEnvs(const EnvFactory& factory, int64_t num_envs, int threads, uint64_t seed,
                           std::vector<GroupControl> control)
    : env_(factory, num_envs, seed, threads),
      control_(std::move(control)),
      fixed_rng_(derive_seed(seed, 0x6669786564ULL)),  // "fixed"
      tally_(env_) {}

void TrainingEnvs::act_scripted(int group) {
  control_[group].scripted->act(env_, group, std::span<FastRandom>(&fixed_rng_, 1));
}

void TrainingEnvs::step() {
  env_.step();
  env_steps_ += env_.num_envs();
  tally_.add_step(env_, env_steps_);
}

void save_envs_and_tally(const VectorEnv& env, const EpisodeTally& tally, int64_t env_steps, nlohmann::json& out) {
  out["env"] = env.save_state();
  out["env_steps"] = env_steps;
  tally.save_json(out);
}

void load_envs_and_tally(const nlohmann::json& state, const std::string& where, VectorEnv& env, EpisodeTally& tally,
                         int64_t& env_steps) {
  const int64_t steps =
      json_integer_in(json_field(state, "env_steps", where), 0, std::numeric_limits<int64_t>::max(), where + ".env_steps");
  // The tally is read into a copy, committed only once the envs have read theirs (each reader
  // keeps its object unchanged when it throws).
  EpisodeTally loaded = tally;
  loaded.load_json(state, where, steps);  // an episode lasts an env-step at least
  env.load_state(json_field(state, "env", where));
  tally = std::move(loaded);
  env_steps = steps;
}

void TrainingEnvs::save_json(nlohmann::json& out) const {
  save_envs_and_tally(env_, tally_, env_steps_, out);
  out["fixed_rng"] = fixed_rng_.state();
}

void TrainingEnvs::load_json(const nlohmann::json& state, const std::string& where) {
  const auto rng = json_random_state(json_field(state, "fixed_rng", where), where + ".fixed_rng");
  load_envs_and_tally(state, where, env_, tally_, env_steps_);
  fixed_rng_.set_state(rng);
}

EpisodeTally::EpisodeTally(const VectorEnv& env) : returns_(env) {
  stats_.return_sum.assign(env.spec().groups.size(), 0.0);
  stats_.metric_sum.assign(static_cast<size_t>(env.spec().num_metrics()), 0.0);
}

void EpisodeTally::add_step(const VectorEnv& env, int64_t env_steps) {
  returns_.add_step(env);
  const int64_t metrics = env.spec().num_metrics();
  for (int64_t k = 0; k < env.num_envs(); ++k) {
    if (!env.episode_ended()[k]) continue;
    const auto group_returns = returns_.finish(k);
    stats_.records.push_back(static_cast<double>(env_steps));
    for (size_t g = 0; g < group_returns.size(); ++g) {
      stats_.return_sum[g] += group_returns[g];
      stats_.records.push_back(group_returns[g]);
    }
    for (int64_t m = 0; m < metrics; ++m) {
      const double v = env.final_metrics()[k * metrics + m];
      stats_.metric_sum[m] += v;
      stats_.records.push_back(v);
    }
    ++stats_.episodes;
  }
}

EpisodeStats EpisodeTally::take() {
  EpisodeStats out = stats_;
  stats_.episodes = 0;
  std::fill(stats_.return_sum.begin(), stats_.return_sum.end(), 0.0);
  std::fill(stats_.metric_sum.begin(), stats_.metric_sum.end(), 0.0);
  stats_.records.clear();
  return out;
}

void EpisodeTally::save_json(nlohmann::json& out) const {
  // Episode statistics not yet taken are part of the state: a resumed run's next log row must
  // count the same episodes.
  out["partial_returns"] = returns_.partial();
  out["pending_episodes"] = stats_.episodes;
  out["pending_return_sum"] = stats_.return_sum;
  out["pending_metric_sum"] = stats_.metric_sum;
  out["pending_records"] = stats_.records;
}

void EpisodeTally::load_json(const nlohmann::json& state, const std::string& where, int64_t max_episodes) {
  const auto partial = json_numbers(json_field(state, "partial_returns", where), where + ".partial_returns",
                                    static_cast<long>(returns_.partial().size()));
  const int64_t episodes =
      json_integer_in(json_field(state, "pending_episodes", where), 0, max_episodes, where + ".pending_episodes");
  const auto return_sum = json_numbers(json_field(state, "pending_return_sum", where), where + ".pending_return_sum",
                                       static_cast<long>(stats_.return_sum.size()));
  const auto metric_sum = json_numbers(json_field(state, "pending_metric_sum", where), where + ".pending_metric_sum",
                                       static_cast<long>(stats_.metric_sum.size()));
  // Checkpoints written before episode records existed have none: their pending episodes are
  // counted but not listed, and a run resumed from one saves fewer records than episodes until
  // they are taken (the episode log refuses such a state; nothing else reads the records). The
  // records are counted by division, which no count can overflow.
  std::vector<double> records;
  if (state.contains("pending_records")) {
    records = json_numbers(state["pending_records"], where + ".pending_records");
    const auto record_size = static_cast<size_t>(1 + return_sum.size() + metric_sum.size());
    if (records.size() % record_size != 0 || records.size() / record_size > static_cast<size_t>(episodes)) {
      throw InputError(where + ".pending_records must hold " + std::to_string(record_size) +
                       " numbers for each of at most " + std::to_string(episodes) + " pending_episodes, got " +
                       std::to_string(records.size()));
    }
  }
  returns_.set_partial(partial);
  stats_.records = std::move(records);
  stats_.episodes = episodes;
  stats_.return_sum = return_sum;
  stats_.metric_sum = metric_sum;
}

}  // namespace covey::rl
