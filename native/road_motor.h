/*
 * road_motor.h — brushless hub motor as a DC machine (road model).
 *
 *   E      = Ke·ω                                  back EMF, V (ω wheel speed, rad/s)
 *   T      = Ke·I_m − T_loss                        shaft torque, N·m (I_m motor current, A)
 *   T_loss = (T0 + Kv·|ω|)·sgn(ω)                   no-load (iron and bearing) loss torque, N·m;
 *                                                   present whether or not current flows (the
 *                                                   magnets turn with the wheel)
 *   R_w    = R20·(1 + α_T·(T_w − 20))               winding resistance, Ω
 *   C_th·Ṫ_w = R_w·I_m² + T_loss·ω − (T_w − T_air)/R_th   winding temperature, °C
 * Both the copper loss and the iron loss heat the one lumped stator node: in a hub motor
 * the windings sit in the stator iron, and a single node is all the data can support.
 */
#ifndef EBIKE_ROAD_MOTOR_H
#define EBIKE_ROAD_MOTOR_H

typedef struct {
  double ke, r20, alpha_t, t0, kv, rth_inv, cth_inv, t_air;
} rm_params;

void rm_derive(rm_params *p, const double *set);

static inline double rm_resistance(const rm_params *p, double t_w) {
  const double f = 1.0 + p->alpha_t * (t_w - 20.0);
  return p->r20 * (f > 0.05 ? f : 0.05); /* copper has no negative resistance, even far off the table */
}

/* Loss torque against the motion at wheel speed ω (N·m, signed like ω). */
static inline double rm_loss_torque(const rm_params *p, double omega, int motion) {
  if (motion == 0) return 0.0;
  const double w = omega < 0.0 ? -omega : omega;
  return (double)motion * (p->t0 + p->kv * w);
}

/* out[0] torque N·m, out[1] mechanical power W, out[2] electrical power W, out[3] efficiency. */
void rm_point(const rm_params *p, double t_w, double omega, double current_a, double *out4);

#endif
