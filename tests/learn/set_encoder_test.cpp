// Set encoders (covey/nn/set_encoder.h): ARE's equations against a loop written from the paper,
// invariance to the order and number of entities, masks that never leak, empty sets, gradients
// through the attention, the vector form's reduction to the scalar one, and graph attention.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "covey/core/error.h"
#include "covey/nn/set_encoder.h"

namespace covey::nn {
namespace {

constexpr int64_t kEntities = 5, kFeatures = 3, kKinds = 2;

SetEncoderOptions encoder_options(SetEncoderKind kind, bool vector_attention = false) {
  SetEncoderOptions o;
  o.kind = kind;
  o.max_entities = kEntities;
  o.features = kFeatures;
  o.kinds = kKinds;
  o.embed = 8;
  o.hidden = 16;
  o.vector_attention = vector_attention;
  o.heads = 2;
  return o;
}

// The attention-based encoders, each as its name.
std::vector<std::pair<std::string, SetEncoderOptions>> attending_encoders() {
  return {{"mean", encoder_options(SetEncoderKind::kMean)},
          {"are", encoder_options(SetEncoderKind::kAre)},
          {"are-vector", encoder_options(SetEncoderKind::kAre, true)},
          {"gat", encoder_options(SetEncoderKind::kGat)}};
}

// A batch of N sets: random features and kinds, self (slot 0) always visible, others at random,
// the last row with only itself.
struct Sets {
  torch::Tensor features, kind, mask;
};

Sets random_sets(int64_t n, uint64_t seed) {
  torch::manual_seed(seed);
  Sets s;
  s.features = torch::randn({1, n, kEntities, kFeatures});
  s.kind = torch::randint(0, kKinds, {1, n, kEntities}, torch::kInt32);
  s.mask = (torch::rand({1, n, kEntities}) < 0.6).to(torch::kUInt8);
  s.mask.select(2, 0).fill_(1);
  s.mask[0][n - 1].narrow(0, 1, kEntities - 1).zero_();
  return s;
}

Mlp child_mlp(SetEncoder& encoder, const std::string& name) {
  return Mlp(std::dynamic_pointer_cast<MlpImpl>(encoder->named_children()[name]));
}

TEST(SetEncoder, AreFollowsThePapersEquationsEntityByEntity) {
  torch::manual_seed(3);
  for (bool self_slot : {true, false}) {
    SetEncoderOptions o = encoder_options(SetEncoderKind::kAre);
    o.self_slot = self_slot;
    SetEncoder are(o);
    // A bigger attention output than the initialisation gives, so the weights differ visibly.
    {
      torch::NoGradGuard no_grad;
      for (auto& p : child_mlp(are, "attention")->parameters()) p.normal_(0.0, 1.0);
    }
    Sets s = random_sets(6, 11);
    // Row 0: self and exactly one neighbour, where eq 4's set G_i \ {i, j} is empty.
    s.mask[0][0].zero_();
    s.mask[0][0][0] = 1;
    s.mask[0][0][3] = 1;
    auto y = are->forward(s.features, s.kind, s.mask);
    auto f = child_mlp(are, "feature"), c = child_mlp(are, "relation"), a = child_mlp(are, "attention");
    for (int64_t row = 0; row < 6; ++row) {
      std::vector<int64_t> g;  // G_i: the visible slots
      for (int64_t j = 0; j < kEntities; ++j) {
        if (s.mask[0][row][j].item<int>()) g.push_back(j);
      }
      auto input = [&](int64_t j) {
        auto x = torch::zeros({kFeatures + kKinds});
        x.narrow(0, 0, kFeatures).copy_(s.features[0][row][j]);
        x[kFeatures + s.kind[0][row][j].item<int64_t>()] = 1.0f;
        return x.view({1, 1, -1});
      };
      auto ec = [&](int64_t j) { return c->forward(input(j)).view({-1}); };
      const bool has_self = self_slot;
      auto e_i = has_self ? ec(0) : torch::zeros({8});
      std::vector<torch::Tensor> logits, values;
      for (int64_t j : g) {
        torch::Tensor mean = torch::zeros({8});
        int64_t others = 0;
        for (int64_t k : g) {
          if (k == j || (has_self && k == 0)) continue;
          mean = mean + ec(k);
          ++others;
        }
        if (others > 0) mean = mean / static_cast<double>(others);
        logits.push_back(a->forward(torch::cat({e_i, ec(j), mean}).view({1, 1, -1})).squeeze());
        values.push_back(f->forward(input(j)).view({-1}));
      }
      auto weights = torch::softmax(torch::stack(logits), 0);
      auto expected = (weights.unsqueeze(1) * torch::stack(values)).sum(0);
      EXPECT_TRUE(torch::allclose(y[0][row], expected, 1e-5, 1e-5)) << "self_slot " << self_slot << " row " << row;
      auto shown = are->last_attention()[0][row];
      for (size_t k = 0; k < g.size(); ++k) {
        EXPECT_NEAR(shown[g[k]].item<float>(), weights[static_cast<int64_t>(k)].item<float>(), 1e-6);
      }
      EXPECT_NEAR(shown.sum().item<float>(), 1.0f, 1e-5);
    }
  }
}

TEST(SetEncoder, OutputsDoNotDependOnTheOrderOfTheOtherEntities) {
  for (auto& [name, o] : attending_encoders()) {
    torch::manual_seed(5);
    SetEncoder encoder(o);
    Sets s = random_sets(8, 21);
    auto y = encoder->forward(s.features, s.kind, s.mask);
    // Slot 0 stays the agent itself; the others, masked ones included, change places.
    auto order = torch::tensor({0, 3, 1, 4, 2}, torch::kLong);
    auto permuted = encoder->forward(s.features.index_select(2, order), s.kind.index_select(2, order),
                                     s.mask.index_select(2, order));
    EXPECT_TRUE(torch::allclose(y, permuted, 1e-5, 1e-5)) << name;
  }
  // Concatenation keeps the order: the same permutation moves its output.
  SetEncoder concat(encoder_options(SetEncoderKind::kConcat));
  Sets s = random_sets(8, 21);
  auto order = torch::tensor({0, 3, 1, 4, 2}, torch::kLong);
  EXPECT_FALSE(torch::allclose(concat->forward(s.features, s.kind, s.mask),
                               concat->forward(s.features.index_select(2, order), s.kind.index_select(2, order),
                                               s.mask.index_select(2, order))));
}

TEST(SetEncoder, MaskedEntitiesNeverReachTheOutputOrTheirGradients) {
  auto encoders = attending_encoders();
  encoders.emplace_back("concat", encoder_options(SetEncoderKind::kConcat));
  for (auto& [name, o] : encoders) {
    torch::manual_seed(7);
    SetEncoder encoder(o);
    Sets s = random_sets(8, 31);
    auto y = encoder->forward(s.features, s.kind, s.mask);
    auto hidden = (s.mask == 0).unsqueeze(-1).expand_as(s.features);
    // Garbage in every masked slot: NaN, huge values, other kinds.
    auto garbage = s.features.clone();
    garbage.masked_fill_(hidden, std::numeric_limits<float>::quiet_NaN());
    garbage.select(3, 1).masked_fill_(s.mask == 0, 1e30f);
    auto kinds = torch::where(s.mask == 0, torch::ones_like(s.kind), s.kind);
    auto leaked = garbage.clone().requires_grad_(true);
    auto y2 = encoder->forward(leaked, kinds, s.mask);
    EXPECT_TRUE(torch::equal(y, y2)) << name;
    y2.sum().backward();
    auto grad = leaked.grad();
    EXPECT_TRUE(torch::isfinite(grad).all().item<bool>()) << name;
    EXPECT_EQ(grad.masked_select(hidden).abs().sum().item<float>(), 0.0f) << name;
    EXPECT_GT(grad.masked_select(~hidden).abs().sum().item<float>(), 0.0f) << name;
  }
}

TEST(SetEncoder, AnyNumberOfEntitiesIncludingNone) {
  for (auto& [name, o] : attending_encoders()) {
    torch::manual_seed(9);
    SetEncoder encoder(o);
    Sets s = random_sets(4, 41);
    // Row 0: nothing visible (an inactive agent) encodes to 0 with finite gradients.
    s.mask[0][0].zero_();
    auto features = s.features.clone().requires_grad_(true);
    auto y = encoder->forward(features, s.kind, s.mask);
    EXPECT_TRUE(torch::isfinite(y).all().item<bool>()) << name;
    EXPECT_EQ(y[0][0].abs().sum().item<float>(), 0.0f) << name;
    y.sum().backward();
    EXPECT_TRUE(torch::isfinite(features.grad()).all().item<bool>()) << name;
    // Row 3 (random_sets' last) sees only itself: every weight on it.
    if (o.kind == SetEncoderKind::kAre) {
      EXPECT_TRUE(torch::allclose(encoder->last_attention()[0][3][0], torch::ones({}))) << name;
    }
    // The same sets in a bigger encoder (three more masked slots) with the same weights give the
    // same outputs: the weights do not depend on the set's size.
    SetEncoderOptions bigger = o;
    bigger.max_entities = kEntities + 3;
    SetEncoder wide(bigger);
    {
      torch::NoGradGuard no_grad;
      auto from = encoder->named_parameters(), to = wide->named_parameters();
      for (const auto& p : from) to[p.key()].copy_(p.value());
    }
    auto pad = [](const torch::Tensor& t) {
      std::vector<int64_t> shape = t.sizes().vec();
      shape[2] = 3;
      return torch::cat({t, torch::zeros(shape, t.options())}, 2);
    };
    auto y_wide = wide->forward(pad(s.features), pad(s.kind), pad(s.mask));
    EXPECT_TRUE(torch::allclose(y.detach(), y_wide, 1e-6, 1e-6)) << name;
  }
}

TEST(SetEncoder, VectorAttentionWithTiedOutputsIsTheScalarForm) {
  torch::manual_seed(13);
  SetEncoder scalar(encoder_options(SetEncoderKind::kAre));
  SetEncoder vector(encoder_options(SetEncoderKind::kAre, true));
  {
    torch::NoGradGuard no_grad;
    auto from = scalar->named_parameters(), to = vector->named_parameters();
    for (const auto& p : from) {
      auto& target = to[p.key()];
      // The attention's last layer: every one of the vector form's 8 outputs takes the scalar's.
      if (target.sizes() != p.value().sizes()) {
        target.copy_(p.value().expand_as(target));
      } else {
        target.copy_(p.value());
      }
    }
    for (auto& p : child_mlp(scalar, "attention")->parameters()) p.mul_(50.0);
    for (auto& p : child_mlp(vector, "attention")->parameters()) p.mul_(50.0);
  }
  Sets s = random_sets(8, 51);
  auto a = scalar->forward(s.features, s.kind, s.mask);
  auto b = vector->forward(s.features, s.kind, s.mask);
  EXPECT_TRUE(torch::allclose(a, b, 1e-5, 1e-5));
  // Not merely uniform: the weights differ across the visible entities.
  EXPECT_GT((scalar->last_attention() - s.mask.to(torch::kFloat32) / s.mask.sum(2, true)).abs().max().item<float>(),
            0.05f);
  // Untied, the vector form weighs each feature on its own.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : child_mlp(vector, "attention")->parameters()) p.add_(torch::randn_like(p));
  }
  EXPECT_FALSE(torch::allclose(a, vector->forward(s.features, s.kind, s.mask), 1e-3, 1e-3));
}

// d(sum of outputs)/d(one weight) by autograd and by central differences, in double precision.
void expect_gradient_matches_differences(SetEncoder& encoder, torch::Tensor weight, const Sets& s,
                                         const std::string& name) {
  auto features = s.features.to(torch::kDouble);
  encoder->zero_grad();
  encoder->forward(features, s.kind, s.mask).sum().backward();
  auto analytic = weight.grad().clone();
  ASSERT_GT(analytic.abs().sum().item<double>(), 0.0) << name;
  torch::NoGradGuard no_grad;
  auto flat = weight.view({-1});
  const double h = 1e-6;
  for (int64_t i = 0; i < std::min<int64_t>(flat.numel(), 12); ++i) {
    const double kept = flat[i].item<double>();
    flat[i] = kept + h;
    const double up = encoder->forward(features, s.kind, s.mask).sum().item<double>();
    flat[i] = kept - h;
    const double down = encoder->forward(features, s.kind, s.mask).sum().item<double>();
    flat[i] = kept;
    EXPECT_NEAR(analytic.view({-1})[i].item<double>(), (up - down) / (2 * h), 1e-6) << name << " element " << i;
  }
}

TEST(SetEncoder, GradientsFlowThroughTheAttention) {
  torch::manual_seed(17);
  Sets s = random_sets(6, 61);
  SetEncoder are(encoder_options(SetEncoderKind::kAre));
  are->to(torch::kDouble);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : child_mlp(are, "attention")->parameters()) p.normal_(0.0, 1.0);
  }
  // The attention's first layer and the relation encoder reach the output only through a_ij.
  expect_gradient_matches_differences(are, child_mlp(are, "attention")->parameters()[0], s, "are attention");
  expect_gradient_matches_differences(are, child_mlp(are, "relation")->parameters()[0], s, "are relation");
  SetEncoder gat(encoder_options(SetEncoderKind::kGat));
  gat->to(torch::kDouble);
  expect_gradient_matches_differences(gat, gat->named_parameters()["query"], s, "gat query");
  expect_gradient_matches_differences(gat, gat->named_parameters()["key"], s, "gat key");
}

TEST(SetEncoder, ConcatenationIsThePaddedSetWithItsMask) {
  SetEncoder concat(encoder_options(SetEncoderKind::kConcat));
  Sets s = random_sets(3, 71);
  auto y = concat->forward(s.features, s.kind, s.mask);
  ASSERT_EQ(y.size(2), concat->out_size());
  const int64_t width = kFeatures + kKinds + 1;
  for (int64_t row = 0; row < 3; ++row) {
    for (int64_t j = 0; j < kEntities; ++j) {
      auto slot = y[0][row].narrow(0, j * width, width);
      const bool shown = s.mask[0][row][j].item<int>() != 0;
      EXPECT_EQ(slot[width - 1].item<float>(), shown ? 1.0f : 0.0f);
      if (!shown) {
        EXPECT_EQ(slot.abs().sum().item<float>(), 0.0f);
        continue;
      }
      EXPECT_TRUE(torch::equal(slot.narrow(0, 0, kFeatures), s.features[0][row][j]));
      EXPECT_EQ(slot[kFeatures + s.kind[0][row][j].item<int64_t>()].item<float>(), 1.0f);
    }
  }
}

TEST(GraphAttention, NodesAttendOnlyToTheirNeighbours) {
  torch::manual_seed(19);
  const int64_t heads = 2, d = 3, nodes = 4;
  auto z = torch::randn({1, 2, nodes, heads, d});
  auto a_q = torch::randn({1, heads, d}), a_k = torch::randn({1, heads, d});
  // A chain 0 - 1 - 2 with self-loops; node 3 has no neighbour at all.
  auto adjacency = torch::zeros({1, 2, nodes, nodes});
  for (int64_t v = 0; v < 3; ++v) {
    for (int64_t u = 0; u < 3; ++u) {
      if (std::abs(v - u) <= 1) adjacency[0].select(1, v).select(1, u).fill_(1.0);
    }
  }
  torch::Tensor alpha;
  auto out = graph_attention(z, z, a_q, a_k, adjacency, &alpha);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{1, 2, nodes, heads * d}));
  auto weight_sums = alpha.sum(3);  // [1, 2, V, heads]
  for (int64_t v = 0; v < 3; ++v) {
    EXPECT_TRUE(torch::allclose(weight_sums[0].select(1, v), torch::ones({2, heads}))) << v;
  }
  EXPECT_EQ(alpha[0].select(1, 0).select(1, 2).abs().sum().item<float>(), 0.0f);  // 0 does not hear 2
  EXPECT_EQ(out[0].select(1, 3).abs().sum().item<float>(), 0.0f);                 // nobody: 0
  // Node 1 in row 0, head 0, by hand: softmax of LeakyReLU(a_q . z_1 + a_k . z_u) over u in {0, 1, 2}.
  auto zr = z[0][0];
  std::vector<torch::Tensor> scores;
  for (int64_t u = 0; u < 3; ++u) {
    scores.push_back(torch::leaky_relu((a_q[0][0] * zr[1][0]).sum() + (a_k[0][0] * zr[u][0]).sum(), 0.2));
  }
  auto w = torch::softmax(torch::stack(scores), 0);
  auto expected = torch::elu((w.unsqueeze(1) * zr.narrow(0, 0, 3).select(1, 0)).sum(0));
  EXPECT_TRUE(torch::allclose(out[0][0][1].narrow(0, 0, d), expected, 1e-5, 1e-5));
}

TEST(SetEncoder, BadShapesAndNamesAreInputErrors) {
  SetEncoder are(encoder_options(SetEncoderKind::kAre));
  Sets s = random_sets(2, 81);
  try {
    are->forward(s.features.narrow(3, 0, 2), s.kind, s.mask);
    FAIL() << "a wrong feature size was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("got features [1, 2, 5, 2]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(are->forward(s.features, s.kind.narrow(2, 0, 4), s.mask), InputError);
  EXPECT_THROW(are->forward(s.features.expand({2, 2, kEntities, kFeatures}), s.kind, s.mask), InputError);
  EXPECT_THROW(parse_set_encoder("attention"), InputError);
  SetEncoderOptions o = encoder_options(SetEncoderKind::kGat);
  o.heads = 3;
  EXPECT_THROW(SetEncoder{o}, InputError);
  for (auto kind : {SetEncoderKind::kConcat, SetEncoderKind::kMean, SetEncoderKind::kAre, SetEncoderKind::kGat}) {
    EXPECT_EQ(parse_set_encoder(set_encoder_name(kind)), kind);
  }
}

}  // namespace
}  // namespace covey::nn
