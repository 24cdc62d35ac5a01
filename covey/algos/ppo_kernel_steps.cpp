#include "covey/algos/ppo_kernel_steps.h"

#include <stdexcept>

namespace covey::algos {
namespace {

// A minibatch tensor as the kernels read it: dense, on the CPU, of one dtype (a no-op for
// ppo.cpp's rows, which already are).
torch::Tensor kernel_rows(const torch::Tensor& x, torch::ScalarType type) { return x.to(type).contiguous(); }

}  // namespace

bool PpoKernelSteps::supports(nn::GroupActorCritic& model) {
  const auto& o = model->options();
  return o.critic && !o.recurrent && o.share_parameters && o.action_space.is_discrete() &&
         nn::MlpKernel::supports(model->actor()) && nn::MlpKernel::supports(model->critic());
}

PpoKernelSteps::PpoKernelSteps(nn::GroupActorCritic& model) : actor_(model->actor()), critic_(model->critic()) {
  if (!supports(model)) throw std::invalid_argument("PpoKernelSteps: the group's networks do not support this path");
}

rl::SurrogateFigures PpoKernelSteps::actor_forward(const torch::Tensor& actor_in, const torch::Tensor& action_mask,
                                                   const torch::Tensor& actions, const torch::Tensor& old_log_probs,
                                                   const torch::Tensor& advantages, const torch::Tensor& active,
                                                   double clip, double entropy_coef) {
  actor_in_ = kernel_rows(actor_in, torch::kFloat32);
  const int64_t rows = actor_in_.numel() / actor_.in();
  const auto mask = action_mask.defined() ? kernel_rows(action_mask, torch::kBool) : torch::Tensor();
  const auto taken = kernel_rows(actions, torch::kInt64);
  const auto old = kernel_rows(old_log_probs, torch::kFloat32);
  const auto adv = kernel_rows(advantages, torch::kFloat32);
  const auto on = kernel_rows(active, torch::kFloat32);
  rl::CategoricalBatch batch;
  batch.logits = actor_.forward(actor_in_.data_ptr<float>(), rows);
  batch.mask = mask.defined() ? mask.data_ptr<bool>() : nullptr;
  batch.actions = taken.data_ptr<int64_t>();
  batch.old_log_probs = old.data_ptr<float>();
  batch.advantages = adv.data_ptr<float>();
  batch.active = on.data_ptr<float>();
  batch.rows = rows;
  batch.choices = actor_.out();
  grad_logits_.resize(static_cast<size_t>(rows * actor_.out()));
  return rl::clipped_surrogate_gradient(batch, clip, entropy_coef, grad_logits_.data());
}

double PpoKernelSteps::critic_forward(const torch::Tensor& critic_in, const torch::Tensor& old_values,
                                      const torch::Tensor& targets, const torch::Tensor& active, double value_clip,
                                      double huber_delta, double value_coef) {
  critic_in_ = kernel_rows(critic_in, torch::kFloat32);
  const int64_t rows = critic_in_.numel() / critic_.in();
  const auto old = kernel_rows(old_values, torch::kFloat32);
  const auto target = kernel_rows(targets, torch::kFloat32);
  const auto on = kernel_rows(active, torch::kFloat32);
  const float* values = critic_.forward(critic_in_.data_ptr<float>(), rows);
  grad_values_.resize(static_cast<size_t>(rows));
  return rl::value_loss_gradient(values, old.data_ptr<float>(), target.data_ptr<float>(), on.data_ptr<float>(), rows,
                                 value_clip, huber_delta, value_coef, grad_values_.data());
}

}  // namespace covey::algos
