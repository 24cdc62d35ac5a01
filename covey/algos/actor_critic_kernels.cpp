#include "covey/algos/actor_critic_kernels.h"

#include <stdexcept>

namespace covey::algos {
namespace {

// A rows tensor as the kernels read it: dense, on the CPU, of one dtype (a no-op for the
// learners' rows, which already are).
torch::Tensor kernel_rows(const torch::Tensor& x, torch::ScalarType type) { return x.to(type).contiguous(); }

}  // namespace

bool ActorCriticKernels::supports(nn::GroupActorCritic& model) {
  const auto& o = model->options();
  return o.critic && !o.recurrent && o.share_parameters && o.action_space.is_discrete() && !o.encoder.enabled() &&
         rl::MlpKernel::supports(model->actor()) && rl::MlpKernel::supports(model->critic());
}

ActorCriticKernels::ActorCriticKernels(nn::GroupActorCritic& model) : actor_(model->actor()), critic_(model->critic()) {
  if (!supports(model)) throw std::invalid_argument("ActorCriticKernels: the group's networks do not support this path");
}

rl::CategoricalBatch ActorCriticKernels::actor_batch(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                                     const torch::Tensor& actions, const torch::Tensor& advantages,
                                                     const torch::Tensor& active) {
  const auto x = kernel_rows(actor_in, torch::kFloat32);
  const int64_t rows = x.numel() / actor_.in();
  mask_ = action_mask.defined() ? kernel_rows(action_mask, torch::kBool) : torch::Tensor();
  actions_ = kernel_rows(actions, torch::kInt64);
  advantages_ = kernel_rows(advantages, torch::kFloat32);
  active_ = kernel_rows(active, torch::kFloat32);
  rl::CategoricalBatch batch;
  batch.logits = actor_.forward(x.data_ptr<float>(), rows);
  batch.mask = mask_.defined() ? mask_.data_ptr<bool>() : nullptr;
  batch.actions = actions_.data_ptr<int64_t>();
  batch.advantages = advantages_.data_ptr<float>();
  batch.active = active_.data_ptr<float>();
  batch.rows = rows;
  batch.choices = actor_.out();
  grad_logits_.resize(static_cast<size_t>(rows * actor_.out()));
  return batch;
}

rl::SurrogateFigures ActorCriticKernels::surrogate_forward(const torch::Tensor& actor_in,
                                                           const torch::Tensor& action_mask,
                                                           const torch::Tensor& actions,
                                                           const torch::Tensor& old_log_probs,
                                                           const torch::Tensor& advantages,
                                                           const torch::Tensor& active, double clip,
                                                           double entropy_coef) {
  auto batch = actor_batch(actor_in, action_mask, actions, advantages, active);
  const auto old = kernel_rows(old_log_probs, torch::kFloat32);
  batch.old_log_probs = old.data_ptr<float>();
  return rl::clipped_surrogate_gradient(batch, clip, entropy_coef, grad_logits_.data());
}

rl::SurrogateFigures ActorCriticKernels::policy_gradient_forward(const torch::Tensor& actor_in,
                                                                 const torch::Tensor& action_mask,
                                                                 const torch::Tensor& actions,
                                                                 const torch::Tensor& advantages,
                                                                 const torch::Tensor& active, double entropy_coef) {
  const auto batch = actor_batch(actor_in, action_mask, actions, advantages, active);
  return rl::policy_gradient_gradient(batch, entropy_coef, grad_logits_.data());
}

torch::Tensor ActorCriticKernels::critic_values(const torch::Tensor& critic_in) {
  const auto x = kernel_rows(critic_in, torch::kFloat32);
  critic_rows_ = x.numel() / critic_.in();
  values_ = critic_.forward(x.data_ptr<float>(), critic_rows_);
  return torch::from_blob(const_cast<float*>(values_), {critic_rows_}, torch::kFloat32);
}

double ActorCriticKernels::value_loss(const torch::Tensor& old_values, const torch::Tensor& targets,
                                      const torch::Tensor& active, double value_clip, double huber_delta,
                                      double value_coef) {
  const auto old = old_values.defined() ? kernel_rows(old_values, torch::kFloat32) : torch::Tensor();
  const auto target = kernel_rows(targets, torch::kFloat32);
  const auto on = kernel_rows(active, torch::kFloat32);
  if (target.numel() != critic_rows_ || on.numel() != critic_rows_ || (old.defined() && old.numel() != critic_rows_) ||
      (value_clip >= 0 && !old.defined())) {
    throw std::invalid_argument("ActorCriticKernels::value_loss: targets, active and old values need one entry a row (old values when clipped)");
  }
  grad_values_.resize(static_cast<size_t>(critic_rows_));
  return rl::value_loss_gradient(values_, old.defined() ? old.data_ptr<float>() : nullptr, target.data_ptr<float>(),
                                 on.data_ptr<float>(), critic_rows_, value_clip, huber_delta, value_coef,
                                 grad_values_.data());
}

}  // namespace covey::algos
