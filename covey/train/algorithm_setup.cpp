#include "covey/train/algorithm_setup.h"

#include "covey/algos/registry.h"
#include "covey/core/error.h"
#include "covey/policy/fixed_policy.h"

namespace covey::train {

namespace {

torch::Device parse_device(const std::string& text) {
  try {
    torch::Device device(text);
    if (device.is_cuda() && !torch::cuda::is_available()) {
      throw InputError("device '" + text + "': CUDA is not available on this machine (use device = \"cpu\")");
    }
    return device;
  } catch (const c10::Error&) {
    throw InputError("device '" + text + "' is not a torch device (\"cpu\", \"cuda\", \"cuda:1\")");
  }
}

}  // namespace

std::vector<int> learning_groups(const config::RunConfig& config, const EnvSpec& spec) {
  std::vector<int> groups;
  for (size_t g = 0; g < spec.groups.size(); ++g) {
    if (config.group_policy.at(spec.groups[g].name) == "learn") groups.push_back(static_cast<int>(g));
  }
  return groups;
}

std::unique_ptr<algos::TrainingAlgorithm> make_algorithm(const config::RunConfig& config, const EnvFactory& factory) {
  const torch::Device device = parse_device(config.device);
  algos::TrainingSetup training;
  training.factory = &factory;
  algos::LearnerSetup& learner = training.learner;
  learner.spec = factory.spec();
  learner.learning_groups = learning_groups(config, learner.spec);
  for (const auto& group : learner.spec.groups) {
    const std::string& policy = config.group_policy.at(group.name);
    rl::GroupControl control;
    control.learns = policy == "learn";
    if (!control.learns) control.scripted = policy::make_fixed_policy(policy, learner.spec.name, group);
    training.control.push_back(control);
  }
  learner.model = config.model;
  learner.params = config.algo_params;
  for (int g : learner.learning_groups) {
    const std::string& name = learner.spec.groups[g].name;
    const auto algo = config.group_algo.find(name);
    learner.group_algos.push_back(algo == config.group_algo.end() ? config.algo : algo->second);
    learner.group_params.push_back(algo == config.group_algo.end() ? config.algo_params : config.group_algo_params.at(name));
  }
  learner.device = device;
  learner.num_envs = config.env.get_int("num_envs");
  learner.learner_threads = static_cast<int>(config.train.get_int("learner_threads"));
  training.seed = config.seed;
  training.threads = static_cast<int>(config.env.get_int("threads"));
  return algos::find_algorithm(config.algo).make(training);
}

}  // namespace covey::train
