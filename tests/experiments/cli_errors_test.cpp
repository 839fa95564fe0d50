// Bad command lines: one clear line on stderr and exit code 2.
#include <gtest/gtest.h>

#include "cli_runner.h"

namespace motionopt {
namespace {
using namespace motionopt::testing;
namespace fs = std::filesystem;

void expect_usage_error(const CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find(needle), std::string::npos) << lines[0];
  EXPECT_TRUE(r.out.empty()) << r.out;
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(CliErrorsTest, VersionAndHelpSucceed) {
  const CliResult v = run_cli({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("motionopt"), std::string::npos);
  for (const char* sub : {"optimize", "eval", "fk", "constraints", "points", "sdf", "simplify",
                          "convert", "batch", "example", "export", "view"}) {
    const CliResult h = run_cli({sub, "--help"});
    EXPECT_EQ(h.exit_code, 0) << sub;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(CliErrorsTest, UnknownSubcommandSuggestsTheNearest) {
  expect_usage_error(run_cli({"optimise"}), "did you mean 'optimize'");
  expect_usage_error(run_cli({}), "A subcommand is required");
}

TEST(CliErrorsTest, MissingFilesAndOptions) {
  expect_usage_error(run_cli({"optimize", "--config", "/no/such.yaml"}), "/no/such.yaml");
  expect_usage_error(run_cli({"fk", "--char", shared("parc/humanoid.xml"), "--motion",
                              "/no/motion.pkl", "--out", "/tmp/x.json"}),
                     "/no/motion.pkl");
  expect_usage_error(run_cli({"fk", "--char", shared("parc/humanoid.xml")}), "--motion");
  expect_usage_error(run_cli({"optimize", "--config", shared("parc/cases/teaser/weights.yaml"),
                              "--bogus"}),
                     "--bogus");
}

TEST(CliErrorsTest, ConfigProblemsNameFileLineAndKey) {
  const fs::path dir = test_dir();
  const std::string motion = shared("parc/cases/teaser/input.pkl");
  auto optimize = [&](const fs::path& cfg, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"optimize", "--config", cfg.string(), "--char",
                                     shared("parc/humanoid.xml"), "--motion", motion,
                                     "--out", (dir / "o.pkl").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cli(args);
  };
  expect_usage_error(optimize(write(dir, "types.yaml", "num_iters: 10\nstep_size: fast\n")),
                     "types.yaml:2: step_size: expected a number, got 'fast'");
  expect_usage_error(optimize(write(dir, "unknown.yaml", "w_penetraton: 1\n")),
                     "did you mean 'w_penetration'");
  expect_usage_error(optimize(write(dir, "bad.yaml", "num_iters: [1,\n")), "bad YAML");
  expect_usage_error(optimize(write(dir, "ok.yaml", "num_iters: 1\n"), {"--set", "num_iters=x"}),
                     "--set: num_iters: expected an integer");
  expect_usage_error(optimize(write(dir, "ok2.yaml", "num_iters: 1\n"),
                              {"--set", "terrain.backend=voxels"}),
                     "unknown backend 'voxels'");
  expect_usage_error(run_cli({"optimize", "--config", write(dir, "nochar.yaml", "num_iters: 1\n").string(),
                              "--motion", motion, "--out", (dir / "o.pkl").string()}),
                     "character: none given");
  EXPECT_FALSE(fs::exists(dir / "o.pkl"));
}

TEST(CliErrorsTest, BadShardAndManifest) {
  const fs::path dir = test_dir();
  const fs::path cfg = write(dir, "c.yaml", "num_iters: 1\n");
  const fs::path manifest = write(dir, "m.yaml", "motions:\n  - {weight: 1}\n");
  expect_usage_error(run_cli({"batch", "--manifest", manifest.string(), "--config", cfg.string(),
                              "--out-dir", (dir / "out").string()}),
                     "expected a 'file' key");
  const fs::path good = write(dir, "g.yaml", "- a.pkl\n");
  expect_usage_error(run_cli({"batch", "--manifest", good.string(), "--config", cfg.string(),
                              "--out-dir", (dir / "out").string(), "--shard", "3/3"}),
                     "--shard 3/3");
}

}  // namespace
}  // namespace motionopt
