/*
 * road_motor.c — motor constants and the efficiency map point (equations in road_motor.h).
 * Defaults (plant.h): Ke from the §4.3.2 no-load point, (51 V − 0.85 A·R)/39.06 rad/s;
 * T0 + Kv·ω split the rest of that point's loss; R20, R_th, C_th are assumptions.
 */
#include "road_motor.h"
#include "plant.h"

void rm_derive(rm_params *p, const double *s) {
  p->ke = s[PLANT_S_MOTOR_KE];
  p->r20 = s[PLANT_S_MOTOR_R];
  p->alpha_t = s[PLANT_S_MOTOR_TEMP_COEF];
  p->t0 = s[PLANT_S_MOTOR_T0];
  p->kv = s[PLANT_S_MOTOR_KV];
  p->rth_inv = 1.0 / s[PLANT_S_MOTOR_RTH];
  p->cth_inv = 1.0 / s[PLANT_S_MOTOR_CTH];
  p->t_air = s[PLANT_S_AIR_TEMP];
}

void rm_point(const rm_params *p, double t_w, double omega, double current_a, double *out) {
  const double rw = rm_resistance(p, t_w);
  const int motion = omega > 0.0 ? 1 : omega < 0.0 ? -1 : 0;
  const double torque = p->ke * current_a - rm_loss_torque(p, omega, motion);
  const double p_mech = torque * omega;
  const double p_elec = (p->ke * omega + rw * current_a) * current_a;
  double eff = 0.0;
  if (p_elec > 0.0 && p_mech > 0.0) eff = p_mech / p_elec;         /* motoring */
  else if (p_elec < 0.0 && p_mech < 0.0) eff = p_elec / p_mech;    /* generating */
  out[0] = torque;
  out[1] = p_mech;
  out[2] = p_elec;
  out[3] = eff > 1.0 ? 1.0 : eff;
}
