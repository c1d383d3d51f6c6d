#include "apps/plot_script.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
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

namespace {

// The exit status of the child `pid`, or -1 when it did not exit normally
// or a stop request (StopSignals) terminated it.
int WaitForChild(pid_t pid) {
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

}  // namespace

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
  return WaitForChild(pid);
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

namespace {

bool DeclaresWaitForGo(const std::string& script) {
  std::ifstream in(script, std::ios::binary);
  std::string head(8192, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find(kPlotScriptWaitMarker) != std::string::npos;
}

}  // namespace

EarlyPlotScript::EarlyPlotScript(const char* command, std::string script, fs::path dir)
    : command_(command), script_(std::move(script)), dir_(std::move(dir)) {
  const char* python = "/usr/bin/python3";
  std::error_code ec;
  if (StopSignals::stop_requested() || !fs::is_regular_file(script_, ec) ||
      ::access(python, X_OK) != 0 || !DeclaresWaitForGo(script_))
    return;
  int sockets[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sockets) != 0) return;
  std::cout.flush();
  std::fflush(nullptr);
  const std::string dir_arg = dir_.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(sockets[1], STDIN_FILENO);  // dup2 clears close-on-exec
    const char* argv[] = {python,    script_.c_str(), "--wait-for-go",
                          "--quiet", dir_arg.c_str(), nullptr};
    ::execv(python, const_cast<char* const*>(argv));
    ::_exit(127);
  }
  ::close(sockets[1]);
  if (pid < 0) {
    ::close(sockets[0]);
    return;
  }
  pid_ = pid;
  socket_ = sockets[0];
}

EarlyPlotScript::~EarlyPlotScript() {
  if (pid_ < 0) return;
  ::close(socket_);  // end of file: the script exits without drawing
  ::kill(pid_, SIGTERM);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

int EarlyPlotScript::Finish() {
  if (pid_ < 0) return RunPlotScript(command_, script_, dir_);
  const pid_t pid = pid_;
  pid_ = -1;
  // MSG_NOSIGNAL: a script that has already exited (no matplotlib) must
  // not raise SIGPIPE here; its status says what happened.
  ::send(socket_, "go\n", 3, MSG_NOSIGNAL);
  ::close(socket_);
  const int status = WaitForChild(pid);
  if (StopSignals::stop_requested()) return kExitFailure;
  // No matplotlib in /usr/bin/python3, or no Python: the probing path.
  if (status == kPlotScriptNoMatplotlib || status == 127)
    return RunPlotScript(command_, script_, dir_);
  if (status != 0) {
    std::cerr << command_ << ": error: the plot script " << script_ << " failed (exit status "
              << status << "); figures may be missing\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace usvtune::cli
