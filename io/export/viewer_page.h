// A self-contained HTML report: the terrain, one or more motions (e.g. the input beside the
// optimized result), play/pause/scrub, per-frame penetration and contact markers, and the
// loss curve. The page inlines the three.js viewer bundle (experiments/viewer, built by
// experiments/viewer/build.sh) and a JSON of the data, so it opens offline.
//
// The data JSON (what experiments/viewer/src reads from <script id="motionopt-data">):
//   title, fps, body_names [B], body_parents [B],
//   body_meshes [B] of {positions: flat [3V], indices: flat [3F]} (body frame; the page
//     computes normals),
//   motions [M] of {label, color "#rrggbb", frames T, fps,
//                   pos flat [T*B*3], rot flat [T*B*4] (x, y, z, w; world),
//                   contacts flat [T*B] or null, penetration flat [T*B] (metres) or null},
//   contact_threshold, terrain {positions, indices} (world; drawn flat shaded) or null,
//   loss {terms [K], iterations [N], values [K][N] (null where absent)} or null.
// The page sets window.motionopt = {frames, bodies, motions, frame, setFrame(i), play(),
// pause()} once the scene is built.
#pragma once

#include <string>
#include <vector>

#include "geometry/primitive_sampling.h"
#include "geometry/signed_distance.h"
#include "geometry/terrain.h"
#include "io/export/loss_log.h"
#include "kinematics/model.h"
#include "kinematics/motion.h"

namespace motionopt {

struct ViewerMotion {
  std::string label;  // e.g. "input", "optimized"
  const MotionFrames* motion = nullptr;
  std::string color;  // "#rrggbb"; empty: a default per position
};

struct ViewerInputs {
  const Model* model = nullptr;
  std::vector<ViewerMotion> motions;  // at least one
  const Terrain* terrain = nullptr;   // may be null
  // When set, per-frame body penetration depths are computed with it.
  const SignedDistance* sdf = nullptr;
  PointSamplingOptions sampling;      // body sample points for penetration
  const LossLog* loss = nullptr;      // may be null
  std::string title = "motionopt";
  double contact_threshold = 0.5;
  int segments = 16;                  // mesh resolution of round geoms
};

// The data JSON described above. Throws std::invalid_argument naming the motion and field
// when a motion does not fit the model.
std::string viewer_data_json(const ViewerInputs& inputs);

// The HTML page around a data JSON and the viewer bundle's JavaScript.
std::string viewer_page_html(const std::string& title, const std::string& data_json,
                             const std::string& bundle_js);

// Path of the built viewer bundle, "" when there is none. Looks at $MOTIONOPT_VIEWER_BUNDLE,
// then the bundle the CMake build made, then experiments/viewer/dist/ in the source tree.
std::string find_viewer_bundle();
// What to tell a user when find_viewer_bundle() is empty: the bundle is missing and the
// command that builds it.
std::string viewer_bundle_missing_message();

// Builds the page and writes it to `out_path` atomically; returns the absolute path.
// Throws std::runtime_error with viewer_bundle_missing_message() when there is no bundle.
std::string write_viewer_page(const std::string& out_path, const ViewerInputs& inputs);

}  // namespace motionopt
