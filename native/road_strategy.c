/*
 * road_strategy.c — the regeneration strategy's constants (equations in road_strategy.h).
 * Defaults (plant.h): regen_when = 0 regenerates whenever braking, as the model did before
 * strategies existed, so every earlier result and the calibration stand.
 */
#include "road_strategy.h"
#include "plant.h"

#include <math.h>

void rs_derive(rs_params *p, const double *s) {
  p->when = (int)s[PLANT_S_REGEN_WHEN];
  p->v_min = s[PLANT_S_REGEN_ABOVE_SPEED];
  p->theta_min = atan(s[PLANT_S_REGEN_DESCENT_GRADE] / 100.0);
  p->gate = s[PLANT_S_REGEN_GATE] != 0.0;
  p->i_cap = s[PLANT_S_REGEN_CURRENT_MAX];
}
