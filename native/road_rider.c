/*
 * road_rider.c — rider constants (equations in road_rider.h). Defaults (plant.h): crank
 * torque 60 N·m at rest falling to 0 at 130 rpm and the 60–90 rpm band are typical of
 * recreational riders (assumptions); the chosen effort is the user's.
 */
#include "road_rider.h"
#include "plant.h"

void rr_derive(rr_params *p, const double *s) {
  const double rpm = 6.283185307179586 / 60.0;
  p->tau_max = s[PLANT_S_RIDER_TORQUE_MAX];
  p->inv_w_cmax = 1.0 / (s[PLANT_S_RIDER_CADENCE_MAX] * rpm);
  p->power_w = s[PLANT_S_RIDER_POWER];
  p->g_set = s[PLANT_S_GEAR];
  p->shifts = s[PLANT_S_SHIFT_ON] != 0.0;
  p->inv_w_lo = 1.0 / (s[PLANT_S_CADENCE_LO] * rpm);
  p->inv_w_hi = 1.0 / (s[PLANT_S_CADENCE_HI] * rpm);
  p->eta_dt = s[PLANT_S_DRIVETRAIN_EFF];
  p->inv_r = 1.0 / s[PLANT_S_RADIUS];
  p->v_target = s[PLANT_S_TARGET_SPEED];
  p->v_limit = s[PLANT_S_SPEED_LIMIT];
  p->a_stop = s[PLANT_S_STOP_DECEL];
  p->dwell_s = s[PLANT_S_STOP_DWELL];
  p->v_walk = s[PLANT_S_WALK_SPEED];
  p->walk_on = s[PLANT_S_WALK_ON] != 0.0;
  p->rollback = s[PLANT_S_ROLLBACK] != 0.0;
}
