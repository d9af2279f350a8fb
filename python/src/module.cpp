// The extension behind `import mocap` (python/mocap/__init__.py wraps it): a binding over
// the library's public headers and the tool's jobs (tools/mocap, mocap_jobs), no algorithm
// of its own, so that the module and `mocap` give the same results bit for bit.
#include "py_common.h"

PYBIND11_MODULE(_mocap, m) {
  m.doc() = "The compiled part of the mocap module; use `import mocap`.";
  mocap::python::BindTake(m);
  mocap::python::BindFit(m);
  mocap::python::BindJobs(m);
}
