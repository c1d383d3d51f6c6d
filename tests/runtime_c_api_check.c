/* A C99 program against the runtime's C API (runtime/usvtune_runtime.h), run
 * by tests/runtime_c_api_test.cc. It reads a case file the C++ test wrote
 * (whitespace-separated numbers, %.17g, so that doubles round-trip):
 *   Ts mapping, then per channel: form n integral output_index p_index v_index
 *   f_index kp kd b0 feedforward mass saturate tau_max rate_limit
 *   tau_rate_max, A_d (n × n row-major), B_d (n), L (n);
 *   K, then K rows: y[3] r[3] rd[3] rdd[3] tau_expected[3]
 * and steps the controller through the C API, comparing τ to the C++
 * runtime's within tol · (1 + |τ_expected|) (tol from argv[2]).
 * Exit 0 when every τ agrees, 1 on a mismatch, 2 on a bad file or API error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/usvtune_runtime.h"

static int ReadDouble(FILE* f, double* x) { return fscanf(f, "%lf", x) == 1; }
static int ReadInt(FILE* f, int* x) { return fscanf(f, "%d", x) == 1; }

int main(int argc, char** argv) {
  usvtune_rt_params p;
  usvtune_rt* c = NULL;
  FILE* f;
  long k, K, mismatches = 0;
  int i, j, rc;
  double tol, worst = 0.0;
  if (argc != 3) {
    fprintf(stderr, "usage: runtime_c_api_check CASE_FILE TOLERANCE\n");
    return 2;
  }
  tol = atof(argv[2]);
  f = fopen(argv[1], "r");
  if (!f) {
    fprintf(stderr, "%s: cannot open\n", argv[1]);
    return 2;
  }
  memset(&p, 0, sizeof p);
  if (!ReadDouble(f, &p.Ts) || !ReadInt(f, &p.mapping)) goto bad;
  for (i = 0; i < 3; ++i) {
    usvtune_rt_channel* ch = &p.channel[i];
    if (!ReadInt(f, &ch->form) || !ReadInt(f, &ch->n) || !ReadInt(f, &ch->integral) ||
        !ReadInt(f, &ch->output_index) || !ReadInt(f, &ch->p_index) || !ReadInt(f, &ch->v_index) ||
        !ReadInt(f, &ch->f_index) || !ReadDouble(f, &ch->kp) || !ReadDouble(f, &ch->kd) ||
        !ReadDouble(f, &ch->b0) || !ReadInt(f, &ch->feedforward) || !ReadDouble(f, &ch->mass) ||
        !ReadInt(f, &ch->saturate) || !ReadDouble(f, &ch->tau_max) ||
        !ReadInt(f, &ch->rate_limit) || !ReadDouble(f, &ch->tau_rate_max))
      goto bad;
    if (ch->n < 1 || ch->n > USVTUNE_RT_MAX_STATES) goto bad;
    for (j = 0; j < ch->n * ch->n; ++j)
      if (!ReadDouble(f, &ch->Ad[j / ch->n][j % ch->n])) goto bad;
    for (j = 0; j < ch->n; ++j)
      if (!ReadDouble(f, &ch->Bd[j])) goto bad;
    for (j = 0; j < ch->n; ++j)
      if (!ReadDouble(f, &ch->L[j])) goto bad;
  }
  if (fscanf(f, "%ld", &K) != 1 || K < 1) goto bad;
  rc = usvtune_rt_create(&p, &c);
  if (rc != USVTUNE_RT_OK) {
    const char* why = usvtune_rt_validate(&p);
    fprintf(stderr, "usvtune_rt_create: %d (%s)\n", rc, why ? why : "");
    fclose(f);
    return 2;
  }
  for (k = 0; k < K; ++k) {
    double in[12], want[3], tau[3];
    for (j = 0; j < 12; ++j)
      if (!ReadDouble(f, &in[j])) goto bad;
    for (j = 0; j < 3; ++j)
      if (!ReadDouble(f, &want[j])) goto bad;
    if (usvtune_rt_step(c, in, in + 3, in + 6, in + 9, tau) != USVTUNE_RT_OK) goto bad;
    for (j = 0; j < 3; ++j) {
      const double d = fabs(tau[j] - want[j]) / (1.0 + fabs(want[j]));
      if (d > worst) worst = d;
      if (!(d <= tol)) {
        if (mismatches < 5)
          fprintf(stderr, "k = %ld channel %d: tau %.17g vs %.17g\n", k, j, tau[j], want[j]);
        ++mismatches;
      }
    }
  }
  usvtune_rt_destroy(c);
  fclose(f);
  printf("runtime_c_api_check: %ld steps, worst relative difference %.3e, %ld mismatches\n", K,
         worst, mismatches);
  return mismatches == 0 ? 0 : 1;
bad:
  fprintf(stderr, "%s: malformed case file\n", argv[1]);
  usvtune_rt_destroy(c);
  fclose(f);
  return 2;
}
