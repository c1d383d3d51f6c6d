// The fixture every CLI test shares: a private temporary directory
// (temp_dir.h) with a work/ subdirectory the binary runs in, stdout and
// stderr captured to files, and helpers to write inputs and list what the
// run left behind.
// Runs go through fork/exec with an argv (no shell), so paths need no
// quoting; RunLine splits a command line on spaces for the simple cases.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "testing/temp_dir.h"

namespace usvtune::testing {

namespace fs = std::filesystem;

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliResult {
  int status = -1;  // exit status, or 1000 + signal number if killed
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
#ifndef USVTUNE_CLI
    GTEST_SKIP() << "the usvtune target is not built";
#else
    scratch_.emplace("usvtune_cli_");
    dir_ = scratch_->path();
    ASSERT_FALSE(dir_.empty()) << "no temporary directory";
    fs::create_directory(dir_ / "work");
#endif
  }
  void TearDown() override { scratch_.reset(); }

  // Starts `usvtune <args>` in work/; stdout and stderr go to files.
  pid_t Spawn(const std::vector<std::string>& args) const {
#ifdef USVTUNE_CLI
    std::vector<std::string> argv = {USVTUNE_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    const std::string out = (dir_ / "stdout").string(), err = (dir_ / "stderr").string();
    const std::string work = (dir_ / "work").string();
    // So that StderrSoFar() never shows the previous run's output.
    std::remove(out.c_str());
    std::remove(err.c_str());
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (::chdir(work.c_str()) != 0) ::_exit(127);
      if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr))
        ::_exit(127);
      std::vector<char*> c;
      for (std::string& a : argv) c.push_back(a.data());
      c.push_back(nullptr);
      ::execv(c[0], c.data());
      ::_exit(127);
    }
    return pid;
#else
    (void)args;
    return -1;
#endif
  }
  CliResult Wait(pid_t pid) const {
    CliResult r;
    if (pid <= 0) return r;
    int st = 0;
    ::waitpid(pid, &st, 0);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 1000 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    r.out = Slurp(dir_ / "stdout");
    r.err = Slurp(dir_ / "stderr");
    return r;
  }
  CliResult Run(const std::vector<std::string>& args) const { return Wait(Spawn(args)); }
  // "simulate --config a.json --quiet": arguments separated by single
  // spaces, none containing a space.
  // `seconds` of the shipped open-loop experiment
  // (configs/experiment_cybership2.json, 20 Hz) as work/<name>: a good
  // identification log.
  void MakeExperimentLog(const std::string& name, int seconds = 30) const {
    const CliResult r = RunLine("simulate --config " + std::string(USVTUNE_SOURCE_DIR) +
                                "/configs/experiment_cybership2.json --quiet --set sim.T=" +
                                std::to_string(seconds) + " --out " + name);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  CliResult RunLine(const std::string& line) const {
    std::vector<std::string> args;
    std::istringstream in(line);
    for (std::string a; in >> a;) args.push_back(a);
    return Run(args);
  }

  fs::path Work(const std::string& name) const { return dir_ / "work" / name; }
  void WriteWork(const std::string& name, const std::string& text) const {
    std::ofstream(Work(name)) << text;
  }
  // Names in work/, sorted.
  std::vector<std::string> WorkFiles() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_ / "work"))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  // The `.name.tmp-PID-N` files of io/atomic_file.h in `dir`, sorted.
  static std::vector<std::string> Temporaries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (n.size() > 1 && n[0] == '.' && n.find(".tmp-") != std::string::npos) names.push_back(n);
    }
    std::sort(names.begin(), names.end());
    return names;
  }
  // Polls `done` every 10 ms until it holds (true) or `timeout_s` passed
  // (false): for a test that must act on an event of a running command
  // (a temporary written to, a progress line), not after a fixed sleep.
  template <typename Predicate>
  static bool WaitUntil(Predicate done, double timeout_s = 60.0) {
    for (int i = 0; i < static_cast<int>(timeout_s * 100); ++i) {
      if (done()) return true;
      ::usleep(10000);
    }
    return done();
  }
  // What the running (or finished) command has written to stderr so far.
  std::string StderrSoFar() const { return Slurp(dir_ / "stderr"); }

  std::optional<TempDir> scratch_;  // set in SetUp, removed in TearDown
  fs::path dir_;                    // scratch_->path()
};

}  // namespace usvtune::testing
