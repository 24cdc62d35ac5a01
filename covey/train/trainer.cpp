#include "covey/train/trainer.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include "covey/train/algorithm_setup.h"
#include "covey/train/checkpoint.h"
#include "covey/train/checkpointer.h"
#include "covey/train/episode_log.h"
#include "covey/train/evaluator.h"
#include "covey/train/loop_state.h"
#include "covey/train/metrics_log.h"
#include "covey/train/policy_selector.h"
#include "covey/train/progress.h"

namespace covey::train {

const char* stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::kBudget: return "budget";
    case StopReason::kStopAtReturn: return "stop_at_return";
  }
  return "?";
}

namespace {

// eval.json: the final evaluation of the last policy or, when the validation chose one, of that
// (eval_last.json then holds the last policy's).
nlohmann::ordered_json final_evaluation(algos::TrainingAlgorithm& algorithm, int64_t episodes, const Evaluator& evaluator,
                                        const PolicySelector& selector, Checkpointer& checkpointer,
                                        const RunDirectory& run, LoopState& state) {
  auto report = evaluator.evaluate(algorithm, episodes, Evaluator::When::kFinal, state);
  report["checkpoint"] = checkpointer.latest();
  report["env_steps"] = algorithm.env_steps();
  if (selector.has_choice(state)) {
    run.write_report("eval_last.json", report);
    // Training is over: the learner becomes the chosen policy (the last checkpoint holds the last).
    const std::string best = best_checkpoint_dir(run.path());
    const LoopState chosen = checkpointer.load_learner(best);
    report = selector.chosen_report(evaluator.evaluate(algorithm, episodes, Evaluator::When::kFinal, state), best,
                                    chosen);
  }
  run.write_report("eval.json", report);
  return report;
}

// train.stop_at_return stops on the figure the final evaluation reports. An evaluation during
// training smaller than the final one that reaches the threshold (a lucky draw of 200 episodes, say)
// stops the run only if an evaluation on the final evaluation's episodes reaches it too; that
// evaluation's report is then the final one's, for the same policy on the same episodes.
bool confirms_stop(algos::TrainingAlgorithm& algorithm, double eval_return, double stop_at, const ParamValues& t,
                   const Evaluator& evaluator, LoopState& state, Progress& progress) {
  const int64_t finals = t.get_int("final_eval_episodes"), during = t.get_int("eval_episodes");
  if (finals <= during) return true;
  const double confirmed =
      evaluator.team_return(evaluator.evaluate(algorithm, finals, Evaluator::When::kFinal, state));
  std::ostringstream line;
  line << "stop_at_return " << stop_at << ": evaluation of " << during << " episodes " << eval_return << ", of the final "
       << finals << " " << confirmed << (confirmed >= stop_at ? ": stopping" : ": training on");
  progress.note(line.str());
  return confirmed >= stop_at;
}

}  // namespace

TrainSummary train(config::RunConfig config, const TrainOptions& options) {
  const auto& t = config.train;
  const int64_t total = t.get_int("total_env_steps"), log_every = t.get_int("log_every");
  const int64_t total_episodes = t.get_int("total_episodes");
  const int64_t eval_every = t.get_int("eval_every"), checkpoint_every = t.get_int("checkpoint_every");
  const double stop_at = t.get_double("stop_at_return");
  const EnvFactory factory(config.env_name, config.env_params);
  const EnvSpec& spec = factory.spec();
  const std::vector<int> learners = learning_groups(config, spec);
  const Evaluator evaluator(config, spec, learners);
  torch::manual_seed(config.seed);
  const auto algorithm = make_algorithm(config, factory);
  algorithm->profile_into(options.profile);
  const PolicySelector selector(config);
  Progress progress(options.progress, options.progress_is_terminal, learners);

  const RunDirectory run = options.resume ? RunDirectory::open(options.run_dir)
                                          : RunDirectory::create(options.run_dir, options.runs_root, config);
  const MetricsLog log(run.file("metrics.csv"), spec, algorithm->stat_names());
  const bool log_episodes = t.get_bool("episode_log");
  const EpisodeLog episode_log(run.file("episodes.csv"), spec);
  Checkpointer checkpointer(run.path(), config, spec, *algorithm);
  LoopState state;
  if (options.resume) {
    state = checkpointer.restore_newest();
    log.cut_back(algorithm->env_steps());
    if (log_episodes) episode_log.cut_back(state.episodes);
    progress.resumed(algorithm->env_steps(), state.train_seconds);
  } else {
    log.create();
    if (log_episodes) episode_log.create();
    state = LoopState::starting(log_every, eval_every, checkpoint_every);
  }

  // The episodes finished so far: those the metrics rows have counted, and those still pending.
  const auto episodes_spent = [&] {
    return total_episodes > 0 && state.episodes + algorithm->pending_episodes() >= total_episodes;
  };
  StopReason stop = StopReason::kBudget;
  while (algorithm->env_steps() < total && !episodes_spent()) {
    const auto start = std::chrono::steady_clock::now();
    const auto stats = algorithm->iterate();
    ++state.updates;
    state.train_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    check_finite(stats, *algorithm, checkpointer.latest());
    log.add_update(stats, state);
    const int64_t steps = algorithm->env_steps();

    std::optional<nlohmann::ordered_json> report;
    std::optional<double> eval_return;
    // With policy selection the last policy is a candidate too.
    if (state.next_eval > 0 && (steps >= state.next_eval || (selector.selects() && steps >= total))) {
      report = evaluator.evaluate(*algorithm, t.get_int("eval_episodes"), Evaluator::When::kDuringTraining, state);
      state.next_eval = next_boundary(state.next_eval, steps, eval_every);
      state.evaluated = true;
      eval_return = evaluator.team_return(*report);
      if (!std::isnan(stop_at) && *eval_return >= stop_at &&
          confirms_stop(*algorithm, *eval_return, stop_at, t, evaluator, state, progress)) {
        stop = StopReason::kStopAtReturn;
      }
      if (selector.offer(*report, steps, evaluator, state)) checkpointer.write(kBestCheckpointName, state);
    }
    const bool last = steps >= total || episodes_spent() || stop != StopReason::kBudget;
    if (steps >= state.next_log || report || last) {
      const rl::EpisodeStats episodes = algorithm->take_episode_stats();
      if (log_episodes) episode_log.append(episodes, state.episodes);
      const double rate = log.write_row(steps, episodes, report ? &*report : nullptr, state);
      progress.row(steps, rate, episodes, eval_return);
      state.next_log = next_boundary(state.next_log, steps, log_every);
    }
    progress.update(steps, total, state, last);
    if (steps >= state.next_checkpoint || last) {
      // Advanced first, so that a run resumed from this checkpoint writes its next one where an
      // uninterrupted run does (not again at the first iteration past this one).
      state.next_checkpoint = next_boundary(state.next_checkpoint, steps, checkpoint_every);
      checkpointer.write_periodic(state);
    }
    if (stop != StopReason::kBudget) break;
  }
  progress.finish();

  TrainSummary summary;
  summary.run_dir = run.path();
  summary.env_steps = algorithm->env_steps();
  summary.gradient_updates = algorithm->gradient_updates();
  summary.stop_reason = stop;
  if (const int64_t episodes = t.get_int("final_eval_episodes"); episodes > 0) {
    summary.final_eval = final_evaluation(*algorithm, episodes, evaluator, selector, checkpointer, run, state);
  }
  summary.train_seconds = state.train_seconds;
  summary.eval_seconds = state.eval_seconds;
  return summary;
}

}  // namespace covey::train
