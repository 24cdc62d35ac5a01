#include "covey/policy/policy.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <sstream>

#include "covey/policy/loader.h"
#include "covey/env/registry.h"
#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/policy/checkpoint_files.h"
#include "covey/policy/fixed_policy.h"
#include "covey/policy/policy_file.h"
#include "covey/policy/policy_manifest.h"

namespace covey::policy {

Policy Policy::load(const std::string& path, torch::Device device) {
  torch::serialize::InputArchive archive;
  if (looks_like_policy_file(path)) {
    PolicyFileContents file = read_policy_file(path);
    try {
      archive.load_from(file.networks.data(), file.networks.size());
    } catch (const c10::Error& e) {
      throw InputError("policy file " + path + ": its networks are not a readable archive: " + e.what_without_backtrace());
    }
    return from_parts(path, std::move(file.policy), archive, device, "policy file " + path);
  }
  std::string checkpoint = resolve_policy_checkpoint(path);
  verify_resolved_checkpoint(path, checkpoint);
  const std::string manifest_file = (std::filesystem::path(checkpoint) / "policy.json").string();
  nlohmann::json manifest = read_json(manifest_file);
  read_archive((std::filesystem::path(checkpoint) / "learner.pt").string(), archive);
  return from_parts(std::move(checkpoint), std::move(manifest), archive, device, manifest_file);
}

Policy Policy::from_parts(std::string source, nlohmann::json manifest, torch::serialize::InputArchive& archive,
                          torch::Device device, const std::string& where) {
  Policy p;
  p.checkpoint_ = std::move(source);
  p.device_ = device;
  PolicyManifest parsed = parse_policy_manifest(manifest, where);
  p.env_name_ = std::move(parsed.env);
  p.env_steps_ = parsed.env_steps;
  p.env_params_ = std::move(parsed.env_params);
  p.blas_kernels_ = std::move(parsed.blas_kernels);
  // Made on first use (the loaders and the scripted sides read the env's spec), once for all groups.
  std::optional<EnvFactory> made;
  auto factory = [&]() -> const EnvFactory& {
    if (!made) made.emplace(p.env_name_, p.env_params_);
    return *made;
  };
  for (const auto& entry : parsed.groups) {
    Group group;
    group.name = entry.name;
    group.policy = entry.policy;
    const std::string gw = where + ".groups." + group.name;
    if (group.policy == "learn") {
      const nlohmann::json& model = entry.model;
      const PolicyLoader& loader = find_policy_loader(model, gw + ".model");
      torch::serialize::InputArchive model_archive;
      try {
        archive.read("model/" + group.name, model_archive);
        LoadedPolicy loaded = loader.load(model, model_archive, factory(), device, gw + ".model");
        group.model = loaded.model;
        group.team = loaded.team;
        group.network = loaded.network;
      } catch (const c10::Error& e) {
        throw InputError(p.checkpoint_ + ": no usable network for group '" + group.name +
                         "': " + e.what_without_backtrace());
      }
    } else {
      try {
        const EnvSpec& spec = factory().spec();
        const auto it = std::find_if(spec.groups.begin(), spec.groups.end(),
                                     [&](const AgentGroup& a) { return a.name == group.name; });
        if (it == spec.groups.end()) throw InputError("env " + p.env_name_ + " has no such group");
        group.scripted = make_fixed_policy(group.policy, p.env_name_, *it);
      } catch (const InputError& e) {
        throw InputError(gw + ".policy: " + e.what() + " (or learn)");
      }
    }
    p.groups_.push_back(std::move(group));
  }
  p.manifest_ = std::move(manifest);
  return p;
}

void Policy::save(const std::string& file) const {
  torch::serialize::OutputArchive archive;
  for (const auto& g : groups_) {
    if (!g.network) continue;
    torch::serialize::OutputArchive network;
    g.network->save(network);
    archive.write("model/" + g.name, network);
  }
  std::ostringstream bytes;
  archive.save_to(bytes);
  write_policy_file(file, manifest_, bytes.str(), checkpoint_);
}

const Policy::Group& Policy::learned_group(size_t g) const {
  if (g >= groups_.size()) throw InputError("policy has no group " + std::to_string(g));
  if (groups_[g].team) {
    throw InputError("group '" + groups_[g].name + "' is a networked team: it carries LSTM states and channels, "
                     "so it acts through team_actor() (or covey eval), not act()");
  }
  if (!groups_[g].model) {
    throw InputError("group '" + groups_[g].name + "' did not learn (policy " + groups_[g].policy + "): it has no network");
  }
  return groups_[g];
}

std::unique_ptr<policy::TeamActor> Policy::team_actor(size_t group, int64_t envs, uint64_t seed) const {
  if (!networked(group)) {
    throw InputError("policy group " + std::to_string(group) + " is not a networked team: use act()");
  }
  return groups_[group].team->team_actor(envs, seed);
}

torch::Tensor Policy::initial_hidden(size_t group, int64_t rows, int64_t agents) const {
  const Group& g = learned_group(group);
  return torch::zeros({rows, agents > 0 ? agents : g.model->options().num_agents, g.model->hidden_size()},
                      torch::TensorOptions().device(device_));
}

std::string Policy::unfit_reason(const EnvSpec& env) const {
  if (env.groups.size() != groups_.size()) {
    return env.name + " has " + std::to_string(env.groups.size()) + " groups here, the policy " +
           std::to_string(groups_.size());
  }
  const EnvSpec trained = EnvFactory(env_name_, env_params_).spec();
  for (size_t i = 0; i < groups_.size(); ++i) {
    const Group& g = groups_[i];
    const AgentGroup& now = env.groups[i];
    const AgentGroup& then = trained.groups[i];
    const std::string name = "group " + g.name;
    if (now.name != g.name || now.action_space != then.action_space || now.has_action_mask != then.has_action_mask) {
      return name + "'s actions differ from the trained env's";
    }
    if (now.num_agents() == then.num_agents() && now.obs_shape == then.obs_shape) continue;
    const std::string sizes = " (trained: " + std::to_string(then.num_agents()) + " agents observing " +
                              std::to_string(then.obs_size()) + " values each; here " +
                              std::to_string(now.num_agents()) + " observing " + std::to_string(now.obs_size()) + ")";
    if (g.team) return name + " is a networked team, whose networks are one per agent" + sizes;
    if (!g.model) return name + " plays " + g.policy + ", made for the trained team" + sizes;
    const auto& o = g.model->options();
    if (!o.encoder.enabled()) {
      return name + " reads a flat observation, whose size is the trained team's" + sizes +
             "; a set encoder ([model] encoder with [env.params] observation = \"entities\") reads any";
    }
    if (!g.model->reads_any_team_size()) {
      return name + "'s network is tied to the trained team" + sizes + ": " +
             (o.encoder.kind == "concat" ? "concatenation reads a fixed number of entities"
                                         : "it has one network per agent (share_parameters = false)");
    }
    const EntitySpec& set = now.entities;
    if (!set.enabled() || now.obs_shape != std::vector<int64_t>{set.max_entities, set.feature_size() + 2} ||
        set.feature_size() != o.encoder.features || static_cast<int64_t>(set.kinds.size()) != o.encoder.kinds) {
      return name + " must observe packed entity sets of " + std::to_string(o.encoder.features) + " features and " +
             std::to_string(o.encoder.kinds) + " kinds, as in training" + sizes;
    }
  }
  return "";
}

torch::Tensor Policy::act(size_t group, const torch::Tensor& obs, const torch::Tensor& action_mask,
                          torch::Tensor* hidden, bool sample) const {
  const Group& g = learned_group(group);
  const auto& o = g.model->options();
  if (o.recurrent && (!hidden || !hidden->defined() || hidden->dim() != 3 || hidden->size(0) != obs.size(0))) {
    throw InputError("group '" + g.name + "' has a recurrent policy: act() needs its hidden state [M, " +
                     std::to_string(o.num_agents) + ", " + std::to_string(o.hidden) + "] (initial_hidden())");
  }
  const int64_t packed_row = o.encoder.features + 2;
  const bool fits = g.model->reads_any_team_size()
                        ? obs.dim() == 3 && obs.size(1) >= 1 && obs.size(2) >= packed_row && obs.size(2) % packed_row == 0
                        : obs.dim() == 3 && obs.size(1) == o.num_agents && obs.size(2) == o.obs_size;
  if (!fits) {
    throw InputError("group '" + g.name + "': observations must be [M, " +
                     (g.model->reads_any_team_size()
                          ? "agents, entities x " + std::to_string(packed_row) + "] (packed entity sets)"
                          : std::to_string(o.num_agents) + ", " + std::to_string(o.obs_size) + "]"));
  }
  if (o.recurrent && hidden->size(1) != obs.size(1)) {
    throw InputError("group '" + g.name + "': the hidden state is for " + std::to_string(hidden->size(1)) +
                     " agents, the observations for " + std::to_string(obs.size(1)));
  }
  if (!torch::isfinite(obs).all().item<bool>()) throw InputError("group '" + g.name + "': observations are not finite");
  torch::InferenceMode inference;
  auto model = g.model;
  const auto mask = action_mask.defined() ? action_mask.to(device_) : torch::Tensor();
  auto actor_in = model->actor_input(obs.to(device_, torch::kFloat32));
  torch::Tensor next;
  auto dist = o.recurrent ? model->policy(actor_in, mask, *hidden, &next) : model->policy(actor_in, mask);
  if (o.recurrent) *hidden = next;
  auto actions = sample ? dist.sample() : dist.mode();
  if (!dist.discrete()) {
    const auto& space = o.action_space;
    auto low = torch::tensor(space.low(), actions.options());
    auto high = torch::tensor(space.high(), actions.options());
    actions = torch::max(torch::min(actions, high), low);
  }
  return actions;
}

torch::Tensor Policy::one_env_obs(const Group& g, std::span<const float> obs) {
  const auto& o = g.model->options();
  if (static_cast<int64_t>(obs.size()) != o.num_agents * o.obs_size) {
    throw InputError("group '" + g.name + "': expected " + std::to_string(o.num_agents * o.obs_size) +
                     " observation values, got " + std::to_string(obs.size()));
  }
  return torch::from_blob(const_cast<float*>(obs.data()), {1, o.num_agents, o.obs_size}, torch::kFloat32);
}

std::vector<int64_t> Policy::act_discrete(size_t group, std::span<const float> obs,
                                          std::span<const uint8_t> action_mask) const {
  const Group& g = learned_group(group);
  const auto& o = g.model->options();
  if (!o.action_space.is_discrete()) throw InputError("group '" + g.name + "' has Box actions: use act_box");
  auto x = one_env_obs(g, obs);
  torch::Tensor mask;
  if (!action_mask.empty()) {
    if (static_cast<int64_t>(action_mask.size()) != o.num_agents * o.action_space.n()) {
      throw InputError("group '" + g.name + "': the action mask must hold agents x actions values");
    }
    mask = torch::from_blob(const_cast<uint8_t*>(action_mask.data()), {1, o.num_agents, o.action_space.n()},
                            torch::kUInt8);
  }
  auto a = act(group, x, mask).to(torch::kCPU).to(torch::kInt64).contiguous();
  return std::vector<int64_t>(a.data_ptr<int64_t>(), a.data_ptr<int64_t>() + a.numel());
}

std::vector<float> Policy::act_box(size_t group, std::span<const float> obs) const {
  const Group& g = learned_group(group);
  if (g.model->options().action_space.is_discrete()) {
    throw InputError("group '" + g.name + "' has Discrete actions: use act_discrete");
  }
  auto x = one_env_obs(g, obs);
  auto a = act(group, x).to(torch::kCPU).contiguous();
  return std::vector<float>(a.data_ptr<float>(), a.data_ptr<float>() + a.numel());
}

std::vector<std::shared_ptr<policy::Actor>> Policy::actors() const {
  std::vector<std::shared_ptr<policy::Actor>> out;
  for (const auto& g : groups_) {
    if (g.team) {
      out.push_back(g.team);
    } else if (g.model) {
      out.push_back(policy::model_actor(g.model, device_));
    } else {
      out.push_back(policy::scripted_actor(g.scripted));
    }
  }
  return out;
}

}  // namespace covey::policy
