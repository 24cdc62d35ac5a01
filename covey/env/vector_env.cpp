#include "covey/env/vector_env.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/core/random.h"
#include "covey/env/actions.h"

namespace covey {

namespace {

template <class T>
void copy_row(const std::vector<T>& from, std::vector<T>& to, int64_t row, int64_t width) {
  if (width > 0) std::memcpy(to.data() + row * width, from.data() + row * width, width * sizeof(T));
}

}  // namespace

VectorEnv::VectorEnv(const EnvFactory& factory, int64_t num_envs, uint64_t seed, int num_threads,
                     SeedScheme scheme, std::vector<uint64_t> listed_seeds, bool entities)
    : spec_(factory.spec()),
      strict_actions_(factory.strict_actions()),
      scheme_(scheme),
      listed_seeds_(std::move(listed_seeds)),
      num_envs_(num_envs),
      seed_(seed),
      pool_(std::max(1, num_threads)) {
  if (num_envs < 1) throw InputError("num_envs must be at least 1, got " + std::to_string(num_envs));
  if (num_threads < 1) throw InputError("num_threads must be at least 1, got " + std::to_string(num_threads));
  const auto B = static_cast<size_t>(num_envs);
  groups_.resize(spec_.groups.size());
  for (size_t g = 0; g < spec_.groups.size(); ++g) {
    const AgentGroup& group = spec_.groups[g];
    const auto agents = static_cast<size_t>(group.num_agents());
    Group& b = groups_[g];
    b.obs.assign(B * agents * group.obs_size(), 0.0f);
    b.final_obs.assign(b.obs.size(), 0.0f);
    b.reward.assign(B * agents, 0.0);
    b.terminated.assign(B * agents, 0);
    b.truncated.assign(B * agents, 0);
    b.active.assign(B * agents, 0);
    b.final_active.assign(B * agents, 0);
    b.acting.assign(B * agents, 0);
    if (group.has_action_mask) b.action_mask.assign(B * agents * group.action_space.n(), 0);
    if (group.action_space.is_discrete()) {
      b.discrete_actions.assign(B * agents, 0);
    } else {
      b.box_actions.assign(B * agents * group.action_size(), 0.0f);
    }
    if (entities && group.has_entities()) {
      const auto e = B * agents * static_cast<size_t>(group.entities.max_entities);
      b.entities.assign(e * group.entities.feature_size(), 0.0f);
      b.final_entities.assign(b.entities.size(), 0.0f);
      b.entity_mask.assign(e, 0);
      b.final_entity_mask.assign(e, 0);
      b.entity_kind.assign(e, 0);
      b.final_entity_kind.assign(e, 0);
    }
  }
  state_.assign(B * spec_.state_size(), 0.0f);
  final_state_.assign(state_.size(), 0.0f);
  metrics_.assign(B * spec_.num_metrics(), 0.0);
  final_metrics_.assign(metrics_.size(), 0.0);
  positions_.assign(B * spec_.num_agents() * spec_.position_dim, 0.0f);
  episode_ended_.assign(B, 0);
  own_truncation_.assign(B, 0);
  episode_.assign(B, 0);

  // Each env is made by the thread that steps it, so its memory comes from that thread's malloc
  // arena and is first touched there: envs stepped by different threads never share a cache line.
  envs_.resize(B);
  pool_.run(num_envs, [&](int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) envs_[k] = factory.make();
  });
  slots_.resize(B);
  action_slots_.resize(B);
  for (int64_t k = 0; k < num_envs; ++k) {
    OutputSlot& slot = slots_[k];
    ActionSlot& actions = action_slots_[k];
    slot.groups.resize(spec_.groups.size());
    actions.resize(spec_.groups.size());
    for (size_t g = 0; g < spec_.groups.size(); ++g) {
      const AgentGroup& group = spec_.groups[g];
      const int64_t agents = group.num_agents();
      Group& b = groups_[g];
      slot.groups[g] = {b.obs.data() + k * agents * group.obs_size(),
                        b.reward.data() + k * agents,
                        b.terminated.data() + k * agents,
                        b.truncated.data() + k * agents,
                        b.active.data() + k * agents,
                        group.has_action_mask ? b.action_mask.data() + k * agents * group.action_space.n() : nullptr};
      if (!b.entity_mask.empty()) {
        const int64_t e = k * agents * group.entities.max_entities;
        slot.groups[g].entities = b.entities.data() + e * group.entities.feature_size();
        slot.groups[g].entity_mask = b.entity_mask.data() + e;
        slot.groups[g].entity_kind = b.entity_kind.data() + e;
      }
      if (group.action_space.is_discrete()) {
        actions[g].discrete = b.discrete_actions.data() + k * agents;
      } else {
        actions[g].box = b.box_actions.data() + k * agents * group.action_size();
      }
    }
    slot.state = state_.data() + k * spec_.state_size();
    slot.metrics = metrics_.data() + k * spec_.num_metrics();
    slot.positions = spec_.position_dim > 0 ? positions_.data() + k * spec_.num_agents() * spec_.position_dim : nullptr;
    slot.episode_end = episode_ended_.data() + k;
  }
  reset(seed);
}

uint64_t VectorEnv::episode_seed(int64_t k, int64_t episode) const {
  if (scheme_ == SeedScheme::kPerEpisode) {
    const auto j = static_cast<uint64_t>(episode * num_envs_ + k);
    return j < listed_seeds_.size() ? listed_seeds_[j] : derive_seed(seed_, j);
  }
  return derive_seed(seed_, k, episode);
}

void VectorEnv::clear_step_outputs() {
  for (Group& b : groups_) {
    std::fill(b.reward.begin(), b.reward.end(), 0.0);
    std::fill(b.terminated.begin(), b.terminated.end(), 0);
    std::fill(b.truncated.begin(), b.truncated.end(), 0);
    std::fill(b.final_obs.begin(), b.final_obs.end(), 0.0f);
    std::fill(b.final_active.begin(), b.final_active.end(), 0);
    std::fill(b.final_entities.begin(), b.final_entities.end(), 0.0f);
    std::fill(b.final_entity_mask.begin(), b.final_entity_mask.end(), 0);
    std::fill(b.final_entity_kind.begin(), b.final_entity_kind.end(), 0);
  }
  std::fill(final_state_.begin(), final_state_.end(), 0.0f);
  std::fill(final_metrics_.begin(), final_metrics_.end(), 0.0);
  std::fill(episode_ended_.begin(), episode_ended_.end(), 0);
  any_own_truncation_ = false;
}

void VectorEnv::reset(uint64_t seed) {
  seed_ = seed;
  clear_step_outputs();
  std::fill(episode_.begin(), episode_.end(), 0);
  pool_.run(num_envs_, [this](int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) {
      envs_[k]->reset(episode_seed(k, 0), slots_[k]);
      update_acting(k);
    }
  });
}

nlohmann::json VectorEnv::save_state() const {
  nlohmann::json envs = nlohmann::json::array();
  for (const auto& env : envs_) envs.push_back(env->save_state());
  nlohmann::json acting = nlohmann::json::array();
  for (const Group& b : groups_) acting.push_back(b.acting);
  return {{"env", spec_.name}, {"seed", seed_}, {"episode", episode_}, {"envs", std::move(envs)},
          {"acting", std::move(acting)}};
}

void VectorEnv::load_state(const nlohmann::json& state) {
  if (!state.is_object()) throw InputError("vector env state: must be a JSON object");
  const auto& envs = json_field(state, "envs", "vector env state");
  const auto& episodes = json_field(state, "episode", "vector env state");
  const std::string name = json_string(json_field(state, "env", "vector env state"), "vector env state.env");
  if (name != spec_.name) throw InputError("vector env state: env is '" + name + "', expected '" + spec_.name + "'");
  if (!envs.is_array() || static_cast<int64_t>(envs.size()) != num_envs_ || !episodes.is_array() ||
      static_cast<int64_t>(episodes.size()) != num_envs_) {
    throw InputError("vector env state: 'envs' and 'episode' must be arrays of " + std::to_string(num_envs_) +
                     " entries (one per env)");
  }
  std::vector<int64_t> episode(num_envs_);
  for (int64_t k = 0; k < num_envs_; ++k) {
    if (!episodes[k].is_number_integer() || episodes[k].get<int64_t>() < 0) {
      throw InputError("vector env state: episode[" + std::to_string(k) + "] must be a non-negative integer");
    }
    episode[k] = episodes[k].get<int64_t>();
  }
  const auto& seed = json_field(state, "seed", "vector env state");
  if (!seed.is_number_unsigned()) throw InputError("vector env state: 'seed' must be a non-negative integer");
  // Validate every env's state on a scratch copy first, so a bad entry changes nothing.
  {
    auto scratch = envs_[0]->save_state();
    for (int64_t k = 0; k < num_envs_; ++k) {
      try {
        envs_[0]->load_state(envs[k]);
      } catch (const InputError& e) {
        envs_[0]->load_state(scratch);
        throw InputError("vector env state: envs[" + std::to_string(k) + "]: " + e.what());
      }
    }
    envs_[0]->load_state(scratch);
  }
  std::vector<std::vector<uint8_t>> acting;
  if (state.contains("acting")) {
    const auto& a = state["acting"];
    if (!a.is_array() || a.size() != groups_.size()) {
      throw InputError("vector env state: 'acting' must be an array of " + std::to_string(groups_.size()) +
                       " entries (one per group)");
    }
    for (size_t g = 0; g < groups_.size(); ++g) {
      const size_t n = groups_[g].acting.size();
      if (!a[g].is_array() || a[g].size() != n) {
        throw InputError("vector env state: acting[" + std::to_string(g) + "] must be an array of " + std::to_string(n) +
                         " 0/1 entries");
      }
      std::vector<uint8_t> row(n);
      for (size_t i = 0; i < n; ++i) {
        if (!a[g][i].is_number_unsigned() || a[g][i].get<uint64_t>() > 1) {
          throw InputError("vector env state: acting[" + std::to_string(g) + "][" + std::to_string(i) + "] must be 0 or 1");
        }
        row[i] = static_cast<uint8_t>(a[g][i].get<uint64_t>());
      }
      acting.push_back(std::move(row));
    }
  }
  seed_ = seed.get<uint64_t>();
  episode_ = episode;
  clear_step_outputs();
  for (int64_t k = 0; k < num_envs_; ++k) {
    envs_[k]->load_state(envs[k]);
    envs_[k]->observe(slots_[k]);
    update_acting(k);
  }
  for (size_t g = 0; g < acting.size(); ++g) groups_[g].acting = std::move(acting[g]);
}

void VectorEnv::validate() {
  for (size_t g = 0; g < spec_.groups.size(); ++g) {
    const AgentGroup& group = spec_.groups[g];
    Group& b = groups_[g];
    if (group.action_space.is_discrete()) {
      check_discrete_actions(group, b.discrete_actions.data(), group.has_action_mask ? b.action_mask.data() : nullptr,
                             num_envs_);
    } else {
      check_box_actions(group, b.box_actions.data(), num_envs_, strict_actions_);
    }
  }
}

void VectorEnv::save_final(int64_t k) {
  for (size_t g = 0; g < spec_.groups.size(); ++g) {
    const AgentGroup& group = spec_.groups[g];
    Group& b = groups_[g];
    copy_row(b.obs, b.final_obs, k, group.num_agents() * group.obs_size());
    copy_row(b.active, b.final_active, k, group.num_agents());
    if (!b.entity_mask.empty()) {
      const int64_t e = group.num_agents() * group.entities.max_entities;
      copy_row(b.entities, b.final_entities, k, e * group.entities.feature_size());
      copy_row(b.entity_mask, b.final_entity_mask, k, e);
      copy_row(b.entity_kind, b.final_entity_kind, k, e);
    }
  }
  copy_row(state_, final_state_, k, spec_.state_size());
  copy_row(metrics_, final_metrics_, k, spec_.num_metrics());
}

void VectorEnv::update_acting(int64_t k) {
  const bool ended = episode_ended_[k] != 0;
  bool own_truncation = false;
  for (size_t g = 0; g < spec_.groups.size(); ++g) {
    Group& b = groups_[g];
    const int64_t agents = spec_.groups[g].num_agents();
    for (int64_t i = k * agents; i < (k + 1) * agents; ++i) {
      b.acting[i] = b.active[i] && (ended || !(b.terminated[i] || b.truncated[i])) ? 1 : 0;
      own_truncation = own_truncation || (!ended && b.active[i] && b.truncated[i]);
    }
  }
  own_truncation_[k] = own_truncation ? 1 : 0;
}

void VectorEnv::step_env(int64_t k) {
  envs_[k]->step(action_slots_[k], slots_[k]);
  if (episode_ended_[k]) {
    save_final(k);
    envs_[k]->reset(episode_seed(k, ++episode_[k]), slots_[k]);
  }
  update_acting(k);
}

void VectorEnv::step() {
  validate();
  pool_.run(num_envs_, [this](int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) step_env(k);
  });
  any_own_truncation_ = std::any_of(own_truncation_.begin(), own_truncation_.end(), [](uint8_t x) { return x != 0; });
}

}  // namespace covey
