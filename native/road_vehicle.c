/*
 * road_vehicle.c — constants of the vehicle element (equations in road_vehicle.h).
 * Air: dry-air gas constant R_d = 287.05 J/(kg·K), sea-level pressure p0 = 101325 Pa
 * (ISA); the column is taken isothermal at air_temp_c, which over a ride's few hundred
 * metres of climbing differs from the ISA lapse rate by < 0.1 % in ρ.
 */
#include "road_vehicle.h"
#include "plant.h"

void rv_derive(rv_params *p, const double *s) {
  const double r = s[PLANT_S_RADIUS];
  p->m_kg = s[PLANT_S_BIKE_MASS] + s[PLANT_S_RIDER_MASS] + s[PLANT_S_CARGO_MASS];
  p->m_eff_kg = p->m_kg + (s[PLANT_S_JR] + s[PLANT_S_JF]) / (r * r);
  p->inv_m_eff = 1.0 / p->m_eff_kg;
  p->g = s[PLANT_S_GRAVITY];
  p->r = r;
  p->inv_r = 1.0 / r;
  p->mg = p->m_kg * p->g;
  p->half_cda = 0.5 * s[PLANT_S_CDA];
  p->auto_rho = s[PLANT_S_AIR_DENSITY_AUTO] != 0.0;
  p->rho_fixed = s[PLANT_S_AIR_DENSITY];
  const double rd = 287.05, p0 = 101325.0, t_k = s[PLANT_S_AIR_TEMP] + 273.15;
  const double h_scale = rd * t_k / p->g;
  p->inv_h_scale = 1.0 / h_scale;
  p->rho0 = p0 / (rd * t_k) * det_exp(-s[PLANT_S_ALTITUDE] / h_scale);
  p->headwind = s[PLANT_S_HEADWIND];
  p->wind_speed = s[PLANT_S_WIND_SPEED];
  p->wind_from_rad = s[PLANT_S_WIND_FROM] * (3.141592653589793 / 180.0);
  p->f_rear_n = s[PLANT_S_TFR] / r;
  p->f_front_n = s[PLANT_S_TFF] / r;
  p->f_bear_n = p->f_rear_n + p->f_front_n;
  p->brake_fmax_n = s[PLANT_S_BRAKE_DECEL_MAX] * p->m_eff_kg;
  p->eta_dt = s[PLANT_S_DRIVETRAIN_EFF];
}
