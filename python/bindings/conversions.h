// Python <-> C++ conversions shared by the bindings: numpy arrays in (float32 or float64, any
// strides, read in place), arrays out (owning the C++ buffer, no copy), keyword arguments as
// config keys, and the Python exception each C++ error becomes.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "experiments/app/config.h"
#include "kinematics/body_constraint.h"
#include "kinematics/motion.h"
#include "optim/loss_type.h"

namespace motionopt::python {
namespace py = pybind11;

// Raised as FileNotFoundError.
class FileNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// Raised as TypeError.
class WrongType : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws FileNotFound "<what>: no such file: <path>" unless `path` names an existing file.
void require_file(const std::string& path, const std::string& what);

// A float array argument: an ndarray of float32 or float64 (else WrongType), or anything
// numpy.asarray makes float64 (lists). `shape` gives the expected size of each axis, -1 for
// any; a mismatch is std::invalid_argument naming `name`, the expected and the actual shape.
py::array float_array(py::handle obj, const std::string& name,
                      const std::vector<py::ssize_t>& shape);
// The values of `a` in C order as doubles; non-finite values are std::invalid_argument naming
// `name` and the index when `finite`.
std::vector<double> read_doubles(const py::array& a, const std::string& name, bool finite = true);

RowMatrix read_matrix(py::handle obj, const std::string& name, int cols);  // T by cols
std::vector<Vec3> read_vec3s(py::handle obj, const std::string& name);     // N by 3
std::vector<Quat> read_quats(py::handle obj, const std::string& name);     // N by 4, (x, y, z, w)
std::vector<std::vector<Vec3>> read_point_lists(py::handle obj, const std::string& name);

// Arrays that own `data` (moved, not copied).
py::array_t<double> owning_array(std::vector<double>&& data, std::vector<py::ssize_t> shape);
py::array_t<double> to_array(const RowMatrix& m);
py::array_t<double> to_array(const std::vector<Vec3>& v, std::vector<py::ssize_t> shape);
py::array_t<double> to_array(const std::vector<Quat>& v, std::vector<py::ssize_t> shape);

// Keyword arguments as config keys, applied in order with the config's own parser and
// checks (apply_config_override): a dict value stands for nested keys (terrain={"backend":
// "vdb"} is terrain.backend), None means "not given". `prefix` is put before every key.
void apply_kwargs(const py::dict& kwargs, Config& config, const std::string& prefix = "");
Config config_from_kwargs(const py::kwargs& kwargs);

// {"ROOT_POS_LOSS": value, ..., "TOTAL": value} for the listed terms.
py::dict losses_dict(const LossValues& values, const std::vector<LossType>& terms);
py::dict gradient_dict(const MotionParams& gradient);

// One list per body of (start_frame, end_frame, point) objects, and back.
BodyConstraints read_body_constraints(py::handle obj);
py::list body_constraints_list(const BodyConstraints& constraints);

// Registers the exception translations (FileNotFound, WrongType, the app's UsageError).
void register_exceptions();

}  // namespace motionopt::python
