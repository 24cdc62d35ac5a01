// Comparing VectorEnvs buffer by buffer, for the tests of VectorEnv and of the env contract.
//
// same_outputs() compares every output buffer of two batches bit for bit (the action buffers are
// inputs, left out) and names the first that differs; copy_actions() makes one batch's action
// buffers another's, for stepping two batches of one spec and size alike.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "covey/env/vector_env.h"

namespace covey::testing {

template <class T>
inline bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every output buffer of a VectorEnv, bit for bit (the action buffers are inputs, left out); the
// entity buffers too unless `entities` is false.
inline ::testing::AssertionResult same_outputs(const VectorEnv& x, const VectorEnv& y, bool entities = true) {
  for (size_t g = 0; g < x.spec().groups.size(); ++g) {
    const auto& a = x.group(static_cast<int>(g));
    const auto& b = y.group(static_cast<int>(g));
    if (!same_bytes(a.obs, b.obs)) return ::testing::AssertionFailure() << "group " << g << " obs";
    if (!same_bytes(a.final_obs, b.final_obs)) return ::testing::AssertionFailure() << "group " << g << " final_obs";
    if (!same_bytes(a.reward, b.reward)) return ::testing::AssertionFailure() << "group " << g << " reward";
    if (!same_bytes(a.terminated, b.terminated)) return ::testing::AssertionFailure() << "group " << g << " terminated";
    if (!same_bytes(a.truncated, b.truncated)) return ::testing::AssertionFailure() << "group " << g << " truncated";
    if (!same_bytes(a.active, b.active)) return ::testing::AssertionFailure() << "group " << g << " active";
    if (!same_bytes(a.final_active, b.final_active)) return ::testing::AssertionFailure() << "group " << g << " final_active";
    if (!same_bytes(a.action_mask, b.action_mask)) return ::testing::AssertionFailure() << "group " << g << " action_mask";
    if (!entities) continue;
    if (!same_bytes(a.entities, b.entities)) return ::testing::AssertionFailure() << "group " << g << " entities";
    if (!same_bytes(a.final_entities, b.final_entities)) return ::testing::AssertionFailure() << "group " << g << " final_entities";
    if (!same_bytes(a.entity_mask, b.entity_mask)) return ::testing::AssertionFailure() << "group " << g << " entity_mask";
    if (!same_bytes(a.final_entity_mask, b.final_entity_mask)) {
      return ::testing::AssertionFailure() << "group " << g << " final_entity_mask";
    }
    if (!same_bytes(a.entity_kind, b.entity_kind)) return ::testing::AssertionFailure() << "group " << g << " entity_kind";
    if (!same_bytes(a.final_entity_kind, b.final_entity_kind)) {
      return ::testing::AssertionFailure() << "group " << g << " final_entity_kind";
    }
  }
  if (!same_bytes(x.state(), y.state())) return ::testing::AssertionFailure() << "state";
  if (!same_bytes(x.final_state(), y.final_state())) return ::testing::AssertionFailure() << "final_state";
  if (!same_bytes(x.metrics(), y.metrics())) return ::testing::AssertionFailure() << "metrics";
  if (!same_bytes(x.final_metrics(), y.final_metrics())) return ::testing::AssertionFailure() << "final_metrics";
  if (!same_bytes(x.positions(), y.positions())) return ::testing::AssertionFailure() << "positions";
  if (!same_bytes(x.episode_ended(), y.episode_ended())) return ::testing::AssertionFailure() << "episode_ended";
  return ::testing::AssertionSuccess();
}

// Copies one VectorEnv's action buffers into another of the same spec and size.
inline void copy_actions(VectorEnv& from, VectorEnv& to) {
  for (size_t g = 0; g < from.spec().groups.size(); ++g) {
    const auto& group = from.group(static_cast<int>(g));
    if (!group.discrete_actions.empty()) {
      std::memcpy(to.discrete_actions(static_cast<int>(g)), group.discrete_actions.data(),
                  group.discrete_actions.size() * sizeof(int32_t));
    } else {
      std::memcpy(to.box_actions(static_cast<int>(g)), group.box_actions.data(), group.box_actions.size() * sizeof(float));
    }
  }
}

}  // namespace covey::testing
