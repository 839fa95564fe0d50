// The YAML configuration of a run: PARC's motion_opt.yaml keys plus ours.
//
// Every key is optional (defaults below are PARC's case weights); an unknown key is an
// error that names the nearest known key; a value of the wrong type is an error naming
// the file, line, key and expected type. Nested keys are written dotted on the command
// line (--set terrain.backend=vdb, --set char_point_samples.box_dim_x=2).
#pragma once

#include <cstdint>
#include <map>
#include <limits>
#include <string>
#include <vector>

#include "geometry/primitive_sampling.h"
#include "optim/loss_weights.h"

namespace motionopt {

struct TerrainConfig {
  std::string file;                 // overrides the input file's own terrain_data
  // auto: heightfield for heightfields, vdb for meshes, primitives for MJCF scenes of
  // primitives only (vdb when they hold meshes or hfields)
  std::string backend = "auto";
  double voxel_size = 0.02;         // metres (vdb)
  double exterior_band = 1.0;       // metres (vdb)
  double interior_band = 0.3;       // metres (vdb)
  // vdb beyond its band: "exact" (Embree / heightfield SDF) or "coarse" (a second, coarse
  // level set first; per-point cost nearly flat in mesh size, error ~1 coarse voxel).
  std::string far_field = "exact";
  double far_voxel_size = 0.2;      // metres (vdb, far_field coarse)
  double far_exterior_band = 2.0;   // metres (vdb, far_field coarse)
  std::string cache_dir;            // where .vdb grids are cached; empty: no cache
  // An open mesh terrain (a sheet with one rim) gets walls and a floor 1 m below its lowest
  // vertex before a mesh backend signs it (geometry/terrain_sheet_closure.h).
  bool close_open_mesh = false;
  // An MJCF scene terrain keeps its visual-only geoms (contype = conaffinity = 0) too.
  bool include_visual_geoms = false;
};

struct Config {
  // PARC's keys.
  std::string motions_yaml_path;    // a manifest or one motion file
  std::string char_model;           // MJCF
  std::string output_folder_path;
  int num_iters = 1000;
  double step_size = 0.001;
  LossWeights weights;  // w_* and max_jerk, PARC's keys at the top level
  bool use_wandb = false;           // accepted; we never log to wandb (noted)
  int frame_stride = 1;
  bool auto_compute_body_constraints = false;
  // Ours: how recomputed constraints reach the terrain. "closest": the exact closest surface
  // point (Embree); "parc": PARC's SGD on the heightfield columns, to reproduce PARC's points
  // (optim/parc_column_projection.h; heightfield terrains only).
  std::string body_constraint_projection = "closest";
  // Ours: the sole rule of recomputed constraints for bodies whose first geom is neither a
  // sphere nor a box (optim/approx_body_constraints.h), metres.
  double body_constraint_sole_height = 0.02;
  double body_constraint_sole_radius = 0.02;
  // Ours: "adam" (PARC's, the default) or "lbfgs" (optim/lbfgs.h; num_iters counts its steps).
  std::string optimizer = "adam";
  // Ours: stop once TOTAL is at most this (for time-to-quality measurements); absent: never.
  double stop_at_total = -std::numeric_limits<double>::infinity();
  double lbfgs_smoothing = 5e-4;  // OptimizationOptions::lbfgs_smoothing
  PointSamplingOptions char_point_samples;
  // Ours: body points from a skinned glTF character instead of the geoms
  // (geometry/skin/skin_points.h): char_point_samples.skin, .skin_body_map (skin joint ->
  // body), .skin_y_up, .skin_num_points (mesh_points_per_m2 applies when > 0).
  std::string skin_file;
  std::map<std::string, std::string> skin_body_map;
  bool skin_y_up = true;
  int skin_num_points = 2048;
  // Ours: "parc" (SLIDING keeps the source's contact velocities) or "plant" (PLANT holds
  // contact points still during each contact run; optim/contact_model.h), PLANT's ramp in and
  // out of a run, and the cleanup of flickering labels (optim/contact_label_cleanup.h).
  std::string contact_model = "parc";
  int plant_blend_frames = 2;
  std::string plant_target = "anchor";  // anchor | step
  double plant_huber_scale = 0.03;     // m
  int contact_gap_fill = 0;  // fill label gaps of at most this many frames
  int min_contact_run = 1;   // then drop contact runs shorter than this
  // Ours.
  TerrainConfig terrain;
  std::string body_points_file;       // JSON list per body of body-local [x, y, z]
  std::string body_constraints_file;  // JSON list per body of {start_frame, end_frame, point}
  int threads = 0;                    // 0: all cores
  std::string log_file;
  std::string exp_name;
  std::uint64_t seed = 0;

  std::string source;                 // the file it came from ("" for defaults)
  std::vector<std::string> notes;     // accepted-but-ignored keys, one sentence each
};

// Reads `path`. Throws UsageError for a missing file, bad YAML, an unknown key or a bad
// value; the message is one line and starts with the file name.
Config load_config(const std::string& path);
// Parses YAML text (for tests and --set); `source_name` appears in messages.
Config load_config_from_string(const std::string& yaml, const std::string& source_name);
// Applies one "key=value" override (value is parsed as YAML). Throws UsageError.
void apply_config_override(const std::string& assignment, Config& config);

// Every key the loader knows, dotted ("terrain.backend"), in documentation order.
std::vector<std::string> known_config_keys();

// A relative input path as the user meant it: as given when it exists from the working
// directory, else beside the config file when it exists there, else as given.
std::string resolve_input_path(const std::string& path, const Config& config);

}  // namespace motionopt
