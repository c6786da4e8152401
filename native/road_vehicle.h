/*
 * road_vehicle.h — the bike as a lumped mass on a road (road model, model_variant 2).
 *
 *   m      = bike_mass + rider_mass + cargo                       kg
 *   m_eff  = m + (Jr + Jf)/r²        (the wheels' rotating inertia)  kg
 *   m_eff·v̇ = F_drive − F_drag − F_roll − F_grade − F_bearing − F_iron − F_brake   N
 *   F_drag  = ½·ρ·CdA·v_air·|v_air|,  v_air = v + headwind + w·cos(wind_from − heading(x))  m/s
 *   ρ(h)    = ρ0·exp(−h/H),  ρ0 = p0/(R_d·T)·exp(−g·alt/(R_d·T)),  H = R_d·T/g  (isothermal)
 *             or the fixed air_density_kgm3
 *   F_roll  = crr(x)·m·g·cosθ·sgn(v),   F_grade = m·g·sinθ
 *   F_bearing = (Tfr + Tff)/r·sgn(v)  (the thesis's measured hub and wheel frictions)
 *   friction brake: 0 ≤ F_brake ≤ brake_decel_max·m_eff
 * Drivetrain: the rider's crank power reaches the wheel times drivetrain_efficiency.
 */
#ifndef EBIKE_ROAD_VEHICLE_H
#define EBIKE_ROAD_VEHICLE_H

#include "detmath.h"

typedef struct {
  double m_kg, m_eff_kg, inv_m_eff, g, r, inv_r, mg;
  double half_cda;      /* ½·CdA, m² */
  int auto_rho;
  double rho_fixed, rho0, inv_h_scale; /* kg/m³, kg/m³, 1/m */
  double headwind, wind_speed, wind_from_rad;
  double f_rear_n, f_front_n, f_bear_n; /* Tfr/r, Tff/r, their sum */
  double brake_fmax_n, eta_dt;
} rv_params;

void rv_derive(rv_params *p, const double *set);

static inline double rv_air_density(const rv_params *p, double h_m) {
  if (!p->auto_rho) return p->rho_fixed;
  const double u = -h_m * p->inv_h_scale;
  if (u > 0.05 || u < -0.05) return p->rho0 * det_exp(u);
  /* A ride's few hundred metres: e^u to u^9/9! (the first omitted term < 2e-18). */
  double s = 1.0 / 362880.0;
  s = s * u + 1.0 / 40320.0;
  s = s * u + 1.0 / 5040.0;
  s = s * u + 1.0 / 720.0;
  s = s * u + 1.0 / 120.0;
  s = s * u + 1.0 / 24.0;
  s = s * u + 1.0 / 6.0;
  s = s * u + 0.5;
  s = s * u + 1.0;
  s = s * u + 1.0;
  return p->rho0 * s;
}

static inline double rv_drag_n(const rv_params *p, double rho, double v_air) {
  return p->half_cda * rho * v_air * (v_air < 0.0 ? -v_air : v_air);
}

#endif
