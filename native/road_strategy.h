/*
 * road_strategy.h — when braking may regenerate (road model): the regeneration strategy.
 *
 * The rider's brake demand F_b (road_rider.h: to a stop sign, or to the speed limit) is split
 * as before, regeneration first and friction the rest, but regeneration takes part only where
 * the strategy's gate g > 0:
 *   regen_when 0  always          g = 1                          (the model as before: default)
 *              1  above a speed   g = v − v_min                   m/s
 *              2  on descents     g = −θ − atan(G_min/100)        rad, θ the road angle (< 0 downhill)
 *              3  stop signs      g = +1 braking for a sign, −1 otherwise
 *              4  speed limit     g = −1 braking for a sign, +1 otherwise (holding v_lim downhill)
 *              5  host gate       g = +1 while regen_gate_on, −1 otherwise (the keypad; custom rules)
 * and the generator (motor) current it may ask for is min(I_req, I_cap) when I_cap > 0.
 * g is continuous in the state within a riding mode, so road.c locates its zero as a drive kink
 * (K_RGATE): no step straddles the moment regeneration switches on or off.
 * The vehicle's motion does not depend on the gate (friction takes what regeneration does not,
 * up to brake_force_max_n); the battery current, charge and the ledger do.
 */
#ifndef EBIKE_ROAD_STRATEGY_H
#define EBIKE_ROAD_STRATEGY_H

enum { RS_ALWAYS = 0, RS_ABOVE_SPEED = 1, RS_DESCENT = 2, RS_STOPS = 3, RS_SPEED_LIMIT = 4, RS_GATE = 5 };

typedef struct {
  int when;
  double v_min;     /* m/s */
  double theta_min; /* rad, > 0: the descent must be steeper than this */
  int gate;
  double i_cap; /* A, 0: none */
} rs_params;

void rs_derive(rs_params *p, const double *s);

/* The gate's switching function: regeneration may take the brake where it is > 0. */
static inline double rs_gate(const rs_params *p, int braking_for_stop, double v, double theta) {
  switch (p->when) {
  case RS_ABOVE_SPEED: return v - p->v_min;
  case RS_DESCENT: return -theta - p->theta_min;
  case RS_STOPS: return braking_for_stop ? 1.0 : -1.0;
  case RS_SPEED_LIMIT: return braking_for_stop ? -1.0 : 1.0;
  case RS_GATE: return p->gate ? 1.0 : -1.0;
  default: return 1.0;
  }
}

/* The generator current regeneration may ask for. */
static inline double rs_current(const rs_params *p, double i_req) {
  return p->i_cap > 0.0 && i_req > p->i_cap ? p->i_cap : i_req;
}

#endif
