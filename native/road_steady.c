/*
 * road_steady.c — performance curves of the road model (equations in road_steady.h): the
 * elements at a speed through road.c's own right-hand side, the RC pair settled by fixed-point
 * iteration, and the steady speed by a scan and bisection.
 */
#include "road_steady.h"

#include "plant.h"
#include "road_battery.h"
#include "road_rider.h"

#include <math.h>

static const char *const steady_names[] = {
#define ROAD_X_NAME(id, name) #name,
    ROAD_STEADY_FIELDS(ROAD_X_NAME)
#undef ROAD_X_NAME
};

const char *road_steady_name(int k) { return (k >= 0 && k < ROAD_NSTEADY) ? steady_names[k] : ""; }

/* The RC pair settled: v_rc = R1·I_b(v_rc). The map contracts by R1·|∂I_b/∂V| (R1 milliohms against
 * a controller and motor of tenths of ohms), so plain iteration reaches the fixed point to the bit
 * in a few steps. For a pack whose R1 is large the map need not contract; then bisection on
 * g(v) = v − R1·I_b(v), which rises with v (I_b falls as the cell voltage behind R1 falls), between
 * the voltages R1·(∓RC_BRACKET_A). */
#define RC_ITERATIONS 30
#define RC_BRACKET_A 1000.0

static void evaluate(road *r, const double *set, double v, int flags, road_point *pt, road_point_state *st) {
  const int hold = flags & ROAD_STEADY_HOLD;
  road_point_state_now(r, st);
  if (flags & ROAD_STEADY_RC_PRESENT) {
    road_eval_point(r, v, hold, st, pt);
    return;
  }
  rb_params bat;
  rb_derive(&bat, set);
  st->v_rc_v = 0.0;
  for (int k = 0; k < RC_ITERATIONS; ++k) {
    road_eval_point(r, v, hold, st, pt);
    const double next = bat.r1 * pt->i_b;
    if (next == st->v_rc_v) return;
    st->v_rc_v = next;
  }
  double lo = -bat.r1 * RC_BRACKET_A, hi = bat.r1 * RC_BRACKET_A;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    st->v_rc_v = mid;
    road_eval_point(r, v, hold, st, pt);
    if (mid - bat.r1 * pt->i_b > 0.0)
      hi = mid;
    else
      lo = mid;
  }
  st->v_rc_v = 0.5 * (lo + hi);
  road_eval_point(r, v, hold, st, pt);
}

static void fill(const road_point *p, const road_point_state *st, road *r, double *o) {
  const double v = p->v;
  const double load = p->f_drag + p->f_roll + p->f_grade + p->f_rear + p->f_front;
  const double thrust = p->f_motor - p->f_iron - p->f_regen - p->f_chain;
  const double drive = thrust + p->f_rider - p->f_brake;
  /* Motor current signed like road.c's bond 14: positive motoring, negative generating. */
  const double i_motor = p->i_in > 0.0 ? -p->i_in : (p->f_regen > 0.0 ? -p->i_m : p->i_m);
  double mp[4];
  road_motor_point(r, p->omega, i_motor, mp);
  const double p_batt = p->v_bus * p->i_b;
  const double p_wheel = thrust * v;
  double sys = 0.0;
  if (p_batt > 0.0 && p_wheel > 0.0) sys = p_wheel / p_batt;
  else if (p_batt < 0.0 && p_wheel < 0.0) sys = p_batt / p_wheel;
  for (int k = 0; k < ROAD_NSTEADY; ++k) o[k] = 0.0;
  o[ROAD_ST_SPEED] = v;
  o[ROAD_ST_ACCEL] = p->accel;
  o[ROAD_ST_LOAD] = load;
  o[ROAD_ST_LOAD_POWER] = load * v;
  o[ROAD_ST_DRAG] = p->f_drag;
  o[ROAD_ST_ROLLING] = p->f_roll;
  o[ROAD_ST_GRADE] = p->f_grade;
  o[ROAD_ST_BEARING] = p->f_rear + p->f_front;
  o[ROAD_ST_MOTOR_THRUST] = thrust;
  o[ROAD_ST_WHEEL_TORQUE] = thrust * p->r_wheel;
  o[ROAD_ST_MOTOR_LOSS] = p->f_iron;
  o[ROAD_ST_RIDER_THRUST] = p->f_rider;
  o[ROAD_ST_BRAKE] = p->f_brake;
  o[ROAD_ST_DRIVE] = drive;
  o[ROAD_ST_DRIVE_POWER] = drive * v;
  o[ROAD_ST_BATT_CURRENT] = p->i_b;
  o[ROAD_ST_BATT_VOLTAGE] = p->v_bus;
  o[ROAD_ST_BATT_POWER] = p_batt;
  o[ROAD_ST_MOTOR_CURRENT] = i_motor;
  o[ROAD_ST_MOTOR_MECH] = mp[1];
  o[ROAD_ST_MOTOR_ELEC] = mp[2];
  o[ROAD_ST_MOTOR_EFF] = mp[3];
  o[ROAD_ST_SYSTEM_EFF] = sys > 1.0 ? 1.0 : sys;
  o[ROAD_ST_DUTY] = p->duty;
  o[ROAD_ST_LIMITED] = p->limited;
  o[ROAD_ST_RIDER_POWER] = p->p_crank;
  o[ROAD_ST_GEAR] = p->gear;
  o[ROAD_ST_PEDAL_RPM] = rr_cadence(p->w_c, p->tau_c) * 60.0 / 6.283185307179586; /* freewheel: road_rider.h */
  o[ROAD_ST_REGEN_POWER] = p->p_regen;
  o[ROAD_ST_COPPER_LOSS] = p->p_cu;
  o[ROAD_ST_CTRL_LOSS] = p->p_ctrl;
  o[ROAD_ST_BATT_LOSS] = p->p_bint;
  o[ROAD_ST_AIR_SPEED] = p->v_air;
  o[ROAD_ST_AIR_DENSITY] = p->rho;
  o[ROAD_ST_GRADE_RAD] = p->theta;
  o[ROAD_ST_SOC] = st->soc;
  o[ROAD_ST_RC_V] = st->v_rc_v;
  o[ROAD_ST_MOTOR_TEMP] = st->t_winding_c;
}

void road_steady_point(road *r, const double *set, double v_mps, int flags, double *out) {
  road_point pt;
  road_point_state st;
  evaluate(r, set, v_mps, flags, &pt, &st);
  fill(&pt, &st, r, out);
}

static double accel_at(road *r, const double *set, double v, int flags) {
  road_point pt;
  road_point_state st;
  evaluate(r, set, v, flags, &pt, &st);
  return pt.accel;
}

int road_steady_speed(road *r, const double *set, double v_max_mps, int flags, double *out) {
  flags &= ~ROAD_STEADY_HOLD; /* holding any speed is steady by construction */
  double lo = ROAD_STEADY_V_MIN;
  if (!(v_max_mps > lo)) v_max_mps = lo;
  if (!(accel_at(r, set, lo, flags) > 0.0)) {
    road_steady_point(r, set, lo, flags, out);
    return ROAD_STEADY_NONE;
  }
  double hi = lo;
  for (;;) {
    double next = hi + ROAD_STEADY_SCAN_DV;
    if (next > v_max_mps) next = v_max_mps;
    if (!(accel_at(r, set, next, flags) > 0.0)) {
      hi = next;
      break;
    }
    lo = next;
    if (next >= v_max_mps) {
      road_steady_point(r, set, v_max_mps, flags, out);
      return ROAD_STEADY_ABOVE;
    }
    hi = next;
  }
  /* v̇(lo) > 0 ≥ v̇(hi): bisect until the bracket is two neighbouring doubles. */
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    if (accel_at(r, set, mid, flags) > 0.0)
      lo = mid;
    else
      hi = mid;
  }
  /* The side whose |v̇| is smaller. */
  const double a_lo = accel_at(r, set, lo, flags), a_hi = accel_at(r, set, hi, flags);
  road_steady_point(r, set, fabs(a_lo) < fabs(a_hi) ? lo : hi, flags, out);
  return ROAD_STEADY_FOUND;
}
