#include "covey/policy/actor.h"

#include <cmath>
#include <stdexcept>

#include "covey/policy/acting.h"

namespace covey::policy {

namespace {

// Box-Muller from two uniforms of the episode's generator.
double standard_normal(FastRandom& rng) {
  const double u1 = 1.0 - rng.next_double();  // (0, 1]
  const double u2 = rng.next_double();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

class ModelActor final : public Actor {
 public:
  ModelActor(nn::GroupActorCritic model, torch::Device device) : model_(std::move(model)), device_(device) {}

  void start(const VectorEnv& /*env*/, uint64_t /*seed*/) override {
    started_ = true;
    hidden_ = torch::Tensor();  // zeros at the first act(), sized by the env's group
  }

  void act(VectorEnv& env, int g, bool stochastic, std::vector<FastRandom>& rngs) override {
    torch::InferenceMode inference;
    auto obs = obs_tensor(env, g, device_);
    auto mask = action_mask_tensor(env, g, device_);
    torch::Tensor next;
    if (model_->recurrent() && !started_) throw std::logic_error("model actor: act() before start()");
    if (model_->recurrent() && !hidden_.defined()) {
      hidden_ = torch::zeros({obs.size(0), obs.size(1), model_->hidden_size()}, torch::TensorOptions().device(device_));
    }
    auto dist = model_->recurrent() ? model_->policy(model_->actor_input(obs), mask, hidden_, &next)
                                    : model_->policy(model_->actor_input(obs), mask);
    if (model_->recurrent()) hidden_ = next;
    if (!stochastic) {
      write_actions(env, g, dist.mode());
      return;
    }
    if (dist.discrete()) {
      write_sampled_actions(env, g, dist.probs(), rngs);
      return;
    }
    const auto& group = env.spec().groups[g];
    const int64_t b = env.num_envs(), a = group.num_agents(), d = group.action_size();
    auto mean = dist.mean().to(torch::kCPU).contiguous();
    auto std = dist.std().to(torch::kCPU).contiguous();
    const float* m = mean.data_ptr<float>();
    const float* s = std.data_ptr<float>();
    float* out = env.box_actions(g);
    for (int64_t k = 0; k < b; ++k) {
      for (int64_t j = 0; j < a * d; ++j) {
        const int64_t e = k * a * d + j;
        out[e] = static_cast<float>(m[e] + s[e] * standard_normal(rngs[k]));
      }
    }
  }

  void stepped(const VectorEnv& env) override {
    if (!hidden_.defined()) return;
    torch::InferenceMode inference;
    auto restarts = 1.0 - episode_ended_tensor(env).to(torch::kFloat32).to(device_).view({-1, 1, 1});
    hidden_ = hidden_ * restarts;  // a new episode starts from a zero state
  }

 private:
  nn::GroupActorCritic model_;
  torch::Device device_;
  torch::Tensor hidden_;  // [B, A, H], a recurrent model's state for the coming step
  bool started_ = false;
};

class ScriptedActor final : public Actor {
 public:
  explicit ScriptedActor(std::shared_ptr<const ScriptedPolicy> policy) : policy_(std::move(policy)) {}
  void act(VectorEnv& env, int group, bool /*stochastic*/, std::vector<FastRandom>& rngs) override {
    policy_->act(env, group, std::span<FastRandom>(rngs.data(), rngs.size()));
  }

 private:
  std::shared_ptr<const ScriptedPolicy> policy_;
};

}  // namespace

std::shared_ptr<Actor> model_actor(nn::GroupActorCritic model, torch::Device device) {
  return std::make_shared<ModelActor>(std::move(model), device);
}

std::shared_ptr<Actor> scripted_actor(std::shared_ptr<const ScriptedPolicy> policy) {
  return std::make_shared<ScriptedActor>(std::move(policy));
}

void write_sampled_actions(VectorEnv& env, int g, const torch::Tensor& probs_in, std::vector<FastRandom>& rngs) {
  const auto& group = env.spec().groups[g];
  const int64_t b = env.num_envs(), a = group.num_agents();
  auto probs = probs_in.to(torch::kCPU).to(torch::kFloat64).contiguous();
  const int64_t n = probs.size(-1);
  const double* p = probs.data_ptr<double>();
  int32_t* out = env.discrete_actions(g);
  for (int64_t k = 0; k < b; ++k) {
    for (int64_t i = 0; i < a; ++i) {
      const double* row = p + (k * a + i) * n;
      const double u = rngs[k].next_double();
      double total = 0;
      for (int64_t c = 0; c < n; ++c) total += row[c];
      double acc = 0;
      int64_t pick = n - 1;
      for (int64_t c = 0; c < n; ++c) {
        acc += row[c];
        if (u * total < acc && row[c] > 0) {
          pick = c;
          break;
        }
      }
      while (pick > 0 && row[pick] == 0) --pick;  // never an illegal action from rounding
      out[k * a + i] = static_cast<int32_t>(pick);
    }
  }
}

}  // namespace covey::policy
