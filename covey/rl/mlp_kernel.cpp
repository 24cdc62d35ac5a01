#include "covey/rl/mlp_kernel.h"

#include <cblas.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace covey::rl {
namespace {

constexpr float kMlpKernelNormEps = 1e-5f;  // torch::layer_norm's default, which nn::MlpImpl uses

// c [m, n] = op(a) op(b), every matrix row-major and dense: a is [m, k] ([k, m] when trans_a), b is
// [k, n] ([n, k] when trans_b). (Rows-first is the faster orientation at a minibatch's shapes on
// one OpenBLAS thread; feature-major activations were tried and were slower.)
void kernel_sgemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, const float* a, const float* b,
                  float* c) {
  cblas_sgemm(CblasRowMajor, trans_a ? CblasTrans : CblasNoTrans, trans_b ? CblasTrans : CblasNoTrans,
              static_cast<int>(m), static_cast<int>(n), static_cast<int>(k), 1.0f, a,
              static_cast<int>(trans_a ? m : k), b, static_cast<int>(trans_b ? k : n), 0.0f, c, static_cast<int>(n));
}

// out[j] = the sum over the rows of x [rows, cols], column j.
void kernel_column_sums(const float* x, int64_t rows, int64_t cols, float* out) {
  std::fill(out, out + cols, 0.0f);
  for (int64_t i = 0; i < rows; ++i) {
    const float* row = x + i * cols;
    for (int64_t j = 0; j < cols; ++j) out[j] += row[j];
  }
}

float* kernel_grad(torch::Tensor& p) {
  if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
  return p.grad().data_ptr<float>();
}

}  // namespace

bool MlpKernel::supports(const nn::Mlp& mlp) {
  if (mlp->options().copies != 1) return false;
  for (const auto& p : mlp->parameters()) {
    if (!p.device().is_cpu() || p.scalar_type() != torch::kFloat32 || !p.is_contiguous()) return false;
  }
  return true;
}

MlpKernel::MlpKernel(nn::Mlp& mlp) : options_(mlp->options()), params_(mlp->parameters()) {
  if (!supports(mlp)) throw std::invalid_argument("MlpKernel: the nn::Mlp must be one copy of float32 CPU tensors");
  acts_.resize(static_cast<size_t>(options_.layers) + 1);
}

const float* MlpKernel::forward(const float* x, int64_t rows) {
  rows_ = rows;
  const int64_t in = options_.in, hidden = options_.hidden;
  const bool norm = options_.input_layer_norm;
  const size_t first_layer = norm ? 2 : 0;
  auto& input = acts_[0];
  input.resize(static_cast<size_t>(rows * in));
  if (norm) {
    xhat_.resize(static_cast<size_t>(rows * in));
    const float* gain = params_[0].data_ptr<float>();
    const float* shift = params_[1].data_ptr<float>();
    for (int64_t i = 0; i < rows; ++i) {
      const float* xi = x + i * in;
      float mean = 0.0f;
      for (int64_t j = 0; j < in; ++j) mean += xi[j];
      mean /= static_cast<float>(in);
      float var = 0.0f;
      for (int64_t j = 0; j < in; ++j) var += (xi[j] - mean) * (xi[j] - mean);
      const float r = 1.0f / std::sqrt(var / static_cast<float>(in) + kMlpKernelNormEps);
      float* hi = xhat_.data() + i * in;
      float* ni = input.data() + i * in;
      for (int64_t j = 0; j < in; ++j) {
        hi[j] = (xi[j] - mean) * r;
        ni[j] = hi[j] * gain[j] + shift[j];
      }
    }
  } else {
    std::copy(x, x + rows * in, input.begin());
  }
  const bool relu = options_.activation == nn::Activation::kRelu;
  for (int64_t l = 0; l <= options_.layers; ++l) {
    const bool last = l == options_.layers;
    const int64_t k = l == 0 ? in : hidden, m = last ? options_.out : hidden;
    std::vector<float>& y = last ? output_ : acts_[static_cast<size_t>(l) + 1];
    y.resize(static_cast<size_t>(rows * m));
    const float* w = params_[first_layer + 2 * static_cast<size_t>(l)].data_ptr<float>();
    const float* bias = params_[first_layer + 2 * static_cast<size_t>(l) + 1].data_ptr<float>();
    kernel_sgemm(false, false, rows, m, k, acts_[static_cast<size_t>(l)].data(), w, y.data());  // x W
    for (int64_t i = 0; i < rows; ++i) {
      float* row = y.data() + i * m;
      if (last) {
        for (int64_t j = 0; j < m; ++j) row[j] += bias[j];
      } else if (relu) {
        for (int64_t j = 0; j < m; ++j) row[j] = std::max(row[j] + bias[j], 0.0f);
      } else {
        for (int64_t j = 0; j < m; ++j) row[j] = std::tanh(row[j] + bias[j]);
      }
    }
  }
  return output_.data();
}

void MlpKernel::backward(const float* grad_out) {
  const int64_t rows = rows_, in = options_.in, hidden = options_.hidden;
  const bool norm = options_.input_layer_norm;
  const bool relu = options_.activation == nn::Activation::kRelu;
  const size_t first_layer = norm ? 2 : 0;
  const float* g = grad_out;  // dL/d(this layer's output, before its activation), [rows, m]
  std::vector<float>* next = &grad_a_;
  for (int64_t l = options_.layers; l >= 0; --l) {
    const int64_t k = l == 0 ? in : hidden, m = l == options_.layers ? options_.out : hidden;
    const float* a = acts_[static_cast<size_t>(l)].data();
    auto& w = params_[first_layer + 2 * static_cast<size_t>(l)];
    auto& b = params_[first_layer + 2 * static_cast<size_t>(l) + 1];
    kernel_sgemm(true, false, k, m, rows, a, g, kernel_grad(w));  // dW = x^T dy
    kernel_column_sums(g, rows, m, kernel_grad(b));
    if (l == 0 && !norm) break;
    // dx = dy W^T; a hidden layer's x came out of an activation, which the gradient goes back through
    next->resize(static_cast<size_t>(rows * k));
    float* ga = next->data();
    kernel_sgemm(false, true, rows, k, m, g, w.data_ptr<float>(), ga);
    if (l > 0) {
      const int64_t n = rows * k;
      if (relu) {
        for (int64_t i = 0; i < n; ++i) ga[i] = a[i] > 0.0f ? ga[i] : 0.0f;
      } else {
        for (int64_t i = 0; i < n; ++i) ga[i] *= 1.0f - a[i] * a[i];
      }
    }
    g = ga;
    next = next == &grad_a_ ? &grad_b_ : &grad_a_;
  }
  if (!norm) return;
  // g is now dL/d(gain * xhat + shift).
  kernel_column_sums(g, rows, in, kernel_grad(params_[1]));
  float* g_gain = kernel_grad(params_[0]);
  std::fill(g_gain, g_gain + in, 0.0f);
  for (int64_t i = 0; i < rows; ++i) {
    const float* gi = g + i * in;
    const float* hi = xhat_.data() + i * in;
    for (int64_t j = 0; j < in; ++j) g_gain[j] += gi[j] * hi[j];
  }
}

}  // namespace covey::rl
