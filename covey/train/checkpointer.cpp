#include "covey/train/checkpointer.h"

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <ATen/CPUGeneratorImpl.h>

#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/core/json_fields.h"
#include "covey/train/checkpoint.h"

namespace fs = std::filesystem;

namespace covey::train {
namespace {

// LibTorch's errors carry a C++ backtrace in what(); the message alone is what a user reads.
std::string error_message(const std::exception& e) {
  if (const auto* c = dynamic_cast<const c10::Error*>(&e)) return c->what_without_backtrace();
  return e.what();
}

}  // namespace

Checkpointer::Checkpointer(std::string run_dir, const config::RunConfig& config, const EnvSpec& spec,
                           algos::TrainingAlgorithm& algorithm)
    : run_dir_(std::move(run_dir)),
      config_(config),
      spec_(spec),
      algorithm_(algorithm),
      keep_(config.train.get_int("keep_checkpoints")) {}

void Checkpointer::write_periodic(const LoopState& state) {
  latest_ = write(checkpoint_name(algorithm_.env_steps()), state);
  prune_checkpoints(run_dir_, keep_);
}

std::string Checkpointer::write(const std::string& name, const LoopState& state) {
  const fs::path dir = checkpoints_dir(run_dir_);
  const fs::path partial = dir / ("." + name + ".partial");
  try {
    fs::remove_all(partial);
    fs::create_directories(partial);
    torch::serialize::OutputArchive archive;
    algorithm_.save(archive);
    {
      auto generator = at::detail::getDefaultCPUGenerator();
      std::lock_guard<std::mutex> lock(generator.mutex());
      archive.write("torch_rng", generator.get_state());
    }
    // Through covey's writer: LibTorch's own file writer aborts the program when a write fails.
    AtomicFileWriter learner((partial / "learner.pt").string());
    archive.save_to([&learner](const void* data, size_t bytes) {
      learner.append(data, bytes);
      return bytes;
    });
    learner.commit();
    const nlohmann::json saved = {{"format", 1},
                                  {"env_steps", algorithm_.env_steps()},
                                  {"counters", state.to_json()},
                                  {"runner", algorithm_.save_state()}};
    write_file_atomically((partial / "state.json").string(), saved.dump() + "\n");
    write_file_atomically((partial / "policy.json").string(), policy_description().dump(2) + "\n");
    write_files_manifest(partial.string());
    commit_checkpoint(partial.string(), (dir / name).string());
  } catch (const std::exception& e) {
    // A full disk (or any failed write) leaves the checkpoints written before intact; the run
    // stops here rather than train on with nothing to resume from.
    std::error_code ec;
    fs::remove_all(partial, ec);
    throw std::runtime_error(
        "could not write checkpoint " + (dir / name).string() + ": " + error_message(e) + "; " +
        (latest_.empty() ? "the run has no checkpoint to resume from"
                         : "the last good checkpoint is " + latest_ + " (covey train --resume " + run_dir_ +
                               " continues from it)"));
  }
  return (dir / name).string();
}

LoopState Checkpointer::restore_newest() {
  const auto all = list_checkpoints(run_dir_);
  if (all.empty()) resolve_checkpoint(run_dir_);  // throws its InputError: no checkpoint
  // The newest intact checkpoint: a newer one cut short or altered (a full disk, a copy that
  // stopped) is passed over with a warning, never read.
  std::string checkpoint;
  std::vector<std::string> corrupt;
  for (auto it = all.rbegin(); it != all.rend() && checkpoint.empty(); ++it) {
    try {
      verify_checkpoint(*it);
      checkpoint = *it;
    } catch (const InputError& e) {
      corrupt.push_back(e.what());
    }
  }
  if (checkpoint.empty()) {
    std::string message = "--resume " + run_dir_ + ": no intact checkpoint";
    for (const auto& c : corrupt) message += "; " + c;
    throw InputError(message);
  }
  for (const auto& c : corrupt) std::fprintf(stderr, "warning: %s; resuming from %s\n", c.c_str(), checkpoint.c_str());
  torch::serialize::InputArchive archive;
  read_archive((fs::path(checkpoint) / "learner.pt").string(), archive);
  const std::string state_file = (fs::path(checkpoint) / "state.json").string();
  const nlohmann::json saved = read_json(state_file);
  try {
    algorithm_.load(archive);
    torch::Tensor rng;
    archive.read("torch_rng", rng);
    auto generator = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(generator.mutex());
    generator.set_state(rng);
  } catch (const c10::Error& e) {
    throw InputError("checkpoint " + checkpoint + "/learner.pt does not match this configuration: " +
                     e.what_without_backtrace());
  }
  if (!saved.is_object()) throw InputError(state_file + ": must be a JSON object");
  LoopState state;
  state.from_json(json_field(saved, "counters", state_file), state_file + ".counters");
  algorithm_.load_state(json_field(saved, "runner", state_file));
  latest_ = checkpoint;
  return state;
}

LoopState Checkpointer::load_learner(const std::string& checkpoint) {
  verify_checkpoint(checkpoint);
  torch::serialize::InputArchive archive;
  read_archive((fs::path(checkpoint) / "learner.pt").string(), archive);
  algorithm_.load(archive);
  const std::string state_file = (fs::path(checkpoint) / "state.json").string();
  LoopState recorded;
  recorded.from_json(json_field(read_json(state_file), "counters", state_file), state_file + ".counters");
  return recorded;
}

nlohmann::json Checkpointer::policy_description() const {
  nlohmann::json groups = nlohmann::json::array();
  size_t learner = 0;
  for (const auto& g : spec_.groups) {
    const std::string& policy = config_.group_policy.at(g.name);
    nlohmann::json entry = {{"name", g.name}, {"policy", policy}};
    if (policy == "learn") entry["model"] = algorithm_.model_json(learner++);
    groups.push_back(entry);
  }
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : config_.env_params) params[k] = v;
  nlohmann::json description = {{"format", 1}, {"env", config_.env_name}, {"env_params", params}, {"algo", config_.algo},
                                 {"env_steps", algorithm_.env_steps()}, {"groups", groups}};
  // Only where it is not the default, so that the policies of every other run stay as they were.
  if (const std::string kernels = config_.train.get_choice("blas_kernels"); kernels != "openblas") {
    description["blas_kernels"] = kernels;
  }
  return description;
}

}  // namespace covey::train
