// Checkpointer: writes a run's checkpoints and reads them back (covey/train/checkpoint.h gives the
// files of one).
//
// A checkpoint holds the whole state: the learner's tensors and torch's CPU generator
// (learner.pt), the loop state and the runner's state (state.json), and what a Policy needs to act
// without the trainer (policy.json). Restoring one and training on gives the rows, checkpoints
// and evaluations an uninterrupted run gives.
// latest() is the newest periodic checkpoint written or restored ("" before any): the one a
// diverged run names and eval.json scores when no policy is selected.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/algos/training_algorithm.h"
#include "covey/env/spec.h"
#include "covey/config/run_config.h"
#include "covey/train/loop_state.h"

namespace covey::train {

class Checkpointer {
 public:
  // The algorithm and the config must outlive the checkpointer.
  Checkpointer(std::string run_dir, const config::RunConfig& config, const EnvSpec& spec,
               algos::TrainingAlgorithm& algorithm);

  // checkpoints/<env-steps>/, which becomes latest(); then all but the newest
  // train.keep_checkpoints are deleted.
  void write_periodic(const LoopState& state);
  // checkpoints/<name>/ (such as best); returns its path. A failed write (a full disk) removes what
  // it wrote and throws std::runtime_error naming the checkpoint and the last good one.
  std::string write(const std::string& name, const LoopState& state);

  // Resume: the run's newest intact checkpoint restores the learner, torch's generator, the runner
  // and the loop state; newer ones that fail verify_checkpoint() are passed over, each with a
  // warning on stderr. InputError when none is intact or it does not fit this configuration.
  LoopState restore_newest();
  // The learner alone of a checkpoint (its generator and runner stay as they are), and the loop
  // state it recorded: for evaluating checkpoints/best/ once training is over.
  LoopState load_learner(const std::string& checkpoint);

  const std::string& latest() const { return latest_; }

 private:
  nlohmann::json policy_description() const;  // policy.json

  std::string run_dir_;
  const config::RunConfig& config_;
  EnvSpec spec_;
  algos::TrainingAlgorithm& algorithm_;
  int64_t keep_;
  std::string latest_;
};

}  // namespace covey::train
