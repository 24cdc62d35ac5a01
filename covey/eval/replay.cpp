#include "covey/eval/replay.h"

#include "covey/env/vector_env.h"

namespace covey::eval {

namespace {

class Recorder final : public EvalObserver {
 public:
  Recorder(const EnvFactory& factory, int64_t episodes)
      : spec_(factory.spec()), shadow_(factory.make()), shadow_out_(spec_, false), episodes_(episodes) {
    for (const auto& g : spec_.groups) {
      for (const auto& name : g.agents) agents.push_back({{"name", name}, {"group", g.name}});
    }
    for (const auto& m : spec_.metrics) metric_names.push_back(m.name);
    recorded.resize(static_cast<size_t>(episodes));
  }

  void before_step(const VectorEnv& env) override {
    if (open_.empty()) open_.resize(static_cast<size_t>(env.num_envs()));
    for (int64_t k = 0; k < env.num_envs(); ++k) {
      Open& o = open_[static_cast<size_t>(k)];
      if (o.frames.empty()) o.frames.push_back(env.env(k).frame());
      o.before = env.env(k).save_state();
    }
  }

  void after_step(const VectorEnv& env) override {
    const int64_t envs = env.num_envs();
    for (int64_t k = 0; k < envs; ++k) {
      Open& o = open_[static_cast<size_t>(k)];
      const bool ended = env.episode_ended()[k] != 0;
      nlohmann::json actions = nlohmann::json::array(), rewards = nlohmann::json::array(),
                     active = nlohmann::json::array();
      ActionSlot slot(spec_.groups.size());
      for (size_t g = 0; g < spec_.groups.size(); ++g) {
        const AgentGroup& group = spec_.groups[g];
        const VectorEnv::Group& b = env.group(static_cast<int>(g));
        const int64_t n = group.num_agents(), width = group.action_size();
        const auto& alive = ended ? b.final_active : b.active;
        for (int64_t i = 0; i < n; ++i) {
          const int64_t at = k * n + i;
          if (group.action_space.is_discrete()) {
            actions.push_back(b.discrete_actions[at]);
          } else {
            actions.push_back(std::vector<float>(b.box_actions.begin() + at * width,
                                                 b.box_actions.begin() + (at + 1) * width));
          }
          rewards.push_back(b.reward[at]);
          active.push_back(alive[at]);
        }
        if (group.action_space.is_discrete()) {
          slot[g].discrete = b.discrete_actions.data() + k * n;
        } else {
          slot[g].box = b.box_actions.data() + k * n * width;
        }
      }
      const auto& metrics = ended ? env.final_metrics() : env.metrics();
      const auto m = static_cast<size_t>(spec_.num_metrics());
      o.actions.push_back(std::move(actions));
      o.rewards.push_back(std::move(rewards));
      o.active.push_back(std::move(active));
      o.metrics.push_back(std::vector<double>(metrics.begin() + static_cast<std::ptrdiff_t>(k * m),
                                              metrics.begin() + static_cast<std::ptrdiff_t>((k + 1) * m)));
      if (!ended) {
        o.frames.push_back(env.env(k).frame());
        continue;
      }
      shadow_->load_state(o.before);
      shadow_->step(slot, shadow_out_.slot);
      o.frames.push_back(shadow_->frame());
      const int64_t j = env.episode_number(k) - envs;  // the episode that just ended
      if (j < episodes_) {
        recorded[static_cast<size_t>(j)] = {{"episode", j},       {"frames", std::move(o.frames)},
                                            {"actions", std::move(o.actions)}, {"rewards", std::move(o.rewards)},
                                            {"active", std::move(o.active)},   {"metrics", std::move(o.metrics)}};
      }
      o = Open{};
    }
  }

  nlohmann::json agents = nlohmann::json::array(), metric_names = nlohmann::json::array();
  std::vector<nlohmann::json> recorded;  // [episodes]

 private:
  struct Open {  // an env's episode under way
    nlohmann::json frames = nlohmann::json::array(), actions = nlohmann::json::array(),
                   rewards = nlohmann::json::array(), active = nlohmann::json::array(),
                   metrics = nlohmann::json::array();
    nlohmann::json before;  // the env's state before the step under way
  };

  const EnvSpec& spec_;
  std::unique_ptr<Env> shadow_;
  EnvOutputs shadow_out_;
  int64_t episodes_;
  std::vector<Open> open_;
};

}  // namespace

Replay record_replay(const EnvFactory& factory, const std::vector<std::shared_ptr<policy::Actor>>& actors,
                     EvalOptions options) {
  Recorder recorder(factory, options.episodes);
  options.observer = &recorder;
  Replay replay;
  replay.result = evaluate(factory, actors, options);
  replay.agents = std::move(recorder.agents);
  replay.metric_names = std::move(recorder.metric_names);
  replay.episodes = nlohmann::json::array();
  const EnvSpec& spec = factory.spec();
  for (size_t j = 0; j < recorder.recorded.size(); ++j) {
    nlohmann::json& e = recorder.recorded[j];
    e["returns"] = nlohmann::json::object();
    for (size_t g = 0; g < spec.groups.size(); ++g) e["returns"][spec.groups[g].name] = replay.result.group_returns[g][j];
    replay.episodes.push_back(std::move(e));
  }
  return replay;
}

}  // namespace covey::eval
