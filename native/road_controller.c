/*
 * road_controller.c — the controller's currents (equations in road_controller.h).
 * Defaults (plant.h): limits and efficiency are assumptions for a 48 V hub controller.
 */
#include "road_controller.h"
#include "plant.h"
#include "road_blend.h"

#include <math.h>

void rc_derive(rc_params *p, const double *s) {
  p->iph_max = s[PLANT_S_CTRL_PHASE_MAX];
  p->ib_max = s[PLANT_S_CTRL_BATT_MAX];
  p->eta = s[PLANT_S_CTRL_EFF];
  p->inv_eta = 1.0 / p->eta;
  p->ireg_max = s[PLANT_S_CTRL_REGEN_MAX];
  p->w_ph = RC_PHASE_BLEND * p->iph_max;
  p->w_ib = RC_BATT_BLEND * p->ib_max;
}

double rc_duty_current(const rc_params *p, double d, double ve, double e, double rw, double r0) {
  return (d * ve - e) / (rw + d * d * r0 * p->inv_eta);
}

/* From a motor current the limits allow: terminal voltage and power, the battery current of
 * η·V_bus·I_b = P_m in closed form. */
static double motoring_ib(const rc_params *p, double ve, double e, double rw, double r0, double im, rc_out *o) {
  const double vm = e + rw * im;
  const double pm = vm * im;
  double disc = ve * ve - 4.0 * r0 * pm * p->inv_eta;
  if (disc < 0.0) disc = 0.0;
  o->i_m = im;
  o->v_m = vm;
  return 2.0 * pm * p->inv_eta / (ve + sqrt(disc));
}

static void motoring_off(double ve, double e, rc_out *o) {
  o->i_m = 0.0;
  o->i_b = 0.0;
  o->v_m = e;
  o->v_bus = ve;
}

void rc_motoring(const rc_params *p, double ve, double e, double rw, double r0, double i_cmd, rc_out *o) {
  rc_motoring_nat(p, ve, e, rw, r0, i_cmd, rc_duty_current(p, 1.0, ve, e, rw, r0), o);
}

void rc_motoring_nat(const rc_params *p, double ve, double e, double rw, double r0, double i_cmd, double inat,
                     rc_out *o) {
  o->sw_cmd = i_cmd - inat;
  double im = i_cmd < inat ? i_cmd : inat;
  o->sw_pos = im;
  o->sw_ph = im - p->iph_max;
  o->limited = o->sw_ph > -p->w_ph;
  im = bl_min(im, p->iph_max, p->w_ph);
  o->sw_ib = -1.0;
  if (!(im > 0.0)) {
    motoring_off(ve, e, o);
    return;
  }
  const double ib_raw = motoring_ib(p, ve, e, rw, r0, im, o);
  o->sw_ib = ib_raw - p->ib_max;
  const double ib = bl_min(ib_raw, p->ib_max, p->w_ib);
  if (ib < ib_raw) {
    /* Battery-limited (or in the limit's blend): the motor gets what that battery current delivers. */
    o->limited = 1;
    const double vbus = ve - r0 * ib;
    double pm = p->eta * vbus * ib;
    if (pm < 0.0) pm = 0.0;
    im = 2.0 * pm / (e + sqrt(e * e + 4.0 * rw * pm));
    o->i_m = im;
    o->v_m = e + rw * im;
  }
  o->i_b = ib;
  o->v_bus = ve - r0 * ib;
}

void rc_motoring_at(const rc_params *p, double ve, double e, double rw, double r0, double i_m, rc_out *o) {
  o->limited = 0;
  o->sw_cmd = o->sw_pos = o->sw_ph = o->sw_ib = -1.0;
  if (!(i_m > 0.0)) {
    motoring_off(ve, e, o);
    return;
  }
  o->i_b = motoring_ib(p, ve, e, rw, r0, i_m, o);
  o->v_bus = ve - r0 * o->i_b;
}

void rc_regen(const rc_params *p, double ve, double e, double rw, double r0, double v_charge_max, double i_req,
              rc_out *o) {
  o->limited = 0;
  o->v_bus = ve;
  o->i_m = 0.0;
  o->i_b = 0.0;
  o->v_m = e;
  if (!(e > 0.0) || !(i_req > 0.0)) return;
  double ig = i_req;
  const double i_peak = e / (2.0 * rw);
  if (ig > i_peak) ig = i_peak;
  if (ig > p->iph_max) {
    ig = p->iph_max;
    o->limited = 1;
  }
  double pb = p->eta * (e - rw * ig) * ig;
  double ich = 2.0 * pb / (ve + sqrt(ve * ve + 4.0 * r0 * pb));
  double ilim = p->ireg_max;
  if (r0 > 0.0) {
    double taper = (v_charge_max - ve) / r0;
    if (taper < ilim) ilim = taper;
  } else if (ve >= v_charge_max) {
    ilim = 0.0;
  }
  if (ilim < 0.0) ilim = 0.0;
  if (ich > ilim) {
    ich = ilim;
    o->limited = 1;
    pb = (ve + r0 * ich) * ich;
    double disc = e * e - 4.0 * rw * pb * p->inv_eta;
    if (disc < 0.0) disc = 0.0;
    ig = 2.0 * pb * p->inv_eta / (e + sqrt(disc));
  }
  o->i_m = ig;
  o->i_b = -ich;
  o->v_m = e - rw * ig;
  o->v_bus = ve + r0 * ich;
}
