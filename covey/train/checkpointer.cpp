#include "covey/train/checkpointer.h"

#include <filesystem>
#include <mutex>

#include <ATen/CPUGeneratorImpl.h>

#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/core/json_fields.h"
#include "covey/train/checkpoint.h"

namespace fs = std::filesystem;

namespace covey::train {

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
  fs::remove_all(partial);
  fs::create_directories(partial);
  torch::serialize::OutputArchive archive;
  algorithm_.save(archive);
  {
    auto generator = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(generator.mutex());
    archive.write("torch_rng", generator.get_state());
  }
  archive.save_to((partial / "learner.pt").string());
  const nlohmann::json saved = {{"format", 1},
                                {"env_steps", algorithm_.env_steps()},
                                {"counters", state.to_json()},
                                {"runner", algorithm_.save_state()}};
  write_file_atomically((partial / "state.json").string(), saved.dump() + "\n");
  write_file_atomically((partial / "policy.json").string(), manifest().dump(2) + "\n");
  commit_checkpoint(partial.string(), (dir / name).string());
  return (dir / name).string();
}

LoopState Checkpointer::restore_newest() {
  const std::string checkpoint = resolve_checkpoint(run_dir_);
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
  torch::serialize::InputArchive archive;
  read_archive((fs::path(checkpoint) / "learner.pt").string(), archive);
  algorithm_.load(archive);
  const std::string state_file = (fs::path(checkpoint) / "state.json").string();
  LoopState recorded;
  recorded.from_json(json_field(read_json(state_file), "counters", state_file), state_file + ".counters");
  return recorded;
}

nlohmann::json Checkpointer::manifest() const {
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
  return {{"format", 1}, {"env", config_.env_name}, {"env_params", params}, {"algo", config_.algo},
          {"env_steps", algorithm_.env_steps()}, {"groups", groups}};
}

}  // namespace covey::train
