#include "apps/plot_script.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <system_error>
#include <thread>

#include "apps/exit_codes.h"
#include "apps/stop_signals.h"

#ifndef USVTUNE_PLOT_SCRIPT_RELATIVE
#define USVTUNE_PLOT_SCRIPT_RELATIVE "../share/usvtune/plot_bench.py"
#endif

namespace usvtune::cli {

namespace fs = std::filesystem;

int RunProcess(const std::vector<std::string>& argv, bool silent) {
  if (StopSignals::stop_requested()) return -1;
  // What is buffered would otherwise be written twice, by the child too.
  std::cout.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (silent) {
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) {
        ::dup2(null, STDOUT_FILENO);
        ::dup2(null, STDERR_FILENO);
      }
    }
    std::vector<char*> c;
    for (const std::string& a : argv) c.push_back(const_cast<char*>(a.c_str()));
    c.push_back(nullptr);
    ::execvp(c[0], c.data());
    ::_exit(127);
  }
  int status = 0;
  // Polled rather than blocking: a signal that lands just before a
  // blocking waitpid would not interrupt it.
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) return -1;
    if (StopSignals::stop_requested()) {
      ::kill(pid, SIGTERM);
      for (int i = 0; i < 200 && ::waitpid(pid, &status, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (::waitpid(pid, &status, WNOHANG) == 0) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
      }
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string PlotScriptPath(const char* env_var, const char* file_name) {
  if (const char* env = std::getenv(env_var); env && *env) return env;
  const fs::path relative = fs::path(USVTUNE_PLOT_SCRIPT_RELATIVE).parent_path() / file_name;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return relative.string();
  return (exe.parent_path() / relative).lexically_normal().string();
}

namespace {

// /usr/bin/python3 if it imports matplotlib, else python3 on PATH if it does.
std::optional<std::string> FindPlottingPython() {
  for (const std::string python : {"/usr/bin/python3", "python3"}) {
    if (python.front() == '/' && ::access(python.c_str(), X_OK) != 0) continue;
    if (RunProcess({python, "-c", "import matplotlib"}, true) == 0) return python;
  }
  return std::nullopt;
}

}  // namespace

int RunPlotScript(const char* command, const std::string& script, const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) {
    std::cerr << command << ": plotting unavailable: no plot script at " << script
              << "; figures skipped, everything else is written\n";
    return kExitOk;
  }
  const std::optional<std::string> python = FindPlottingPython();
  if (!python) {
    std::cerr << command
              << ": plotting unavailable: no python3 that can import matplotlib "
                 "(Debian: python3-matplotlib); figures skipped, everything else is written\n";
    return kExitOk;
  }
  const int status = RunProcess({*python, script, "--quiet", dir.string()}, false);
  if (StopSignals::stop_requested()) return kExitFailure;
  if (status != 0) {
    std::cerr << command << ": error: the plot script " << script << " failed (exit status "
              << status << "); figures may be missing\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace usvtune::cli
