// rlnav._rlnav: the C++ core as Python objects. C++ exceptions become Python ones with the C++
// message: std::invalid_argument (and rlnav::InputError, "file:line:column: key: ...") ValueError,
// std::logic_error RuntimeError, std::out_of_range IndexError.
#include <pybind11/pybind11.h>

namespace rlnav::python {
void BindEnvs(pybind11::module_& m);
void BindTools(pybind11::module_& m);
void BindLearn(pybind11::module_& m);
void BindRun(pybind11::module_& m);
}  // namespace rlnav::python

PYBIND11_MODULE(_rlnav, m) {
  m.doc() = "rlnav's C++ core (see the rlnav package and docs/python.md)";
  rlnav::python::BindEnvs(m);
  rlnav::python::BindTools(m);
  rlnav::python::BindLearn(m);
  rlnav::python::BindRun(m);  // after BindTools: it takes rlnav.Policy objects
}
