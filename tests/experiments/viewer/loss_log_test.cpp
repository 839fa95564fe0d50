#include "io/export/loss_log.h"

#include <cmath>

#include <gtest/gtest.h>

namespace motionopt {
namespace {

TEST(LossLogTest, ReadsNestedAndFlatTermsWithTotalFirst) {
  const LossLog log = parse_loss_log(
      "{\"iteration\": 0, \"penetration\": 2.5, \"TOTAL\": 10, \"name\": \"x\"}\n"
      "\n"
      "{\"iteration\": 10, \"TOTAL\": 4, \"terms\": {\"penetration\": 1.5, \"contact\": 0.25}}\n",
      "log.jsonl");
  ASSERT_EQ(log.terms, (std::vector<std::string>{"TOTAL", "penetration", "contact"}));
  ASSERT_EQ(log.iterations, (std::vector<double>{0, 10}));
  EXPECT_EQ(log.values[0], (std::vector<double>{10, 4}));
  EXPECT_EQ(log.values[1], (std::vector<double>{2.5, 1.5}));
  EXPECT_TRUE(std::isnan(log.values[2][0]));
  EXPECT_EQ(log.values[2][1], 0.25);
}

TEST(LossLogTest, ReadsTheOptimizersParcStyleKeys) {
  const LossLog log = parse_loss_log(
      "{\"exp_name\": \"a\", \"Iteration\": 25, \"Time (min)\": 0.5, "
      "\"TOTAL WEIGHTED LOSS\": 7, \"PENETRATION_LOSS\": 0.5}\n",
      "run.log");
  ASSERT_EQ(log.terms, (std::vector<std::string>{"TOTAL", "PENETRATION_LOSS"}));
  ASSERT_EQ(log.iterations, (std::vector<double>{25}));
  EXPECT_EQ(log.values[0], (std::vector<double>{7}));
}

TEST(LossLogTest, ErrorsNameFileAndLine) {
  try {
    parse_loss_log("{\"iteration\": 0, \"TOTAL\": 1}\n{\"TOTAL\": 2}\n", "run.log");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run.log:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("iteration"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_loss_log("not json\n", "x"), std::runtime_error);
  EXPECT_THROW(read_loss_log("/nonexistent/loss.log"), std::runtime_error);
}

}  // namespace
}  // namespace motionopt
