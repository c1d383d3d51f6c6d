# The `usvtune` Python module (issue 14): pybind11 over the C++ parts, one
# binding file per concept, no logic of its own. Built when
# USVTUNE_BUILD_PYTHON is on (top-level CMakeLists.txt).
# NO_EXTRAS: no LTO (a serial link of minutes on these machines, and
# the libraries are not built with it) and no strip.
pybind11_add_module(usvtune_python MODULE NO_EXTRAS
  module.cc
  config_argument.cc
  simulate_binding.cc
  eso_binding.cc
  controller_binding.cc
  tune_binding.cc
  verify_binding.cc
  analyze_binding.cc
  export_binding.cc
  identify_binding.cc
  bench_binding.cc)
set_target_properties(usvtune_python PROPERTIES OUTPUT_NAME usvtune CXX_VISIBILITY_PRESET hidden
  # Beside its stub, so that `PYTHONPATH=build/python python3` finds both.
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(usvtune_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(usvtune_python PRIVATE usvtune_io usvtune_io_tuning usvtune_io_export
  usvtune_io_verification usvtune_io_identification usvtune_identification_solver usvtune_io_bench
  Python3::NumPy)
target_compile_definitions(usvtune_python PRIVATE USVTUNE_VERSION="${PROJECT_VERSION}")
usvtune_warnings(usvtune_python)
configure_file(usvtune.pyi ${CMAKE_CURRENT_BINARY_DIR}/usvtune.pyi COPYONLY)

# The interpreter's site-packages relative to the install prefix, unless
# given: lib/python3.11/dist-packages for Debian's python3 (its posix_local
# scheme, /usr/local/lib/python3.11/dist-packages with the default prefix,
# which is on its sys.path), lib/python3.X/site-packages elsewhere.
if(NOT USVTUNE_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c [=[
import os, sysconfig
p = sysconfig.get_path('platlib', vars={'platbase': '/P', 'base': '/P'})
print(os.path.relpath(p, '/P/local' if sysconfig.get_default_scheme() == 'posix_local' else '/P'))
]=] OUTPUT_VARIABLE usvtune_sitearch OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(USVTUNE_PYTHON_INSTALL_DIR ${usvtune_sitearch} CACHE STRING
      "Where `cmake --install` puts the usvtune Python module (relative: to the prefix)")
endif()
install(TARGETS usvtune_python LIBRARY DESTINATION ${USVTUNE_PYTHON_INSTALL_DIR})
install(FILES usvtune.pyi DESTINATION ${USVTUNE_PYTHON_INSTALL_DIR})
