// The `config` and `set` arguments every function of the module takes, and
// the translation of the C++ errors into Python's (docs/python.md).
//
// config: a path (str or os.PathLike) of an existing file, else a JSON
// string, or a dict. A file's relative paths resolve against its folder, as
// for the CLI; those of a string or a dict against the working directory.
// set: None, one "PATH=VALUE" string, a list of them, or a dict
// {PATH: value} whose values are written as JSON (the CLI's --set).
#pragma once

#include <pybind11/pybind11.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/config_reader.h"

namespace usvtune::python {

namespace py = pybind11;

struct ConfigArgument {
  std::optional<std::string> path;  // a file; else `text`
  std::string text;
  std::string source;  // the name in messages: the path, "<string>" or "<dict>"
  std::filesystem::path base_dir;
};

ConfigArgument ReadConfigArgument(py::handle config);
std::vector<std::string> ReadSetArgument(py::handle set);

// Loads with `from_file(path, sets)` or `from_text(text, source, dir, sets)`:
// LoadConfigFile/LoadConfigText, or the tune config's pair.
template <class FromFile, class FromText>
auto LoadConfigArgument(py::handle config, py::handle set, FromFile from_file, FromText from_text) {
  const ConfigArgument a = ReadConfigArgument(config);
  const std::vector<std::string> sets = ReadSetArgument(set);
  if (a.path) return from_file(*a.path, sets);
  return from_text(a.text, a.source, a.base_dir, sets);
}

// A scenario config (io/config_reader.h) from the two arguments.
LoadedConfig LoadScenarioArgument(py::handle config, py::handle set);

// The same JSON as a Python object (json.loads of its text: the doubles are
// those the CLI writes, read back exactly).
py::object ToPython(const nlohmann::ordered_json& j);
py::object ToPython(const nlohmann::json& j);

// usvtune.ConfigError (a ValueError) for ConfigError and CsvError, and
// OSError for OutputError: the message is the C++ one, which names the
// file, the JSON path and a did-you-mean.
void RegisterErrors(py::module_& m);

// Raises `type(message)` with e.<attribute> = value (TuneInterrupted's
// .result, IdentificationFailed's .table).
[[noreturn]] void RaiseWithAttribute(const py::object& type, const std::string& message,
                                     const char* attribute, const py::object& value);

}  // namespace usvtune::python
