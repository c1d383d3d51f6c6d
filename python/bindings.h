// The parts of the `usvtune` module, each registered by its own file;
// python/module.cc calls them in this order.
#pragma once

#include <pybind11/pybind11.h>

namespace usvtune::python {

void RegisterSimulate(pybind11::module_& m);    // simulate_binding.cc: simulate, Run
void RegisterEso(pybind11::module_& m);         // eso_binding.cc: design_eso
void RegisterController(pybind11::module_& m);  // controller_binding.cc: Controller
void RegisterTune(pybind11::module_& m);        // tune_binding.cc: tune
void RegisterVerify(pybind11::module_& m);      // verify_binding.cc: verify
void RegisterAnalyze(pybind11::module_& m);     // analyze_binding.cc: analyze
void RegisterExport(pybind11::module_& m);      // export_binding.cc: export
void RegisterIdentify(pybind11::module_& m);    // identify_binding.cc: identify
void RegisterBench(pybind11::module_& m);       // bench_binding.cc: bench

}  // namespace usvtune::python
