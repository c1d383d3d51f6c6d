/* Firmware's view of `usvtune export --format c-header`: a C99 program that
 * includes the header CMake generated from configs/paper.json at build
 * time, creates the controller through the C API from its static const
 * struct and steps the fixed sequence of export_c_header_test.cc (which
 * steps the same sequence through the JSON export and compares), printing
 * tau and f_hat per step with 17 significant digits (they read back
 * exactly). */
#include <math.h>
#include <stdio.h>

#include "usvtune_paper_controller.h"

#define STEPS 3000

int main(void) {
  usvtune_rt* c = NULL;
  int k;
  if (usvtune_rt_create(&usvtune_controller_params, &c) != USVTUNE_RT_OK) {
    const char* why = usvtune_rt_validate(&usvtune_controller_params);
    fprintf(stderr, "create failed: %s\n", why ? why : "(no reason)");
    return 1;
  }
  for (k = 0; k < STEPS; ++k) {
    /* The sequence: keep in step with FixedSequence() in the C++ test. */
    const double t = k * 0.01;
    const double r[3] = {0.5 * t, 10.0 * sin(0.05 * t), 0.1};
    const double rd[3] = {0.5, 0.5 * cos(0.05 * t), 0.0};
    const double rdd[3] = {0.0, -0.025 * sin(0.05 * t), 0.0};
    const double y[3] = {r[0] + 0.02 * sin(1.3 * t), r[1] + 0.03 * cos(0.7 * t) - 0.5,
                         r[2] + 0.01 * sin(2.1 * t)};
    double tau[3], f_hat[3];
    if (usvtune_rt_step(c, y, r, rd, rdd, tau) != USVTUNE_RT_OK ||
        usvtune_rt_estimates(c, NULL, NULL, f_hat, NULL) != USVTUNE_RT_OK) {
      fprintf(stderr, "step %d failed\n", k);
      usvtune_rt_destroy(c);
      return 1;
    }
    printf("%.17g %.17g %.17g %.17g %.17g %.17g\n", tau[0], tau[1], tau[2], f_hat[0], f_hat[1],
           f_hat[2]);
  }
  usvtune_rt_destroy(c);
  return 0;
}
