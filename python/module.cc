// The `usvtune` Python module (issue 14, docs/python.md): registration only;
// each concept is in its own *_binding.cc.
#include <pybind11/pybind11.h>

#include "python/bindings.h"
#include "python/config_argument.h"

PYBIND11_MODULE(usvtune, m) {
  // Each docstring starts with its Python signature; pybind11's own would
  // show the C++ types (`config: handle`).
  pybind11::options options;
  options.disable_function_signatures();
  m.doc() =
      "usvtune: ADRC design, simulation and tuning for unmanned surface vessels, from Python.\n\n"
      "Thin over the C++ library: the same configs (docs/config_reference.md), the same numbers "
      "as the usvtune command line. Units are SI: m, s, rad, N, N m.";
  m.attr("__version__") = USVTUNE_VERSION;
  usvtune::python::RegisterErrors(m);
  usvtune::python::RegisterSimulate(m);
  usvtune::python::RegisterEso(m);
  usvtune::python::RegisterController(m);
  usvtune::python::RegisterTune(m);
  usvtune::python::RegisterVerify(m);
  usvtune::python::RegisterAnalyze(m);
  usvtune::python::RegisterExport(m);
  usvtune::python::RegisterIdentify(m);
  usvtune::python::RegisterBench(m);
}
