#include "covey/policy/networked_model.h"

#include <cmath>

#include "covey/core/error.h"

namespace covey::policy {

namespace {
const double kGain = std::sqrt(2.0);
// [B, A, ...] <-> the copies layout [A, B, ...].
torch::Tensor copies(const torch::Tensor& x) { return x.transpose(0, 1); }
torch::Tensor flat_slots(const torch::Tensor& x) { return x.flatten(2); }  // [B, A, K, d] -> [B, A, K*d]
}  // namespace

NetworkedModelImpl::NetworkedModelImpl(const NetworkedModelOptions& o) : options_(o) {
  const int64_t a = o.agents, k = o.slots;
  obs_fc_ = register_module("obs_fc", nn::StackedLinear(a, o.obs_size, o.fc, kGain));
  int64_t lstm_in = o.fc;
  if (uses_fingerprints()) {
    fp_fc_ = register_module("fp_fc", nn::StackedLinear(a, k * o.actions, o.fc, kGain));
    lstm_in += o.fc;
  }
  switch (o.variant) {
    case NetVariant::kNeurComm:
      msg_fc_ = register_module("msg_fc", nn::StackedLinear(a, k * o.hidden, o.fc, kGain));
      lstm_in += o.fc;
      break;
    case NetVariant::kCommNet:
      msg_fc_ = register_module("msg_fc", nn::StackedLinear(a, o.hidden, o.fc, kGain));
      break;
    case NetVariant::kDial:
      msg_out_ = register_module("msg_out", nn::StackedLinear(a, o.hidden, o.fc, kGain));
      msg_fc_ = register_module("msg_fc", nn::StackedLinear(a, k * o.fc, o.fc, kGain));
      break;
    default:
      break;
  }
  lstm_ = register_module("lstm", nn::StackedLstm(a, lstm_in, o.hidden, kGain));
  actor_ = register_module("actor", nn::StackedLinear(a, o.hidden, o.actions, kGain));
  critic_ = register_module("critic", nn::StackedLinear(a, o.hidden + k * o.actions, 1, kGain));
}

bool NetworkedModelImpl::uses_fingerprints() const {
  return options_.variant == NetVariant::kFingerprint || options_.variant == NetVariant::kNeurComm;
}
bool NetworkedModelImpl::uses_own_fingerprint() const {
  return options_.variant == NetVariant::kDial && options_.own_action_input;
}
bool NetworkedModelImpl::uses_messages() const {
  return options_.variant == NetVariant::kNeurComm || options_.variant == NetVariant::kCommNet ||
         options_.variant == NetVariant::kDial;
}
int64_t NetworkedModelImpl::message_size() const {
  return options_.variant == NetVariant::kDial ? options_.fc : options_.hidden;
}

torch::Tensor NetworkedModelImpl::message(const torch::Tensor& h_prev) {
  if (options_.variant != NetVariant::kDial) return h_prev;
  return copies(torch::relu(msg_out_->forward(copies(h_prev))));
}

std::pair<torch::Tensor, torch::Tensor> NetworkedModelImpl::core(const torch::Tensor& obs,
                                                                 const torch::Tensor& fingerprints,
                                                                 const torch::Tensor& own_fingerprint,
                                                                 const torch::Tensor& messages,
                                                                 const torch::Tensor& slot_mask,
                                                                 const torch::Tensor& h, const torch::Tensor& c) {
  auto x = obs_fc_->forward(copies(obs));  // [A, B, fc]
  torch::Tensor s;
  switch (options_.variant) {
    case NetVariant::kIa2c:
    case NetVariant::kConsensus:
      s = torch::relu(x);
      break;
    case NetVariant::kFingerprint:
      s = torch::cat({torch::relu(x), torch::relu(fp_fc_->forward(copies(flat_slots(fingerprints))))}, -1);
      break;
    case NetVariant::kNeurComm:
      s = torch::cat({torch::relu(x), torch::relu(fp_fc_->forward(copies(flat_slots(fingerprints)))),
                      torch::relu(msg_fc_->forward(copies(flat_slots(messages))))},
                     -1);
      break;
    case NetVariant::kCommNet: {
      // The mean over the slots that have a sender.
      auto count = slot_mask.sum(1).clamp_min(1.0);            // [A, 1]
      auto mean = messages.sum(2) / count.unsqueeze(0);        // [B, A, H] (empty slots are zero)
      s = torch::tanh(x) + msg_fc_->forward(copies(mean));
      break;
    }
    case NetVariant::kDial: {
      s = torch::relu(x) + torch::relu(msg_fc_->forward(copies(flat_slots(messages))));
      if (uses_own_fingerprint()) {
        auto own = torch::one_hot(own_fingerprint.argmax(-1), options_.fc).to(x.dtype());  // [B, A, fc]
        s = s + copies(own);
      }
      break;
    }
  }
  auto [h_next, c_next] = lstm_->forward(s, copies(h), copies(c));
  return {copies(h_next), copies(c_next)};
}

torch::Tensor NetworkedModelImpl::logits(const torch::Tensor& h) { return copies(actor_->forward(copies(h))); }

torch::Tensor NetworkedModelImpl::value(const torch::Tensor& h, const torch::Tensor& neighbour_actions) {
  auto in = torch::cat({h, flat_slots(neighbour_actions)}, -1);
  return copies(critic_->forward(copies(in))).squeeze(-1);
}

}  // namespace covey::policy
