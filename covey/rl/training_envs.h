// What every training loop's env side shares, whichever family learns: the envs a run steps, the
// groups that do not learn acting by their ScriptedPolicy, the env-step counter, and the tally of
// completed episodes, with their part of a checkpoint's state.json.
//
// load_json() reads that part whole or not at all: a field that is missing, of the wrong type or
// size, or out of range is an InputError naming it, and the object keeps its state. No LibTorch:
// the fuzz harness runner_state reads state.json's runner fields through this code.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/random.h"
#include "covey/env/episode_returns.h"
#include "covey/env/scripted_policy.h"
#include "covey/env/vector_env.h"

namespace covey::rl {

struct GroupControl {
  bool learns = true;
  std::shared_ptr<const ScriptedPolicy> scripted;  // when it does not learn
};

struct EpisodeStats {
  int64_t episodes = 0;
  std::vector<double> return_sum;  // per spec group
  std::vector<double> metric_sum;  // per spec metric
  // Each episode on its own, in the order they ended (env order within a step), record_size()
  // numbers each: the env-steps counted when it ended, each group's return, each metric.
  std::vector<double> records;
  static int64_t record_size(const EnvSpec& spec) {
    return 1 + static_cast<int64_t>(spec.groups.size()) + spec.num_metrics();
  }
};

// The episodes a training loop completes, in covey's return definition: add_step() after every
// env.step() adds the step's rewards and counts each episode that ended (its group returns and
// final metrics, summed and one by one); take() hands the completed ones over and starts counting
// afresh; pending() is how many it would hand over now.
// save_json()/load_json() cover the partial returns and the completed episodes not yet taken,
// so a resumed run's next log row counts the same episodes; load_json() takes at most
// max_episodes of them.
class EpisodeTally {
 public:
  explicit EpisodeTally(const VectorEnv& env);
  // env_steps: the run's env-steps counted with this step (what an episode's record holds).
  void add_step(const VectorEnv& env, int64_t env_steps);
  EpisodeStats take();
  int64_t pending() const { return stats_.episodes; }
  void save_json(nlohmann::json& out) const;  // adds partial_returns and pending_* to `out`
  void load_json(const nlohmann::json& state, const std::string& where, int64_t max_episodes);

 private:
  EpisodeReturns returns_;
  EpisodeStats stats_;
};

// A runner's env side in its JSON: keys env, env_steps and the tally's. load_envs_and_tally()
// reads them whole or not at all (InputError naming the field; nothing changed when it throws).
void save_envs_and_tally(const VectorEnv& env, const EpisodeTally& tally, int64_t env_steps, nlohmann::json& out);
void load_envs_and_tally(const nlohmann::json& state, const std::string& where, VectorEnv& env, EpisodeTally& tally,
                         int64_t& env_steps);

// The envs a training run steps, with what every family's collection shares: the groups that do
// not learn (acting with their ScriptedPolicy from one generator), the env-step counter and the
// episode tally. save_json()/load_json() cover all of it (keys env, env_steps, fixed_rng and the
// tally's), so a resumed run steps on exactly.
class TrainingEnvs {
 public:
  TrainingEnvs(const EnvFactory& factory, int64_t num_envs, int threads, uint64_t seed,
               std::vector<GroupControl> control);
  VectorEnv& env() { return env_; }
  const VectorEnv& env() const { return env_; }
  const std::vector<GroupControl>& control() const { return control_; }
  int64_t env_steps() const { return env_steps_; }

  void act_scripted(int group);  // a group that does not learn writes its actions
  void step();                   // every env steps; counts the env-steps and the episodes that ended
  EpisodeStats take_episode_stats() { return tally_.take(); }
  int64_t pending_episodes() const { return tally_.pending(); }

  void save_json(nlohmann::json& out) const;
  void load_json(const nlohmann::json& state, const std::string& where);  // InputError naming the field

 private:
  VectorEnv env_;
  std::vector<GroupControl> control_;
  FastRandom fixed_rng_;
  int64_t env_steps_ = 0;
  EpisodeTally tally_;
};

}  // namespace covey::rl
