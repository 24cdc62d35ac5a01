// SetEncoder: one fixed-size vector per agent from its entity set (covey/env/spec.h, EntitySpec),
// however many entities are visible and in whatever order: the input stage of an actor or a
// critic whose neighbourhood changes in size. Four kinds:
//
//   concat  the padded set as it is: every slot's features, its kind's one-hot and its mask bit,
//           masked slots zero; E * (F + K + 1) outputs. Order-dependent; the baseline.
//   mean    mean embedding: y = mean over visible j of E^f(x_j); an empty set gives 0.
//   are     the Attentive Relational Encoder (the ARE paper, §3.2, equations 1-9):
//             e^f_j = E^f(x_j), e^c_j = E^c(x_j)                       (shared over the set)
//             ebar_ij = mean of e^c_k over k in G_i \ {i, j}          (0 when that set is empty)
//             e^a_ij = E^a([e^c_i, e^c_j, ebar_ij])                  (concatenation)
//             a_ij = softmax over visible j, self included, of e^a_ij
//             y_i = sum_j a_ij * e^f_j
//           scalar attention (one weight per entity) or vector attention (one per feature of e^f,
//           the softmax per feature across j: the paper leaves this open; this is the reading
//           under which the vector form reduces to the scalar one when all its outputs are tied).
//   gat     graph attention (Velickovic et al. 2018), multi-head: z_j = W x_j split into heads,
//           alpha_ij = softmax over visible j of LeakyReLU_0.2(a_q . z_i + a_k . z_j) per head,
//           y_i = ELU(concat over heads of sum_j alpha_ij z_j) (GAT's hidden-layer form).
//           graph_attention() is the same layer over any graph of nodes (COIN's critic).
//
// Contract: forward(features [C, N, E, F], kind [C, N, E] int32/int64, mask [C, N, E] uint8/bool)
// returns [C, N, out_size()], as Mlp's [C, N, in] convention: C independent copies (C = 1: one
// encoder shared by every row). An entity's input x_j is its F features joined by the one-hot of
// its kind when the set has more than one kind. Masked entities never reach the output: their
// features and kinds are not read (a masked slot may hold anything) and their gradients are 0.
// With self_slot, entity 0 is the agent itself, i in the equations; without one (a set of
// neighbours only, as the drive envs'), e^c_i and z_i are 0 and G_i is the visible entities. A
// set with no visible entity (an inactive agent) encodes to 0, finite. The weights of mean, are
// and gat do not depend on E, and they read sets of any size E >= 1 (max_entities is the size
// they were built for); concat reads exactly max_entities slots.
//
// Each encoder MLP (E^f, E^c, E^a, mean's E^f) is one hidden layer of `hidden` units, `activation`,
// then linear; the paper gives no sizes, and this is the smallest form that is not linear.
#pragma once

#include <cstdint>
#include <string>

#include <torch/torch.h>

#include "covey/nn/mlp.h"
#include "covey/nn/model_options.h"

namespace covey::nn {

enum class SetEncoderKind { kConcat, kMean, kAre, kGat };
SetEncoderKind parse_set_encoder(const std::string& name);  // "concat" | "mean" | "are" | "gat"
const char* set_encoder_name(SetEncoderKind kind);

struct SetEncoderOptions {
  SetEncoderKind kind = SetEncoderKind::kMean;
  int64_t max_entities = 1;  // E: slots per agent
  int64_t features = 1;      // F: features per entity
  int64_t kinds = 1;         // K: entity kinds; more than one adds the kind's one-hot to x_j
  bool self_slot = true;     // entity 0 is the agent itself (ARE's i, GAT's query)
  int64_t embed = 64;        // width of e^f and e^c (ARE), of the embedding (mean), of y (GAT)
  int64_t hidden = 64;       // hidden units of each encoder MLP
  bool vector_attention = false;  // ARE: an attention weight per feature of e^f
  int64_t heads = 1;              // GAT: heads, each embed / heads wide
  int64_t copies = 1;
  Activation activation = Activation::kRelu;
};

// An encoder's output width, without building one: E * (F + K + 1) for concat (K counted when it
// is above 1), embed otherwise.
int64_t set_encoder_out_size(const SetEncoderOptions& options);

class SetEncoderImpl : public torch::nn::Module {
 public:
  explicit SetEncoderImpl(const SetEncoderOptions& options);
  const SetEncoderOptions& options() const { return options_; }
  int64_t out_size() const { return set_encoder_out_size(options_); }
  // An entity's input width: F, plus K for the kind's one-hot when K > 1.
  int64_t entity_size() const;

  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& kind, const torch::Tensor& mask);

  // The attention weights of the last forward, [C, N, E] (scalar ARE, GAT's head mean) or
  // [C, N, E, embed] (vector ARE); undefined for concat and mean. For inspection and tests.
  const torch::Tensor& last_attention() const { return attention_; }

 private:
  // x_j for every slot, [C, N, E, entity_size()], masked slots zero.
  torch::Tensor entity_inputs(const torch::Tensor& features, const torch::Tensor& kind,
                              const torch::Tensor& mask) const;
  torch::Tensor encode(Mlp& mlp, const torch::Tensor& x) const;  // [C, N, E, in] -> [C, N, E, out]
  torch::Tensor forward_are(const torch::Tensor& x, const torch::Tensor& visible);
  torch::Tensor forward_gat(const torch::Tensor& x, const torch::Tensor& visible);

  SetEncoderOptions options_;
  Mlp feature_{nullptr}, relation_{nullptr}, attention_net_{nullptr};  // E^f, E^c, E^a
  StackedLinear projection_{nullptr};                                 // GAT's W
  torch::Tensor query_weight_, key_weight_;                            // GAT's a_q, a_k: [C, heads, d]
  torch::Tensor attention_;
};
TORCH_MODULE(SetEncoder);

// Graph attention (GAT's layer) of queries over keys: for each head, alpha[q, k] = softmax over k
// with mask[q, k] of LeakyReLU_0.2(a_query . z_query[q] + a_key . z_key[k]), out[q] = ELU(concat
// of heads of sum_k alpha[q, k] z_key[k]). Shapes: z_query [C, N, Q, heads, d], z_key [C, N, K,
// heads, d], a_query and a_key [C, heads, d], mask [C, N, Q, K] (float 0/1; a query with no key
// gives 0). Over a graph of nodes, z_query = z_key = the nodes' and mask the adjacency. Returns
// [C, N, Q, heads * d]; writes alpha [C, N, Q, K, heads] to *alpha when given.
torch::Tensor graph_attention(const torch::Tensor& z_query, const torch::Tensor& z_key, const torch::Tensor& a_query,
                              const torch::Tensor& a_key, const torch::Tensor& mask, torch::Tensor* alpha = nullptr);

// softmax over dim of logits where visible (broadcast to logits), 0 elsewhere; all 0 where nothing
// is visible. visible is a float 0/1 tensor.
torch::Tensor masked_softmax(const torch::Tensor& logits, const torch::Tensor& visible, int64_t dim);

}  // namespace covey::nn
