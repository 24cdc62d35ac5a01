// EntityLayout: an env's entity set (EntitySpec, spec.h) declared as slices of the agent's flat
// observation, and the one routine that writes it.
//
// Each entity slot is a kind and, per feature, the index of the flat observation element it
// copies (or -1: the feature is 0, e.g. a velocity the agent does not observe). Building the set
// by copying observation elements is what makes "no more than the flat observation" true by
// construction, and keeps the writer generic: no env writes entity loops of its own. Every
// declared slot is visible (mask 1) unless the env hides it afterwards with hide(); slots past
// those declared (up to max_entities) stay masked. All agents of a group share one layout, since
// they share one observation layout.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "covey/env/env.h"
#include "covey/env/spec.h"

namespace covey {

class EntityLayout {
 public:
  // An empty layout for up to `max_entities` entities of the given features and kinds.
  EntityLayout(int64_t max_entities, std::vector<std::string> features, std::vector<std::string> kinds,
               std::string doc);

  // Declares the next slot: its kind (index into kinds) and one source index per feature (-1:
  // zero). std::logic_error past max_entities, on a bad kind or a wrong number of sources.
  void add(int kind, std::initializer_list<int32_t> sources);
  void add(int kind, const std::vector<int32_t>& sources);

  const EntitySpec& spec() const { return spec_; }
  // The spec with each feature's scale: the largest obs_scale of the elements it copies in any
  // slot (0 for a feature no slot reads). obs_scale is the group's, [obs_size].
  EntitySpec spec_with_scales(const std::vector<float>& obs_scale) const;
  int64_t declared() const { return static_cast<int64_t>(kind_.size()); }
  // The largest source index plus one: the layout reads obs[0, reads()) (a check for env tests).
  int32_t reads() const;

  // One agent's entities from its observation `obs`: features [E, F], mask [E], kind [E].
  void write(const float* obs, float* features, uint8_t* mask, int32_t* kind) const;
  // A whole group: agent j's observation at obs + j * obs_size; inactive agents get all zeros.
  void write_group(const GroupOutputs& out, int64_t agents, int64_t obs_size) const;
  // Masks one written entity of one agent: zero features, kind 0, mask 0.
  void hide(float* features, uint8_t* mask, int32_t* kind, int64_t entity) const;

 private:
  EntitySpec spec_;
  std::vector<int32_t> kind_;    // [declared]
  std::vector<int32_t> source_;  // [declared, F]
};

}  // namespace covey
