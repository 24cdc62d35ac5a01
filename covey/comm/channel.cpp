#include "covey/comm/channel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey::comm {

uint64_t link_seed(uint64_t seed, uint64_t link) { return derive_seed(seed, 0x636f6d6dULL, link); }  // "comm"

double noise_sample(ChannelConfig::Noise noise, double scale, FastRandom& random) {
  if (noise == ChannelConfig::Noise::kLaplace) {
    // Inverse CDF: u uniform in (-1/2, 1/2), x = -b * sign(u) * ln(1 - 2|u|).
    double u = random.next_double() - 0.5;
    while (u == -0.5) u = random.next_double() - 0.5;  // ln(0): probability 2^-53
    return -scale * std::copysign(1.0, u) * std::log1p(-2 * std::fabs(u));
  }
  // Box-Muller on (0, 1] x [0, 1).
  const double r = std::sqrt(-2 * std::log(1.0 - random.next_double()));
  return scale * r * std::cos(2 * std::numbers::pi * random.next_double());
}

double channel_scale(const ChannelConfig& config, int message_size) {
  using Noise = ChannelConfig::Noise;
  if (config.epsilon > 0) {
    if (config.noise != Noise::kLaplace) throw InputError("comm_epsilon needs comm_noise=laplace");
    if (config.clip <= 0) throw InputError("comm_epsilon needs a clip bound comm_clip > 0 (the sensitivity is 2*clip*d)");
    return 2 * config.clip * message_size / config.epsilon;
  }
  if (config.noise != Noise::kNone && config.scale <= 0) {
    throw InputError("comm_noise=" + std::string(config.noise == Noise::kLaplace ? "laplace" : "gaussian") +
                     " needs comm_noise_scale > 0 or comm_epsilon > 0");
  }
  return config.scale;
}

Channel::Channel(const ChannelConfig& config, int agents, int message_size)
    : config_(config), agents_(agents), size_(message_size) {
  using Noise = ChannelConfig::Noise;
  scale_ = channel_scale(config, message_size);
  if (config.noise == Noise::kLaplace && config.clip > 0) epsilon_ = 2 * config.clip * message_size / scale_;
  if (config.delay < 0) throw InputError("comm_delay must be at least 0");
  if (!(config.drop >= 0 && config.drop <= 1)) throw InputError("comm_drop must be in [0, 1]");
  links_.resize(static_cast<size_t>(agents) * agents);
  for (Link& l : links_) {
    l.queue.assign(static_cast<size_t>(config.delay + 1) * size_, 0.0f);
    l.sent_at.assign(config.delay + 1, -1);
    l.last.assign(size_, 0.0f);
  }
  releases_.assign(agents, 0);
  reset(0);
}

void Channel::reset(uint64_t seed) {
  t_ = 0;
  for (size_t k = 0; k < links_.size(); ++k) {
    Link& l = links_[k];
    l.random.reseed(link_seed(seed, k));
    std::fill(l.sent_at.begin(), l.sent_at.end(), -1);
    std::fill(l.last.begin(), l.last.end(), 0.0f);
  }
  std::fill(releases_.begin(), releases_.end(), 0);
}

void Channel::transmit(const float* sent, const int32_t* senders, int slots, float* received, uint8_t* mask) {
  const int depth = config_.delay + 1;
  const int64_t now = t_++;
  for (int i = 0; i < agents_; ++i) {
    for (int k = 0; k < slots; ++k) {
      float* out = received + (static_cast<size_t>(i) * slots + k) * size_;
      const int j = senders[i * slots + k];
      mask[i * slots + k] = j >= 0;
      if (j < 0) {
        std::fill(out, out + size_, 0.0f);
        continue;
      }
      Link& l = link(j, i);
      // Send: clip and noise this copy, and queue it.
      float* slot = l.queue.data() + (now % depth) * size_;
      const float* message = sent + static_cast<size_t>(j) * size_;
      if (config_.clip > 0 || config_.noise != ChannelConfig::Noise::kNone) {
        for (int e = 0; e < size_; ++e) {
          double x = message[e];
          if (config_.clip > 0) x = std::clamp(x, -config_.clip, config_.clip);
          if (config_.noise != ChannelConfig::Noise::kNone) x += noise_sample(config_.noise, scale_, l.random);
          slot[e] = static_cast<float>(x);
        }
      } else {
        std::copy(message, message + size_, slot);  // a clean copy: the loop's result, without its tests
      }
      l.sent_at[now % depth] = now;
      ++releases_[j];
      // Receive what was sent `delay` steps ago on this link, unless it is lost.
      const int64_t from = now - config_.delay;
      const int64_t at = ((from % depth) + depth) % depth;
      const bool arrived = from >= 0 && l.sent_at[at] == from;
      const bool lost = config_.drop > 0 && l.random.next_double() < config_.drop;
      if (arrived && !lost) {
        const float* copy = l.queue.data() + at * size_;
        std::copy(copy, copy + size_, l.last.data());
        std::copy(copy, copy + size_, out);
      } else if (arrived && !config_.drop_to_zeros) {
        std::copy(l.last.begin(), l.last.end(), out);
      } else {
        std::fill(out, out + size_, 0.0f);
      }
    }
  }
}

nlohmann::json Channel::save_state() const {
  nlohmann::json links = nlohmann::json::array();
  for (const Link& l : links_) {
    links.push_back({{"random", l.random.state()}, {"queue", l.queue}, {"sent_at", l.sent_at}, {"last", l.last}});
  }
  return {{"t", t_}, {"releases", releases_}, {"links", std::move(links)}};
}

void Channel::load_state(const nlohmann::json& state) {
  const int64_t t = json_integer(json_field(state, "t", "channel"), "channel.t");
  const auto& releases = json_array(json_field(state, "releases", "channel"), "channel.releases");
  const auto& links = json_array(json_field(state, "links", "channel"), "channel.links");
  if (releases.size() != releases_.size()) {
    throw InputError("channel.releases must have " + std::to_string(releases_.size()) + " counts (one per agent), got " +
                     std::to_string(releases.size()));
  }
  if (links.size() != links_.size()) {
    throw InputError("channel.links must have " + std::to_string(links_.size()) + " links, got " +
                     std::to_string(links.size()));
  }
  std::vector<Link> loaded = links_;
  for (size_t k = 0; k < links.size(); ++k) {
    const std::string at = "channel.links[" + std::to_string(k) + "]";
    const auto& l = links[k];
    const auto random = json_random_state(json_field(l, "random", at), at + ".random");
    const auto queue = json_numbers(json_field(l, "queue", at), at + ".queue", static_cast<long>(loaded[k].queue.size()));
    const auto sent_at = json_numbers(json_field(l, "sent_at", at), at + ".sent_at", static_cast<long>(loaded[k].sent_at.size()));
    const auto last = json_numbers(json_field(l, "last", at), at + ".last", size_);
    loaded[k].random.set_state(random);
    std::copy(queue.begin(), queue.end(), loaded[k].queue.begin());
    for (size_t q = 0; q < sent_at.size(); ++q) loaded[k].sent_at[q] = static_cast<int64_t>(sent_at[q]);
    std::copy(last.begin(), last.end(), loaded[k].last.begin());
  }
  std::vector<int64_t> counts(releases.size());
  for (size_t j = 0; j < releases.size(); ++j) counts[j] = json_integer(releases[j], "channel.releases[" + std::to_string(j) + "]");
  links_ = std::move(loaded);
  releases_ = std::move(counts);
  t_ = t;
}

}  // namespace covey::comm
