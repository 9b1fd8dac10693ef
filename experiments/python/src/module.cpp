// The extension module lcform._lcform; the API is the package around it
// (experiments/python/lcform/__init__.py).
#include "binding.hpp"

PYBIND11_MODULE(_lcform, m) {
  m.doc() = "lcform's C++ library, bound for the lcform Python package";
  lcform::python::bind_errors(m);
  lcform::python::bind_strategies(m);
  lcform::python::bind_run(m);
  lcform::python::bind_compare(m);
  lcform::python::bind_tune(m);
}
