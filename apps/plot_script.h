// The figures of `bench`, `verify` and `analyze`: a Python script installed
// beside the executable (share/usvtune/, the build tree has the same layout),
// run on the output directory by the first python3 that imports matplotlib.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace usvtune::cli {

// Runs argv (no shell) and returns its exit status, or -1 when it could not
// be started; `silent` sends its stdout and stderr to /dev/null. A stop
// request (StopSignals) terminates the child and returns -1 at once, so
// that an interrupted command does not wait for the figures.
int RunProcess(const std::vector<std::string>& argv, bool silent);

// $`env_var` when set, else `file_name` in share/usvtune/ relative to the
// running executable.
std::string PlotScriptPath(const char* env_var, const char* file_name);

// Draws the figures of `dir` with `script` (given --quiet: it would list
// them under the staging directory's name, which is gone once the run is
// swapped in). 0 when drawn, or when plotting is unavailable (no script, no
// matplotlib: said once on stderr, prefixed by `command`, e.g. "usvtune
// bench"); 1 when the script failed or a stop interrupted it.
int RunPlotScript(const char* command, const std::string& script, const std::filesystem::path& dir);

}  // namespace usvtune::cli
