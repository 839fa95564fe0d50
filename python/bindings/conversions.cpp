#include "python/bindings/conversions.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "experiments/app/usage_error.h"

namespace motionopt::python {
namespace {

std::string shape_text(const std::vector<py::ssize_t>& shape, const char* any = "N") {
  std::ostringstream out;
  out << "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) out << ", ";
    if (shape[i] < 0)
      out << any;
    else
      out << shape[i];
  }
  out << (shape.size() == 1 ? ",)" : ")");
  return out.str();
}

std::vector<py::ssize_t> shape_of(const py::array& a) {
  return std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim());
}

template <typename T>
void gather(const py::array& a, std::vector<double>& out) {
  const py::ssize_t n = a.size();
  const int nd = static_cast<int>(a.ndim());
  out.resize(static_cast<std::size_t>(n));
  const char* base = static_cast<const char*>(a.data());
  if (a.flags() & py::array::c_style) {
    const T* p = reinterpret_cast<const T*>(base);
    for (py::ssize_t k = 0; k < n; ++k) out[k] = static_cast<double>(p[k]);
    return;
  }
  std::vector<py::ssize_t> index(nd, 0);
  for (py::ssize_t k = 0; k < n; ++k) {
    py::ssize_t offset = 0;
    for (int d = 0; d < nd; ++d) offset += index[d] * a.strides(d);
    out[k] = static_cast<double>(*reinterpret_cast<const T*>(base + offset));
    for (int d = nd - 1; d >= 0; --d) {
      if (++index[d] < a.shape(d)) break;
      index[d] = 0;
    }
  }
}

py::object json_text(py::handle value) {
  // Never destroyed: a static py::object would be released after the interpreter is gone.
  static py::object* dumps = new py::object(py::module_::import("json").attr("dumps"));
  py::object v = py::reinterpret_borrow<py::object>(value);
  if (py::hasattr(v, "item") && py::hasattr(v, "dtype")) v = v.attr("item")();  // numpy scalar
  if (py::hasattr(v, "__fspath__")) v = py::str(v.attr("__fspath__")());        // pathlib
  try {
    return (*dumps)(v);
  } catch (py::error_already_set&) {
    throw WrongType("a config value must be a number, string, bool, list or dict, got " +
                    std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
}

}  // namespace

void require_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (path.empty()) throw std::invalid_argument(what + ": no file given");
  if (!std::filesystem::exists(path, ec)) throw FileNotFound(what + ": no such file: " + path);
  if (std::filesystem::is_directory(path, ec))
    throw std::invalid_argument(what + ": is a directory, not a file: " + path);
}

py::array float_array(py::handle obj, const std::string& name,
                      const std::vector<py::ssize_t>& shape) {
  if (obj.is_none()) throw WrongType(name + ": expected an array, got None");
  py::array a;
  if (py::isinstance<py::array>(obj)) {
    a = py::reinterpret_borrow<py::array>(obj);
    const bool ok =
        a.dtype().equal(py::dtype::of<double>()) || a.dtype().equal(py::dtype::of<float>());
    if (!ok)
      throw WrongType(name + ": expected a float32 or float64 array, got dtype " +
                      std::string(py::str(a.dtype())));
  } else {
    try {
      a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    } catch (...) {
    }
    if (!a) {
      PyErr_Clear();
      throw WrongType(name + ": expected an array of numbers, got " +
                      std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
    }
  }
  bool match = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t d = 0; match && d < shape.size(); ++d)
    match = shape[d] < 0 || a.shape(d) == shape[d];
  if (!match)
    throw std::invalid_argument(name + ": expected shape " + shape_text(shape) + ", got " +
                                shape_text(shape_of(a)));
  return a;
}

std::vector<double> read_doubles(const py::array& a, const std::string& name, bool finite) {
  std::vector<double> out;
  if (a.dtype().equal(py::dtype::of<float>()))
    gather<float>(a, out);
  else
    gather<double>(a, out);
  if (finite) {
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (!std::isfinite(out[k])) {
        std::vector<py::ssize_t> index(a.ndim());
        std::size_t rest = k;
        for (int d = static_cast<int>(a.ndim()) - 1; d >= 0; --d) {
          index[d] = static_cast<py::ssize_t>(rest % a.shape(d));
          rest /= a.shape(d);
        }
        std::ostringstream msg;
        msg << name << ": non-finite value " << out[k] << " at index " << shape_text(index);
        throw std::invalid_argument(msg.str());
      }
    }
  }
  return out;
}

RowMatrix read_matrix(py::handle obj, const std::string& name, int cols) {
  const py::array a = float_array(obj, name, {-1, cols});
  const std::vector<double> v = read_doubles(a, name);
  RowMatrix m(a.shape(0), cols);
  std::copy(v.begin(), v.end(), m.data());
  return m;
}

std::vector<Vec3> read_vec3s(py::handle obj, const std::string& name) {
  const py::array a = float_array(obj, name, {-1, 3});
  const std::vector<double> v = read_doubles(a, name);
  std::vector<Vec3> out(a.shape(0));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  return out;
}

std::vector<Quat> read_quats(py::handle obj, const std::string& name) {
  const py::array a = float_array(obj, name, {-1, 4});
  const std::vector<double> v = read_doubles(a, name);
  std::vector<Quat> out(a.shape(0));
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = Quat(v[4 * i + 3], v[4 * i], v[4 * i + 1], v[4 * i + 2]);  // Eigen: (w, x, y, z)
  return out;
}

std::vector<std::vector<Vec3>> read_point_lists(py::handle obj, const std::string& name) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj) ||
      py::isinstance<py::array>(obj))
    throw WrongType(name + ": expected a list with one (N, 3) array per body");
  std::vector<std::vector<Vec3>> out;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  for (std::size_t b = 0; b < seq.size(); ++b)
    out.push_back(read_vec3s(seq[b], name + "[" + std::to_string(b) + "]"));
  return out;
}

py::array_t<double> owning_array(std::vector<double>&& data, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<double>(std::move(data));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(shape, owned->data(), free_when_done);
}

py::array_t<double> to_array(const RowMatrix& m) {
  std::vector<double> v(m.data(), m.data() + m.size());
  return owning_array(std::move(v), {m.rows(), m.cols()});
}

py::array_t<double> to_array(const std::vector<Vec3>& v, std::vector<py::ssize_t> shape) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = v[i][k];
  return owning_array(std::move(out), std::move(shape));
}

py::array_t<double> to_array(const std::vector<Quat>& v, std::vector<py::ssize_t> shape) {
  std::vector<double> out(4 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    out[4 * i] = v[i].x();
    out[4 * i + 1] = v[i].y();
    out[4 * i + 2] = v[i].z();
    out[4 * i + 3] = v[i].w();
  }
  return owning_array(std::move(out), std::move(shape));
}

void apply_kwargs(const py::dict& kwargs, Config& config, const std::string& prefix) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = prefix + std::string(py::str(key));
    if (value.is_none()) continue;
    if (py::isinstance<py::dict>(value)) {
      apply_kwargs(py::reinterpret_borrow<py::dict>(value), config, name + ".");
      continue;
    }
    const std::string text = py::str(json_text(value));
    apply_config_override(name + "=" + text, config);
  }
}

Config config_from_kwargs(const py::kwargs& kwargs) {
  Config config;
  config.source = "keyword arguments";
  apply_kwargs(kwargs, config);
  return config;
}

py::dict losses_dict(const LossValues& values, const std::vector<LossType>& terms) {
  py::dict out;
  for (LossType t : terms) out[loss_type_name(t)] = values[t];
  out[loss_type_name(LossType::kTotal)] = values.total();
  return out;
}

py::dict gradient_dict(const MotionParams& g) {
  py::dict out;
  out["root_pos"] = to_array(g.root_pos);
  out["root_rot_expmap"] = to_array(g.root_exp_map);
  out["joint_dof"] = to_array(g.joint_dof);
  return out;
}

BodyConstraints read_body_constraints(py::handle obj) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj))
    throw WrongType("body_constraints: expected a list with one list of BodyConstraint per body");
  BodyConstraints out;
  const py::sequence bodies = py::reinterpret_borrow<py::sequence>(obj);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const std::string where = "body_constraints[" + std::to_string(b) + "]";
    if (!py::isinstance<py::sequence>(bodies[b]))
      throw WrongType(where + ": expected a list of BodyConstraint");
    std::vector<BodyConstraint> list;
    for (const py::handle c : py::reinterpret_borrow<py::sequence>(bodies[b])) {
      try {
        list.push_back(c.cast<BodyConstraint>());
      } catch (const py::cast_error&) {
        throw WrongType(where + ": expected motionopt.BodyConstraint, got " +
                        std::string(py::str(py::type::handle_of(c).attr("__name__"))));
      }
    }
    out.push_back(std::move(list));
  }
  return out;
}

py::list body_constraints_list(const BodyConstraints& constraints) {
  py::list out;
  for (const auto& body : constraints) {
    py::list list;
    for (const BodyConstraint& c : body) list.append(py::cast(c));
    out.append(list);
  }
  return out;
}

void register_exceptions() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FileNotFound& e) {
      PyErr_SetString(PyExc_FileNotFoundError, e.what());
    } catch (const WrongType& e) {
      PyErr_SetString(PyExc_TypeError, e.what());
    } catch (const UsageError& e) {
      // The app's messages for what the user must fix; a missing file keeps its own type.
      const bool missing = std::string(e.what()).find(": no such file: ") != std::string::npos;
      PyErr_SetString(missing ? PyExc_FileNotFoundError : PyExc_ValueError, e.what());
    }
  });
}

}  // namespace motionopt::python
