// Entity sets as tensors (covey/policy/acting.h): the VectorEnv's entity buffers wrapped without a
// copy, in the shapes the spec gives, and a clear error where there is no entity set to wrap.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <string>
#include <vector>

#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/env/vector_env.h"
#include "covey/policy/acting.h"

namespace covey::rl {
namespace {

TEST(EntityTensors, WrapTheEnvsBuffersInTheSpecsShapesWithoutACopy) {
  const EnvFactory factory("mpe/simple_spread", {{"N", "3"}});
  VectorEnv env(factory, 2, 7, 1, VectorEnv::SeedScheme::kPerEnv, {}, /*entities=*/true);
  const EntitySpec& spec = factory.spec().groups[0].entities;
  ASSERT_TRUE(spec.enabled());
  for (int step = 0; step < 2; ++step) {
    const policy::EntityTensors t = policy::entity_tensors(env, 0, torch::kCPU);
    const int64_t e = spec.max_entities, f = spec.feature_size();
    EXPECT_EQ(t.features.sizes(), (std::vector<int64_t>{2, 3, e, f}));
    EXPECT_EQ(t.mask.sizes(), (std::vector<int64_t>{2, 3, e}));
    EXPECT_EQ(t.kind.sizes(), (std::vector<int64_t>{2, 3, e}));
    EXPECT_EQ(t.features.scalar_type(), torch::kFloat32);
    EXPECT_EQ(t.mask.scalar_type(), torch::kUInt8);
    EXPECT_EQ(t.kind.scalar_type(), torch::kInt32);
    // The same memory as the buffers, so what the env writes next step is what the tensors hold.
    EXPECT_EQ(t.features.data_ptr<float>(), env.group(0).entities.data());
    EXPECT_EQ(t.mask.data_ptr<uint8_t>(), env.group(0).entity_mask.data());
    EXPECT_EQ(t.kind.data_ptr<int32_t>(), env.group(0).entity_kind.data());
    EXPECT_GT(t.mask.sum().item<int64_t>(), 0);
    EXPECT_EQ(policy::final_entity_tensors(env, 0, torch::kCPU).features.data_ptr<float>(),
              env.group(0).final_entities.data());
    env.step();
  }
}

TEST(EntityTensors, ABatchWithoutEntitiesOrAGroupWithoutASetIsAnInputError) {
  const EnvFactory spread("mpe/simple_spread", {{"N", "3"}});
  VectorEnv without(spread, 1, 0);
  try {
    policy::entity_tensors(without, 0, torch::kCPU);
    ADD_FAILURE() << "wrapped entity buffers that were never filled";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("made without entities"), std::string::npos) << e.what();
  }
  const EnvFactory toy("toy/two_step", {});
  VectorEnv no_set(toy, 1, 0, 1, VectorEnv::SeedScheme::kPerEnv, {}, true);
  try {
    policy::entity_tensors(no_set, 0, torch::kCPU);
    ADD_FAILURE() << "a group without an entity set gave tensors";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no entity set"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace covey::rl
