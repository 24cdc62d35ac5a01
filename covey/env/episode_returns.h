// EpisodeReturns: every env's episode returns so far, in covey's return definition (an agent's
// return is the sum of its rewards over the episode, a group's return the mean over its agents),
// for the training loops and the evaluations alike. No LibTorch: the fuzzed state readers keep it.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "covey/env/vector_env.h"

namespace covey {

class EpisodeReturns {
 public:
  explicit EpisodeReturns(const VectorEnv& env);
  void add_step(const VectorEnv& env);  // adds the rewards of the step just taken, every env
  // Env k's group returns (one per spec group) of the episode so far; restarts k's episode.
  std::vector<double> finish(int64_t k);
  // Per-agent partial returns [B, total agents] (global agent order), to save and restore them.
  const std::vector<double>& partial() const { return partial_; }
  void set_partial(std::vector<double> partial) { partial_ = std::move(partial); }

 private:
  std::vector<int64_t> group_sizes_;
  int64_t agents_;
  std::vector<double> partial_;
};

}  // namespace covey
