#include "covey/nn/set_encoder.h"

#include <cmath>

#include "covey/core/error.h"

namespace covey::nn {

namespace {

// A logit far below any a network produces, for slots that must get no weight: exp() of it minus
// any real maximum is 0 in float, and a softmax over only such slots is finite (uniform, then
// zeroed by the mask).
constexpr double kHidden = -1e30;

std::string shape_text(const torch::Tensor& t) {
  std::string s = "[";
  for (int64_t d = 0; d < t.dim(); ++d) s += (d ? ", " : "") + std::to_string(t.size(d));
  return s + "]";
}

}  // namespace

SetEncoderKind parse_set_encoder(const std::string& name) {
  if (name == "concat") return SetEncoderKind::kConcat;
  if (name == "mean") return SetEncoderKind::kMean;
  if (name == "are") return SetEncoderKind::kAre;
  if (name == "gat") return SetEncoderKind::kGat;
  throw InputError("unknown set encoder '" + name + "' (expected concat, mean, are or gat)");
}

const char* set_encoder_name(SetEncoderKind kind) {
  switch (kind) {
    case SetEncoderKind::kConcat: return "concat";
    case SetEncoderKind::kMean: return "mean";
    case SetEncoderKind::kAre: return "are";
    case SetEncoderKind::kGat: return "gat";
  }
  return "?";
}

torch::Tensor masked_softmax(const torch::Tensor& logits, const torch::Tensor& visible, int64_t dim) {
  auto shown = visible.expand_as(logits) > 0.5;
  auto weights = torch::softmax(torch::where(shown, logits, torch::full({}, kHidden, logits.options())), dim);
  return weights * visible;
}

torch::Tensor graph_attention(const torch::Tensor& z_query, const torch::Tensor& z_key, const torch::Tensor& a_query,
                              const torch::Tensor& a_key, const torch::Tensor& mask, torch::Tensor* alpha) {
  const int64_t c = z_key.size(0), n = z_key.size(1), keys = z_key.size(2), heads = z_key.size(3), d = z_key.size(4);
  const int64_t queries = z_query.size(2);
  // a . [z_q || z_k] splits into a query and a key term, each computed once per node.
  auto query_score = (z_query * a_query.view({c, 1, 1, heads, d})).sum(-1);  // [C, N, Q, heads]
  auto key_score = (z_key * a_key.view({c, 1, 1, heads, d})).sum(-1);        // [C, N, K, heads]
  auto logits = torch::leaky_relu(query_score.unsqueeze(3) + key_score.unsqueeze(2), 0.2);
  auto weights = masked_softmax(logits, mask.unsqueeze(-1), 3);  // [C, N, Q, K, heads]
  if (alpha) *alpha = weights.detach();
  // sum_k alpha[q, k, h] z[k, h, :], as one batched matmul per (row, head).
  auto w = weights.permute({0, 1, 4, 2, 3}).reshape({c * n * heads, queries, keys});
  auto z = z_key.permute({0, 1, 3, 2, 4}).reshape({c * n * heads, keys, d});
  auto pooled = torch::bmm(w, z).view({c, n, heads, queries, d}).permute({0, 1, 3, 2, 4});
  return torch::elu(pooled.reshape({c, n, queries, heads * d}));
}

SetEncoderImpl::SetEncoderImpl(const SetEncoderOptions& options) : options_(options) {
  const auto& o = options_;
  if (o.max_entities < 1 || o.features < 1 || o.kinds < 1 || o.embed < 1 || o.hidden < 1 || o.copies < 1) {
    throw InputError("set encoder: max_entities, features, kinds, embed, hidden and copies must be at least 1");
  }
  if (o.kind == SetEncoderKind::kGat && (o.heads < 1 || o.embed % o.heads != 0)) {
    throw InputError("set encoder gat: heads = " + std::to_string(o.heads) + " must divide embed = " +
                     std::to_string(o.embed));
  }
  auto mlp = [&](int64_t in, int64_t out, double out_gain) {
    MlpOptions m;
    m.in = in;
    m.hidden = o.hidden;
    m.layers = 1;
    m.out = out;
    m.activation = o.activation;
    m.out_gain = out_gain;
    m.copies = o.copies;
    return Mlp(m);
  };
  const int64_t in = entity_size();
  switch (o.kind) {
    case SetEncoderKind::kConcat: break;
    case SetEncoderKind::kMean: feature_ = register_module("feature", mlp(in, o.embed, 1.0)); break;
    case SetEncoderKind::kAre:
      feature_ = register_module("feature", mlp(in, o.embed, 1.0));
      relation_ = register_module("relation", mlp(in, o.embed, 1.0));
      // Small attention logits at the start: ARE begins near the mean embedding and learns whom to
      // weight (a choice of ours; the paper gives no initialisation).
      attention_net_ = register_module("attention", mlp(3 * o.embed, o.vector_attention ? o.embed : 1, 0.01));
      break;
    case SetEncoderKind::kGat: {
      projection_ = register_module("projection", StackedLinear(o.copies, in, o.embed, 1.0));
      const int64_t d = o.embed / o.heads;
      const double bound = 1.0 / std::sqrt(static_cast<double>(d));
      torch::NoGradGuard no_grad;
      query_weight_ = register_parameter("query", torch::empty({o.copies, o.heads, d}).uniform_(-bound, bound));
      key_weight_ = register_parameter("key", torch::empty({o.copies, o.heads, d}).uniform_(-bound, bound));
      break;
    }
  }
}

int64_t set_encoder_out_size(const SetEncoderOptions& o) {
  if (o.kind != SetEncoderKind::kConcat) return o.embed;
  return o.max_entities * (o.features + (o.kinds > 1 ? o.kinds : 0) + 1);
}

int64_t SetEncoderImpl::entity_size() const {
  return options_.features + (options_.kinds > 1 ? options_.kinds : 0);
}

torch::Tensor SetEncoderImpl::entity_inputs(const torch::Tensor& features, const torch::Tensor& kind,
                                            const torch::Tensor& mask) const {
  const auto& o = options_;
  // Concatenation reads exactly max_entities slots; the others any number.
  const bool concat = o.kind == SetEncoderKind::kConcat;
  const bool shapes_ok = features.dim() == 4 && features.size(0) == o.copies &&
                         (concat ? features.size(2) == o.max_entities : features.size(2) >= 1) &&
                         features.size(3) == o.features && kind.sizes() == features.sizes().slice(0, 3) &&
                         mask.sizes() == kind.sizes();
  if (!shapes_ok) {
    const std::string slots = concat ? std::to_string(o.max_entities) : "E";
    throw InputError("set encoder (" + std::string(set_encoder_name(o.kind)) + "): expected features [" +
                     std::to_string(o.copies) + ", N, " + slots + ", " + std::to_string(o.features) +
                     "] with kind and mask [" + std::to_string(o.copies) + ", N, " + slots + "], got features " +
                     shape_text(features) + ", kind " + shape_text(kind) + ", mask " + shape_text(mask));
  }
  auto shown = mask.to(torch::kBool).unsqueeze(-1);
  // where(), not a product: a masked slot may hold NaN or garbage, and 0 * NaN is NaN.
  auto x = torch::where(shown, features, torch::zeros({}, features.options()));
  if (o.kinds == 1) return x;
  auto kinds = torch::where(shown.squeeze(-1), kind.to(torch::kLong), torch::zeros({}, kind.options().dtype(torch::kLong)));
  auto one_hot = torch::one_hot(kinds, o.kinds).to(features.scalar_type()) * shown.to(features.scalar_type());
  return torch::cat({x, one_hot}, -1);
}

torch::Tensor SetEncoderImpl::encode(Mlp& mlp, const torch::Tensor& x) const {
  const int64_t c = x.size(0), n = x.size(1), e = x.size(2);
  return mlp->forward(x.reshape({c, n * e, x.size(3)})).view({c, n, e, -1});
}

torch::Tensor SetEncoderImpl::forward(const torch::Tensor& features, const torch::Tensor& kind,
                                      const torch::Tensor& mask) {
  auto x = entity_inputs(features, kind, mask);
  auto visible = mask.to(x.scalar_type()).unsqueeze(-1);  // [C, N, E, 1]
  switch (options_.kind) {
    case SetEncoderKind::kConcat:
      return torch::cat({x, visible}, -1).flatten(2);
    case SetEncoderKind::kMean: {
      auto sum = (encode(feature_, x) * visible).sum(2);
      return sum / visible.sum(2).clamp_min(1.0);
    }
    case SetEncoderKind::kAre: return forward_are(x, visible);
    case SetEncoderKind::kGat: return forward_gat(x, visible);
  }
  return {};
}

torch::Tensor SetEncoderImpl::forward_are(const torch::Tensor& x, const torch::Tensor& visible) {
  const int64_t e = x.size(2);
  auto features = encode(feature_, x);                // e^f_j  [C, N, E, H]
  auto relations = encode(relation_, x) * visible;   // e^c_j, 0 where masked
  auto total = relations.sum(2, true);               // sum over G_i of e^c  [C, N, 1, H]
  auto count = visible.sum(2, true);                 // |G_i|               [C, N, 1, 1]
  torch::Tensor self, others, others_count;
  if (options_.self_slot) {
    // G_i \ {i, j}: for j = i the set less i, for any other visible j the set less both.
    self = relations.narrow(2, 0, 1);
    auto not_self = torch::ones({1, 1, e, 1}, x.options());
    not_self.narrow(2, 0, 1).zero_();
    others = total - self - relations * not_self;
    others_count = count - visible.narrow(2, 0, 1) - visible * not_self;
  } else {
    // No self in the set: e^c_i = 0 and G_i \ {i, j} is the visible set less j.
    self = torch::zeros_like(total);
    others = total - relations;
    others_count = count - visible;
  }
  // The mean over G_i \ {i, j}, 0 when that set is empty (eq 4 would divide by zero).
  auto others_mean = torch::where(others_count > 0.5, others / others_count.clamp_min(1.0), torch::zeros_like(others));
  auto pair = torch::cat({self.expand_as(relations), relations, others_mean}, -1);  // [C, N, E, 3H]
  auto weights = masked_softmax(encode(attention_net_, pair), visible, 2);         // [C, N, E, 1 or H]
  attention_ = options_.vector_attention ? weights.detach() : weights.detach().squeeze(-1);
  return (weights * features).sum(2);
}

torch::Tensor SetEncoderImpl::forward_gat(const torch::Tensor& x, const torch::Tensor& visible) {
  const int64_t c = x.size(0), n = x.size(1), e = x.size(2);
  const int64_t heads = options_.heads, d = options_.embed / heads;
  auto z = projection_->forward(x.reshape({c, n * e, x.size(3)})).view({c, n, e, heads, d});
  auto query = options_.self_slot ? z.narrow(2, 0, 1) : torch::zeros({c, n, 1, heads, d}, z.options());
  torch::Tensor alpha;
  auto out = graph_attention(query, z, query_weight_, key_weight_, visible.squeeze(-1).unsqueeze(2), &alpha);
  attention_ = alpha.squeeze(2).mean(-1);  // [C, N, E]
  return out.squeeze(2);
}

}  // namespace covey::nn
