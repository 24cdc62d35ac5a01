// A run config (covey train CONFIG --set KEY=VALUE ...), or a run directory's config.toml as a
// resume reads it (with an earlier covey's renamed and removed keys): the input is TOML text, read
// as a run directory's when its first line is "#run-directory"; each line after a line "#--set"
// is one --set override. It must be an InputError or a config whose resolved TOML parses back to
// the same config.
//
// The harness links no algorithm (no LibTorch), so it registers two of its own schemas, an
// on-policy one and a per-group value-based one, with a key of every type; the seeds are the
// shipped configs with their algorithm renamed to the stand-in of its family.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "covey/config/algorithm_schema.h"
#include "covey/config/run_config.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "fuzz/fuzz_support.h"

namespace {

using covey::ParamDef;

const covey::config::AlgorithmSchemaRegistrar stand_ins([] {
  covey::config::AlgorithmSchema on_policy;
  on_policy.name = "fuzz_ppo";
  on_policy.summary = "the config fuzzer's on-policy stand-in";
  on_policy.family = "on-policy";
  on_policy.params = {ParamDef::real("lr", 3e-4, 0, 1, "learning rate"),
                      ParamDef::integer("epochs", 5, 1, 1000, "epochs"),
                      ParamDef::boolean("normalize", true, "normalise advantages"),
                      ParamDef::choice("schedule", "constant", {"constant", "linear"}, "learning-rate schedule"),
                      ParamDef::text("gains", "1; 0,2; 1", "a text key")};
  on_policy.model_params = {ParamDef::integer("hidden", 64, 1, 4096, "hidden units"),
                            ParamDef::choice("activation", "relu", {"relu", "tanh"}, "activation"),
                            ParamDef::boolean("recurrent", false, "a GRU")};
  on_policy.renamed = {{"algo_params.update_epochs", "algo_params.epochs"}};
  on_policy.removed = {{"model.layers", "2"}};
  covey::config::AlgorithmSchema value_based;
  value_based.name = "fuzz_qmix";
  value_based.summary = "the config fuzzer's value-based stand-in";
  value_based.family = "value-based";
  value_based.per_group = true;
  value_based.params = {ParamDef::integer("buffer_size", 5000, 1, 100000000, "transitions"),
                        ParamDef::real("gamma", 0.99, 0, 1, "discount"),
                        ParamDef::boolean("double_q", true, "double Q-learning")};
  value_based.model_params = {ParamDef::integer("hidden", 64, 1, 4096, "hidden units")};
  return std::vector<covey::config::AlgorithmSchema>{on_policy, value_based};
});

// The input as TOML text and overrides.
void split(const std::string& input, std::string& toml, std::vector<std::string>& overrides) {
  const std::string marker = "\n#--set\n";
  const auto at = input.find(marker);
  toml = input.substr(0, at);
  if (at == std::string::npos) return;
  std::stringstream rest(input.substr(at + marker.size()));
  for (std::string line; std::getline(rest, line);) overrides.push_back(line);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (!covey::fuzz::writing_seeds()) return 0;
  const std::regex algo_line(R"re(^algo = "([a-z0-9_]+)")re", std::regex::multiline);
  const std::regex section(R"re(^\[(algo_params|model)\][^\[]*)re", std::regex::multiline);
  for (const auto& entry : std::filesystem::directory_iterator(covey::fuzz::source_dir() + "/configs")) {
    if (entry.path().extension() != ".toml") continue;
    std::string text = covey::read_file(entry.path().string());
    std::smatch m;
    const bool value_based = std::regex_search(text, m, algo_line) &&
                             (m[1] == "qmix" || m[1] == "vdn" || m[1] == "iql");
    text = std::regex_replace(text, algo_line, value_based ? "algo = \"fuzz_qmix\"" : "algo = \"fuzz_ppo\"");
    text = std::regex_replace(text, section, "");
    covey::fuzz::write_seed(entry.path().stem().string(), text);
    covey::fuzz::write_seed(entry.path().stem().string() + "-run-directory",
                            "#run-directory\n" + text + "\n[algo_params]\nupdate_epochs = 4\n[model]\nlayers = 2\n");
    covey::fuzz::write_seed(entry.path().stem().string() + "-set",
                            text + "\n#--set\nalgo_params.epochs=3\ntrain.total_env_steps=1000\nenv.params.N=4");
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string toml;
  std::vector<std::string> overrides;
  split(std::string(reinterpret_cast<const char*>(data), size), toml, overrides);
  const bool run_directory = toml.rfind("#run-directory\n", 0) == 0;
  covey::config::RunConfig config;
  try {
    config = covey::config::parse_run_config(toml, run_directory ? "config.toml" : "fuzz.toml", overrides,
                                             run_directory ? covey::config::ConfigOrigin::kRunDirectory
                                                           : covey::config::ConfigOrigin::kWritten);
  } catch (const covey::InputError&) {
    return 0;
  }
  const std::string resolved = config.to_toml();
  try {
    const auto again = covey::config::parse_run_config(resolved, "config.toml", {}, covey::config::ConfigOrigin::kRunDirectory);
    if (again.to_toml() != resolved) covey::fuzz::contract_broken("a resolved config reads back otherwise:\n" + resolved);
  } catch (const covey::InputError& e) {
    covey::fuzz::contract_broken(std::string("a resolved config is rejected: ") + e.what() + "\n" + resolved);
  }
  return 0;
}
