#include "covey/rl/replay.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "covey/core/error.h"
#include "covey/policy/acting.h"

namespace covey::rl {

TransitionReplay::TransitionReplay(const EnvSpec& spec, std::vector<int> groups, int64_t num_envs, int64_t capacity,
                                   torch::Device device)
    : group_ids_(std::move(groups)),
      slots_(std::max<int64_t>(1, (capacity + num_envs - 1) / num_envs)),
      envs_(num_envs),
      device_(device) {
  if (capacity < 1) throw InputError("replay capacity " + std::to_string(capacity) + " must be at least 1");
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32).device(device);
  const int64_t s = slots_, b = envs_;
  for (int g : group_ids_) {
    const AgentGroup& group = spec.groups[g];
    const int64_t a = group.num_agents();
    Group t;
    names_.push_back(group.name);
    t.obs = torch::zeros({s, b, a, group.obs_size()}, f32);
    t.next_obs = torch::zeros_like(t.obs);
    t.actions = group.action_space.is_discrete() ? torch::zeros({s, b, a}, f32.dtype(torch::kInt64))
                                                 : torch::zeros({s, b, a, group.action_space.size()}, f32);
    if (group.has_action_mask) t.next_mask = torch::ones({s, b, a, group.action_space.n()}, f32.dtype(torch::kUInt8));
    t.rewards = torch::zeros({s, b, a}, f32);
    t.active = torch::zeros({s, b, a}, f32);
    t.continues = torch::zeros({s, b, a}, f32);
    t.bootstrap = torch::zeros({s, b, a}, f32);
    groups_.push_back(std::move(t));
  }
  state_ = torch::zeros({s, b, spec.state_size()}, f32);
  next_state_ = torch::zeros_like(state_);
  team_reward_ = torch::zeros({s, b}, f32);
  team_bootstrap_ = torch::zeros({s, b}, f32);
  ended_ = torch::zeros({s, b}, f32);
  active_before_.resize(groups_.size());
  reward_moments_.resize(groups_.size());
}

void TransitionReplay::Moments::add(const torch::Tensor& values) {
  const double n = static_cast<double>(values.numel());
  if (n == 0) return;
  auto v = values.to(torch::kFloat64);
  const double batch_mean = v.mean().item<double>();
  const double batch_m2 = ((v - batch_mean) * (v - batch_mean)).sum().item<double>();
  const double total = count + n, delta = batch_mean - mean;
  mean += delta * n / total;
  m2 += batch_m2 + delta * delta * count * n / total;
  count = total;
}

double TransitionReplay::Moments::stddev() const {
  return count > 0 ? std::sqrt(m2 / count + 1e-8) : 1.0;
}

void TransitionReplay::begin_step(const VectorEnv& env) {
  for (size_t i = 0; i < groups_.size(); ++i) {
    groups_[i].obs[head_].copy_(policy::obs_tensor(env, group_ids_[i], device_));
    active_before_[i] = policy::acting_tensor(env, group_ids_[i]).to(torch::kFloat32).to(device_);
  }
  state_[head_].copy_(policy::state_tensor(env, device_));
}

void TransitionReplay::end_step(const VectorEnv& env, const std::vector<torch::Tensor>& actions) {
  const int64_t t = head_;
  auto ended = policy::episode_ended_tensor(env).to(torch::kFloat32).to(device_);  // [B]
  auto ended_rows = ended.gt(0);
  auto any_bootstrap = torch::zeros({envs_}, ended.options());
  auto team_reward = torch::zeros({envs_}, ended.options());
  for (size_t i = 0; i < groups_.size(); ++i) {
    Group& g = groups_[i];
    const int id = group_ids_[i];
    g.actions[t].copy_(actions[i]);
    g.active[t].copy_(active_before_[i]);
    auto rewards = policy::reward_tensor(env, id).to(torch::kFloat32).to(device_);
    g.rewards[t].copy_(rewards);
    reward_moments_[i].add(rewards.masked_select(active_before_[i].gt(0)));
    team_reward += rewards.sum(1);
    g.next_obs[t].copy_(torch::where(ended_rows.view({envs_, 1, 1}), policy::final_obs_tensor(env, id, device_),
                                     policy::obs_tensor(env, id, device_)));
    auto terminated = policy::terminated_tensor(env, id).to(torch::kFloat32).to(device_);
    auto own_truncated = policy::truncated_tensor(env, id).to(torch::kFloat32).to(device_);
    auto acting_next = policy::acting_tensor(env, id).to(torch::kFloat32).to(device_);
    auto e = ended.unsqueeze(1);
    // An agent that ended at this step does not act next (acting_next = 0); truncated (the
    // episode's time limit, or its own while the episode goes on) it bootstraps from next_obs,
    // which is then its final observation.
    auto continues = (1.0 - e) * acting_next;
    auto truncated = torch::maximum(e, own_truncated) * (1.0 - terminated) * active_before_[i];
    g.continues[t].copy_(continues);
    g.bootstrap[t].copy_(continues + truncated);
    any_bootstrap = torch::maximum(any_bootstrap, g.bootstrap[t].amax(1));
    if (g.next_mask.defined()) {
      auto mask = policy::action_mask_tensor(env, id, device_);
      g.next_mask[t].copy_(torch::where(ended_rows.view({envs_, 1, 1}), torch::ones_like(mask), mask));
    }
  }
  next_state_[t].copy_(torch::where(ended_rows.unsqueeze(1), policy::final_state_tensor(env, device_), policy::state_tensor(env, device_)));
  team_reward_[t].copy_(team_reward);
  team_moments_.add(team_reward);
  team_bootstrap_[t].copy_(1.0 - ended * (1.0 - any_bootstrap));
  ended_[t].copy_(ended);
  head_ = (head_ + 1) % slots_;
  filled_ = std::min(filled_ + 1, slots_);
}

ReplayBatch TransitionReplay::sample(int64_t batch, int64_t n_step, double gamma, Truncation truncation) const {
  if (filled_ == 0) throw InputError("cannot sample from an empty replay buffer");
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64).device(device_);
  return gather(torch::randint(filled_, {batch}, i64), torch::randint(envs_, {batch}, i64), n_step, gamma, truncation);
}

ReplayBatch TransitionReplay::gather(const torch::Tensor& slots, const torch::Tensor& envs, int64_t n_step,
                                     double gamma, Truncation truncation) const {
  if (n_step < 1) throw InputError("n_step " + std::to_string(n_step) + " must be at least 1");
  const int64_t n = slots.size(0);
  auto s0 = slots.to(device_);
  auto e = envs.to(device_);
  auto f32 = torch::TensorOptions().dtype(torch::kFloat32).device(device_);
  // Steps stored after s0 in its env's column: the newest is head_ - 1.
  auto ahead = torch::remainder(head_ - 1 - s0, slots_);
  auto valid = torch::ones({n}, f32.dtype(torch::kBool));
  auto last = s0.clone();
  auto steps = torch::ones({n}, f32);
  auto team_returns = torch::zeros({n}, f32), team_weights = torch::zeros({n}, f32);
  std::vector<torch::Tensor> returns, weights, alive, alive_last;
  for (const auto& g : groups_) {
    const int64_t a = g.rewards.size(2);
    returns.push_back(torch::zeros({n, a}, f32));
    weights.push_back(torch::zeros({n, a}, f32));
    alive.push_back(torch::ones({n, a}, f32));
    alive_last.push_back(torch::ones({n, a}, f32));
  }
  auto previous = s0;
  for (int64_t k = 0; k < n_step; ++k) {
    auto sk = torch::remainder(s0 + k, slots_);
    if (k > 0) valid = valid & ahead.ge(k) & ended_.index({previous, e}).eq(0);
    auto v = valid.to(torch::kFloat32);
    const double discount = std::pow(gamma, static_cast<double>(k));
    team_returns += discount * v * team_reward_.index({sk, e});
    team_weights += discount * v;
    for (size_t i = 0; i < groups_.size(); ++i) {
      auto w = discount * v.unsqueeze(1) * alive[i];
      returns[i] += w * groups_[i].rewards.index({sk, e});
      weights[i] += w;
      alive_last[i] = torch::where(valid.unsqueeze(1), alive[i], alive_last[i]);
      alive[i] = alive[i] * groups_[i].continues.index({sk, e});
    }
    last = torch::where(valid, sk, last);
    steps = torch::where(valid, torch::full({n}, static_cast<double>(k + 1), f32), steps);
    previous = sk;
  }
  auto gamma_m = torch::pow(torch::full({n}, gamma, f32), steps);
  // Where the window ends with its episode, a termination already gives 0; kAsTermination gives 0
  // for a truncation too (below, per agent, for an agent truncated while its episode goes on).
  if (truncation == Truncation::kAsTermination) gamma_m = gamma_m * (1.0 - ended_.index({last, e}));
  ReplayBatch out;
  for (size_t i = 0; i < groups_.size(); ++i) {
    const Group& g = groups_[i];
    GroupTransitions t;
    t.obs = g.obs.index({s0, e});
    t.actions = g.actions.index({s0, e});
    t.active = g.active.index({s0, e});
    t.next_obs = g.next_obs.index({last, e});
    if (g.next_mask.defined()) t.next_mask = g.next_mask.index({last, e});
    t.returns = returns[i];
    t.weights = weights[i];
    t.discounts = gamma_m.unsqueeze(1) * alive_last[i] * g.bootstrap.index({last, e});
    // A bootstrapping agent that does not continue was truncated.
    if (truncation == Truncation::kAsTermination) t.discounts = t.discounts * g.continues.index({last, e});
    out.groups.push_back(std::move(t));
  }
  out.state = state_.index({s0, e});
  out.next_state = next_state_.index({last, e});
  out.team_returns = team_returns;
  out.team_weights = team_weights;
  out.team_discounts = gamma_m * team_bootstrap_.index({last, e});
  return out;
}

EpisodeBatch TransitionReplay::sample_episodes(int64_t episodes, int64_t length) const {
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64).device(device_);
  // starts[s, e]: slot s of env e begins an episode.
  auto starts = torch::zeros({slots_, envs_}, i64.dtype(torch::kBool));
  if (filled_ > 0) {
    const bool wrapped = filled_ == slots_;
    auto after_end = ended_.roll(1, 0).ne(0);  // row s: did the step stored before s end?
    starts.slice(0, 0, filled_).copy_(after_end.slice(0, 0, filled_));
    starts[wrapped ? head_ : 0].fill_(!wrapped);  // the oldest stored step
  }
  auto candidates = starts.nonzero();  // [K, 2]: slot, env
  if (candidates.size(0) == 0) {
    throw InputError("the replay buffer holds no episode's first step: buffer_size must hold more than one episode");
  }
  auto pick = candidates.index({torch::randint(candidates.size(0), {episodes}, i64)});
  auto s0 = pick.select(1, 0), e = pick.select(1, 1);
  auto ahead = torch::remainder(head_ - 1 - s0, slots_);  // steps stored after s0
  auto f32 = torch::TensorOptions().dtype(torch::kFloat32).device(device_);
  std::vector<torch::Tensor> slot_at, valid_at;
  auto valid = torch::ones({episodes}, f32.dtype(torch::kBool));
  for (int64_t k = 0; k < length; ++k) {
    auto sk = torch::remainder(s0 + k, slots_);
    if (k > 0) valid = valid & ahead.ge(k) & ended_.index({slot_at.back(), e}).eq(0);
    slot_at.push_back(sk);
    valid_at.push_back(valid.to(torch::kFloat32));
  }
  auto slots = torch::stack(slot_at);                       // [L, N]
  auto envs = e.unsqueeze(0).expand({length, episodes});  // [L, N]
  auto at = [&](const torch::Tensor& t) { return t.index({slots, envs}); };
  EpisodeBatch out;
  for (const Group& g : groups_) {
    GroupEpisodes x{at(g.obs), at(g.actions), at(g.active), at(g.rewards), at(g.next_obs), {}, at(g.bootstrap)};
    if (g.next_mask.defined()) x.next_mask = at(g.next_mask);
    out.groups.push_back(std::move(x));
  }
  out.state = at(state_);
  out.next_state = at(next_state_);
  out.team_reward = at(team_reward_);
  out.team_bootstrap = at(team_bootstrap_);
  out.ended = at(ended_).to(torch::kFloat32);
  out.valid = torch::stack(valid_at);
  return out;
}

std::vector<TransitionReplay::Stored> TransitionReplay::stored() const {
  // Tensors share their storage, so copy_ into these copies fills the buffer itself.
  std::vector<Stored> out;
  for (size_t i = 0; i < groups_.size(); ++i) {
    const Group& g = groups_[i];
    for (const auto& [name, t] : {std::pair<const char*, torch::Tensor>{"obs", g.obs}, {"actions", g.actions},
                                  {"active", g.active}, {"next_obs", g.next_obs}, {"next_mask", g.next_mask}, {"rewards", g.rewards},
                                  {"continues", g.continues}, {"bootstrap", g.bootstrap}}) {
      if (t.defined()) out.push_back({names_[i], name, t});
    }
  }
  for (const auto& [name, t] : {std::pair<const char*, torch::Tensor>{"state", state_}, {"next_state", next_state_},
                                {"team_reward", team_reward_}, {"team_bootstrap", team_bootstrap_},
                                {"ended", ended_}}) {
    out.push_back({"_team", name, t});
  }
  return out;
}

std::vector<const TransitionReplay::Moments*> TransitionReplay::all_moments() const {
  std::vector<const Moments*> out;
  for (const auto& m : reward_moments_) out.push_back(&m);
  out.push_back(&team_moments_);
  return out;
}

// Layout in the archive: replay/ring (head, filled, slots, envs), replay/<group>/<tensor> and
// replay/_team/<tensor>.
void TransitionReplay::save(torch::serialize::OutputArchive& archive) const {
  torch::serialize::OutputArchive replay;
  std::map<std::string, torch::serialize::OutputArchive> parts;
  for (const auto& s : stored()) parts[s.part].write(s.name, s.tensor);
  for (auto& [part, a] : parts) replay.write(part, a);
  replay.write("ring", torch::tensor({head_, filled_, slots_, envs_}, torch::kInt64));
  std::vector<double> moments;
  for (const Moments* m : all_moments()) moments.insert(moments.end(), {m->count, m->mean, m->m2});
  replay.write("reward_moments", torch::tensor(moments, torch::kFloat64));
  archive.write("replay", replay);
}

void TransitionReplay::load(torch::serialize::InputArchive& archive) {
  torch::serialize::InputArchive replay;
  archive.read("replay", replay);
  torch::Tensor ring;
  replay.read("ring", ring);
  if (ring.numel() != 4 || ring[2].item<int64_t>() != slots_ || ring[3].item<int64_t>() != envs_) {
    throw InputError("the checkpoint's replay buffer does not match this run's (capacity or num_envs differ)");
  }
  std::map<std::string, torch::serialize::InputArchive> parts;
  std::vector<std::pair<torch::Tensor, torch::Tensor>> read;
  for (const auto& s : stored()) {
    if (!parts.count(s.part)) replay.read(s.part, parts[s.part]);
    torch::Tensor t;
    parts[s.part].read(s.name, t);
    if (t.sizes() != s.tensor.sizes() || t.scalar_type() != s.tensor.scalar_type()) {
      throw InputError("the checkpoint's replay buffer: " + s.part + "/" + s.name + " has another shape than this run's");
    }
    read.emplace_back(s.tensor, t);
  }
  torch::Tensor moments;
  replay.read("reward_moments", moments);
  const size_t groups = reward_moments_.size();
  if (moments.numel() != static_cast<int64_t>(3 * (groups + 1))) {
    throw InputError("the checkpoint's replay buffer holds reward moments for another number of groups");
  }
  for (auto& [t, value] : read) t.copy_(value);
  auto m = moments.to(torch::kFloat64).contiguous();
  const double* v = m.data_ptr<double>();
  for (size_t i = 0; i <= groups; ++i) {
    (i < groups ? reward_moments_[i] : team_moments_) = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  }
  head_ = ring[0].item<int64_t>();
  filled_ = ring[1].item<int64_t>();
}

}  // namespace covey::rl
