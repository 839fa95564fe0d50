// evaluate, optimize and constraints: the command line's eval / optimize / constraints on
// Python objects. Inputs are chosen exactly as the command line chooses them (body points,
// terrain, body constraints, frame stride from the config keys), so the same inputs give the
// same numbers bit for bit.
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <chrono>
#include <iterator>
#include <optional>

#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/contact_options.h"
#include "experiments/app/optimization_options.h"
#include "experiments/app/optimize_job.h"
#include "experiments/app/optimized_motion_file.h"
#include "experiments/app/terrain_input.h"
#include "optim/motion_optimization.h"
#include "python/bindings/bound_types.h"

namespace motionopt::python {
namespace {

// The inputs of one clip, as run_optimize / run_eval pick them.
struct Clip {
  Config config;
  MotionFile input;     // the source, validated
  MotionFrames source;  // input.motion after frame_stride
  BodyPoints body_points;
  std::optional<TerrainHandle> terrain;  // none for simplified runs
  BodyConstraints constraints;
  std::string constraints_source;
};

// The config keys, and the terrain section's given as a dict for `terrain`
// (terrain={"backend": "vdb"}, {"file": ..., "include_visual_geoms": True}); the keyword
// `terrain` is the argument's name too.
Config config_of(const py::kwargs& kwargs, py::handle terrain) {
  Config config = config_from_kwargs(kwargs);
  if (py::isinstance<py::dict>(terrain))
    apply_kwargs(py::reinterpret_borrow<py::dict>(terrain), config, "terrain.");
  return config;
}

// The Terrain given, else the file given or terrain.file, else the motion's terrain_data.
std::optional<TerrainHandle> terrain_argument(py::handle terrain, const Config& config,
                                              const MotionFile& input) {
  if (!terrain.is_none() && py::isinstance<TerrainHandle>(terrain))
    return terrain.cast<TerrainHandle>();
  std::string path = terrain_path_of("", config);
  if (!terrain.is_none() && !py::isinstance<py::dict>(terrain)) {
    if (!py::isinstance<py::str>(terrain) && !py::hasattr(terrain, "__fspath__"))
      throw WrongType(
          "terrain: expected a motionopt.Terrain, a path or a dict of terrain "
          "config keys, got " +
          std::string(py::str(py::type::handle_of(terrain).attr("__name__"))));
    path = py::str(terrain);
  }
  if (!path.empty()) require_file(path, "terrain");
  Terrain t =
      require_clip_terrain(path, input.terrain, input.source, config.terrain.include_visual_geoms);
  py::gil_scoped_release release;
  return make_terrain_handle(std::move(t), config.terrain);
}

Clip prepare_clip(const Model& model, py::handle motion, py::handle terrain, py::handle body_points,
                  py::handle body_constraints, bool simplified, const py::kwargs& kwargs) {
  Clip clip;
  clip.config = config_of(kwargs, terrain);
  clip.input = motion_file_argument(motion, model, "motion");
  // Before anything reads the labels, as the command line does (contact_gap_fill,
  // min_contact_run; nothing with the defaults).
  clean_motion_contacts(clip.config, clip.input.motion);
  if (simplified) {
    // no terrain terms: no body points
  } else if (body_points.is_none()) {
    py::gil_scoped_release release;
    clip.body_points = character_body_points(model, clip.config);
  } else {
    clip.body_points = read_point_lists(body_points, "body_points");
    if (static_cast<int>(clip.body_points.size()) != model.num_bodies())
      throw std::invalid_argument("body_points: " + std::to_string(clip.body_points.size()) +
                                  " lists, the character has " +
                                  std::to_string(model.num_bodies()) + " bodies");
  }
  if (!simplified) clip.terrain = terrain_argument(terrain, clip.config, clip.input);
  if (simplified) {
    clip.constraints_source = "none";
  } else if (body_constraints.is_none()) {
    ConstraintSource source;
    py::gil_scoped_release release;
    clip.constraints = choose_body_constraints(clip.config, "", clip.input, model,
                                               *clip.terrain->terrain, &source, &clip.body_points);
    clip.constraints_source = constraint_source_name(source);
  } else {
    clip.constraints = read_body_constraints(body_constraints);
    bool any = false;
    for (const auto& body : clip.constraints) any = any || !body.empty();
    if (!any) clip.constraints.clear();
    if (!clip.constraints.empty())
      validate_body_constraints(model, clip.constraints, clip.input.motion.num_frames(),
                                "body_constraints");
    clip.constraints_source = "argument";
  }
  clip.source = clip.input.motion;
  apply_frame_stride(clip.config.frame_stride, clip.source, clip.constraints);
  return clip;
}

std::unique_ptr<tbb::global_control> thread_limit(const Config& config) {
  if (config.threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               config.threads);
}

py::dict loss_map_dict(const LossMap& losses) {
  py::dict out;
  for (const auto& [type, value] : losses) out[loss_type_name(type)] = value;
  return out;
}

struct OptimizeResult {
  MotionFile output;
  LossValues before, after;
  std::vector<LossType> terms;
  int iterations = 0;
  int evaluations = 0;  // L-BFGS: line-search trials too
  double seconds = 0.0;
  std::string termination, error, backend, constraints_source;
  BodyConstraints constraints;
};

// Why the optimizer that ran stopped (OptimizeResult.termination), in enum order.
const char* termination_name(const OptimizationReport& report, Optimizer optimizer) {
  static const char* const kAdam[] = {"max_iterations", "numerical_failure", "stopped"};
  static const char* const kLbfgs[] = {"converged", "max_iterations", "numerical_failure",
                                       "line_search_failure", "stopped"};
  if (optimizer == Optimizer::kLbfgs) {
    const auto i = static_cast<std::size_t>(report.lbfgs.termination);
    return i < std::size(kLbfgs) ? kLbfgs[i] : "?";
  }
  const auto i = static_cast<std::size_t>(report.adam.termination);
  return i < std::size(kAdam) ? kAdam[i] : "?";
}

OptimizeResult run_optimize_clip(const Model& model, Clip& clip, bool simplified, bool progress,
                                 py::object callback) {
  const Config& config = clip.config;
  OptimizationOptions options = optimization_options(config, clip.input.source, progress, "python");
  const std::vector<LossType> terms =
      reported_terms(simplified, !simplified && options.contact.model == ContactModel::kPlant);

  // Every iteration looks at Python once, with the GIL: Ctrl-C (and the callback's own
  // exceptions) stop the run cleanly and are raised once the optimizer has returned.
  std::optional<py::error_already_set> pending;
  options.on_iteration = [&](int iteration, double elapsed, const LossValues& losses) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      pending.emplace();
      return false;
    }
    if (callback.is_none()) return true;
    try {
      const py::object keep_going = callback(iteration, losses_dict(losses, terms), elapsed);
      return keep_going.is_none() || keep_going.cast<bool>();
    } catch (py::error_already_set& e) {
      pending.emplace(std::move(e));
      return false;
    }
  };

  OptimizeResult result;
  OptimizationReport report;
  MotionFrames optimized;
  {
    py::gil_scoped_release release;
    const auto limit = thread_limit(config);
    const auto start = std::chrono::steady_clock::now();
    optimized = simplified
                    ? simplified_motion_optimization(clip.source, model, options, &report)
                    : motion_contact_optimization(clip.source, clip.body_points, *clip.terrain->sdf,
                                                  model, options, clip.constraints, &report);
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (pending) throw std::move(*pending);

  result.terms = terms;
  result.before = report.initial_losses;
  result.after = report.final_losses;
  result.iterations = report.iterations;
  result.evaluations = report.evaluations;
  result.termination = termination_name(report, options.optimizer);
  result.error = report.error;
  result.backend = clip.terrain ? clip.terrain->backend : "none";
  result.constraints = clip.constraints;
  result.constraints_source = clip.constraints_source;
  // The file the command line writes.
  result.output =
      optimized_motion_file(clip.input, optimized, clip.constraints, config.frame_stride);
  return result;
}

}  // namespace

void bind_optimize(py::module_& m) {
  py::class_<OptimizeResult>(m, "OptimizeResult", "What optimize() did and the motion it made")
      .def_property_readonly("motion", [](const OptimizeResult& r) { return r.output.motion; })
      .def_readonly("motion_file", &OptimizeResult::output,
                    "The input file's contents with the optimized frames (what the command line "
                    "writes); pass it to write_motion.")
      .def_property_readonly("before",
                             [](const OptimizeResult& r) { return losses_dict(r.before, r.terms); })
      .def_property_readonly("after",
                             [](const OptimizeResult& r) { return losses_dict(r.after, r.terms); })
      .def_readonly("iterations", &OptimizeResult::iterations)
      .def_readonly("evaluations", &OptimizeResult::evaluations,
                    "Loss and gradient evaluations (Adam: one per iteration, plus the iterate it "
                    "stopped at; L-BFGS: line-search trials too)")
      .def_readonly("seconds", &OptimizeResult::seconds)
      .def_property_readonly(
          "seconds_per_iter",
          [](const OptimizeResult& r) { return r.iterations > 0 ? r.seconds / r.iterations : 0.0; })
      .def_readonly("termination", &OptimizeResult::termination)
      .def_readonly("error", &OptimizeResult::error)
      .def_readonly("backend", &OptimizeResult::backend)
      .def_readonly("body_constraints_source", &OptimizeResult::constraints_source)
      .def_property_readonly("body_constraints", [](const OptimizeResult& r) {
        return body_constraints_list(r.constraints);
      });

  m.def(
      "evaluate",
      [](const Model& character, py::handle motion, py::handle terrain, py::handle source,
         py::handle body_points, py::handle body_constraints, bool gradient, bool simplified,
         const py::kwargs& config) -> py::object {
        const bool params_given = is_params_tuple(motion);
        if (params_given && source.is_none())
          throw std::invalid_argument("source: needed when the motion is given as params");
        Clip clip = prepare_clip(character, source.is_none() ? motion : source, terrain,
                                 body_points, body_constraints, simplified, config);
        MotionParams params;
        if (params_given) {
          params = params_argument(motion, character, "motion");
        } else {
          MotionFile target = motion_file_argument(motion, character, "motion");
          BodyConstraints unused;
          apply_frame_stride(clip.config.frame_stride, target.motion, unused);
          params = params_from_motion(character, target.motion);
        }
        if (params.num_frames() != clip.source.num_frames())
          throw std::invalid_argument(
              "motion: " + std::to_string(params.num_frames()) + " frames, the source " +
              std::to_string(clip.source.num_frames()) + "; they must match");
        MotionParams grad;
        LossResult result;
        {
          py::gil_scoped_release release;
          const auto limit = thread_limit(clip.config);
          MotionParams* g = gradient ? &grad : nullptr;
          result = simplified ? simplified_motion_loss(params, clip.source, character,
                                                       clip.config.weights, g)
                              : motion_terrain_contact_loss(params, clip.source, clip.body_points,
                                                            *clip.terrain->sdf, character,
                                                            clip.config.weights, clip.constraints,
                                                            g, contact_model_options(clip.config));
        }
        py::dict losses = loss_map_dict(result.losses);
        if (!gradient) return std::move(losses);
        return py::make_tuple(losses, gradient_dict(grad));
      },
      py::arg("character"), py::arg("motion"), py::arg("terrain") = py::none(), py::kw_only(),
      py::arg("source") = py::none(), py::arg("body_points") = py::none(),
      py::arg("body_constraints") = py::none(), py::arg("gradient") = false,
      py::arg("simplified") = false,
      "Every term of `motion` (a Motion, MotionFile or (root_pos, root_exp_map, joint_dof)) "
      "against `source` (default: the motion itself) and TOTAL, as `motionopt eval` gives "
      "them; with gradient=True also the gradient of TOTAL. Keyword arguments are config keys. "
      "`terrain`: a Terrain, a terrain file, or a dict of the config's terrain keys (file, "
      "backend, ...); none: the motion file's terrain_data.");

  m.def(
      "optimize",
      [](const Model& character, py::handle motion, py::handle terrain, py::handle body_points,
         py::handle body_constraints, py::object callback, bool simplified, bool progress,
         const py::kwargs& config) {
        if (!callback.is_none() && !PyCallable_Check(callback.ptr()))
          throw WrongType("callback: expected a callable (iteration, losses, seconds) -> bool");
        Clip clip = prepare_clip(character, motion, terrain, body_points, body_constraints,
                                 simplified, config);
        return run_optimize_clip(character, clip, simplified, progress, callback);
      },
      py::arg("character"), py::arg("motion"), py::arg("terrain") = py::none(), py::kw_only(),
      py::arg("body_points") = py::none(), py::arg("body_constraints") = py::none(),
      py::arg("callback") = py::none(), py::arg("simplified") = false, py::arg("progress") = false,
      "Adam on PARC's losses from `motion` (a Motion or MotionFile), as `motionopt optimize` "
      "runs it. Keyword arguments are config keys (num_iters, step_size, w_contact, ...); "
      "`terrain` as for evaluate. "
      "`callback(iteration, losses, seconds)` runs after every evaluation; returning False "
      "stops. Ctrl-C stops the run and raises KeyboardInterrupt.");

  m.def(
      "constraints",
      [](const Model& character, py::handle motion, py::handle terrain,
         const std::string& projection, const py::kwargs& config) {
        const Config c = config_of(config, terrain);
        const MotionFile input = motion_file_argument(motion, character, "motion");
        const std::optional<TerrainHandle> t = terrain_argument(terrain, c, input);
        const ApproxBodyConstraintOptions options =
            constraint_options_for(projection, "projection");
        require_terrain_mesh(*t->terrain, "constraints (projecting contacts onto it)");
        if (input.motion.contacts.empty())
          throw std::invalid_argument("motion: " + input.source + " has no contact labels");
        BodyConstraints out;
        {
          py::gil_scoped_release release;
          out = compute_approx_body_constraints(input.motion, character, *t->terrain, options);
        }
        return body_constraints_list(out);
      },
      py::arg("character"), py::arg("motion"), py::arg("terrain") = py::none(), py::kw_only(),
      py::arg("projection") = "closest",
      "PARC's approximate body constraints from the contact labels: one list per body. "
      "projection: 'closest' (exact closest surface point) or 'parc' (PARC's SGD).");
}

}  // namespace motionopt::python
