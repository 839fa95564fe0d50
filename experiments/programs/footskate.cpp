// footskate: PARC's contact model against plant, on the bundled example, the robot example
// (`motionopt example --robot`), PARC's shared cases and the example with flickering labels. Each
// run goes through the same library call as `motionopt optimize` (run_optimize), and is judged with
// the skating metrics of its summary (experiments/app/motion_metrics.h): skate distance and ratio
// (labels and height alone), penetration, contact distance, how far the joints moved (JOINT_ROT),
// JERK, and the largest change to a foot's per-frame step (a pop). Per-frame foot speed of the
// example before and after goes to foot_speed.csv (plotted by plot_results.py).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/config.h"
#include "experiments/app/example_generator.h"
#include "experiments/app/motion_metrics.h"
#include "experiments/app/optimize_job.h"
#include "experiments/app/robot_example.h"
#include "experiments/app/terrain_input.h"
#include "experiments/programs/experiment_motions.h"
#include "experiments/programs/experiment_output.h"
#include "io/motion_file.h"

namespace motionopt::experiments {
namespace {
namespace fs = std::filesystem;

struct Options {
  std::string out = "results/footskate";
  bool quick = false;
  int iters = 0;  // 0: each case's own
  int threads = 0;
};

struct Case {
  std::string name;
  std::string config, motion, character, constraints;  // constraints: "" as the config says
  std::vector<std::string> overrides;                  // for every run of the case
  // --quick caps PARC's cases at 40 iterations; the examples keep their configs' (200 for the
  // walk, under a second a run; 800 for the robot, about 3 s), where plant's checks hold.
  bool quick_keeps_iters = false;
};

struct Run {
  std::string label;                   // "parc", "plant", ...
  std::vector<std::string> overrides;  // on top of the case's
};

// One-frame gaps in every other stance and one-frame contacts in every other swing of each
// labelled body, in the middle of runs of at least 5 frames: labels that flicker.
int add_label_flicker(MotionFrames& motion) {
  int flips = 0;
  const int T = motion.num_frames();
  if (motion.contacts.empty()) return 0;
  const int B = static_cast<int>(motion.contacts[0].size());
  for (int b = 0; b < B; ++b) {
    bool any = false;
    for (int t = 0; t < T; ++t) any |= motion.contacts[t][b] > 0.5;
    if (!any) continue;
    int run_index = 0;
    for (int t = 0; t < T;) {
      const bool on = motion.contacts[t][b] > 0.5;
      int e = t;
      while (e + 1 < T && (motion.contacts[e + 1][b] > 0.5) == on) ++e;
      // Runs touching the ends are left alone (no neighbour on one side).
      if (e - t + 1 >= 5 && t > 0 && e < T - 1 && run_index++ % 2 == b % 2) {
        motion.contacts[(t + e) / 2][b] = on ? 0.0 : 1.0;
        ++flips;
      }
      t = e + 1;
    }
  }
  return flips;
}

Config load_with(const std::string& path, const std::vector<std::string>& overrides) {
  Config c = load_config(path);
  for (const std::string& o : overrides) apply_config_override(o, c);
  return c;
}

int run(const Options& options) {
  const ThreadLimit limit(options.threads);
  const fs::path out(options.out);
  const fs::path data = out / "data";
  fs::create_directories(data);
  const ExampleOutputs ex = generate_example((data / "example").string(), 1);

  // The example with flickering labels.
  const Model example_model = load_character_model(ex.character);
  MotionFile noisy = load_motion(ex.motion, example_model);
  const int flips = add_label_flicker(noisy.motion);
  const std::string noisy_path = (data / "walk_stairs_flicker.pkl").string();
  write_motion_file(noisy_path, noisy, example_model, MotionFileFormat::kParcMs);

  // PARC's model as the example was before `plant`: no label cleanup either.
  const std::vector<std::string> parc = {"contact_model=parc", "contact_gap_fill=0",
                                         "min_contact_run=1"};
  std::vector<std::string> plant = {"contact_model=plant"};
  std::vector<Case> cases = {
      {"example", ex.config, ex.motion, ex.character, "", {}, true},
      {"example-flicker", ex.config, noisy_path, ex.character, "", {}, true}};
  const RobotExampleOutputs robot = generate_robot_example((data / "robot").string(), 1);
  cases.push_back({"robot", robot.config, robot.motion, robot.character, "", {}, true});
  const std::string parc_config =
      std::string(MOTIONOPT_SOURCE_DIR) + "/experiments/configs/parc_cases.yaml";
  for (const std::string& dir : shared_case_dirs()) {
    const std::string name = fs::path(dir).filename().string();
    cases.push_back({"parc-" + name,
                     parc_config,
                     dir + "/input.pkl",
                     shared_dir() + "/parc/humanoid.xml",
                     dir + "/constraints.json",
                     {"body_points_file=" + dir + "/body_points.json"}});
  }

  Table results(
      "runs", "parc against plant (after the optimization; before: the input)",
      {"case", "contact_model", "iterations", "skate_distance_before_m", "skate_distance_after_m",
       "skate_ratio_before", "skate_ratio_after", "skate_max_speed_after_m_per_s",
       "height_skate_distance_after_m", "height_skate_ratio_after", "max_penetration_after_m",
       "contact_distance_after_m", "joint_rot_after", "jerk_after", "foot_jump_vs_steady_labels_m",
       "label_gaps_filled", "label_runs_dropped", "seconds"},
      {"seconds"});
  Table speeds("foot_speed", "example: per-frame foot speed (m/s) of the contact points",
               {"frame", "foot", "in_contact", "source", "parc", "plant"});
  std::vector<std::vector<std::vector<double>>> example_steps;  // source, parc, plant
  std::vector<std::string> feet;
  MotionFrames example_source;
  std::map<std::string, MotionFrames> example_results;  // by contact model

  for (const Case& c : cases) {
    std::vector<Run> runs = {{"parc", parc}, {"plant", plant}};
    if (c.name == "example-flicker")
      runs.insert(
          runs.begin() + 1,
          {"plant-raw-labels", {"contact_model=plant", "contact_gap_fill=0", "min_contact_run=1"}});
    for (const Run& r : runs) {
      std::vector<std::string> overrides = c.overrides;
      overrides.insert(overrides.end(), r.overrides.begin(), r.overrides.end());
      if (options.iters > 0) overrides.push_back("num_iters=" + std::to_string(options.iters));
      if (options.quick && options.iters <= 0 && !c.quick_keeps_iters)
        overrides.push_back("num_iters=40");
      OptimizeRequest request;
      request.config = load_with(c.config, overrides);
      request.motion_path = c.motion;
      request.char_path = c.character;
      request.constraints_path = c.constraints;
      request.out_path = (data / (c.name + "_" + r.label + ".pkl")).string();
      request.summary_path = (data / (c.name + "_" + r.label + ".summary.json")).string();
      request.progress = false;
      std::cout << "== " << c.name << " " << r.label << std::endl;
      const Stopwatch watch;
      const OptimizeReport rep = run_optimize(request);
      if (!rep.error.empty()) throw std::runtime_error(c.name + " " + r.label + ": " + rep.error);
      const Model model = load_character_model(c.character);
      const MotionFrames result = load_motion(request.out_path, model).motion;
      // Flickering labels against the same model's result from the steady labels.
      Cell jump = std::string("-");
      if (c.name == "example") example_results[request.config.contact_model] = result;
      if (c.name == "example-flicker")
        jump = max_foot_jump_m(model, result, example_results.at(request.config.contact_model));
      results.add_row(
          {c.name, r.label, static_cast<std::int64_t>(rep.iterations),
           rep.metrics_before.skate.distance_m, rep.metrics_after.skate.distance_m,
           rep.metrics_before.skate.ratio, rep.metrics_after.skate.ratio,
           rep.metrics_after.skate.max_speed_m_per_s, rep.metrics_after.height_skate.distance_m,
           rep.metrics_after.height_skate.ratio, rep.metrics_after.max_penetration_m,
           rep.metrics_after.contact_distance_m, rep.after[LossType::kJointRot],
           rep.after[LossType::kJerk], jump,
           static_cast<std::int64_t>(rep.contact_cleanup.gaps_filled),
           static_cast<std::int64_t>(rep.contact_cleanup.runs_dropped), watch.seconds()});
      if (c.name == "example") {
        const Config& config = request.config;
        const BodyPoints points = character_body_points(model, config);
        const MotionFile input = load_motion(c.motion, model);
        const Terrain terrain = require_clip_terrain("", input.terrain, c.motion);
        const TerrainSdf sdf = make_terrain_sdf(terrain, config.terrain);
        if (example_steps.empty()) {
          example_source = input.motion;
          example_steps.push_back(foot_steps(model, input.motion, points, *sdf.sdf, &feet));
        }
        example_steps.push_back(foot_steps(model, result, points, *sdf.sdf));
      }
    }
  }
  if (example_steps.size() == 3) {
    const Model model = load_character_model(ex.character);
    for (size_t t = 0; t < example_steps[0].size(); ++t)
      for (size_t f = 0; f < feet.size(); ++f) {
        const int body = model.require_body(feet[f]);
        const bool contact =
            example_source.contacts[t][body] > 0.5 && example_source.contacts[t + 1][body] > 0.5;
        const double fps = example_source.fps;
        speeds.add_row({static_cast<std::int64_t>(t), feet[f], static_cast<std::int64_t>(contact),
                        fps * example_steps[0][t][f], fps * example_steps[1][t][f],
                        fps * example_steps[2][t][f]});
      }
  }
  const nlohmann::json config = {{"quick", options.quick},
                                 {"iters", options.iters},
                                 {"threads", options.threads},
                                 {"label_flips", flips}};
  write_results(options.out, "footskate", config, {results, speeds},
                "Skate distance: sum over frame pairs labelled in contact at both frames of the "
                "mean horizontal step of the body's points within 5 cm of the surface (README, "
                "Skating metrics). foot_jump_vs_steady_labels_m: the largest difference between "
                "the per-frame foot steps of a result from flickering labels and the same "
                "model's result from the steady ones. example-flicker has " +
                    std::to_string(flips) + " labels flipped (one-frame gaps and contacts).");
  std::cout << results.to_markdown();
  return 0;
}

}  // namespace
}  // namespace motionopt::experiments

int main(int argc, char** argv) {
  using namespace motionopt::experiments;
  Options options;
  CLI::App app{"footskate: PARC's contact model against plant (foot skating removed)"};
  app.add_option("--out", options.out, "Result folder");
  app.add_flag("--quick", options.quick,
               "40 iterations per run of PARC's cases (CI-sized); the example keeps its own");
  app.add_option("--iters", options.iters, "Iterations per run (default: each config's own)");
  app.add_option("--threads", options.threads, "TBB threads (0: all)");
  CLI11_PARSE(app, argc, argv);
  return run_reporting_errors("footskate", [&] { return run(options); });
}
