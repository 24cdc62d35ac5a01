#include "covey/nn/tensor_channel.h"

#include <algorithm>

#include "covey/core/error.h"

namespace covey::nn {

TensorChannel::TensorChannel(const comm::ChannelConfig& config, const comm::Topology& topology, int64_t batch,
                             int64_t message_size, torch::Device device)
    : config_(config),
      topology_(topology),
      batch_(batch),
      agents_(topology.agents),
      slots_(topology.slots),
      size_(message_size),
      scale_(comm::channel_scale(config, static_cast<int>(message_size))),
      device_(device) {
  if (config.delay < 0) throw InputError("comm_delay must be at least 0");
  if (!(config.drop >= 0 && config.drop <= 1)) throw InputError("comm_drop must be in [0, 1]");
  std::vector<int64_t> index(static_cast<size_t>(agents_ * slots_));
  std::vector<float> mask(index.size());
  for (size_t s = 0; s < index.size(); ++s) {
    index[s] = std::max<int64_t>(topology.senders[s], 0);
    mask[s] = topology.senders[s] >= 0 ? 1.0f : 0.0f;
  }
  sender_index_ = torch::tensor(index, torch::kInt64).to(device);
  slot_mask_ = torch::tensor(mask).reshape({agents_, slots_, 1}).to(device);
  random_.resize(static_cast<size_t>(batch_ * agents_ * agents_));
  round_.assign(static_cast<size_t>(batch_), 0);
  for (int64_t b = 0; b < batch_; ++b) restart(b, 0);
  state_.last = torch::zeros({batch_, agents_, slots_, size_}, torch::TensorOptions().device(device));
}

bool TensorChannel::clean() const {
  return config_.clip <= 0 && config_.noise == comm::ChannelConfig::Noise::kNone && config_.delay == 0 &&
         config_.drop <= 0;
}

void TensorChannel::restart(int64_t env, uint64_t seed) {
  for (int64_t link = 0; link < agents_ * agents_; ++link) {
    random_[static_cast<size_t>(env * agents_ * agents_ + link)].reseed(comm::link_seed(seed, static_cast<uint64_t>(link)));
  }
  round_[static_cast<size_t>(env)] = 0;
}

ChannelDraw TensorChannel::draw() {
  // A clean channel delivers sent[sender] whatever the draw: nothing to draw but the rounds.
  if (clean()) {
    for (auto& round : round_) ++round;
    return {};
  }
  const bool noisy = config_.noise != comm::ChannelConfig::Noise::kNone;
  std::vector<float> noise(noisy ? static_cast<size_t>(batch_ * agents_ * slots_ * size_) : 0);
  std::vector<float> arrived(static_cast<size_t>(batch_ * agents_ * slots_), 0.0f);
  std::vector<float> kept(arrived.size(), 0.0f);
  std::vector<float> restart(static_cast<size_t>(batch_));
  for (int64_t b = 0; b < batch_; ++b) {
    int64_t& round = round_[static_cast<size_t>(b)];
    restart[static_cast<size_t>(b)] = round == 0 ? 1.0f : 0.0f;
    const bool arrives = round >= config_.delay;
    for (int64_t i = 0; i < agents_; ++i) {
      for (int64_t k = 0; k < slots_; ++k) {
        const int32_t j = topology_.sender(static_cast<int>(i), static_cast<int>(k));
        if (j < 0) continue;
        FastRandom& random = random_[static_cast<size_t>((b * agents_ + j) * agents_ + i)];
        const size_t slot = static_cast<size_t>((b * agents_ + i) * slots_ + k);
        if (noisy) {
          for (int64_t e = 0; e < size_; ++e) {
            noise[slot * size_ + e] = static_cast<float>(comm::noise_sample(config_.noise, scale_, random));
          }
        }
        const bool lost = config_.drop > 0 && random.next_double() < config_.drop;
        arrived[slot] = arrives ? 1.0f : 0.0f;
        kept[slot] = arrives && !lost ? 1.0f : 0.0f;
      }
    }
    ++round;
  }
  ChannelDraw d;
  if (noisy) d.noise = torch::tensor(noise).reshape({batch_, agents_, slots_, size_}).to(device_);
  d.arrived = torch::tensor(arrived).reshape({batch_, agents_, slots_, 1}).to(device_);
  d.kept = torch::tensor(kept).reshape({batch_, agents_, slots_, 1}).to(device_);
  d.restart = torch::tensor(restart).reshape({batch_, 1, 1, 1}).to(device_);
  return d;
}

torch::Tensor TensorChannel::transmit(const torch::Tensor& sent, const ChannelDraw& draw) {
  auto x = config_.clip > 0 ? sent.clamp(-config_.clip, config_.clip) : sent;
  auto copy = x.index_select(1, sender_index_).reshape({batch_, agents_, slots_, size_});
  if (draw.noise.defined()) copy = copy + draw.noise;
  copy = copy * slot_mask_;
  if (clean()) return copy;
  state_.in_flight.push_back(copy);
  if (static_cast<int64_t>(state_.in_flight.size()) > config_.delay + 1) state_.in_flight.erase(state_.in_flight.begin());
  auto arriving = static_cast<int64_t>(state_.in_flight.size()) == config_.delay + 1
                      ? state_.in_flight.front()
                      : torch::zeros_like(copy);
  auto last = state_.last * (1.0 - draw.restart);
  auto fill = config_.drop_to_zeros ? torch::zeros_like(last) : draw.arrived * last;
  auto received = draw.kept * arriving + (1.0 - draw.kept) * fill;
  state_.last = draw.kept * arriving + (1.0 - draw.kept) * last;
  return received;
}

void TensorChannel::save(torch::serialize::OutputArchive& archive, const std::string& prefix) const {
  std::vector<int64_t> words;
  for (const auto& r : random_) {
    for (uint64_t w : r.state()) words.push_back(static_cast<int64_t>(w));
  }
  archive.write(prefix + "/random", torch::tensor(words, torch::kInt64));
  archive.write(prefix + "/round", torch::tensor(round_, torch::kInt64));
  archive.write(prefix + "/last", state_.last);
  archive.write(prefix + "/in_flight_count", torch::tensor(static_cast<int64_t>(state_.in_flight.size())));
  for (size_t q = 0; q < state_.in_flight.size(); ++q) archive.write(prefix + "/in_flight/" + std::to_string(q), state_.in_flight[q]);
}

void TensorChannel::load(torch::serialize::InputArchive& archive, const std::string& prefix) {
  torch::Tensor words, round, last, count;
  archive.read(prefix + "/random", words);
  archive.read(prefix + "/round", round);
  archive.read(prefix + "/last", last);
  archive.read(prefix + "/in_flight_count", count);
  if (words.numel() != static_cast<int64_t>(random_.size() * 4) || round.numel() != batch_ ||
      last.sizes() != state_.last.sizes()) {
    throw InputError("checkpoint channel " + prefix + " does not match this configuration's envs and agents");
  }
  auto w = words.contiguous();
  for (size_t r = 0; r < random_.size(); ++r) {
    std::array<uint64_t, 4> s{};
    for (size_t k = 0; k < 4; ++k) s[k] = static_cast<uint64_t>(w.data_ptr<int64_t>()[r * 4 + k]);
    random_[r].set_state(s);
  }
  auto rc = round.contiguous();
  for (int64_t b = 0; b < batch_; ++b) round_[static_cast<size_t>(b)] = rc.data_ptr<int64_t>()[b];
  state_.last = last.to(device_);
  state_.in_flight.clear();
  for (int64_t q = 0; q < count.item<int64_t>(); ++q) {
    torch::Tensor t;
    archive.read(prefix + "/in_flight/" + std::to_string(q), t);
    state_.in_flight.push_back(t.to(device_));
  }
}

}  // namespace covey::nn
