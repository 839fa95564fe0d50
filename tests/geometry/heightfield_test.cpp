#include "geometry/heightfield.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace motionopt {
namespace {

Heightfield small() {
  Heightfield hf;
  hf.nx = 3;
  hf.ny = 2;
  hf.dx = 0.1;
  hf.heights = {0, 1, 2, 3, 4, 5};
  return hf;
}

void expect_invalid(const Heightfield& hf, const std::string& fragment) {
  try {
    hf.validate("terrain.pkl");
    FAIL() << "accepted: " << fragment;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("terrain.pkl"), std::string::npos) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
  }
}

TEST(Heightfield, RowMajorIndexing) {
  Heightfield hf = small();
  EXPECT_EQ(hf.height(0, 1), 1.0);
  EXPECT_EQ(hf.height(2, 0), 4.0);
  hf.height(1, 1) = 9.0;
  EXPECT_EQ(hf.heights[3], 9.0);
  EXPECT_NO_THROW(hf.validate("terrain.pkl"));
}

TEST(Heightfield, ValidateNamesWhatIsWrong) {
  Heightfield hf = small();
  hf.nx = 0;
  expect_invalid(hf, "size");
  hf = small();
  hf.dx = 0.0;
  expect_invalid(hf, "dx");
  hf = small();
  hf.heights.pop_back();
  expect_invalid(hf, "nx*ny");
  hf = small();
  hf.height(2, 1) = std::nan("");
  expect_invalid(hf, "(2, 1)");
  hf = small();
  hf.maxmin.assign(5, 0.0);
  expect_invalid(hf, "maxmin");
  hf.maxmin.assign(12, 0.0);
  EXPECT_NO_THROW(hf.validate("terrain.pkl"));
  hf.min_point.x() = INFINITY;
  expect_invalid(hf, "min_point");
}

}  // namespace
}  // namespace motionopt
