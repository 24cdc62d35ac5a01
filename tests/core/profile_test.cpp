// Profile: parts are kept in the order first entered, each with its calls and seconds; a scope
// over a null profile measures nothing.
#include <gtest/gtest.h>

#include <thread>

#include "covey/core/profile.h"

namespace covey {
namespace {

TEST(Profile, PartsKeepTheirFirstEntryOrderCallsAndTime) {
  Profile profile;
  for (int i = 0; i < 3; ++i) {
    { ProfileScope scope(&profile, "b"); }
    ProfileScope scope(&profile, "a");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(profile.parts().size(), 2u);
  EXPECT_EQ(profile.parts()[0].name, "b");
  EXPECT_EQ(profile.parts()[1].name, "a");
  EXPECT_EQ(profile.parts()[0].calls, 3);
  EXPECT_EQ(profile.parts()[1].calls, 3);
  EXPECT_GE(profile.parts()[1].seconds, 0.006);
  EXPECT_LT(profile.parts()[0].seconds, profile.parts()[1].seconds);
  { ProfileScope none(nullptr, "c"); }
  EXPECT_EQ(profile.parts().size(), 2u);
}

}  // namespace
}  // namespace covey
