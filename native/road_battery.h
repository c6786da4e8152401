/*
 * road_battery.h — equivalent-circuit battery pack (road model).
 *
 * Per cell: OCV(soc) (piecewise linear, a table per chemistry), series R0, one RC pair
 * (R1, τ = R1·C1). Pack of n_s cells in series × n_p strings in parallel:
 *   R0_pack = n_s·R0/n_p,  R1_pack = n_s·R1/n_p,  C1_pack = τ/R1_pack,  OCV_pack = n_s·OCV
 *   V_bus   = OCV_pack(soc) − v_rc − R0_pack·I_b          terminal voltage, V (I_b > 0 discharging)
 *   v̇_rc   = (R1_pack·I_b − v_rc)/τ                       V/s
 *   soċ    = −I_eff/Q,  Q = capacity_ah·3600·n_p           1/s
 *   I_eff  = I_b·max(1, I_b/(n_p·I_rated))^(k−1) discharging (Peukert, I_rated = capacity/rated_hours;
 *            below the rated current the rated capacity holds), I_b charging (coulombic efficiency 1)
 * End-of-discharge knee (Shepherd's polarization resistance, as in Tremblay & Dessaint 2009's generic
 * battery model): the series resistance is R = R0_pack + K_pack/max(soc, RB_SOC_FLOOR) discharging and
 * R0_pack + K_pack/(1.1 − min(soc, 1)) charging (Tremblay's charge form, rising near full), with
 * K_pack = n_s·K/n_p; it replaces R0_pack above. The direction is known before the current (the controller
 * motoring, or the chain or controller charging), so each closed-form current uses one R; at I_b = 0 both give
 * V_bus = OCV − v_rc, so V_bus stays continuous. K = 0 gives R0 alone.
 * Chemical power OCV·I_b = V_bus·I_b + R·I_b² + v_rc·I_b, and v_rc·I_b = v_rc²/R1 + d(½C1·v_rc²)/dt.
 */
#ifndef EBIKE_ROAD_BATTERY_H
#define EBIKE_ROAD_BATTERY_H

#include "detmath.h"

#define RB_TABLE_N 11 /* OCV points at soc = 0, 0.1, …, 1 */
#define RB_SOC_FLOOR 0.01 /* the polarization resistance K/soc stops rising below 1 % charge */
#define RB_PK_E 24        /* rb_peukert's table covers I/I_rated < 2^24 (beyond it, det_exp and det_log) */
#define RB_PK_TERMS 8     /* (1 + r)^(k−1) to r^8, |r| < 1/128: the first omitted term < 1e-19 */

typedef struct {
  double ocv[RB_TABLE_N];    /* pack OCV, V */
  double e_cum[RB_TABLE_N];  /* ∫0^soc OCV·Q dsoc at each point, J */
  double r0, r1, tau, inv_tau, c1; /* Ω, Ω, s, 1/s, F (c1 = 0 when r1 = 0: no RC pair) */
  double kpol;               /* pack polarization resistance at full charge K_pack, Ω */
  double q_c, inv_q, i_rated_pack, peukert_m1; /* C, 1/C, A, k − 1 */
  double v_charge_max;       /* the chemistry's charge voltage limit for the pack, V */
  /* rb_peukert's tables for this k: (2^e)^(k−1), c_j^(k−1) (c_j det_log's table points) and the
   * binomial coefficients C(k − 1, n) of (1 + r)^(k−1). */
  double pk_pow2[RB_PK_E], pk_c[64], pk_binom[RB_PK_TERMS + 1];
} rb_params;

void rb_derive(rb_params *p, const double *set);

static inline double rb_ocv(const rb_params *p, double soc) {
  double u = soc * (RB_TABLE_N - 1);
  if (!(u > 0.0)) return p->ocv[0];
  if (u >= RB_TABLE_N - 1) return p->ocv[RB_TABLE_N - 1];
  const int k = (int)u;
  return p->ocv[k] + (u - k) * (p->ocv[k + 1] - p->ocv[k]);
}

/* Series resistance discharging (R0 + K/soc, floored) and charging (R0 + K/(1.1 − soc)), Ω. */
static inline double rb_r_discharge(const rb_params *p, double soc) {
  if (p->kpol == 0.0) return p->r0;
  return p->r0 + p->kpol / (soc > RB_SOC_FLOOR ? soc : RB_SOC_FLOOR);
}
static inline double rb_r_charge(const rb_params *p, double soc) {
  if (p->kpol == 0.0) return p->r0;
  return p->r0 + p->kpol / (1.1 - (soc < 1.0 ? soc : 1.0));
}

/* z^(k−1) for z ≥ 1: det_exp((k − 1)·det_log(z))'s value to a few ulp at a third of its work (every
 * evaluation above the rated current pays it). z = 2^e·u, u ∈ [1, 2) split as det_log splits it,
 * u = c_j·(1 + r) with |r| < 1/128, so z^(k−1) = (2^e)^(k−1)·c_j^(k−1)·(1 + r)^(k−1): the first two
 * from tables made once per setting (rb_derive), the last by its binomial series. */
static inline double rb_peukert(const rb_params *p, double z) {
  union { double d; uint64_t u; } b = {.d = z};
  const int e = (int)((b.u >> 52) & 0x7ff) - 1023, j = (int)((b.u >> 46) & 63);
  if (!(z >= 1.0) || e >= RB_PK_E) return det_exp(p->peukert_m1 * det_log(z));
  b.u = (b.u & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
  const double r = b.d * DET_LOG_INVC[j] - 1.0;
  const double *c = p->pk_binom;
  double s = c[RB_PK_TERMS];
  for (int n = RB_PK_TERMS - 1; n >= 1; --n) s = s * r + c[n];
  return p->pk_pow2[e] * p->pk_c[j] * (1.0 + r * s);
}

/* d soc/dt at battery current I_b (A). */
static inline double rb_soc_rate(const rb_params *p, double i_b) {
  if (i_b > p->i_rated_pack && p->peukert_m1 != 0.0) return -i_b * rb_peukert(p, i_b / p->i_rated_pack) * p->inv_q;
  return -i_b * p->inv_q;
}

/* Chemical energy left above soc = 0 at the rated rate, J. */
double rb_energy_left_j(const rb_params *p, double soc);

#endif
