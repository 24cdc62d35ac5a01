// train.stop_at_return stops on the figure the final evaluation reports: an evaluation during
// training smaller than the final one that reaches the threshold is checked on the final
// evaluation's episodes before the run stops.
#include <sstream>

#include <gtest/gtest.h>

#include "covey/config/run_config.h"
#include "covey/train/trainer.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

// One evaluation during training, at the end, of one episode on reset seed 34: the trained policy
// does far better there (-37.9) than over the final evaluation's 200 episodes (-65.6).
const char* kLuckyEpisode = R"(
name = "stop"
algo = "ippo"
[env]
name = "mpe/simple_spread"
num_envs = 4
[algo_params]
rollout_steps = 25
epochs = 1
[model]
hidden = 16
[train]
total_env_steps = 20000
eval_every = 20000
eval_episodes = 1
validation_seeds_from = 34
final_eval_episodes = 200
torch_threads = 1
)";

struct Stopped {
  train::TrainSummary summary;
  std::string progress;
};

Stopped train_with_stop(double stop_at) {
  train::TrainOptions options;
  options.run_dir = temp_dir("stop");
  std::ostringstream progress;
  options.progress = &progress;
  auto summary = train::train(
      config::parse_run_config(kLuckyEpisode, "stop.toml", {"train.stop_at_return=" + std::to_string(stop_at)}), options);
  return {std::move(summary), progress.str()};
}

double final_return(const train::TrainSummary& s) { return s.final_eval["groups"]["agent"]["return_mean"].get<double>(); }

TEST(StopAtReturn, ALuckySmallEvaluationDoesNotStopARunWhoseFinalFigureFallsShort) {
  const Stopped s = train_with_stop(-50);
  EXPECT_NE(s.progress.find("stop_at_return -50: evaluation of 1 episodes"), std::string::npos) << s.progress;
  EXPECT_NE(s.progress.find(": training on"), std::string::npos) << s.progress;
  EXPECT_EQ(s.summary.stop_reason, train::StopReason::kBudget);
  EXPECT_LT(final_return(s.summary), -50);
}

TEST(StopAtReturn, AStopReportsAFinalFigureAtTheThreshold) {
  const Stopped s = train_with_stop(-70);
  EXPECT_NE(s.progress.find(": stopping"), std::string::npos) << s.progress;
  EXPECT_EQ(s.summary.stop_reason, train::StopReason::kStopAtReturn);
  EXPECT_GE(final_return(s.summary), -70);
}

}  // namespace
}  // namespace covey::testing
