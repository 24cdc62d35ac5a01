// An imperfect channel between agents: what a receiver gets from each sender in its slots.
//
// Every transmitted copy of a message goes through, in order:
//   1. clipping, with a DP clip bound c > 0: each element into [-c, c];
//   2. noise, independent per copy: Laplace of scale b (density exp(-|x|/b)/(2b)), or, given
//      epsilon and c, b = 2*c*d/epsilon (epsilon-differential privacy: the clipped d-dimensional
//      message has L1 sensitivity 2*c*d); or Gaussian of standard deviation sigma;
//   3. delay: what was sent at step t arrives at t + k (zeros until a link's first arrival);
//   4. loss: with probability p the arriving copy is dropped and the receiver keeps the last copy
//      it received on that link (or zeros, by option).
// Privacy accounting: every copy releases its sender's data once, at the epsilon above; under
// basic composition an agent has spent epsilon times its releases so far this episode. Without
// clipping (or without Laplace noise) a release is not private: epsilon is infinite.
//
// Randomness: each ordered link (sender -> receiver) has its own generator, seeded by reset(seed)
// from (seed, link) alone; an env seeds it from its own reset seed, itself a function of
// (run seed, env index, episode), so nothing depends on threads or on other envs.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "covey/core/random.h"

namespace covey::comm {

struct ChannelConfig {
  enum class Noise { kNone, kLaplace, kGaussian };
  Noise noise = Noise::kNone;
  double scale = 0;    // Laplace b or Gaussian sigma; with epsilon > 0, derived
  double epsilon = 0;  // > 0: Laplace with b = 2*clip*d/epsilon
  double clip = 0;     // > 0: clip each element to [-clip, clip]
  int delay = 0;       // steps
  double drop = 0;     // probability
  bool drop_to_zeros = false;
};

// The generator of ordered link `link` (sender * agents + receiver) for an episode reset with
// `seed`, and one noise sample of the configured kind at scale b: what every channel form draws.
uint64_t link_seed(uint64_t seed, uint64_t link);
double noise_sample(ChannelConfig::Noise noise, double scale, FastRandom& random);
// The noise scale a configuration implies for d-dimensional messages (b, or 2*c*d/epsilon);
// InputError naming the comm_* parameter when the configuration is inconsistent.
double channel_scale(const ChannelConfig& config, int message_size);

class Channel {
 public:
  // InputError (naming the comm_* parameter) for an inconsistent configuration.
  Channel(const ChannelConfig& config, int agents, int message_size);

  // A new episode: empties every link and reseeds the link generators from (seed, link).
  void reset(uint64_t seed);
  // One round at the next step: sent [agents, d]; senders [agents, slots] (-1 = empty); writes
  // received [agents, slots, d] and mask [agents, slots] (1 where a slot has a sender).
  void transmit(const float* sent, const int32_t* senders, int slots, float* received, uint8_t* mask);

  double laplace_scale() const { return scale_; }
  // Epsilon of one release, infinite when releases are not private.
  double epsilon_per_release() const { return epsilon_; }
  // Epsilon agent j has spent this episode (basic composition).
  double epsilon_spent(int agent) const { return epsilon_ * static_cast<double>(releases_[agent]); }
  int64_t releases(int agent) const { return releases_[agent]; }

  nlohmann::json save_state() const;
  void load_state(const nlohmann::json& state);  // InputError naming the bad field

 private:
  struct Link {
    FastRandom random;
    std::vector<float> queue;          // [delay + 1, d]: what was sent at t, in slot t % (delay + 1)
    std::vector<int64_t> sent_at;      // [delay + 1]: the step each queue slot holds, -1 = none
    std::vector<float> last;           // [d]: the last copy received
  };
  Link& link(int sender, int receiver) { return links_[static_cast<size_t>(sender) * agents_ + receiver]; }

  ChannelConfig config_;
  int agents_;
  int size_;
  double scale_ = 0;
  double epsilon_ = std::numeric_limits<double>::infinity();
  int64_t t_ = 0;
  std::vector<Link> links_;        // [sender * agents + receiver]
  std::vector<int64_t> releases_;  // [agents]
};

}  // namespace covey::comm
