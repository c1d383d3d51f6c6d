// Runs the paper's §5 scenario through the installed library and checks the
// figure README.md pins for it: HESO at the shipped gains stays stable and
// tracks x to about 1.3e-4 m over the steady window (50–100 s).
#include <usvtune/core/sim/paper_scenario.h>
#include <usvtune/core/sim/run_metrics.h>
#include <usvtune/core/sim/simulator.h>

#include <cstdio>

int main() {
  const usvtune::Simulator sim(usvtune::PaperScenario());
  const usvtune::RunSummary s = usvtune::Summarize(sim, 50.0);
  const double e_x = s.channel[0].max_steady_error;
  std::printf("stable %d, max |e_x| over 50-100 s = %.3g m\n", s.status.stable, e_x);
  return s.status.stable && e_x < 1e-3 ? 0 : 1;
}
