#include "optim/optimization_logger.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace motionopt {
namespace {

LossValues some_losses() {
  LossValues losses;
  losses[LossType::kRootPos] = 0.25;
  losses[LossType::kPenetration] = 0.0132;
  losses[LossType::kContact] = 1.5;
  losses[LossType::kTotal] = 81.2;
  return losses;
}

TEST(ProgressLine, ShowsIterationTotalPenetrationAndEta) {
  const std::vector<LossType> terms = {LossType::kRootPos, LossType::kPenetration,
                                       LossType::kContact};
  const std::string line = progress_line("teaser", 25, 200, 0.5, some_losses(), terms);
  EXPECT_EQ(line, "teaser: iter 25/200  TOTAL 81.2  PENETRATION_LOSS 0.0132  0.50s  eta 3.5s");
}

TEST(ProgressLine, LeavesOutPenetrationWhenNotComputed) {
  // The simplified optimization has no penetration term.
  const std::string line =
      progress_line("clip", 0, 10, 0.0, some_losses(), {LossType::kRootPos, LossType::kJerkSimple});
  EXPECT_EQ(line.find("PENETRATION"), std::string::npos) << line;
  EXPECT_NE(line.find("iter 0/10  TOTAL 81.2"), std::string::npos) << line;
  EXPECT_NE(line.find("eta 0.0s"), std::string::npos) << line;
}

TEST(OptimizationLogger, LogFileLinesHoldTotalAndEveryTerm) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("motionopt_logger_" + std::to_string(::getpid()) + ".jsonl");
  LoggerOptions options;
  options.exp_name = "teaser";
  options.log_file = file.string();
  options.print = false;
  options.total_iterations = 200;
  {
    OptimizationLogger logger(options);
    logger.log(25, 0.5, some_losses(), {LossType::kPenetration, LossType::kContact});
  }
  std::ifstream in(file);
  std::string text;
  std::getline(in, text);
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"exp_name", "Iteration", "Time (min)", "TOTAL WEIGHTED LOSS",
                                      "PENETRATION_LOSS", "CONTACT_LOSS"}));
  EXPECT_EQ(j["PENETRATION_LOSS"].get<double>(), 0.0132);
  EXPECT_EQ(j["TOTAL WEIGHTED LOSS"].get<double>(), 81.2);
  EXPECT_EQ(j["Iteration"].get<int>(), 25);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace motionopt
