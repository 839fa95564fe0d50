// motionopt._motionopt: the compiled half of the Python package (see motionopt/__init__.py).
#include "python/bindings/bound_types.h"

PYBIND11_MODULE(_motionopt, m) {
  m.doc() = "motionopt's C++ core: characters, terrains, motions, losses and the optimizer";
  motionopt::python::register_exceptions();
  motionopt::python::bind_character(m);
  motionopt::python::bind_terrain(m);
  motionopt::python::bind_optimize(m);
}
