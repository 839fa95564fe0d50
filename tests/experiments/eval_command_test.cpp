// motionopt eval on PARC's own cases: every term and the gradient as PARC computes them.
#include <gtest/gtest.h>

#include "cli_runner.h"

namespace motionopt {
namespace {
using namespace motionopt::testing;

const char* kCases[] = {"teaser", "sfu"};

std::vector<std::string> eval_args(const std::string& c) {
  return {"eval", "--char", shared("parc/humanoid.xml"), "--config",
          std::string(MOTIONOPT_SOURCE_DIR) + "/experiments/configs/parc_cases.yaml",
          "--body-points", shared("parc/cases/" + c + "/body_points.json")};
}

TEST(EvalCommandTest, TermsOfTheInputMatchParc) {
  for (const std::string c : kCases) {
    auto args = eval_args(c);
    args.insert(args.end(), {"--motion", shared("parc/cases/" + c + "/input.pkl")});
    const CliResult r = run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json losses = nlohmann::json::parse(r.out);
    const nlohmann::json reference =
        read_json(shared("parc/cases/" + c + "/reference.json"))["losses_src"];
    for (const auto& [name, value] : reference.items()) {
      ASSERT_TRUE(losses.contains(name)) << c << " " << name;
      expect_close(losses[name].get<double>(), value.get<double>(), 2e-4, 1e-6, c + " " + name);
    }
  }
}

TEST(EvalCommandTest, ParcResultAgainstInputAndGradientMatchParc) {
  const std::string c = "teaser";
  const auto dir = test_dir();
  auto args = eval_args(c);
  args.insert(args.end(), {"--motion", shared("parc/cases/" + c + "/parc_opt.pkl"), "--source",
                           shared("parc/cases/" + c + "/input.pkl"), "--constraints",
                           shared("parc/cases/" + c + "/constraints.json"), "--grad",
                           (dir / "grad.json").string()});
  const CliResult r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json reference = read_json(shared("parc/cases/" + c + "/reference.json"));
  const nlohmann::json losses = nlohmann::json::parse(r.out);
  for (const auto& [name, value] : reference["losses_opt"].items())
    expect_close(losses[name].get<double>(), value.get<double>(), 2e-3, 1e-5, name);
  // The gradient of TOTAL, same layout as reference.json's grad_opt.
  const nlohmann::json grad = read_json(dir / "grad.json");
  for (const char* block : {"root_pos", "root_rot_expmap", "joint_dof"}) {
    const auto& ours = grad[block];
    const auto& theirs = reference["grad_opt"][block];
    ASSERT_EQ(ours.size(), theirs.size()) << block;
    double max_ref = 0, max_diff = 0;
    for (size_t t = 0; t < ours.size(); ++t)
      for (size_t k = 0; k < ours[t].size(); ++k) {
        max_ref = std::max(max_ref, std::abs(theirs[t][k].get<double>()));
        max_diff = std::max(max_diff, std::abs(ours[t][k].get<double>() - theirs[t][k].get<double>()));
      }
    EXPECT_GT(max_ref, 0.0) << block;
    EXPECT_LE(max_diff, 1e-3 * max_ref) << block;
  }
}

}  // namespace
}  // namespace motionopt
