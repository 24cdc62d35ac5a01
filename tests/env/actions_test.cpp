#include "covey/env/actions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "covey/core/error.h"
#include "tests/test_support.h"

namespace covey {
namespace {

AgentGroup discrete_group() { return {"agent", {"agent_0", "agent_1"}, {4}, Space::discrete(5), false}; }
AgentGroup box_group() { return {"agent", {"agent_0", "agent_1"}, {4}, Space::box(0.0f, 1.0f, {2}), false}; }

using testing::input_error_of;

TEST(Actions, DiscreteInRangePass) {
  const int32_t a[] = {0, 4, 2, 3};
  EXPECT_NO_THROW(check_discrete_actions(discrete_group(), a, nullptr, 2));
}

TEST(Actions, DiscreteOutOfRangeNamesEnvAgentAndValue) {
  const int32_t a[] = {0, 4, 2, 5};
  const std::string e = input_error_of([&] { check_discrete_actions(discrete_group(), a, nullptr, 2); });
  EXPECT_NE(e.find("agent_1 in env 1 is 5, outside Discrete(5)"), std::string::npos) << e;
  const int32_t negative[] = {-1, 0};
  const std::string single = input_error_of([&] { check_discrete_actions(discrete_group(), negative, nullptr, 1); });
  EXPECT_NE(single.find("agent_0 is -1"), std::string::npos) << single;
  EXPECT_EQ(single.find("in env"), std::string::npos) << single;
}

TEST(Actions, MaskedActionsAreIllegal) {
  AgentGroup g = discrete_group();
  g.has_action_mask = true;
  const int32_t a[] = {1, 2};
  const uint8_t masks[] = {1, 1, 1, 1, 1, /*agent_1*/ 1, 1, 0, 1, 1};
  const std::string e = input_error_of([&] { check_discrete_actions(g, a, masks, 1); });
  EXPECT_NE(e.find("agent_1 is 2, an illegal action"), std::string::npos) << e;
}

TEST(Actions, BoxOutOfBoundsIsClipped) {
  float a[] = {-0.5f, 0.25f, 1.5f, 1.0f};
  check_box_actions(box_group(), a, 1, /*strict=*/false);
  EXPECT_EQ(a[0], 0.0f);
  EXPECT_EQ(a[1], 0.25f);
  EXPECT_EQ(a[2], 1.0f);
  EXPECT_EQ(a[3], 1.0f);
}

TEST(Actions, BoxStrictRejectsOutOfBounds) {
  float a[] = {0.5f, 0.25f, 1.5f, 1.0f};
  const std::string e = input_error_of([&] { check_box_actions(box_group(), a, 1, /*strict=*/true); });
  EXPECT_NE(e.find("agent_1 element 0 is 1.5, outside [0, 1] (strict_actions)"), std::string::npos) << e;
}

TEST(Actions, BoxNanAndInfinityAreAlwaysErrors) {
  float nan[] = {0.5f, std::nanf(""), 0.5f, 0.5f};
  EXPECT_NE(input_error_of([&] { check_box_actions(box_group(), nan, 1, false); }).find("agent_0 element 1 is nan"),
            std::string::npos);
  float inf[] = {0.5f, 0.5f, 0.5f, -std::numeric_limits<float>::infinity()};
  EXPECT_NE(input_error_of([&] { check_box_actions(box_group(), inf, 1, false); }).find("agent_1 element 1 is -inf"),
            std::string::npos);
}

}  // namespace
}  // namespace covey
