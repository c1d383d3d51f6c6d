// What every subcommand does on SIGINT, SIGTERM, SIGHUP and SIGQUIT: remove
// its temporaries and exit with 128 + the signal number (130 for Ctrl-C,
// 143 for SIGTERM), the shell's convention, so that a stopped run never
// leaves a `.name.tmp-PID-N` file or a half-written output behind.
//
// Two modes:
//  - kExitNow: the handler removes the live AtomicFile temporaries
//    (RemoveLiveTemporaries) and calls _exit at once. For commands with no
//    partial result worth keeping (simulate, identify).
//  - kGraceful: the first signal only sets a flag that the work polls
//    (stop_flag(), e.g. TunerOptions::stop); the command then finishes
//    cleanly (tune writes its best point so far) and returns exit_code().
//    A second signal falls back to kExitNow.
#pragma once

#include <atomic>
#include <csignal>

namespace usvtune::cli {

class StopSignals {
 public:
  enum class Mode { kExitNow, kGraceful };

  // Installs the handlers for the guard's lifetime; restores the old ones.
  explicit StopSignals(Mode mode);
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Set by the first signal in kGraceful mode.
  static const std::atomic<bool>& stop_flag();
  static bool stop_requested() { return stop_flag().load(std::memory_order_relaxed); }
  // The signal received (0 if none) and 128 + it.
  static int signal_number();
  static int exit_code() { return 128 + signal_number(); }
  // "SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT", or "a signal", for messages.
  static const char* signal_name() { return name_of(signal_number()); }
  static const char* name_of(int signal);

 private:
  struct sigaction old_[4] = {};
};

}  // namespace usvtune::cli
