#include "apps/stop_signals.h"

#include <unistd.h>

#include "io/atomic_file.h"

namespace usvtune::cli {
namespace {

constexpr int kSignals[4] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

// Lock-free, so that the handler may touch them (signal-safety(7)).
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_graceful{false};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void OnStopSignal(int sig) {
  // The number before the flag: whoever sees stop_requested() then reads
  // the right exit_code(), even when the handler runs on another thread.
  int none = 0;
  const bool first = g_signal.compare_exchange_strong(none, sig);
  if (first) g_stop.store(true);
  if (first && g_graceful.load()) return;
  RemoveLiveTemporaries();
  ::_exit(128 + g_signal.load());
}

}  // namespace

StopSignals::StopSignals(Mode mode) {
  g_stop.store(false);
  g_signal.store(0);
  g_graceful.store(mode == Mode::kGraceful);
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < 4; ++i) sigaction(kSignals[i], &sa, &old_[i]);
}

StopSignals::~StopSignals() {
  for (int i = 0; i < 4; ++i) sigaction(kSignals[i], &old_[i], nullptr);
}

const std::atomic<bool>& StopSignals::stop_flag() { return g_stop; }

int StopSignals::signal_number() { return g_signal.load(); }

const char* StopSignals::name_of(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    case SIGQUIT:
      return "SIGQUIT";
    default:
      return "a signal";
  }
}

}  // namespace usvtune::cli
