// deploy TEAM.covey [EPISODES]: plays a team exported by `covey export` in its env, greedily, and
// prints each group's mean return per agent. Only covey::policy and covey::envs are linked.
#include <cstdio>
#include <string>
#include <vector>

#include "covey/env/vector_env.h"
#include "covey/policy/policy.h"

int main(int argc, char** argv) {
  if (argc < 2) return std::fprintf(stderr, "usage: deploy TEAM.covey [EPISODES]\n"), 2;
  const auto policy = covey::policy::Policy::load(argv[1]);
  const int episodes = argc > 2 ? std::stoi(argv[2]) : 10;
  covey::VectorEnv env(covey::EnvFactory(policy.env_name(), policy.env_params()), /*num_envs=*/1, /*seed=*/7);
  const auto& groups = env.spec().groups;
  std::vector<double> total(groups.size(), 0.0);
  for (int done = 0; done < episodes; done += env.episode_ended()[0]) {
    for (size_t g = 0; g < groups.size(); ++g) {
      const int gi = static_cast<int>(g);
      if (!policy.learned(g)) continue;  // a group the run did not train keeps action 0
      if (groups[g].action_space.is_discrete()) {
        const auto actions = policy.act_discrete(g, env.group(gi).obs, env.group(gi).action_mask);
        for (size_t i = 0; i < actions.size(); ++i) env.discrete_actions(gi)[i] = static_cast<int32_t>(actions[i]);
      } else {
        const auto actions = policy.act_box(g, env.group(gi).obs);
        std::copy(actions.begin(), actions.end(), env.box_actions(gi));
      }
    }
    env.step();
    for (size_t g = 0; g < groups.size(); ++g) {
      for (double r : env.group(static_cast<int>(g)).reward) total[g] += r / groups[g].num_agents();
    }
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    std::printf("%s: mean return per agent %.4f over %d episodes\n", groups[g].name.c_str(), total[g] / episodes,
                episodes);
  }
}
