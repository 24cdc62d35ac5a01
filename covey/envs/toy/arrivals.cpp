// toy/arrivals — agents that come and go while the episode goes on, as vehicles do in driving
// scenarios: what the framework's handling of per-agent endings and reused slots is tested on
// (covey/env/vector_env.h, "agents that end").
//
// `slots` agent slots (group "agent"), an episode of `steps` steps. Each agent has a serial
// number (0, 1, ... in order of arrival) and an age (steps it has lived). Its cue is
// (serial + age + seed) mod 2; its observation is [cue == 0, cue == 1, age / lifespan]. Actions
// Discrete(3): 0 and 1 name the cue (reward 1 when right, else 0), 2 leaves (reward 0, the agent
// is terminated). An agent whose age reaches `lifespan` is truncated (its own time limit); at the
// last step every agent still there is truncated and the episode ends.
// At reset slot i holds agent i with age i mod lifespan, so the slots' flights end at different
// steps. An agent that ended is shown at that step, active, with its final observation and flag;
// at the next step a new agent takes its slot (the soonest the env contract allows), shown with
// age 0, reward 0 and no flag; its action counts from the step after. At the last step no agent
// arrives: the slot is shown inactive. State: every slot's observation and its active flag.
// Metric agents: the distinct agents of the episode.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/env/registry.h"

namespace covey::toy {

namespace {

constexpr const char* kArrivalsSafety = "none: a toy task without collisions or crashes";  // covey robustness


constexpr int32_t kLeave = 2;
constexpr int64_t kObsSize = 3;

class Arrivals final : public Env {
 public:
  explicit Arrivals(const ParamValues& p)
      : slots_(p.get_int("slots")), steps_(p.get_int("steps")), lifespan_(p.get_int("lifespan")) {
    spec_.name = "toy/arrivals";
    spec_.safety.doc = kArrivalsSafety;
    AgentGroup g;
    g.name = "agent";
    for (int64_t i = 0; i < slots_; ++i) g.agents.push_back("agent_" + std::to_string(i));
    g.obs_shape = {kObsSize};
    g.obs_scale.assign(kObsSize, 1.0f);  // a cue and its age, in [0, 1]
    g.action_space = Space::discrete(3);
    spec_.groups.push_back(std::move(g));
    spec_.state_shape = {slots_ * (kObsSize + 1)};
    spec_.episode_limit = steps_;
    spec_.metrics = {{"agents", "the distinct agents of the episode"}};
    agents_.resize(slots_);
  }
  const EnvSpec& spec() const override { return spec_; }

  void reset(uint64_t seed, const OutputSlot& out) override {
    parity_ = static_cast<int64_t>(seed % 2);
    t_ = 0;
    for (int64_t i = 0; i < slots_; ++i) agents_[i] = {i, i % lifespan_, false, true};
    next_serial_ = slots_;
    observe(out);
  }

  void step(const ActionSlot& actions, const OutputSlot& out) override {
    const GroupOutputs& g = out.groups[0];
    ++t_;
    const bool last = t_ == steps_;
    for (int64_t i = 0; i < slots_; ++i) {
      Agent& a = agents_[i];
      g.reward[i] = 0;
      g.terminated[i] = g.truncated[i] = 0;
      if (!a.present) continue;
      if (a.ended) {  // shown as it ended at the last step: a new agent takes the slot
        a = last ? Agent{0, 0, false, false} : Agent{next_serial_++, 0, false, true};
        continue;
      }
      const int32_t action = actions[0].discrete[i];
      if (action == kLeave) {
        g.terminated[i] = 1;
      } else {
        g.reward[i] = action == cue(a) ? 1.0 : 0.0;
        ++a.age;
        g.truncated[i] = a.age >= lifespan_ ? 1 : 0;
      }
      if (last && !g.terminated[i]) g.truncated[i] = 1;
      a.ended = g.terminated[i] || g.truncated[i];
    }
    observe(out);
    *out.episode_end = last;
  }

  void observe(const OutputSlot& out) const override {
    const GroupOutputs& g = out.groups[0];
    for (int64_t i = 0; i < slots_; ++i) {
      const Agent& a = agents_[i];
      float* o = g.obs + i * kObsSize;
      o[0] = a.present && cue(a) == 0 ? 1.0f : 0.0f;
      o[1] = a.present && cue(a) == 1 ? 1.0f : 0.0f;
      o[2] = a.present ? static_cast<float>(a.age) / static_cast<float>(lifespan_) : 0.0f;
      g.active[i] = a.present ? 1 : 0;
      for (int64_t k = 0; k < kObsSize; ++k) out.state[i * (kObsSize + 1) + k] = o[k];
      out.state[i * (kObsSize + 1) + kObsSize] = a.present ? 1.0f : 0.0f;
    }
    out.metrics[0] = static_cast<double>(next_serial_);
  }

  nlohmann::json save_state() const override {
    nlohmann::json agents = nlohmann::json::array();
    for (const Agent& a : agents_) {
      agents.push_back({{"serial", a.serial}, {"age", a.age}, {"ended", a.ended}, {"present", a.present}});
    }
    return {{"t", t_}, {"parity", parity_}, {"next_serial", next_serial_}, {"agents", std::move(agents)}};
  }

  void load_state(const nlohmann::json& s) override {
    const int64_t t = json_integer(json_field(s, "t", "state"), "state.t");
    const int64_t parity = json_integer(json_field(s, "parity", "state"), "state.parity");
    const int64_t next = json_integer(json_field(s, "next_serial", "state"), "state.next_serial");
    const auto& list = json_field(s, "agents", "state");
    if (t < 0 || t > steps_) throw InputError("state.t must be in [0, " + std::to_string(steps_) + "], got " + std::to_string(t));
    if (parity < 0 || parity > 1) throw InputError("state.parity must be 0 or 1, got " + std::to_string(parity));
    if (!list.is_array() || static_cast<int64_t>(list.size()) != slots_) {
      throw InputError("state.agents must be an array of " + std::to_string(slots_) + " agents");
    }
    std::vector<Agent> agents(slots_);
    for (int64_t i = 0; i < slots_; ++i) {
      const std::string where = "state.agents[" + std::to_string(i) + "]";
      Agent& a = agents[i];
      a.serial = json_integer(json_field(list[i], "serial", where), where + ".serial");
      a.age = json_integer(json_field(list[i], "age", where), where + ".age");
      a.ended = json_bool(json_field(list[i], "ended", where), where + ".ended");
      a.present = json_bool(json_field(list[i], "present", where), where + ".present");
      if (a.ended && !a.present) throw InputError(where + ": an absent agent cannot have ended");
      if (a.serial < 0 || a.serial >= next) {
        throw InputError(where + ".serial must be in [0, next_serial=" + std::to_string(next) + "), got " +
                         std::to_string(a.serial));
      }
      if (a.age < 0 || a.age > lifespan_) {
        throw InputError(where + ".age must be in [0, " + std::to_string(lifespan_) + "], got " + std::to_string(a.age));
      }
    }
    t_ = t;
    parity_ = parity;
    next_serial_ = next;
    agents_ = std::move(agents);
  }

 private:
  struct Agent {
    int64_t serial = 0, age = 0;
    bool ended = false;    // its flight ended at the last step (it is shown once more)
    bool present = false;  // false: an empty slot (only after the episode's last step)
  };
  int32_t cue(const Agent& a) const { return static_cast<int32_t>((a.serial + a.age + parity_) % 2); }

  EnvSpec spec_;
  int64_t slots_, steps_, lifespan_;
  std::vector<Agent> agents_;
  int64_t t_ = 0, parity_ = 0, next_serial_ = 0;
};

const EnvRegistrar registered_arrivals({
    {"toy/arrivals", "agents that come and go while the episode goes on (ended flights, reused slots)",
     {ParamDef::integer("slots", 2, 1, 64, "agent slots"),
      ParamDef::integer("steps", 8, 1, 100000, "steps per episode"),
      ParamDef::integer("lifespan", 3, 1, 100000, "an agent's own time limit in steps")},
     [](const ParamValues& p) { return std::make_unique<Arrivals>(p); }},
});

}  // namespace

}  // namespace covey::toy
