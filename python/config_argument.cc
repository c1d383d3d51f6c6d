#include "python/config_argument.h"

#include <pybind11/stl.h>

#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/json_path.h"

namespace usvtune::python {

ConfigArgument ReadConfigArgument(py::handle config) {
  ConfigArgument a;
  a.base_dir = std::filesystem::current_path();
  const py::module_ json = py::module_::import("json");
  if (py::isinstance<py::dict>(config)) {
    a.text = py::cast<std::string>(json.attr("dumps")(config));
    a.source = "<dict>";
    return a;
  }
  const bool path_like = py::hasattr(config, "__fspath__");
  if (!path_like && !py::isinstance<py::str>(config))
    throw py::type_error("config must be a path, a JSON string or a dict, not " +
                         py::cast<std::string>(py::str(config.get_type().attr("__name__"))));
  const std::string s = py::cast<std::string>(py::module_::import("os").attr("fspath")(config));
  // A str naming an existing file is that file; any other str is JSON text
  // (a missing file then fails as JSON, which the message says).
  std::error_code ec;
  if (path_like || std::filesystem::is_regular_file(s, ec)) {
    a.path = s;
    return a;
  }
  a.text = s;
  a.source = "<string>";
  return a;
}

std::vector<std::string> ReadSetArgument(py::handle set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::str>(set)) return {py::cast<std::string>(set)};
  if (py::isinstance<py::dict>(set)) {
    const py::module_ json = py::module_::import("json");
    for (auto [key, value] : py::cast<py::dict>(set))
      out.push_back(py::cast<std::string>(key) + "=" +
                    py::cast<std::string>(json.attr("dumps")(value)));
    return out;
  }
  return py::cast<std::vector<std::string>>(set);
}

LoadedConfig LoadScenarioArgument(py::handle config, py::handle set) {
  return LoadConfigArgument(
      config, set, [](const std::string& p, const auto& s) { return LoadConfigFile(p, s); },
      [](const std::string& t, const std::string& src, const auto& dir, const auto& s) {
        return LoadConfigText(t, src, dir, s);
      });
}

py::object ToPython(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}
py::object ToPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

void RaiseWithAttribute(const py::object& type, const std::string& message, const char* attribute,
                        const py::object& value) {
  py::object e = type(message);
  e.attr(attribute) = value;
  PyErr_SetObject(type.ptr(), e.ptr());
  throw py::error_already_set();
}

void RegisterErrors(py::module_& m) {
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  config_error.doc() =
      "A bad config, --set value or input file: the message names the file, the JSON path "
      "and what was expected (with a did-you-mean), as the CLI's error does.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    } catch (const CsvError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    } catch (const OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
}

}  // namespace usvtune::python
