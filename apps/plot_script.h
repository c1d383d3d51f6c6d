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

// The line by which a plot script says it takes --wait-for-go (below).
inline constexpr const char* kPlotScriptWaitMarker = "usvtune-plot-protocol: --wait-for-go";

// A plot script started before its inputs are written, so that the Python
// start and the imports of numpy and matplotlib (about 0.7 s of one core,
// which RunPlotScript spends after the simulations with the other core
// idle) overlap the simulations (issue 12 point 5). Only a script that
// holds kPlotScriptWaitMarker in its first 8 KiB is started early: as
// `/usr/bin/python3 SCRIPT --wait-for-go --quiet DIR`, its standard input a
// socket. It imports, then reads one line: "go" draws DIR; end of file
// (this object destroyed without Finish(): the command failed or was
// stopped) exits without drawing. It exits with kPlotScriptNoMatplotlib,
// without waiting, when that Python cannot import matplotlib. Any other
// script, or that status, is run by RunPlotScript at Finish().
class EarlyPlotScript {
 public:
  EarlyPlotScript(const char* command, std::string script, std::filesystem::path dir);
  ~EarlyPlotScript();  // an unfinished script is told to stop, then reaped
  EarlyPlotScript(const EarlyPlotScript&) = delete;
  EarlyPlotScript& operator=(const EarlyPlotScript&) = delete;

  // DIR is complete: draws it and returns as RunPlotScript does (the same
  // messages and statuses; a stop request terminates the script).
  int Finish();

 private:
  const char* command_;
  std::string script_;
  std::filesystem::path dir_;
  int pid_ = -1;     // the early script, or -1
  int socket_ = -1;  // our end of its standard input
};

// The status of a --wait-for-go script whose Python cannot import matplotlib.
inline constexpr int kPlotScriptNoMatplotlib = 3;

}  // namespace usvtune::cli
