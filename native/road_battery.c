/*
 * road_battery.c — open-circuit curves and pack constants (equations in road_battery.h).
 *
 * Rest voltage per cell against state of charge (soc 0, 0.1, …, 1), typical published curves
 * (assumptions within about ±30 mV a cell):
 *   VRLA (AGM): 1.95 V empty to 2.146 V full, close to linear (manufacturers' rest-voltage
 *     charts, 11.7–12.9 V a 12 V block); full is 51.5 V for the prototype's 24 cells, as the
 *     road tests start.
 *   Li-ion NMC: 3.0–4.2 V, steep at both ends (typical 18650 NMC OCV curves).
 *   LiFePO4: 2.5–3.6 V with its flat 3.25–3.35 V plateau.
 * Charge limits per cell: VRLA 2.40 V (absorption), NMC 4.20 V, LFP 3.65 V.
 */
#include "road_battery.h"
#include "plant.h"

static const double k_ocv_cell[3][RB_TABLE_N] = {
    {1.950, 1.975, 1.995, 2.015, 2.035, 2.055, 2.072, 2.090, 2.108, 2.127, 2.146},
    {3.000, 3.450, 3.550, 3.620, 3.670, 3.730, 3.800, 3.880, 3.960, 4.070, 4.200},
    {2.500, 3.200, 3.250, 3.280, 3.290, 3.300, 3.310, 3.320, 3.330, 3.350, 3.600},
};
static const double k_charge_cell[3] = {2.40, 4.20, 3.65};

void rb_derive(rb_params *p, const double *s) {
  int chem = (int)s[PLANT_S_BATT_CHEM];
  if (chem < 0 || chem > 2) chem = 0;
  const double ns = s[PLANT_S_BATT_SERIES], np = s[PLANT_S_BATT_PARALLEL];
  p->q_c = s[PLANT_S_BATT_CAP] * 3600.0 * np;
  p->inv_q = 1.0 / p->q_c;
  const double du = 1.0 / (RB_TABLE_N - 1);
  for (int k = 0; k < RB_TABLE_N; ++k) {
    p->ocv[k] = ns * k_ocv_cell[chem][k];
    p->e_cum[k] = k == 0 ? 0.0 : p->e_cum[k - 1] + 0.5 * (p->ocv[k - 1] + p->ocv[k]) * du * p->q_c;
  }
  p->r0 = ns * s[PLANT_S_BATT_R0] / np;
  p->r1 = ns * s[PLANT_S_BATT_R1] / np;
  p->kpol = ns * s[PLANT_S_BATT_RPOL] / np;
  p->tau = s[PLANT_S_BATT_TAU];
  p->inv_tau = 1.0 / p->tau;
  p->c1 = p->r1 > 0.0 ? p->tau / p->r1 : 0.0;
  p->i_rated_pack = np * s[PLANT_S_BATT_CAP] / s[PLANT_S_BATT_RATED_H];
  p->peukert_m1 = s[PLANT_S_PEUKERT] - 1.0;
  {
    const double m = p->peukert_m1;
    static const double LN2 = 0.6931471805599453;
    for (int e = 0; e < RB_PK_E; ++e) p->pk_pow2[e] = det_exp(m * (double)e * LN2);
    for (int j = 0; j < 64; ++j) p->pk_c[j] = det_exp(m * (DET_LOG_LOGC[j] + DET_LOG_LOGC_LO[j]));
    p->pk_binom[0] = 1.0;
    for (int n = 1; n <= RB_PK_TERMS; ++n) p->pk_binom[n] = p->pk_binom[n - 1] * (m - (n - 1)) / n;
  }
  p->v_charge_max = ns * k_charge_cell[chem];
}

double rb_energy_left_j(const rb_params *p, double soc) {
  double u = soc * (RB_TABLE_N - 1);
  if (!(u > 0.0)) return 0.0;
  if (u >= RB_TABLE_N - 1) return p->e_cum[RB_TABLE_N - 1];
  const int k = (int)u;
  const double f = u - k, du = 1.0 / (RB_TABLE_N - 1);
  const double v_here = p->ocv[k] + f * (p->ocv[k + 1] - p->ocv[k]);
  return p->e_cum[k] + 0.5 * (p->ocv[k] + v_here) * f * du * p->q_c;
}
