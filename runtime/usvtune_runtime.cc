// The C API over AdrcController<double>: conversion of the C struct, and
// nothing that can throw across the boundary (nothrow new, no library call
// that throws).
#include "runtime/usvtune_runtime.h"

#include <new>

#include "runtime/adrc_controller.h"

namespace {

using usvtune::runtime::AdrcController;
using usvtune::runtime::AdrcParams;
using usvtune::runtime::InputMapping;
using usvtune::runtime::ObserverForm;

static_assert(USVTUNE_RT_MAX_STATES == usvtune::runtime::kMaxStates,
              "the C API and the runtime must agree on the largest observer");

// Out-of-range enums become values ValidateParams rejects.
AdrcParams<double> FromC(const usvtune_rt_params& c) {
  AdrcParams<double> p;
  p.Ts = c.Ts;
  p.mapping = c.mapping == USVTUNE_RT_MAPPING_ROTATED    ? InputMapping::kRotated
              : c.mapping == USVTUNE_RT_MAPPING_DIAGONAL ? InputMapping::kDiagonal
                                                         : static_cast<InputMapping>(-1);
  for (int i = 0; i < 3; ++i) {
    const usvtune_rt_channel& a = c.channel[i];
    usvtune::runtime::ChannelParams<double>& b = p.channel[i];
    b.observer.form = a.form == USVTUNE_RT_FORM_CURRENT      ? ObserverForm::kCurrent
                      : a.form == USVTUNE_RT_FORM_PREDICTIVE ? ObserverForm::kPredictive
                                                             : static_cast<ObserverForm>(-1);
    b.observer.n = a.n;
    for (int r = 0; r < USVTUNE_RT_MAX_STATES; ++r) {
      b.observer.Bd[r] = a.Bd[r];
      b.observer.L[r] = a.L[r];
      for (int s = 0; s < USVTUNE_RT_MAX_STATES; ++s) b.observer.Ad[r][s] = a.Ad[r][s];
    }
    b.observer.output_index = a.output_index;
    b.observer.p_index = a.p_index;
    b.observer.v_index = a.v_index;
    b.observer.f_index = a.f_index;
    b.observer.integral = a.integral != 0;
    b.kp = a.kp;
    b.kd = a.kd;
    b.b0 = a.b0;
    b.feedforward = a.feedforward != 0;
    b.mass = a.mass;
    b.saturate = a.saturate != 0;
    b.tau_max = a.tau_max;
    b.rate_limit = a.rate_limit != 0;
    b.tau_rate_max = a.tau_rate_max;
  }
  return p;
}

}  // namespace

struct usvtune_rt {
  explicit usvtune_rt(const AdrcParams<double>& p) : controller(p) {}
  AdrcController<double> controller;
};

extern "C" {

const char* usvtune_rt_validate(const usvtune_rt_params* params) {
  if (!params) return "params: NULL";
  // A C caller may leave any value in the enums and flags.
  for (int i = 0; i < 3; ++i) {
    const usvtune_rt_channel& a = params->channel[i];
    if (a.form != USVTUNE_RT_FORM_CURRENT && a.form != USVTUNE_RT_FORM_PREDICTIVE)
      return "channel[].form: must be USVTUNE_RT_FORM_CURRENT or USVTUNE_RT_FORM_PREDICTIVE";
  }
  if (params->mapping != USVTUNE_RT_MAPPING_ROTATED &&
      params->mapping != USVTUNE_RT_MAPPING_DIAGONAL)
    return "mapping: must be USVTUNE_RT_MAPPING_ROTATED or USVTUNE_RT_MAPPING_DIAGONAL";
  return usvtune::runtime::ValidateParams(FromC(*params));
}

int usvtune_rt_create(const usvtune_rt_params* params, usvtune_rt** out) {
  if (!params || !out) return USVTUNE_RT_NULL_ARGUMENT;
  *out = nullptr;
  if (usvtune_rt_validate(params)) return USVTUNE_RT_INVALID_PARAMS;
  usvtune_rt* c = new (std::nothrow) usvtune_rt(FromC(*params));
  if (!c) return USVTUNE_RT_OUT_OF_MEMORY;
  *out = c;
  return USVTUNE_RT_OK;
}

void usvtune_rt_destroy(usvtune_rt* controller) { delete controller; }

int usvtune_rt_reset(usvtune_rt* controller) {
  if (!controller) return USVTUNE_RT_NULL_ARGUMENT;
  controller->controller.Reset();
  return USVTUNE_RT_OK;
}

int usvtune_rt_step(usvtune_rt* controller, const double y[3], const double r[3],
                    const double rd[3], const double rdd[3], double tau[3]) {
  if (!controller || !y || !r || !rd || !rdd || !tau) return USVTUNE_RT_NULL_ARGUMENT;
  controller->controller.Step(y, r, rd, rdd, tau);
  return USVTUNE_RT_OK;
}

int usvtune_rt_estimates(const usvtune_rt* controller, double p_hat[3], double v_hat[3],
                         double f_hat[3], double u_applied[3]) {
  if (!controller) return USVTUNE_RT_NULL_ARGUMENT;
  const AdrcController<double>& c = controller->controller;
  for (int i = 0; i < 3; ++i) {
    if (p_hat) p_hat[i] = c.position(i);
    if (v_hat) v_hat[i] = c.velocity(i);
    if (f_hat) f_hat[i] = c.disturbance(i);
    if (u_applied) u_applied[i] = c.applied_virtual_input(i);
  }
  return USVTUNE_RT_OK;
}

}  // extern "C"
