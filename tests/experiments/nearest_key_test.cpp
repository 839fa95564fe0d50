#include "experiments/app/nearest_key.h"

#include <gtest/gtest.h>

namespace motionopt {
namespace {

TEST(NearestKeyTest, EditDistanceCountsEdits) {
  EXPECT_EQ(edit_distance("", ""), 0);
  EXPECT_EQ(edit_distance("abc", ""), 3);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
  EXPECT_EQ(edit_distance("num_iters", "num_iter"), 1);
}

TEST(NearestKeyTest, SuggestsCloseKeysOnly) {
  const std::vector<std::string> keys = {"num_iters", "step_size", "w_jerk"};
  EXPECT_EQ(nearest_key("num_itres", keys), "num_iters");
  EXPECT_EQ(nearest_key("w_jerks", keys), "w_jerk");
  EXPECT_EQ(nearest_key("completely_different", keys), "");
}

}  // namespace
}  // namespace motionopt
