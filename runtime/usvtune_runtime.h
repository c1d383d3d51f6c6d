/* The embeddable ADRC behind a C interface (docs/runtime.md, "C API"), for
 * firmware in C and for other languages' foreign-function interfaces.
 * C99 and C++; the controller is runtime/adrc_controller.h in double.
 *
 *   usvtune_rt_params p = {...};              designed A_d, B_d, L, gains, limits
 *   usvtune_rt *c = NULL;
 *   if (usvtune_rt_create(&p, &c) != USVTUNE_RT_OK) { ...usvtune_rt_validate(&p)... }
 *   every Ts: usvtune_rt_step(c, y, r, rd, rdd, tau);
 *   usvtune_rt_destroy(c);
 *
 * create is the only allocation; no function throws or prints. */
#ifndef USVTUNE_RUNTIME_USVTUNE_RUNTIME_H_
#define USVTUNE_RUNTIME_USVTUNE_RUNTIME_H_

#ifdef __cplusplus
extern "C" {
#endif

#define USVTUNE_RT_MAX_STATES 10 /* = usvtune::runtime::kMaxStates */

/* Return codes. */
#define USVTUNE_RT_OK 0
#define USVTUNE_RT_NULL_ARGUMENT 1  /* a pointer argument was NULL */
#define USVTUNE_RT_INVALID_PARAMS 2 /* usvtune_rt_validate says why */
#define USVTUNE_RT_OUT_OF_MEMORY 3

#define USVTUNE_RT_FORM_CURRENT 0
#define USVTUNE_RT_FORM_PREDICTIVE 1
#define USVTUNE_RT_MAPPING_ROTATED 0
#define USVTUNE_RT_MAPPING_DIAGONAL 1

/* One channel, the fields of docs/runtime.md's parameter table (SPEC §14);
 * ints used as booleans are 0 or 1. */
typedef struct usvtune_rt_channel {
  int form; /* USVTUNE_RT_FORM_* */
  int n;    /* observer states, 1 … USVTUNE_RT_MAX_STATES */
  double Ad[USVTUNE_RT_MAX_STATES][USVTUNE_RT_MAX_STATES]; /* top-left n × n, zero elsewhere */
  double Bd[USVTUNE_RT_MAX_STATES];
  double L[USVTUNE_RT_MAX_STATES];
  int output_index; /* C = e_output_index */
  int p_index, v_index, f_index;
  int integral; /* N-variant: fed y_I = ∫ y dt */
  double kp, kd, b0;
  int feedforward;
  double mass; /* nominal m̂_ii [kg, kg, kg m²] */
  int saturate;
  double tau_max; /* [N, N, N m] */
  int rate_limit;
  double tau_rate_max; /* [N/s, N/s, N m/s] */
} usvtune_rt_channel;

typedef struct usvtune_rt_params {
  usvtune_rt_channel channel[3]; /* x, y, ψ */
  int mapping;                   /* USVTUNE_RT_MAPPING_* */
  double Ts;                     /* controller period [s] */
} usvtune_rt_params;

typedef struct usvtune_rt usvtune_rt; /* opaque */

/* NULL when the parameters can run, else a static message naming the field. */
const char* usvtune_rt_validate(const usvtune_rt_params* params);

/* Allocates and initialises a controller at k = 0; *out stays NULL on failure. */
int usvtune_rt_create(const usvtune_rt_params* params, usvtune_rt** out);
void usvtune_rt_destroy(usvtune_rt* controller); /* NULL is fine */

/* Back to k = 0: the next step initialises the observer from its measurement. */
int usvtune_rt_reset(usvtune_rt* controller);

/* One period: measured pose y [m, m, rad], reference r, ṙ, r̈; writes τ
 * (body frame [N, N, N m]). */
int usvtune_rt_step(usvtune_rt* controller, const double y[3], const double r[3],
                    const double rd[3], const double rdd[3], double tau[3]);

/* The estimates the last step's U used (any pointer may be NULL), and its
 * applied virtual input. */
int usvtune_rt_estimates(const usvtune_rt* controller, double p_hat[3], double v_hat[3],
                         double f_hat[3], double u_applied[3]);

#ifdef __cplusplus
}
#endif

#endif /* USVTUNE_RUNTIME_USVTUNE_RUNTIME_H_ */
