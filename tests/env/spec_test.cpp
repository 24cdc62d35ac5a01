#include "covey/env/spec.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace covey {
namespace {

enum Metric { kFirst, kSecond, kThird, kNumMetrics };

TEST(MetricsByEnum, EachDefinitionLandsAtItsEnumeratorWhateverTheOrderGiven) {
  const std::vector<MetricDef> metrics =
      metrics_by_enum(kNumMetrics, {{kThird, {"third", "c"}}, {kFirst, {"first", "a"}}, {kSecond, {"second", "b"}}});
  ASSERT_EQ(metrics.size(), 3u);
  EXPECT_EQ(metrics[kFirst].name, "first");
  EXPECT_EQ(metrics[kSecond].name, "second");
  EXPECT_EQ(metrics[kThird].doc, "c");
}

TEST(MetricsByEnum, AMissingRepeatedOrOutOfRangeEnumeratorIsAProgrammingError) {
  EXPECT_THROW(metrics_by_enum(kNumMetrics, {{kFirst, {"first", "a"}}, {kSecond, {"second", "b"}}}), std::logic_error);
  EXPECT_THROW(metrics_by_enum(kNumMetrics, {{kFirst, {"first", "a"}}, {kFirst, {"again", "a"}}, {kThird, {"third", "c"}}}),
               std::logic_error);
  EXPECT_THROW(metrics_by_enum(kSecond, {{kFirst, {"first", "a"}}, {kThird, {"third", "c"}}}), std::logic_error);
}

}  // namespace
}  // namespace covey
