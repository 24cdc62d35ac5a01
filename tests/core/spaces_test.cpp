#include "covey/core/spaces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "covey/core/error.h"

namespace covey {
namespace {

TEST(Space, DiscreteContainsExactlyItsValues) {
  const Space s = Space::discrete(5);
  EXPECT_TRUE(s.is_discrete());
  EXPECT_EQ(s.n(), 5);
  EXPECT_EQ(s.size(), 1);
  EXPECT_TRUE(s.contains(int64_t{0}));
  EXPECT_TRUE(s.contains(int64_t{4}));
  EXPECT_FALSE(s.contains(int64_t{5}));
  EXPECT_FALSE(s.contains(int64_t{-1}));
  EXPECT_EQ(s.to_string(), "Discrete(5)");
}

TEST(Space, DiscreteRejectsEmpty) {
  EXPECT_THROW(Space::discrete(0), InputError);
  EXPECT_THROW(Space::discrete(-3), InputError);
}

TEST(Space, BoxChecksBoundsAndFiniteness) {
  const Space s = Space::box(0.0f, 1.0f, {3});
  EXPECT_TRUE(s.is_box());
  EXPECT_EQ(s.size(), 3);
  const float inside[] = {0.0f, 0.5f, 1.0f};
  const float outside[] = {0.0f, 1.5f, 1.0f};
  const float nan[] = {0.0f, std::nanf(""), 1.0f};
  const float inf[] = {0.0f, std::numeric_limits<float>::infinity(), 1.0f};
  const float short_array[] = {0.5f, 0.5f};
  EXPECT_TRUE(s.contains(std::span<const float>(inside)));
  EXPECT_FALSE(s.contains(std::span<const float>(outside)));
  EXPECT_FALSE(s.contains(std::span<const float>(nan)));
  EXPECT_FALSE(s.contains(std::span<const float>(inf)));
  EXPECT_FALSE(s.contains(std::span<const float>(short_array)));
  EXPECT_EQ(s.to_string(), "Box(0, 1, (3,))");
}

TEST(Space, BoxWithPerElementBounds) {
  const Space s = Space::box({-1.0f, 0.0f}, {1.0f, 2.0f}, {2});
  const float ok[] = {-1.0f, 2.0f};
  const float bad[] = {-1.0f, 2.5f};
  EXPECT_TRUE(s.contains(std::span<const float>(ok)));
  EXPECT_FALSE(s.contains(std::span<const float>(bad)));
  EXPECT_EQ(s.to_string(), "Box([-1, 0], [1, 2], (2,))");
}

TEST(Space, BoxRejectsInvalidBounds) {
  EXPECT_THROW(Space::box(1.0f, 0.0f, {2}), InputError);
  EXPECT_THROW(Space::box(std::nanf(""), 1.0f, {2}), InputError);
  EXPECT_THROW(Space::box({0.0f}, {1.0f, 1.0f}, {2}), InputError);
  EXPECT_THROW(Space::box(0.0f, 1.0f, {-2}), InputError);
}

TEST(Space, BoxRejectsAShapeNoIntegerCounts) {
  // A shape read from a damaged file: its element count must not overflow before it is checked.
  const int64_t big = int64_t{1} << 40;
  try {
    Space::box(std::vector<float>{0.0f}, std::vector<float>{1.0f}, {big, big});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too many elements"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Space::box(0.0f, 1.0f, {big, big}), InputError);
}

TEST(Space, EqualityComparesKindAndBounds) {
  EXPECT_EQ(Space::discrete(3), Space::discrete(3));
  EXPECT_FALSE(Space::discrete(3) == Space::discrete(4));
  EXPECT_EQ(Space::box(0, 1, {5}), Space::box(0, 1, {5}));
  EXPECT_FALSE(Space::box(0, 1, {5}) == Space::box(0, 2, {5}));
}

TEST(Space, ShapeHelpers) {
  EXPECT_EQ(shape_size({}), 1);
  EXPECT_EQ(shape_size({3, 4}), 12);
  EXPECT_EQ(shape_to_string({18}), "(18,)");
  EXPECT_EQ(shape_to_string({3, 4}), "(3, 4)");
}

}  // namespace
}  // namespace covey
