#include "covey/env/entities.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace covey {

EntityLayout::EntityLayout(int64_t max_entities, std::vector<std::string> features, std::vector<std::string> kinds,
                           std::string doc) {
  if (max_entities < 1 || features.empty() || kinds.empty()) {
    throw std::logic_error("an entity layout needs at least one entity, one feature and one kind");
  }
  spec_.max_entities = max_entities;
  spec_.features = std::move(features);
  spec_.kinds = std::move(kinds);
  spec_.doc = std::move(doc);
}

void EntityLayout::add(int kind, std::initializer_list<int32_t> sources) {
  add(kind, std::vector<int32_t>(sources));
}

void EntityLayout::add(int kind, const std::vector<int32_t>& sources) {
  if (declared() >= spec_.max_entities) throw std::logic_error("entity layout: more slots than max_entities");
  if (kind < 0 || kind >= static_cast<int>(spec_.kinds.size())) throw std::logic_error("entity layout: bad kind");
  if (static_cast<int64_t>(sources.size()) != spec_.feature_size()) {
    throw std::logic_error("entity layout: one source per feature");
  }
  kind_.push_back(kind);
  source_.insert(source_.end(), sources.begin(), sources.end());
}

EntitySpec EntityLayout::spec_with_scales(const std::vector<float>& obs_scale) const {
  if (static_cast<int32_t>(obs_scale.size()) < reads()) {
    throw std::logic_error("entity layout: the observation scale is shorter than the elements the layout reads");
  }
  EntitySpec spec = spec_;
  const int64_t F = spec_.feature_size();
  spec.feature_scale.assign(static_cast<size_t>(F), 0.0f);
  for (size_t i = 0; i < source_.size(); ++i) {
    if (source_[i] < 0) continue;
    float& scale = spec.feature_scale[i % static_cast<size_t>(F)];
    scale = std::max(scale, obs_scale[static_cast<size_t>(source_[i])]);
  }
  return spec;
}

int32_t EntityLayout::reads() const {
  int32_t most = 0;
  for (int32_t s : source_) most = std::max(most, s + 1);
  return most;
}

void EntityLayout::write(const float* obs, float* features, uint8_t* mask, int32_t* kind) const {
  const int64_t F = spec_.feature_size();
  const int64_t E = spec_.max_entities;
  const int64_t n = declared();
  const int32_t* source = source_.data();
  for (int64_t i = 0; i < n * F; ++i) features[i] = source[i] >= 0 ? obs[source[i]] : 0.0f;
  std::fill(features + n * F, features + E * F, 0.0f);
  std::fill(mask, mask + n, uint8_t{1});
  std::fill(mask + n, mask + E, uint8_t{0});
  std::copy(kind_.begin(), kind_.end(), kind);
  std::fill(kind + n, kind + E, 0);
}

void EntityLayout::write_group(const GroupOutputs& out, int64_t agents, int64_t obs_size) const {
  const int64_t E = spec_.max_entities;
  const int64_t F = spec_.feature_size();
  for (int64_t j = 0; j < agents; ++j) {
    float* features = out.entities + j * E * F;
    uint8_t* mask = out.entity_mask + j * E;
    int32_t* kind = out.entity_kind + j * E;
    if (out.active[j]) {
      write(out.obs + j * obs_size, features, mask, kind);
    } else {
      std::fill(features, features + E * F, 0.0f);
      std::fill(mask, mask + E, uint8_t{0});
      std::fill(kind, kind + E, 0);
    }
  }
}

void EntityLayout::hide(float* features, uint8_t* mask, int32_t* kind, int64_t entity) const {
  const int64_t F = spec_.feature_size();
  std::fill(features + entity * F, features + (entity + 1) * F, 0.0f);
  mask[entity] = 0;
  kind[entity] = 0;
}

}  // namespace covey
