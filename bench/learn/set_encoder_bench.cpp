// Set encoders' cost per sample (covey/nn/set_encoder.h; docs/encoders.md): one forward and
// backward of each encoder over a minibatch of 1,200 agent-rows (MAPPO's simple_spread
// minibatch), each a set of E entities of 6 features and 3 kinds (simple_spread's: E = 6 at N=3,
// 12 at N=6), embedding 64 wide with 64 hidden units; items/s is rows per second. concat is the
// baseline of the same set: it has no weights of its own (the MLP after it has them), so its
// figure is the cost of packing and of the gradient's way back through it.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "covey/nn/set_encoder.h"

namespace {

using covey::nn::SetEncoderKind;

void BM_SetEncoderStep(benchmark::State& state) {
  torch::set_num_threads(1);
  const auto kind = static_cast<SetEncoderKind>(state.range(0));
  const int64_t entities = state.range(1), rows = 1200;
  covey::nn::SetEncoderOptions o;
  o.kind = kind;
  o.max_entities = entities;
  o.features = 6;
  o.kinds = 3;
  o.embed = 64;
  o.hidden = 64;
  o.vector_attention = state.range(2) != 0;
  o.heads = kind == SetEncoderKind::kGat ? 2 : 1;
  torch::manual_seed(0);
  covey::nn::SetEncoder encoder(o);
  auto features = torch::randn({1, rows, entities, 6}).requires_grad_(true);
  auto kind_ids = torch::randint(0, 3, {1, rows, entities}, torch::kInt32);
  auto mask = (torch::rand({1, rows, entities}) < 0.8).to(torch::kUInt8);
  for (auto _ : state) {
    encoder->zero_grad();
    features.mutable_grad() = torch::Tensor();
    auto y = encoder->forward(features, kind_ids, mask);
    y.sum().backward();
    benchmark::DoNotOptimize(features.grad().data_ptr<float>());
  }
  state.SetItemsProcessed(state.iterations() * rows);
  state.SetLabel(std::string(covey::nn::set_encoder_name(kind)) + (o.vector_attention ? "-vector" : ""));
}
// (kind, E, vector attention)
BENCHMARK(BM_SetEncoderStep)
    ->Args({static_cast<int>(SetEncoderKind::kConcat), 6, 0})
    ->Args({static_cast<int>(SetEncoderKind::kMean), 6, 0})
    ->Args({static_cast<int>(SetEncoderKind::kAre), 6, 0})
    ->Args({static_cast<int>(SetEncoderKind::kAre), 6, 1})
    ->Args({static_cast<int>(SetEncoderKind::kGat), 6, 0})
    ->Args({static_cast<int>(SetEncoderKind::kConcat), 12, 0})
    ->Args({static_cast<int>(SetEncoderKind::kMean), 12, 0})
    ->Args({static_cast<int>(SetEncoderKind::kAre), 12, 0})
    ->Args({static_cast<int>(SetEncoderKind::kGat), 12, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
