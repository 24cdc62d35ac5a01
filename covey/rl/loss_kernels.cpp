#include "covey/rl/loss_kernels.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace covey::rl {
namespace {

constexpr float kDisallowedLogit = -1e10f;  // ActionDistribution::categorical's masked_fill value

double counted_rows(const float* active, int64_t rows) {
  double n = 0;
  for (int64_t i = 0; i < rows; ++i) n += active[i];
  return std::max(n, 1.0);
}

// d min(a, b) / da and / db as LibTorch's derivative gives them: all to the smaller, half each at a
// tie; max the same, to the larger.
void min_shares(float a, float b, float& to_a, float& to_b) {
  to_a = a < b ? 1.0f : (a == b ? 0.5f : 0.0f);
  to_b = 1.0f - to_a;
}
void max_shares(float a, float b, float& to_a, float& to_b) {
  to_a = a > b ? 1.0f : (a == b ? 0.5f : 0.0f);
  to_b = 1.0f - to_a;
}

// The Huber loss of an error (0.5 e^2 when delta <= 0) and its derivative in e.
float huber_loss(float e, float delta) {
  if (delta <= 0) return 0.5f * e * e;
  const float a = std::abs(e);
  return a <= delta ? 0.5f * e * e : delta * (a - 0.5f * delta);
}
float huber_slope(float e, float delta) {
  if (delta <= 0 || std::abs(e) <= delta) return e;
  return e > 0 ? delta : (e < 0 ? -delta : 0.0f);
}


// Row i's log-probabilities (into log_p [choices]) and entropy, masked choices at -1e10.
float row_log_softmax(const CategoricalBatch& b, int64_t i, float* log_p) {
  const int64_t k = b.choices;
  const float* z = b.logits + i * k;
  const bool* allowed = b.mask ? b.mask + i * k : nullptr;
  float top = -INFINITY;
  for (int64_t j = 0; j < k; ++j) {
    log_p[j] = allowed && !allowed[j] ? kDisallowedLogit : z[j];
    top = std::max(top, log_p[j]);
  }
  float sum = 0.0f;
  for (int64_t j = 0; j < k; ++j) sum += std::exp(log_p[j] - top);
  const float log_sum = top + std::log(sum);
  float entropy = 0.0f;
  for (int64_t j = 0; j < k; ++j) {
    log_p[j] -= log_sum;
    entropy -= std::exp(log_p[j]) * log_p[j];
  }
  return entropy;
}

// Row i's dL/dlogits from dL/dlog pi(a) and dL/dH, through log_softmax: d log pi(a)/dz_j =
// [j = a] - p_j, dH/dz_j = -p_j (log p_j + H); 0 at disallowed choices.
void row_logit_gradient(const CategoricalBatch& b, int64_t i, const float* log_p, float entropy, float g_log_prob,
                        float g_entropy, float* grad_logits) {
  const int64_t k = b.choices, a = b.actions[i];
  const bool* allowed = b.mask ? b.mask + i * k : nullptr;
  float* g = grad_logits + i * k;
  for (int64_t j = 0; j < k; ++j) {
    if (allowed && !allowed[j]) {
      g[j] = 0.0f;
      continue;
    }
    const float p = std::exp(log_p[j]);
    g[j] = g_log_prob * ((j == a ? 1.0f : 0.0f) - p) - g_entropy * p * (log_p[j] + entropy);
  }
}


// The rows of a categorical policy's loss: each row's log-softmax and entropy, the entropy's
// mean and its part of the gradient, and row_loss(i, log pi(a), w, -w / n, figures), which adds
// the row's loss terms (weighted by w, its active flag) to the figures and returns dL/dlog pi(a)
// (n: the active rows); every figure is then a masked mean.
template <class RowLoss>
SurrogateFigures categorical_rows(const CategoricalBatch& b, double entropy_coef, float* grad_logits,
                                  RowLoss&& row_loss) {
  const double scale = 1.0 / counted_rows(b.active, b.rows);
  std::vector<float> log_p(static_cast<size_t>(b.choices));
  SurrogateFigures f;
  for (int64_t i = 0; i < b.rows; ++i) {
    const float entropy = row_log_softmax(b, i, log_p.data());
    const float w = b.active[i];
    f.entropy += w * entropy;
    const float g_log_prob =
        row_loss(i, log_p[static_cast<size_t>(b.actions[i])], w, static_cast<float>(-w * scale), f);
    const float g_entropy = static_cast<float>(-entropy_coef * w * scale);
    row_logit_gradient(b, i, log_p.data(), entropy, g_log_prob, g_entropy, grad_logits);
  }
  f.policy_loss *= scale;
  f.entropy *= scale;
  f.approx_kl *= scale;
  f.clip_fraction *= scale;
  return f;
}

}  // namespace

SurrogateFigures clipped_surrogate_gradient(const CategoricalBatch& b, double clip, double entropy_coef,
                                            float* grad_logits) {
  const float lo = static_cast<float>(1.0 - clip), hi = static_cast<float>(1.0 + clip);
  return categorical_rows(b, entropy_coef, grad_logits,
                          [&](int64_t i, float log_prob, float w, float weight, SurrogateFigures& f) {
    const float adv = b.advantages[i];
    const float log_ratio = log_prob - b.old_log_probs[i];
    const float ratio = std::exp(log_ratio);
    const float unclipped = ratio * adv, clipped = std::clamp(ratio, lo, hi) * adv;
    float to_unclipped, to_clipped;
    min_shares(unclipped, clipped, to_unclipped, to_clipped);
    const bool inside = ratio >= lo && ratio <= hi;
    f.policy_loss -= w * std::min(unclipped, clipped);
    f.approx_kl += w * ((ratio - 1.0f) - log_ratio);
    f.clip_fraction += w * (std::abs(ratio - 1.0f) > static_cast<float>(clip) ? 1.0f : 0.0f);
    return weight * (to_unclipped + (inside ? to_clipped : 0.0f)) * adv * ratio;
  });
}

SurrogateFigures policy_gradient_gradient(const CategoricalBatch& b, double entropy_coef, float* grad_logits) {
  return categorical_rows(b, entropy_coef, grad_logits,
                          [&](int64_t i, float log_prob, float w, float weight, SurrogateFigures& f) {
    f.policy_loss -= w * b.advantages[i] * log_prob;
    return weight * b.advantages[i];
  });
}

double value_loss_gradient(const float* values, const float* old_values, const float* targets, const float* active,
                           int64_t rows, double value_clip, double huber_delta, double coef, float* grad_values) {
  const double scale = 1.0 / counted_rows(active, rows);
  const float delta = static_cast<float>(huber_delta), c = static_cast<float>(value_clip);
  double loss = 0;
  for (int64_t i = 0; i < rows; ++i) {
    const float v = values[i], t = targets[i];
    const float e = t - v;
    const float err = huber_loss(e, delta);
    const float g_row = static_cast<float>(coef * active[i] * scale);
    if (value_clip < 0) {
      loss += active[i] * err;
      grad_values[i] = -g_row * huber_slope(e, delta);
      continue;
    }
    const float step = v - old_values[i];
    const float clipped_e = t - (old_values[i] + std::clamp(step, -c, c));
    const float clipped_err = huber_loss(clipped_e, delta);
    float to_err, to_clipped;
    max_shares(err, clipped_err, to_err, to_clipped);
    loss += active[i] * std::max(err, clipped_err);
    const bool inside = step >= -c && step <= c;
    grad_values[i] =
        -g_row * (to_err * huber_slope(e, delta) + (inside ? to_clipped * huber_slope(clipped_e, delta) : 0.0f));
  }
  return loss * scale;
}

}  // namespace covey::rl
