/*
 * road.c — the road model (model_variant 2): a bike on a real road, as a hybrid ODE.
 *
 * Continuous states x[] (SI):
 *   V    speed along the road, m/s (≥ 0 unless allow_rollback)    m_eff·v̇ = ΣF (below)
 *   X    distance, m                                                ẋ = v
 *   H    elevation gained, m                                        ḣ = v·sinθ(x)
 *   SOC  state of charge, 1                                         road_battery.h
 *   VRC  the battery's RC-pair voltage, V                           road_battery.h
 *   TW   motor winding temperature, °C                              road_motor.h
 *   and the energy ledger's quadratures, J (and ∫I_b dt, C), which ride along uncontrolled.
 *
 *   m_eff·v̇ = F_motor + F_rider − F_drag − F_roll − F_bearing − F_iron − F_grade − F_regen − F_brake
 * with the elements' forces from road_vehicle.h, road_motor.h, road_controller.h,
 * road_regen_chain.h, road_battery.h and road_rider.h.
 *
 * Discrete modes, locked during a step and switched only at located or landed events (hybrid.h):
 * the rider's state (riding, walking, standing at a stop sign, held), the braking plan (none, to a
 * stop sign), the speed rules' zone (full drive, held on the target or the limit, coasting, braking
 * down to the limit: road_rider.h), the direction of motion, the surface segment, the next stop
 * sign, the regeneration chain conducting or not, and the battery empty or full. The controller's
 * phase and battery current limits are C² blends (road_blend.h, no events). The other limits of the
 * drive, the rider's torque and power bounds, cadence shifting and the brake split are continuous
 * min/max in the right-hand side; where those of the full drive change branch (a kink in v̇, which a
 * step straddling it integrates badly, its error estimate blind to it) is an event guard
 * (road_eval.sw, K_*), so steps end on them; the rest are left to step-size control. Standing at a
 * stop sign is advanced in closed form (road_stand), and events whose time is known or predicted
 * before a step are landed on (landing_dt): rest and the chain's window while braking, the braking
 * point while held, the hold's start. The grade's kinks (a row every ~10 m) are continuous and get
 * no event; its steps do. docs/model.md lists every rule and which kind it is.
 *
 * Pure C, no I/O, no mutable globals; det_* maths only, so native and wasm agree bit for bit.
 */
#include "road.h"
#include "grade.h"
#include "hybrid.h"
#include "plant.h"
#include "road_battery.h"
#include "road_blend.h"
#include "road_controller.h"
#include "road_motor.h"
#include "road_regen_chain.h"
#include "road_rider.h"
#include "road_strategy.h"
#include "road_vehicle.h"

#include <float.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { XV, XX, XH, XSOC, XVRC, XTW, NXC };
enum {
  LBOUT = NXC, LBIN, LPED, LWALK, LDRAG, LROLL, LFR, LFF, LIRON, LCU, LCTRL, LRECT, LCONV, LBINT, LBRAKE, LDT, LPE,
  LQ, LREGEN, NX
};
/* The drive's kinks (road_eval.sw): each a continuous switching function of the state whose
 * zero is where a min/max of the drive changes branch. */
enum { K_GLO, K_GHI, K_GMIN, K_GMAX, K_TAUP, K_TAU0, K_PAS, K_CMD, K_POS, K_PH, K_IB, K_HT0, K_HTF, K_HLT, K_BRK, K_RGATE, NK };
enum { G_VLOW, G_VHIGH, G_XMAX, G_TMAX, G_SURF, G_GSTEP, G_STOP, G_WALK, G_CHAIN, G_MOTION, G_EMPTY, G_FULL, G_ZONE, G_K0,
       NG = G_K0 + NK };
_Static_assert(NG <= ROAD_PROFILE_GUARDS, "road_profile counts every guard");
enum { RS_RIDE = 0, RS_WALK = 1, RS_STAND = 2, RS_HELD = 3 };
enum { BR_NONE = 0, BR_STOP = 1 };
/* The speed rules' zones (road_rider.h): full drive below the first level; held exactly on the
 * target (drive between 0 and the full drive) or on the limit (brakes below, drive up to the full
 * drive if no lower target); coasting between a target and a higher limit; braking down to the
 * limit at the stop-sign deceleration from above it. Z_NONE: not yet chosen (classify_modes). */
enum { Z_NONE = -1, Z_FULL = 0, Z_HOLD_T = 1, Z_COAST = 2, Z_HOLD_L = 3, Z_ABOVE_L = 4 };

#define MAX_EVENTS_PER_STEP 64
#define MAX_STEPS_PER_CALL 2000000L
#define MAX_SUBSTEPS 10000
#define TWO_PI 6.283185307179586
#define EMPTY_RESUME_SOC 0.01 /* a pack cut off empty serves again once recharged to 1 % */
#define FULL_RESUME_SOC 0.995 /* a full pack takes charge again once below 99.5 % */
#define STOP_OVERRUN_M 0.05   /* past a stop sign by this much, the bike has arrived */
/* The first adaptive step after a dwell: 1/16 s, what the integrated dwell handed on (five times
 * the sliver its located end left); 1e-3 s, 0.01, 0.03, 0.1, 0.2 s measured no better (docs/model.md). */
#define PULL_AWAY_STEP_S 0.0625
#ifndef ZONE_LAND_RTOL
#define ZONE_LAND_RTOL 30.0
#endif


typedef struct {
  int rstate, brake, motion;
  int surf;      /* surface segment (dist_table_segment), −1 before the table */
  int stop_k;    /* the next stop sign */
  int chain;     /* the regeneration chain conducts */
  int empty, full;
  int zone;      /* riding forward, not braking for a sign: where the speed rules put the drive (Z_*) */
  double t_go;   /* standing: the dwell ends */
  double a_brake; /* braking to a stop sign: the planned deceleration, m/s² */
  double crr;    /* rolling coefficient of the locked surface segment */
  double surf_next_x, surf_prev_x, step_next_x;
  double kside[NK]; /* the side (+1/−1) of each drive kink the state is on */
} road_modes;

typedef struct {
  rv_params veh;
  rm_params mot;
  rc_params ctl;
  rg_params chn;
  rb_params bat;
  rr_params rid;
  rs_params strat;
  int drive_mode, chain_on, ctrl_regen;
  double throttle, pas_per_unit; /* pas_level·pas_assist_per_level */
  double tau_fast_s;             /* the fastest time constant, for fixed-step sub-steps */
  double tau_hold_s;             /* a hold's first adaptive step: half the RC pair's or the winding's */
} road_derived;

/* One evaluation of every element at a state. */
typedef struct {
  double v, omega, theta, sin_t, cos_t, rho, v_air;
  double f_drag, f_roll, f_rear, f_front, t_loss, f_iron, f_grade, resist;
  double ocv, ve, rw, e, gear, w_c, tau_c, p_crank, f_rider;
  double i_m, i_b, v_bus, v_m, i_in, v_rect, i_chg, duty;
  double f_motor, f_chain, f_regen, f_brake, accel;
  double p_cu, p_iron, p_ctrl, p_rect, p_conv, p_bint, p_chem, p_walk, p_regen;
  double sw[NK]; /* the drive's switching functions (1 where not in play) */
  int limited;
} road_eval;

struct road {
  const double *set;
  road_derived d;
  road_modes m;
  hy_state y;
  int status;
  double x0[NX];
  double ke0, ec0; /* kinetic and RC-capacitor energy the ledger counts from, J */
  dist_table grade, heading, wind, surface;
  double *gslope; /* the grade table's segment slopes, rad/m (0 across a step) */
  double *gtrig;  /* sin and cos of each row's angle, interleaved (road_grade's addition formula) */
  double *wslope; /* the wind fraction's segment slopes, 1/m (set with the wind table) */
  int hint_grade, hint_wind;
  int wind_fresh;        /* the wind table is the heading table's at wind_built_rad */
  double wind_built_rad;
  double *gsteps; /* grade steps (repeated x), ascending */
  int ngsteps;
  double *stops;
  int nstops;
  long rhs_evals, events;
  road_profile prof;
  /* The right-hand side's last evaluation: the guards at a step's end reuse f(x1)'s. */
  road_eval cache_e;
  double soc_rate_i, soc_rate; /* rhs_cb's last battery current and its d soc/dt */
  double zone_a_prev, zone_v_prev, zone_a_prev_h; /* the last step's starting v̇ and length (landing on a level) */
  double cache_x[NXC], cache_v;
  /* level_time's last result and the state it was taken at (a rejected step's retry reuses it). */
  double level_t, level_t_at, level_v_at;
  unsigned level_gen;
  unsigned cache_gen, mode_gen;
  double stops_made, walk_time, walk_dist, walk_count;
  double max_speed, min_speed, max_rpm, min_voltage, max_temp;
  double *series;
  int srows, scap, sclosed;
  double sinterval, snext, snext_k;
  double out[PLANT_NOUTPUTS];
  char err[200];
};

/* ---- derived constants ------------------------------------------------------------ */

static void derive(road *r) {
  const double *s = r->set;
  road_derived *d = &r->d;
  rv_derive(&d->veh, s);
  rm_derive(&d->mot, s);
  rc_derive(&d->ctl, s);
  rg_derive(&d->chn, s);
  rb_derive(&d->bat, s);
  rr_derive(&d->rid, s);
  rs_derive(&d->strat, s);
  d->drive_mode = (int)s[PLANT_S_MODE];
  d->chain_on = s[PLANT_S_CHAIN_ON] != 0.0;
  d->ctrl_regen = s[PLANT_S_CTRL_REGEN_ON] != 0.0;
  d->throttle = s[PLANT_S_THROTTLE];
  d->pas_per_unit = s[PLANT_S_PAS_LEVEL] * s[PLANT_S_PAS_GAIN];
  /* Fastest dynamics an explicit fixed step must resolve: the RC pair, the winding's
   * thermal time, the motor's back-EMF damping of the bike m_eff·r²·R/Ke² (the speed rules
   * hold exactly: no time constant of their own). */
  double tf = s[PLANT_S_BATT_TAU];
  const double tth = s[PLANT_S_MOTOR_RTH] * s[PLANT_S_MOTOR_CTH];
  if (tth < tf) tf = tth;
  const double ke = d->mot.ke, rr = d->veh.r;
  const double tm = d->veh.m_eff_kg * rr * rr * (d->mot.r20 * 0.5 + d->bat.r0) / (ke * ke);
  if (tm < tf) tf = tm;
  d->tau_fast_s = tf;
  d->tau_hold_s = 0.5 * (tth < s[PLANT_S_BATT_TAU] ? tth : s[PLANT_S_BATT_TAU]);
  r->soc_rate_i = NAN; /* the battery's constants may have changed: nothing reused */
}

/* ---- the elements together ------------------------------------------------------------- */

static inline int chain_usable(const road *r) {
  return r->d.chain_on && !r->m.full && (r->d.drive_mode == PLANT_MODE_REGEN || r->d.drive_mode == PLANT_MODE_MANUAL);
}

/* θ(x) from the cached segment, walking from it (the stages of a step stay within a few rows). */
static inline void road_grade(road *r, double xq, double *th, double *sn, double *cs) {
  const dist_table *t = &r->grade;
  const int n = t->n;
  if (n == 0) {
    *th = 0.0;
    *sn = 0.0;
    *cs = 1.0;
    return;
  }
  int k = r->hint_grade;
  if (k < -1 || k > n - 1) k = -1;
  int moves = 0;
  while (k + 1 < n && t->x[k + 1] <= xq && moves < 16) ++k, ++moves;
  while (k >= 0 && xq < t->x[k] && moves < 16) --k, ++moves;
  if (moves == 16) k = dist_table_segment(t, xq, 1);
  r->hint_grade = k;
  if (k < 0 || k >= n - 1) {
    const int j = k < 0 ? 0 : n - 1;
    *th = t->v[j];
    *sn = r->gtrig[2 * j];
    *cs = r->gtrig[2 * j + 1];
    return;
  }
  const double d = r->gslope[k] * (xq - t->x[k]), a = t->v[k] + d;
  *th = a;
  if (d < 0.02 && d > -0.02) {
    /* sin and cos of the row's angle plus d, from the row's (two series in d to d⁷ and d⁸: the
     * first omitted terms < 1e-19 relative at 0.02): a third of det_sin's and det_cos's work. */
    const double d2 = d * d, sk = r->gtrig[2 * k], ck = r->gtrig[2 * k + 1];
    const double sd = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
    const double cd = 1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
    *sn = sk * cd + ck * sd;
    *cs = ck * cd - sk * sd;
    return;
  }
  *sn = det_sin(a);
  *cs = det_cos(a);
}

/* The wind's head-on fraction at x: dist_table_linear's value, its walk and arithmetic, with the
 * segment slopes computed once per table (rebuild_wind) instead of a division per evaluation. */
static inline double road_wind_fraction(road *r, double xq) {
  const dist_table *t = &r->wind;
  const int n = t->n;
  int k = r->hint_wind;
  if (k < -1 || k > n - 1 || xq != xq) k = -1;
  int moves = 0;
  while (k + 1 < n && t->x[k + 1] <= xq && moves < 8) ++k, ++moves;
  while (k >= 0 && xq < t->x[k] && moves < 8) --k, ++moves;
  if (moves == 8) k = dist_table_segment(t, xq, 1);
  r->hint_wind = k;
  if (k < 0) return t->v[0];
  if (k >= n - 1) return t->v[n - 1];
  return t->v[k] + r->wslope[k] * (xq - t->x[k]);
}

/* Every element at state x with speed v under modes m. best: full effort and throttle (the
 * rider asking whether riding is possible), drive on whatever the braking plan. */
static void eval_at(road *r, const road_modes *m, const double *x, double v, int best, road_eval *e) {
  r->prof.evals_all++;
  const road_derived *d = &r->d;
  const rv_params *vp = &d->veh;
  const double *s = r->set;
  const int motion = m->rstate == RS_WALK ? 1 : m->motion;
  e->v = v;
  e->omega = v * vp->inv_r;
  road_grade(r, x[XX], &e->theta, &e->sin_t, &e->cos_t);
  e->rho = rv_air_density(vp, x[XH]);
  double wind = vp->headwind;
  if (r->wind.n > 0) wind += vp->wind_speed * road_wind_fraction(r, x[XX]);
  e->v_air = v + wind;
  e->f_drag = rv_drag_n(vp, e->rho, e->v_air);
  const double sg = (double)motion;
  e->f_roll = sg * m->crr * vp->mg * e->cos_t;
  e->f_rear = sg * vp->f_rear_n;
  e->f_front = sg * vp->f_front_n;
  e->t_loss = rm_loss_torque(&d->mot, e->omega, motion);
  e->f_iron = e->t_loss * vp->inv_r;
  e->f_grade = vp->mg * e->sin_t;
  e->resist = e->f_drag + e->f_roll + e->f_rear + e->f_front + e->f_iron + e->f_grade;

  double soc = x[XSOC];
  e->ocv = rb_ocv(&d->bat, soc);
  e->ve = e->ocv - x[XVRC];
  e->rw = rm_resistance(&d->mot, x[XTW]);
  e->e = d->mot.ke * e->omega;
  e->gear = rr_gear(&d->rid, e->omega);
  /* Unrolled: a loop of NK stores cost ~60 instructions an evaluation (gcc -O2). */
  _Static_assert(NK == 16, "one store per drive kink");
  {
    double *sw = e->sw;
    sw[0] = sw[1] = sw[2] = sw[3] = sw[4] = sw[5] = sw[6] = sw[7] = 1.0;
    sw[8] = sw[9] = sw[10] = sw[11] = sw[12] = sw[13] = sw[14] = sw[15] = 1.0;
  }
  /* Signed, so the right-hand side stays continuous where a stage probes below v = 0. */
  e->w_c = e->omega / e->gear;

  const int riding = m->rstate == RS_RIDE && motion >= 0;
  const int driving = riding && (best || m->brake == BR_NONE);
  e->tau_c = driving ? rr_crank_torque(&d->rid, e->w_c > 0.0 ? e->w_c : 0.0, d->rid.power_w) : 0.0;
  /* Only under the full drive do its kinks move v̇: held or coasting, they only split the drive. */
  const int kinks = driving && !best && motion > 0 && m->zone == Z_FULL;
  if (kinks) {
    /* Where rr_gear's clamps and rr_crank_torque's bounds change branch. Held to its power bound the rider's wheel force is
     * η·P/v whatever the gear (τ = P/ω_c = P·g/ω), and so is pedal assist's current (∝ τ/g):
     * there a gear clamp is no kink, and gets no event. */
    if (d->rid.power_w > 0.0) {
      const double wc = e->w_c > 0.0 ? e->w_c : 0.0;
      const double tl = rr_legs_torque(&d->rid, wc);
      e->sw[K_TAU0] = tl;
      e->sw[K_TAUP] = tl * wc - d->rid.power_w;
    }
    /* (guards_of leaves the clamps out while power-bound, by the mode's side: the evaluation does
     * not depend on the kinks' sides, so it stays valid when they flip.) */
    if (d->rid.shifts) {
      const double w = e->omega > 0.0 ? e->omega : 0.0, g_lo = w * d->rid.inv_w_hi, g_hi = w * d->rid.inv_w_lo;
      const double g1 = d->rid.g_set > g_lo ? d->rid.g_set : g_lo, g2 = g1 < g_hi ? g1 : g_hi;
      const double g3 = g2 > RR_GEAR_MIN ? g2 : RR_GEAR_MIN;
      e->sw[K_GLO] = g_lo - d->rid.g_set;
      e->sw[K_GHI] = g_hi - g1;
      e->sw[K_GMIN] = g2 - RR_GEAR_MIN;
      e->sw[K_GMAX] = RR_GEAR_MAX - g3;
    }
  }
  const double inv_gear = 1.0 / e->gear;
  e->f_rider = d->rid.eta_dt * e->tau_c * inv_gear * vp->inv_r;

  e->i_m = e->i_b = e->i_in = e->i_chg = 0.0;
  e->v_m = e->e;
  e->v_rect = rg_open_v(&d->chn, e->e);
  e->duty = 0.0;
  e->f_motor = e->f_chain = e->f_regen = e->f_brake = 0.0;
  e->p_cu = e->p_ctrl = e->p_rect = e->p_conv = e->p_regen = 0.0;
  e->limited = 0;
  /* The pack's series resistance with the end-of-discharge knee (road_battery.h): one value
   * discharging, one charging, each used by the closed-form currents, V_bus and the loss. */
  const double r_dis = rb_r_discharge(&d->bat, soc), r_chg = rb_r_charge(&d->bat, soc);
  const int mode = d->drive_mode;
  const int electric = riding && (motion > 0 || m->brake == BR_NONE);
  const int motoring = driving && !m->empty && (mode == PLANT_MODE_BATTERY || mode == PLANT_MODE_REGEN);
  double i_full = 0.0;
  rc_out c_full;
  if (electric && mode == PLANT_MODE_MANUAL && chain_usable(r) && m->chain && motion > 0) {
    /* Pedal charging: the motor is always on the chain, which takes all it can. */
    rg_out g;
    rg_charge(&d->chn, e->e, e->rw, e->ve, r_chg, 1e300, &g);
    e->i_in = g.i_in;
    e->v_rect = g.v_rect;
    e->i_chg = g.i_chg;
    e->f_chain = d->mot.ke * g.i_in * vp->inv_r;
    e->resist += e->f_chain;
  } else if (motoring) {
    /* The motor current throttle and pedal assist ask for; the controller's limits follow. */
    const double i_nat = rc_duty_current(&d->ctl, 1.0, e->ve, e->e, e->rw, r_dis);
    double i_cmd = d->throttle == 1.0 ? i_nat
                   : d->throttle > 0.0 ? rc_duty_current(&d->ctl, d->throttle, e->ve, e->e, e->rw, r_dis)
                                       : 0.0;
    const double i_pas = d->pas_per_unit * e->tau_c * inv_gear / d->mot.ke;
    const rc_params *cp = &d->ctl;
    if (kinks && d->throttle > 0.0 && d->pas_per_unit > 0.0) e->sw[K_PAS] = i_pas - i_cmd;
    if (i_pas > i_cmd) i_cmd = i_pas;
    rc_motoring_nat(cp, e->ve, e->e, e->rw, r_dis, i_cmd, i_nat, &c_full);
    i_full = c_full.i_m;
    if (kinks) {
      e->sw[K_CMD] = c_full.sw_cmd;
      e->sw[K_POS] = c_full.sw_pos;
      if (cp->w_ph == 0.0) e->sw[K_PH] = c_full.sw_ph;
      if (cp->w_ib == 0.0) e->sw[K_IB] = c_full.sw_ib;
    }
  }
  /* The rider's speed rules by zone (road_rider.h; the zone is a mode, switched at events). On a
   * hold the drive is the resistance, so v̇ = 0 exactly; the K_HOLD_* guards end the hold where
   * the drive it needs leaves [0, top]. Clamped there, so the right-hand side stays continuous
   * through a guard's zero within the step that crosses it. */
  const double f_full = d->mot.ke * i_full * vp->inv_r + e->f_rider;
  double f_want = f_full, f_b = 0.0;
  if (driving && !best && motion > 0 && m->zone > Z_FULL) {
    const double f_top = rr_drives_at_limit(&d->rid) ? f_full : 0.0;
    if (m->zone == Z_HOLD_T) {
      e->sw[K_HT0] = e->resist;
      e->sw[K_HTF] = f_full - e->resist;
      f_want = e->resist < f_full ? e->resist : f_full;
      if (f_want < 0.0) f_want = 0.0;
    } else if (m->zone == Z_COAST) {
      f_want = 0.0;
    } else {
      if (m->zone == Z_HOLD_L) {
        e->sw[K_HLT] = f_top - e->resist;
        f_want = e->resist;
      } else {
        f_want = e->resist - vp->m_eff_kg * d->rid.a_stop;
      }
      if (f_want > f_top) f_want = f_top;
      e->sw[K_BRK] = f_want;
      if (f_want < 0.0) {
        f_b = -f_want;
        f_want = 0.0;
      }
    }
  }
  const double scale = f_full > 0.0 ? (f_want < f_full ? f_want / f_full : 1.0) : 0.0;
  if (scale < 1.0) {
    e->tau_c *= scale;
    e->f_rider *= scale;
  }
  e->p_crank = e->tau_c * e->w_c;
  if (motoring && i_full > 0.0) {
    /* Scaled in place (c_full is not read again; a struct copy is a call to memcpy in wasm). */
    rc_out *c = &c_full;
    if (scale < 1.0) rc_motoring_at(&d->ctl, e->ve, e->e, e->rw, r_dis, i_full * scale, c);
    e->i_m = c->i_m;
    e->i_b = c->i_b;
    e->v_m = c->v_m;
    e->limited = c->limited;
    e->duty = e->ve > 0.0 && c->i_m > 0.0 ? c->v_m / c->v_bus : 0.0;
    e->f_motor = d->mot.ke * c->i_m * vp->inv_r;
  }
  if (riding && motion > 0 && m->brake == BR_STOP && !best) {
    /* Braking to a stop sign: a constant deceleration that stops at it (fixed when the
     * braking starts, so the right-hand side stays smooth). */
    f_b = vp->m_eff_kg * m->a_brake - e->resist;
    if (f_b < 0.0) f_b = 0.0;
  }
  if (f_b > 0.0) {
    /* Regeneration takes what it can where the strategy lets it (road_strategy.h), friction the rest. */
    const double gate = rs_gate(&d->strat, m->brake == BR_STOP, v, e->theta);
    e->sw[K_RGATE] = gate;
    const double i_req = rs_current(&d->strat, f_b * vp->r / d->mot.ke);
    if (!(gate > 0.0)) {
      /* friction only */
    } else if (mode == PLANT_MODE_REGEN && chain_usable(r)) {
      if (m->chain) {
        rg_out g;
        rg_charge(&d->chn, e->e, e->rw, e->ve, r_chg, i_req, &g);
        e->i_in = g.i_in;
        e->v_rect = g.v_rect;
        e->i_chg = g.i_chg;
        e->f_regen = d->mot.ke * g.i_in * vp->inv_r;
      }
    } else if (d->ctrl_regen && !m->full && (mode == PLANT_MODE_REGEN || mode == PLANT_MODE_BATTERY)) {
      rc_out c;
      rc_regen(&d->ctl, e->ve, e->e, e->rw, r_chg, d->bat.v_charge_max, i_req, &c);
      e->i_m = c.i_m;
      e->i_b = c.i_b;
      e->v_m = c.v_m;
      e->limited = c.limited;
      e->f_regen = d->mot.ke * c.i_m * vp->inv_r;
      e->p_ctrl = c.v_m * c.i_m - c.v_bus * (-c.i_b);
      e->p_regen = c.v_bus * (-c.i_b);
    }
    double f_fric = f_b - e->f_regen;
    if (f_fric > vp->brake_fmax_n) f_fric = vp->brake_fmax_n;
    e->f_brake = f_fric > 0.0 ? f_fric : 0.0;
  }
  /* Chain currents (pedal charging or braking): battery side and losses. */
  if (e->i_in > 0.0) {
    e->i_b = -e->i_chg;
    e->p_cu = e->rw * e->i_in * e->i_in;
    e->p_rect = (d->chn.vd2 + d->chn.r_rect * e->i_in) * e->i_in;
    e->v_bus = e->ve + r_chg * e->i_chg;
    e->p_conv = e->v_rect * e->i_in - e->v_bus * e->i_chg;
    e->p_regen = e->v_bus * e->i_chg;
  } else {
    e->v_bus = e->ve - (e->i_b < 0.0 ? r_chg : r_dis) * e->i_b;
    e->p_cu = e->rw * e->i_m * e->i_m;
    if (e->i_b > 0.0) e->p_ctrl = e->v_bus * e->i_b - e->v_m * e->i_m;
  }
  e->p_iron = e->t_loss * e->omega;
  e->p_chem = e->ocv * e->i_b;
  e->p_bint = (e->i_b < 0.0 ? r_chg : r_dis) * e->i_b * e->i_b + x[XVRC] * e->i_b;
  e->p_walk = 0.0;
  e->accel = 0.0;
  if (m->rstate == RS_WALK) {
    e->p_walk = e->resist * v;
  } else if (m->rstate == RS_RIDE && motion != 0) {
    const double f = e->f_motor + e->f_rider - e->resist - e->f_regen - e->f_brake;
    e->accel = f * vp->inv_m_eff;
  }
  (void)s;
}

static inline double state_speed(const road *r, const road_modes *m, const double *x) {
  (void)r;
  if (m->rstate == RS_STAND || m->rstate == RS_HELD || (m->motion == 0 && m->rstate != RS_WALK)) return 0.0;
  return x[XV];
}

/* Every element at x under the current modes, from the right-hand side's last evaluation
 * when that was at the same state (a step's end: f(x1) was just evaluated). */
static const road_eval *eval_cached(road *r, const double *x, double v) {
  /* Unrolled (gcc -O2 kept the loops: ~60 instructions a call). */
  _Static_assert(NXC == 6, "one comparison per controlled state");
  const double *c = r->cache_x;
  const int hit = r->cache_gen == r->mode_gen && r->cache_v == v && c[0] == x[0] && c[1] == x[1] && c[2] == x[2] &&
                  c[3] == x[3] && c[4] == x[4] && c[5] == x[5];
  if (!hit) {
    eval_at(r, &r->m, x, v, 0, &r->cache_e);
    r->cache_v = v;
    double *w = r->cache_x;
    w[0] = x[0], w[1] = x[1], w[2] = x[2], w[3] = x[3], w[4] = x[4], w[5] = x[5];
    r->cache_gen = r->mode_gen;
  }
  return &r->cache_e;
}

static void rhs_cb(void *ctx, const double *x, double *dx) {
  road *r = (road *)ctx;
  const double v = state_speed(r, &r->m, x);
  const long before = r->prof.evals_all;
  const road_eval *e = eval_cached(r, x, v);
  if (r->prof.evals_all != before) r->rhs_evals++; /* a fresh evaluation, not the cache's */
  const road_derived *d = &r->d;
  dx[XV] = e->accel;
  dx[XX] = v;
  dx[XH] = v * e->sin_t;
  /* Peukert's exp/log only for a current not seen last time (held at the battery limit, the
   * current is the same at every stage): the same value, reused. */
  if (e->i_b != r->soc_rate_i) {
    r->soc_rate_i = e->i_b;
    r->soc_rate = rb_soc_rate(&d->bat, e->i_b);
  }
  dx[XSOC] = r->soc_rate;
  dx[XVRC] = (d->bat.r1 * e->i_b - x[XVRC]) * d->bat.inv_tau;
  dx[XTW] = (e->p_cu + e->p_iron - (x[XTW] - d->mot.t_air) * d->mot.rth_inv) * d->mot.cth_inv;
  dx[LBOUT] = e->p_chem > 0.0 ? e->p_chem : 0.0;
  dx[LBIN] = e->p_chem < 0.0 ? -e->p_chem : 0.0;
  dx[LPED] = e->p_crank;
  dx[LWALK] = e->p_walk;
  dx[LDRAG] = e->f_drag * v;
  dx[LROLL] = e->f_roll * v;
  dx[LFR] = e->f_rear * v;
  dx[LFF] = e->f_front * v;
  dx[LIRON] = e->p_iron;
  dx[LCU] = e->p_cu;
  dx[LCTRL] = e->p_ctrl;
  dx[LRECT] = e->p_rect;
  dx[LCONV] = e->p_conv;
  dx[LBINT] = e->p_bint;
  dx[LBRAKE] = e->f_brake * v;
  dx[LDT] = (1.0 - d->rid.eta_dt) * e->p_crank;
  dx[LPE] = e->f_grade * v;
  dx[LQ] = e->i_b;
  dx[LREGEN] = e->p_regen;
}


/* The best forward force minus the resistance at twice the walking speed: riding is
 * possible while it is > 0 (the walk's hysteresis: a walk starts at the walking speed). */
static double ride_margin(road *r, const double *x) {
  /* The modes changed in place and put back (a copy of road_modes is a call to memcpy in wasm). */
  road_modes *m = &r->m;
  const int rstate = m->rstate, brake = m->brake, motion = m->motion;
  m->rstate = RS_RIDE;
  m->brake = BR_NONE;
  m->motion = 1;
  road_eval e;
  eval_at(r, m, x, 2.0 * r->d.rid.v_walk, 1, &e);
  m->rstate = rstate, m->brake = brake, m->motion = motion;
  return e.f_motor + e.f_rider - e.resist;
}

/* The guards that are plain functions of t, x and v (no element evaluation): all but the
 * terminal voltage, walking and the drive's kinks. Event location probes only these when
 * only these crossed. */
static int guard_needs_eval(int k) { return k == G_VLOW || k == G_VHIGH || k == G_WALK || k >= G_K0; }

static void guards_of(road *r, double t, const double *x, double *g, int with_eval) {
  const road_modes *m = &r->m;
  const double *s = r->set;
  const double v = state_speed(r, m, x);
  g[G_XMAX] = s[PLANT_S_MAX_DISTANCE] - x[XX];
  g[G_TMAX] = s[PLANT_S_MAX_TIME] - t;
  const int moving = m->rstate == RS_WALK || (m->rstate == RS_RIDE && m->motion != 0);
  const int fwd = m->rstate == RS_WALK || (m->rstate == RS_RIDE && m->motion > 0);
  g[G_SURF] = 1.0;
  if (moving && r->surface.n > 0) {
    if (fwd && isfinite(m->surf_next_x)) g[G_SURF] = m->surf_next_x - x[XX];
    if (!fwd && isfinite(m->surf_prev_x)) g[G_SURF] = x[XX] - m->surf_prev_x;
  }
  g[G_GSTEP] = fwd && isfinite(m->step_next_x) ? m->step_next_x - x[XX] : 1.0;
  g[G_STOP] = 1.0;
  const int stop_ahead = m->stop_k < r->nstops;
  if (m->rstate == RS_STAND)
    g[G_STOP] = m->t_go - t;
  else if (stop_ahead && fwd && m->rstate == RS_WALK)
    g[G_STOP] = r->stops[m->stop_k] - x[XX];
  else if (stop_ahead && fwd && m->brake == BR_STOP)
    /* Braked as planned the bike comes to rest at the sign, where x_s − x would only touch
     * zero (a double root): the rest event takes that case, and arrival counts a hand's
     * width past the line, crossed only by a bike that could not stop. */
    g[G_STOP] = r->stops[m->stop_k] + STOP_OVERRUN_M - x[XX];
  else if (stop_ahead && fwd)
    g[G_STOP] = 2.0 * r->d.rid.a_stop * (r->stops[m->stop_k] - x[XX]) - v * v;
  g[G_CHAIN] = 1.0;
  /* Regenerating, the chain's window matters only while something brakes (a stop-sign plan,
   * or the speed rules' demand below zero, itself an event: K_BRK): classify sets m->chain
   * afresh whenever either begins, so outside them its crossings need no event. */
  const int chain_matters = r->d.drive_mode == PLANT_MODE_MANUAL || m->brake == BR_STOP || m->kside[K_BRK] < 0.0;
  if (chain_usable(r) && chain_matters) {
    /* The back EMF as eval_at computes it, ke·(v/r). */
    const double emf = r->d.mot.ke * (v * r->d.veh.inv_r);
    const double voc = rg_open_v(&r->d.chn, emf), lo = voc - r->d.chn.vin_min, hi = r->d.chn.vin_max - voc;
    g[G_CHAIN] = m->chain ? (lo < hi ? lo : hi) : (-lo > -hi ? -lo : -hi);
  }
  g[G_MOTION] = 1.0;
  if (m->rstate == RS_RIDE && m->motion > 0) g[G_MOTION] = x[XV];
  if (m->rstate == RS_RIDE && m->motion < 0) g[G_MOTION] = -x[XV];
  g[G_ZONE] = 1.0;
  if (m->rstate == RS_RIDE && m->motion > 0 && m->brake == BR_NONE) {
    const rr_params *rp = &r->d.rid;
    if (m->zone == Z_FULL) {
      const double lv = rr_first_level(rp);
      if (lv > 0.0) g[G_ZONE] = lv - v;
    } else if (m->zone == Z_COAST) {
      g[G_ZONE] = v - rp->v_target;
      if (rp->v_limit > 0.0 && rp->v_limit - v < g[G_ZONE]) g[G_ZONE] = rp->v_limit - v;
    } else if (m->zone == Z_ABOVE_L) {
      g[G_ZONE] = v - rp->v_limit;
    }
  }
  g[G_EMPTY] = m->empty ? EMPTY_RESUME_SOC - x[XSOC] : x[XSOC];
  g[G_FULL] = m->full ? x[XSOC] - FULL_RESUME_SOC : 1.0 - x[XSOC];
  if (!with_eval) return;
  const road_eval *e = eval_cached(r, x, v);
  g[G_VLOW] = s[PLANT_S_STOP_LOW_ON] != 0.0 ? e->v_bus - s[PLANT_S_STOP_LOW] : 1.0;
  g[G_VHIGH] = s[PLANT_S_STOP_HIGH_ON] != 0.0 ? s[PLANT_S_STOP_HIGH] - e->v_bus : 1.0;
  g[G_WALK] = 1.0;
  if (m->rstate == RS_RIDE && fwd && m->brake == BR_NONE && !r->d.rid.rollback) {
    /* (A rider who lets the bike roll back does not get off to walk.) */
    const double a = v - r->d.rid.v_walk, b = -e->theta;
    g[G_WALK] = a > b ? a : b;
    /* Slower than walking on a climb by choice (a speed limit or target below walking pace)
     * is no reason to walk: the walk starts only where riding is not possible. */
    if (g[G_WALK] < 0.0) {
      const double margin = ride_margin(r, x);
      if (margin > g[G_WALK]) g[G_WALK] = margin;
    }
  } else if (m->rstate == RS_WALK) {
    g[G_WALK] = -ride_margin(r, x);
  }
  /* The drive's kinks: a step ends on each, so no step straddles a change of branch. */
  for (int k = 0; k < NK; ++k) g[G_K0 + k] = m->kside[k] * e->sw[k];
  /* Held to its power bound, the rider's wheel force is η·P/v whatever the gear (eval_at): the gear
   * clamps are no kinks there and get no events. */
  if (r->d.rid.power_w > 0.0 && !(m->kside[K_TAUP] < 0.0))
    g[G_K0 + K_GLO] = g[G_K0 + K_GHI] = g[G_K0 + K_GMIN] = g[G_K0 + K_GMAX] = 1.0;
}

static void guards_cb(void *ctx, double t, const double *x, double *g) { guards_of((road *)ctx, t, x, g, 1); }

static void project_cb(void *ctx, double *x1) {
  road *r = (road *)ctx;
  if (r->m.rstate == RS_STAND || r->m.rstate == RS_HELD || (r->m.motion == 0 && r->m.rstate != RS_WALK)) x1[XV] = 0.0;
}

static int running_cb(void *ctx) { return ((road *)ctx)->status == PLANT_RUNNING; }

/* ---- recording and statistics ------------------------------------------------------------ */

static void fill_row(road *r, double t, const double *x, double *row) {
  road_eval e;
  const double v = state_speed(r, &r->m, x);
  eval_at(r, &r->m, x, v, 0, &e);
  row[PLANT_C_TIME] = t;
  row[PLANT_C_DISTANCE] = x[XX];
  row[PLANT_C_SPEED] = v;
  row[PLANT_C_PEDAL_RPM] = rr_cadence(e.w_c, e.tau_c) * 60.0 / TWO_PI;
  row[PLANT_C_VOLTAGE] = e.v_bus;
  row[PLANT_C_CURRENT] = e.i_b;
  row[PLANT_C_GRADE] = e.theta;
  row[PLANT_C_ELEVATION] = x[XH];
  row[PLANT_C_MODE] = r->set[PLANT_S_MODE];
  row[PLANT_C_GEAR] = e.gear;
  row[PLANT_C_SOC] = x[XSOC];
  row[PLANT_C_MOTOR_TEMP] = x[XTW];
  row[PLANT_C_RIDER_POWER] = e.p_crank;
  row[PLANT_C_MOTOR_POWER] = (e.f_motor - e.f_regen - e.f_chain) * v;
  row[PLANT_C_BRAKE_POWER] = e.f_brake * v;
  row[PLANT_C_RIDER_STATE] = (double)r->m.rstate;
}

static int series_append(road *r, double t, const double *x) {
  if (r->srows == r->scap) {
    const int cap = r->scap ? r->scap * 2 : 1024;
    double *buf = (double *)realloc(r->series, sizeof(double) * (size_t)cap * PLANT_NSERIES);
    if (!buf) return -1;
    r->series = buf;
    r->scap = cap;
  }
  fill_row(r, t, x, r->series + (size_t)r->srows * PLANT_NSERIES);
  r->srows++;
  return 0;
}

static void sample_stats(road *r, const double *x, double t) {
  const double v = state_speed(r, &r->m, x);
  const road_eval *e = eval_cached(r, x, v);
  (void)t;
  const double av = fabs(v), rpm = rr_cadence(e->w_c, e->tau_c) * 60.0 / TWO_PI;
  if (av > r->max_speed) r->max_speed = av;
  if (av < r->min_speed) r->min_speed = av;
  if (rpm > r->max_rpm) r->max_rpm = rpm;
  if (e->v_bus < r->min_voltage) r->min_voltage = e->v_bus;
  if (x[XTW] > r->max_temp) r->max_temp = x[XTW];
}

/* The speed's extremum inside a step, from the cubic Hermite of v and v̇ at its ends. */
static void interior_speed_extremum(road *r, double v0, double a0, double v1, double a1, double h) {
  if (!((a0 > 0.0 && a1 < 0.0) || (a0 < 0.0 && a1 > 0.0))) return;
  const double A = 6.0 * (v0 - v1) + 3.0 * h * (a0 + a1), B = 6.0 * (v1 - v0) - 4.0 * h * a0 - 2.0 * h * a1,
               C = h * a0;
  double roots[2];
  int nr = 0;
  if (fabs(A) < 1e-300) {
    if (B != 0.0) roots[nr++] = -C / B;
  } else {
    const double disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      const double q = -0.5 * (B + (B >= 0.0 ? sqrt(disc) : -sqrt(disc)));
      if (q != 0.0) roots[nr++] = C / q;
      roots[nr++] = q / A;
    }
  }
  for (int k = 0; k < nr; ++k) {
    const double u = roots[k];
    if (!(u > 0.0 && u < 1.0)) continue;
    const double u2 = u * u, u3 = u2 * u;
    const double v = (2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * h * a0 + (-2 * u3 + 3 * u2) * v1 +
                     (u3 - u2) * h * a1;
    if (fabs(v) > r->max_speed) r->max_speed = fabs(v);
    if (fabs(v) < r->min_speed) r->min_speed = fabs(v);
  }
}

static const hy_system ROAD_SYSTEM;

/* After a step from (t0, x0): x1 and h are the full Runge–Kutta step whose stages are in
 * y->st (its continuous extension serves the whole step); the state now is y->x at y->t ≤
 * t0 + h (earlier when an event cut the step). Rows due in (t0, y->t] come from the
 * extension, so recording never changes the run. */
static void after_step(road *r, const double *x0, double t0, const double *x1, double h) {
  hy_state *y = &r->y;
  if (r->m.rstate == RS_WALK) {
    r->walk_time += y->t - t0;
    r->walk_dist += y->x[XX] - x0[XX];
  }
  if (y->t == t0 + h && r->m.rstate == RS_RIDE && r->m.motion != 0)
    interior_speed_extremum(r, x0[XV], y->st.k[0][XV], x1[XV], y->st.k[6][XV], h);
  sample_stats(r, y->x, y->t);
  if (!(r->sinterval > 0.0)) return;
  while (r->snext <= y->t) {
    double xs[HY_MAX_STATES];
    const double th = (r->snext - t0) / h;
    if (th <= 0.0)
      hy_copy(xs, x0, NX);
    else if (r->snext == y->t)
      hy_copy(xs, y->x, NX);
    else
      hy_dense(&ROAD_SYSTEM, x0, x1, &y->st, h, th, xs);
    project_cb(r, xs);
    if (series_append(r, r->snext, xs) != 0) {
      r->sinterval = 0.0;
      snprintf(r->err, sizeof r->err, "series: out of memory after %d rows; recording stopped", r->srows);
      return;
    }
    r->snext_k += 1.0;
    r->snext = r->snext_k * r->sinterval;
  }
}

static void series_close(road *r) {
  if (r->sinterval > 0.0 && r->status != PLANT_RUNNING && !r->sclosed) {
    const double *last = r->srows ? r->series + (size_t)(r->srows - 1) * PLANT_NSERIES : NULL;
    if (!last || last[PLANT_C_TIME] != r->y.t) series_append(r, r->y.t, r->y.x);
    r->sclosed = 1;
  }
}

/* ---- mode classification and events ---------------------------------------------------- */

static double kinetic_j(const road *r, double v) { return 0.5 * r->d.veh.m_eff_kg * v * v; }

static void enter_walk(road *r) {
  double *x = r->y.x;
  const double v = r->m.motion == 0 ? 0.0 : x[XV], vw = r->d.rid.v_walk;
  /* The walker brings the bike to walking speed: that kinetic energy is walking work. */
  x[LWALK] += kinetic_j(r, vw) - kinetic_j(r, v);
  x[XV] = vw;
  r->m.rstate = RS_WALK;
  r->m.motion = 1;
  r->m.brake = BR_NONE;
  r->walk_count += 1.0;
}

static void enter_stand(road *r) {
  double *x = r->y.x;
  const double v = (r->m.motion == 0 && r->m.rstate != RS_WALK) ? 0.0 : x[XV];
  /* Whatever speed is left at the sign the friction brake takes: an exact ledger entry. */
  x[LBRAKE] += kinetic_j(r, v);
  x[XV] = 0.0;
  r->m.motion = 0;
  r->m.rstate = RS_STAND;
  r->m.brake = BR_NONE;
  r->m.t_go = r->y.t + r->d.rid.dwell_s;
  r->zone_a_prev_h = 0.0; /* the pull-away has no previous step to estimate v̈ from */
  r->m.stop_k++;
  r->stops_made += 1.0;
}

static void set_status(road *r, int st) {
  if (r->status == PLANT_RUNNING) r->status = st;
}

/* Lock surface segment seg: its crr and the boundaries either side. */
static void set_surface(road *r, int seg) {
  road_modes *m = &r->m;
  if (seg < -1) seg = -1;
  if (r->surface.n > 0 && seg > r->surface.n - 1) seg = r->surface.n - 1;
  m->surf = seg;
  m->crr = (m->surf < 0 || r->surface.n == 0) ? r->set[PLANT_S_CRR_ROAD] : r->surface.v[m->surf];
  m->surf_next_x = (m->surf + 1 < r->surface.n) ? r->surface.x[m->surf + 1] : INFINITY;
  m->surf_prev_x = (m->surf >= 0 && r->surface.n > 0) ? r->surface.x[m->surf] : -INFINITY;
}

/* The first grade step (repeated x) strictly beyond x, +inf when none. */
static double next_grade_step(const road *r, double x) {
  for (int k = 0; k < r->ngsteps; ++k)
    if (r->gsteps[k] > x) return r->gsteps[k];
  return INFINITY;
}

/* Choose every discrete mode from the state, so that all guards hold (≥ 0). */
static void classify_modes(road *r) {
  road_modes *m = &r->m;
  double *x = r->y.x;
  const road_derived *d = &r->d;
  if (m->rstate == RS_STAND && !(m->t_go > r->y.t)) m->rstate = RS_RIDE;
  if (m->rstate == RS_HELD) m->rstate = RS_RIDE;
  if (m->rstate == RS_RIDE) m->motion = x[XV] > 0.0 ? 1 : x[XV] < 0.0 ? (d->rid.rollback ? -1 : 0) : 0;
  if (m->rstate == RS_RIDE && m->motion == 0) x[XV] = 0.0;
  const int dir = m->motion < 0 ? -1 : 1;
  set_surface(r, dist_table_segment(&r->surface, x[XX], dir));
  m->step_next_x = next_grade_step(r, x[XX]);
  if (m->rstate != RS_STAND)
    while (m->stop_k < r->nstops && r->stops[m->stop_k] <= x[XX]) m->stop_k++;
  const double soc = x[XSOC];
  if (!m->empty && soc < 0.0) m->empty = 1;
  if (m->empty && soc > EMPTY_RESUME_SOC) m->empty = 0;
  if (!m->full && soc > 1.0) m->full = 1;
  if (m->full && soc < FULL_RESUME_SOC) m->full = 0;

  if (m->rstate == RS_WALK && ride_margin(r, x) > 0.0) m->rstate = RS_RIDE, m->motion = 1;
  if (m->rstate == RS_RIDE && m->motion == 0 && r->status == PLANT_RUNNING) {
    /* At rest: can the rider set off? Static friction holds up to F_static. */
    road_modes h = *m;
    h.motion = 1;
    h.brake = BR_NONE;
    road_eval e;
    eval_at(r, &h, x, 0.0, 0, &e);
    const double f_static = e.f_roll + e.f_rear + e.f_front + e.f_iron;
    const double f_push = e.f_motor + e.f_rider - e.f_grade - e.f_drag;
    const int climb = e.theta > 0.0;
    if (f_push > f_static && !(climb && ride_margin(r, x) <= 0.0)) {
      m->motion = 1;
    } else if (d->rid.rollback && -f_push > f_static) {
      m->motion = -1;
    } else if (climb) {
      if (d->rid.walk_on)
        enter_walk(r);
      else
        set_status(r, PLANT_STOP_WALK);
    } else {
      m->rstate = RS_HELD;
      set_status(r, PLANT_STALLED);
    }
  }
  /* Braking plans that already apply. */
  if (m->rstate == RS_RIDE && m->motion > 0) {
    const double v = x[XV];
    if (m->brake == BR_STOP && m->stop_k >= r->nstops) m->brake = BR_NONE;
    if (m->brake != BR_STOP && m->stop_k < r->nstops &&
        2.0 * d->rid.a_stop * (r->stops[m->stop_k] - x[XX]) - v * v < 0.0) {
      /* Already inside the braking distance: the deceleration that stops at the sign. */
      m->brake = BR_STOP;
      const double dist = r->stops[m->stop_k] - x[XX];
      m->a_brake = dist > 0.0 ? v * v / (2.0 * dist) : d->rid.a_stop;
      if (m->a_brake < d->rid.a_stop) m->a_brake = d->rid.a_stop;
    }
  } else if (m->rstate != RS_RIDE) {
    m->brake = BR_NONE;
  }
  /* The chain conducts inside its input window. */
  m->chain = 0;
  if (chain_usable(r)) {
    const double v = state_speed(r, m, x);
    const double voc = rg_open_v(&d->chn, d->mot.ke * v * d->veh.inv_r);
    m->chain = voc > d->chn.vin_min && voc <= d->chn.vin_max;
  }
}

/* ---- the speed rules' zones ------------------------------------------------------------- */

/* The zone a speed is in by the levels alone (exactly on a level: its hold). */
static int zone_by_speed(const rr_params *p, double v, double tol) {
  const double lv = rr_first_level(p);
  if (!(lv > 0.0) || v < lv - tol) return Z_FULL;
  if (rr_target_first(p)) {
    if (v <= p->v_target + tol) return Z_HOLD_T;
    if (!(p->v_limit > 0.0) || v < p->v_limit - tol) return Z_COAST;
  }
  return v <= p->v_limit + tol ? Z_HOLD_L : Z_ABOVE_L;
}

/* A hold the drive cannot keep gives way at once: to coasting where the resistance is below the
 * drive's floor, to the full drive where it is above its top. */
static int settle_zone(road *r, const double *x, double v, int z) {
  if (z != Z_HOLD_T && z != Z_HOLD_L) return z;
  const int zone = r->m.zone;
  r->m.zone = z;
  road_eval e;
  eval_at(r, &r->m, x, v, 0, &e);
  r->m.zone = zone;
  if (z == Z_HOLD_T) return e.sw[K_HT0] < 0.0 ? Z_COAST : e.sw[K_HTF] < 0.0 ? Z_FULL : Z_HOLD_T;
  return e.sw[K_HLT] < 0.0 ? (rr_drives_at_limit(&r->d.rid) ? Z_FULL : Z_COAST) : Z_HOLD_L;
}

/* A hold starts on its level exactly. The event state is a hair off it (a landed hold start within
 * ZONE_LAND_RTOL·rtol of the level, a located crossing within its location tolerance): the state
 * is taken back along its own rates, x − f(x)·δt with δt = (v − level)/v̇, to where v is the level
 * (t moves by δt too). All states move together, so the energy ledger's balance moves only by
 * ½·m_eff·δv² (its rates balance to rounding), and the distance by the same first order as the
 * time: the run is as if the crossing had been located there. */
static void snap_to_level(road *r, double level) {
  double *x = r->y.x, f[NX];
  rhs_cb(r, x, f); /* the full drive's rates at the event state (its evaluation is cached) */
  const double dv = x[XV] - level;
  if (dv != 0.0 && fabs(f[XV]) > 0.0) {
    const double dt = dv / f[XV];
    for (int j = 0; j < NX; ++j) x[j] -= f[j] * dt;
    r->y.t -= dt;
  }
  x[XV] = level;
}

/* After an event: a zone guard or a hold's bound crossed moves the zone explicitly (the located
 * state may sit a rounding short of the level, where classifying by speed would find the old zone);
 * otherwise a zone not yet chosen is chosen from the speed, within 1e-9 of a level. */
static void update_zone(road *r, const int *crossed) {
  road_modes *m = &r->m;
  const double *x = r->y.x;
  if (!(m->rstate == RS_RIDE && m->motion > 0 && m->brake == BR_NONE)) {
    m->zone = Z_NONE;
    return;
  }
  const rr_params *p = &r->d.rid;
  const double v = x[XV];
  int z = m->zone;
  if (z == Z_NONE) {
    z = zone_by_speed(p, v, 1e-9 * rr_first_level(p));
  } else if (crossed && crossed[G_ZONE]) {
    if (z == Z_FULL) z = rr_target_first(p) ? Z_HOLD_T : Z_HOLD_L;
    else if (z == Z_COAST) z = !(p->v_limit > 0.0) || v - p->v_target <= p->v_limit - v ? Z_HOLD_T : Z_HOLD_L;
    else if (z == Z_ABOVE_L) z = Z_HOLD_L;
  } else if (crossed && z == Z_HOLD_T && crossed[G_K0 + K_HT0]) {
    z = Z_COAST;
  } else if (crossed && z == Z_HOLD_T && crossed[G_K0 + K_HTF]) {
    z = Z_FULL;
  } else if (crossed && z == Z_HOLD_L && crossed[G_K0 + K_HLT]) {
    z = rr_drives_at_limit(p) ? Z_FULL : Z_COAST;
  }
  z = settle_zone(r, x, v, z);
  if (z != m->zone && (z == Z_HOLD_T || z == Z_HOLD_L) && crossed && crossed[G_ZONE]) snap_to_level(r, z == Z_HOLD_T ? p->v_target : p->v_limit);
  m->zone = z;
}

/* The side of each drive kink the state is on (a kink just crossed: on_events_cb). */
static void set_ksides(road *r) {
  road_modes *m = &r->m;
  const road_eval *e = eval_cached(r, r->y.x, state_speed(r, m, r->y.x));
  for (int k = 0; k < NK; ++k) m->kside[k] = e->sw[k] >= 0.0 ? 1.0 : -1.0;
  hy_invalidate(&r->y);
}

/* The modes the right-hand side depends on (all but the kink sides, which only guards use):
 * while they stay the same, a cached evaluation at the same state still holds. */
static int modes_differ(const road_modes *a, const road_modes *b) {
  return memcmp(a, b, offsetof(road_modes, kside)) != 0;
}

/* After a table or setting changed: nothing cached holds. */
static void classify(road *r) {
  r->mode_gen++;
  r->m.zone = Z_NONE;
  classify_modes(r);
  update_zone(r, NULL);
  set_ksides(r);
}

/* A stop rule already broken ends the run now: its guard can no longer cross. */
static void check_status(road *r) {
  if (r->status != PLANT_RUNNING) return;
  double g[NG];
  guards_cb(r, r->y.t, r->y.x, g);
  if (g[G_VLOW] < 0.0) r->status = PLANT_STOP_VOLTAGE_LOW;
  else if (g[G_VHIGH] < 0.0) r->status = PLANT_STOP_VOLTAGE_HIGH;
  else if (g[G_XMAX] < 0.0) r->status = PLANT_STOP_DISTANCE;
  else if (g[G_TMAX] < 0.0) r->status = PLANT_STOP_TIME;
}

static void on_events_cb(void *ctx, hy_state *y, const int *crossed) {
  road *r = (road *)ctx;
  road_modes *m = &r->m;
  const road_modes before = *m;
  r->prof.event_steps++;
  for (int k = 0; k < NG; ++k)
    if (crossed[k]) r->events++, r->prof.events_by_guard[k < ROAD_PROFILE_GUARDS ? k : ROAD_PROFILE_GUARDS - 1]++;
  if (crossed[G_VLOW]) set_status(r, PLANT_STOP_VOLTAGE_LOW);
  if (crossed[G_VHIGH]) set_status(r, PLANT_STOP_VOLTAGE_HIGH);
  if (crossed[G_XMAX]) set_status(r, PLANT_STOP_DISTANCE);
  if (crossed[G_TMAX]) set_status(r, PLANT_STOP_TIME);
  if (crossed[G_STOP]) {
    if (m->rstate == RS_STAND) {
      m->rstate = RS_RIDE; /* the dwell is over */
    } else if (m->rstate == RS_WALK || m->brake == BR_STOP) {
      enter_stand(r);
    } else {
      /* The deceleration that stops at the sign from the located state: a_stop at the exact
       * root (v² = 2·a_stop·(x_s − x)), and a hair more from just past it, so the bike comes to
       * rest on the sign whatever the location's tolerance. */
      m->brake = BR_STOP;
      const double dist = r->stops[m->stop_k] - y->x[XX], v = y->x[XV];
      m->a_brake = dist > 0.0 ? v * v / (2.0 * dist) : r->d.rid.a_stop;
      if (m->a_brake < r->d.rid.a_stop) m->a_brake = r->d.rid.a_stop;
    }
  }
  if (crossed[G_MOTION] && m->rstate == RS_RIDE) {
    if (m->brake == BR_STOP)
      enter_stand(r); /* stopped short of the sign (a climb braked harder than planned) */
    else {
      y->x[XV] = 0.0;
      m->motion = 0;
    }
  }
  if (crossed[G_WALK]) {
    if (m->rstate == RS_RIDE) {
      if (r->d.rid.walk_on)
        enter_walk(r);
      else
        set_status(r, PLANT_STOP_WALK);
    } else if (m->rstate == RS_WALK) {
      m->rstate = RS_RIDE;
      m->motion = 1;
    }
  }
  if (crossed[G_EMPTY]) m->empty = !m->empty;
  if (crossed[G_FULL]) m->full = !m->full;
  double kold[NK];
  for (int k = 0; k < NK; ++k) kold[k] = m->kside[k];
  const int chain_old = m->chain, surf_old = m->surf, fwd_old = m->rstate == RS_WALK || m->motion >= 0;
  const double step_old = m->step_next_x;
  const int zone_old = m->zone;
  classify_modes(r);
  update_zone(r, crossed);
  /* A boundary located on its near side (the located state a hair short of it) is passed
   * all the same, or it would be found again a hair on: the chain's window, a surface
   * boundary, a grade step, a kink. */
  if (crossed[G_CHAIN] && m->chain == chain_old) m->chain = !chain_old;
  if (crossed[G_SURF] && m->surf == surf_old) set_surface(r, surf_old + (fwd_old ? 1 : -1));
  if (crossed[G_GSTEP] && m->step_next_x == step_old) m->step_next_x = next_grade_step(r, step_old);
  if (modes_differ(&before, m)) r->mode_gen++;
  set_ksides(r);
  /* (A zone changed, the kinks' sides are the new zone's, read afresh.) */
  for (int k = 0; k < NK && m->zone == zone_old; ++k)
    if (crossed[G_K0 + k] && m->kside[k] == kold[k]) m->kside[k] = -kold[k];
  check_status(r);
}

static const hy_system ROAD_SYSTEM = {
    NX, NG, NXC, rhs_cb, guards_cb, project_cb, NULL, running_cb, on_events_cb, NXC,
};

/* ---- outputs ------------------------------------------------------------------------------- */

static double ec_of(const road *r, double vrc) { return 0.5 * r->d.bat.c1 * vrc * vrc; }

static void refresh_outputs(road *r) {
  road_eval e;
  const double *x = r->y.x;
  const double v = state_speed(r, &r->m, x);
  eval_at(r, &r->m, x, v, 0, &e);
  const double *s = r->set;
  double *o = r->out;
  for (int k = 0; k < PLANT_NOUTPUTS; ++k) o[k] = 0.0;
  o[PLANT_O_TIME] = r->y.t;
  o[PLANT_O_DISTANCE] = x[XX];
  o[PLANT_O_SPEED] = v;
  o[PLANT_O_WHEEL_OMEGA] = e.omega;
  o[PLANT_O_PEDAL_RPM] = rr_cadence(e.w_c, e.tau_c) * 60.0 / TWO_PI;
  o[PLANT_O_VOLTAGE] = e.v_bus;
  o[PLANT_O_CURRENT] = e.i_b;
  o[PLANT_O_GRADE] = e.theta;
  o[PLANT_O_ELEVATION] = x[XH];
  o[PLANT_O_MODE] = s[PLANT_S_MODE];
  o[PLANT_O_GEAR] = e.gear;
  o[PLANT_O_ACCEL] = e.accel;
  o[PLANT_O_STATUS] = r->status;
  o[PLANT_O_MOTION] = r->m.rstate == RS_WALK ? 1 : r->m.motion;
  o[PLANT_O_CLAMPED] = e.limited;
  /* Bonds, where the road model has them: crank (1), wheel (2), motor (13–16). */
  o[PLANT_O_E1] = e.tau_c;
  o[PLANT_O_F1] = rr_cadence(e.w_c, e.tau_c); /* the crank's side of the freewheel (road_rider.h) */
  o[PLANT_O_E2] = e.f_rider * r->d.veh.r;
  o[PLANT_O_F2] = e.omega;
  o[PLANT_O_E13] = (e.f_motor - e.f_regen - e.f_chain) * r->d.veh.r;
  o[PLANT_O_F13] = e.omega;
  o[PLANT_O_E14] = e.e;
  o[PLANT_O_F14] = e.i_in > 0.0 ? -e.i_in : (e.f_regen > 0.0 ? -e.i_m : e.i_m);
  o[PLANT_O_E15] = e.rw * o[PLANT_O_F14];
  o[PLANT_O_F15] = o[PLANT_O_F14];
  o[PLANT_O_E16] = e.v_bus;
  o[PLANT_O_F16] = e.i_b;

  const double ke = kinetic_j(r, v);
  const double dke = ke - r->ke0;
  const double dec = ec_of(r, x[XVRC]) - r->ec0;
  o[PLANT_O_BATT_OUT] = x[LBOUT];
  o[PLANT_O_BATT_IN] = x[LBIN];
  o[PLANT_O_PEDAL_WORK] = x[LPED];
  o[PLANT_O_RE_LOSS] = x[LCU];
  o[PLANT_O_FRIC_REAR] = x[LFR];
  o[PLANT_O_FRIC_FRONT] = x[LFF];
  o[PLANT_O_ROLLING] = x[LROLL];
  o[PLANT_O_DPE] = x[LPE];
  o[PLANT_O_DKE] = dke;
  const double supplied = x[LBOUT] - x[LBIN] + x[LPED] + x[LWALK];
  const double used = x[LDRAG] + x[LROLL] + x[LFR] + x[LFF] + x[LIRON] + x[LCU] + x[LCTRL] + x[LRECT] + x[LCONV] +
                      x[LBINT] + x[LBRAKE] + x[LDT] + x[LPE] + dke;
  /* The energies that went through the bike: what was supplied, the kinetic energy it
   * started with and what a descent released. */
  const double scale = x[LBOUT] + x[LBIN] + x[LPED] + fabs(x[LWALK]) + r->ke0 + fabs(x[LPE]) + fabs(x[LDRAG]);
  o[PLANT_O_BALANCE] = scale > 0.0 ? fabs(supplied - used) / scale : 0.0;
  o[PLANT_O_CHARGE_OUT] = x[LQ];
  o[PLANT_O_MIN_SPEED] = isfinite(r->min_speed) ? r->min_speed : 0.0;
  o[PLANT_O_MAX_SPEED] = r->max_speed;
  o[PLANT_O_MAX_PEDAL_RPM] = r->max_rpm;
  o[PLANT_O_MEAN_CURRENT] = r->y.t > 0.0 ? x[LQ] / r->y.t : e.i_b;
  o[PLANT_O_STEPS] = (double)r->y.steps;
  o[PLANT_O_RHS_EVALS] = (double)r->rhs_evals;
  o[PLANT_O_EVENTS] = (double)r->events;

  o[PLANT_O_SOC] = x[XSOC];
  o[PLANT_O_BATT_OCV] = e.ocv;
  o[PLANT_O_BATT_RC_V] = x[XVRC];
  o[PLANT_O_ENERGY_LEFT] = rb_energy_left_j(&r->d.bat, x[XSOC]);
  o[PLANT_O_MOTOR_TEMP] = x[XTW];
  o[PLANT_O_MOTOR_CURRENT] = o[PLANT_O_F14];
  o[PLANT_O_MOTOR_TORQUE] = o[PLANT_O_E13] - e.t_loss;
  o[PLANT_O_MOTOR_POWER] = (e.f_motor - e.f_regen - e.f_chain) * v;
  {
    double pt[4];
    rm_point(&r->d.mot, x[XTW], e.omega, o[PLANT_O_F14], pt);
    o[PLANT_O_MOTOR_EFF] = pt[3];
  }
  o[PLANT_O_DUTY] = e.duty;
  o[PLANT_O_RIDER_POWER_OUT] = e.p_crank;
  o[PLANT_O_RIDER_STATE] = (double)r->m.rstate;
  o[PLANT_O_BRAKE_FORCE] = e.f_brake;
  o[PLANT_O_REGEN_CURRENT] = e.i_b < 0.0 ? -e.i_b : 0.0;
  o[PLANT_O_RECT_V] = e.i_in > 0.0 || r->m.chain ? e.v_rect : 0.0;
  o[PLANT_O_PHASE_PEAK_V] = e.e * (3.141592653589793 / (3.0 * 1.7320508075688772));
  o[PLANT_O_AIR_SPEED] = e.v_air;
  o[PLANT_O_DRAG_FORCE] = e.f_drag;
  o[PLANT_O_AIR_DENSITY_NOW] = e.rho;
  o[PLANT_O_CRR_NOW] = r->m.crr;
  o[PLANT_O_STOPS_MADE] = r->stops_made;
  o[PLANT_O_WALK_TIME] = r->walk_time;
  o[PLANT_O_WALK_DISTANCE] = r->walk_dist;
  o[PLANT_O_WALK_COUNT] = r->walk_count;
  o[PLANT_O_MAX_MOTOR_TEMP] = r->max_temp;
  o[PLANT_O_MIN_VOLTAGE] = isfinite(r->min_voltage) ? r->min_voltage : e.v_bus;
  o[PLANT_O_DRAG_LOSS] = x[LDRAG];
  o[PLANT_O_BRAKE_LOSS] = x[LBRAKE];
  o[PLANT_O_DRIVETRAIN_LOSS] = x[LDT];
  o[PLANT_O_COPPER_LOSS] = x[LCU];
  o[PLANT_O_IRON_LOSS] = x[LIRON];
  o[PLANT_O_CTRL_LOSS] = x[LCTRL];
  o[PLANT_O_RECT_LOSS] = x[LRECT];
  o[PLANT_O_CONV_LOSS] = x[LCONV];
  /* The RC pair's dissipation: ∫v_rc·I_b less the energy its capacitor holds now. */
  o[PLANT_O_BATT_LOSS] = x[LBINT] - dec;
  o[PLANT_O_WALK_WORK] = x[LWALK];
  o[PLANT_O_REGEN_ENERGY] = x[LREGEN];
  o[PLANT_O_BRAKE_POWER] = e.f_brake * v;
}

/* ---- lifecycle ------------------------------------------------------------------------------- */

road *road_create(const double *set) {
  road *r = (road *)calloc(1, sizeof(road));
  if (!r) return NULL;
  r->set = set;
  r->hint_grade = r->hint_wind = DIST_HINT_START;
  road_reset(r);
  return r;
}

void road_destroy(road *r) {
  if (!r) return;
  dist_table_free(&r->grade);
  dist_table_free(&r->heading);
  dist_table_free(&r->wind);
  dist_table_free(&r->surface);
  free(r->gsteps);
  free(r->gslope);
  free(r->gtrig);
  free(r->wslope);
  free(r->stops);
  free(r->series);
  free(r);
}

static void set_tolerances(road *r) {
  const double *s = r->set;
  const double nominal[NXC] = {10.0, 1e4, 100.0, 1.0, 1.0, 100.0};
  r->y.rtol = s[PLANT_S_RTOL];
  for (int j = 0; j < NXC; ++j) r->y.atol[j] = s[PLANT_S_ATOL_SCALE] * nominal[j];
}

/* The wind's head-on fraction cos(wind_from − heading) at each heading row. */
static int rebuild_wind(road *r) {
  const int n = r->heading.n;
  r->wind_fresh = 0;
  if (n == 0) {
    dist_table_free(&r->wind);
    free(r->wslope);
    r->wslope = NULL;
    r->wind_fresh = 1;
    r->wind_built_rad = r->d.veh.wind_from_rad;
    return 0;
  }
  double *c = (double *)malloc(sizeof(double) * (size_t)n);
  if (!c) return -1;
  for (int k = 0; k < n; ++k) c[k] = det_cos_any(r->d.veh.wind_from_rad - r->heading.v[k]);
  static const dist_table_spec spec = {"heading table", "wind fraction", "", -1.0, 1.0};
  const int rc = dist_table_set(&r->wind, r->heading.x, c, n, &spec, r->err, sizeof r->err);
  free(c);
  r->hint_wind = DIST_HINT_START;
  /* The slopes of whatever table the wind holds now (a refused table leaves the old one). */
  const dist_table *t = &r->wind;
  free(r->wslope);
  r->wslope = NULL;
  if (t->n > 0) {
    r->wslope = (double *)malloc(sizeof(double) * (size_t)t->n);
    if (!r->wslope) {
      dist_table_free(&r->wind);
      snprintf(r->err, sizeof r->err, "heading table: out of memory for %d points", t->n);
      return -1;
    }
    /* The same division dist_table_linear makes, so the fraction is the same to the bit. */
    for (int k = 0; k < t->n; ++k)
      r->wslope[k] =
          (k + 1 < t->n && t->x[k + 1] > t->x[k]) ? (t->v[k + 1] - t->v[k]) / (t->x[k + 1] - t->x[k]) : 0.0;
  }
  r->wind_fresh = rc == 0;
  r->wind_built_rad = r->d.veh.wind_from_rad;
  return rc;
}

void road_reset(road *r) {
  const double *s = r->set;
  derive(r);
  memset(&r->y, 0, sizeof r->y);
  set_tolerances(r);
  double *x = r->y.x;
  x[XV] = s[PLANT_S_START_SPEED];
  if (x[XV] < 0.0 && s[PLANT_S_ROLLBACK] == 0.0) x[XV] = 0.0;
  x[XSOC] = s[PLANT_S_START_SOC];
  x[XTW] = s[PLANT_S_MOTOR_START_TEMP];
  memset(&r->m, 0, sizeof r->m);
  r->m.rstate = RS_RIDE;
  r->status = PLANT_RUNNING;
  r->rhs_evals = r->events = 0;
  memset(&r->prof, 0, sizeof r->prof);
  r->zone_a_prev = r->zone_v_prev = r->zone_a_prev_h = 0.0; /* no last step: a reset forgets the last ride */
  r->level_t_at = NAN;
  r->stops_made = r->walk_time = r->walk_dist = r->walk_count = 0.0;
  r->max_speed = 0.0;
  r->min_speed = INFINITY;
  r->max_rpm = 0.0;
  r->min_voltage = INFINITY;
  r->max_temp = -INFINITY;
  r->err[0] = 0;
  r->srows = 0;
  r->sclosed = 0;
  r->sinterval = 0.0;
  r->hint_grade = r->hint_wind = DIST_HINT_START;
  /* A sweep resets a plant per ride: the wind table is rebuilt only when stale (rebuild_wind
   * runs as the heading table or the wind's direction is set; a failed one is redone here). */
  if (!r->wind_fresh || r->wind_built_rad != r->d.veh.wind_from_rad) rebuild_wind(r);
  classify(r);
  r->ke0 = kinetic_j(r, state_speed(r, &r->m, r->y.x));
  /* A walk entered at reset: its kinetic energy is the walker's, counted from zero. */
  if (r->m.rstate == RS_WALK) r->ke0 = kinetic_j(r, 0.0);
  r->ec0 = ec_of(r, x[XVRC]);
  memcpy(r->x0, x, sizeof r->x0);
  sample_stats(r, x, 0.0);
  check_status(r);
  refresh_outputs(r);
}

int road_check_settings(const double *s, char *err, size_t errlen) {
  if (s[PLANT_S_CADENCE_LO] >= s[PLANT_S_CADENCE_HI]) {
    snprintf(err, errlen, "rider_cadence_lo_rpm: %g rpm must be below rider_cadence_hi_rpm (%g rpm)",
             s[PLANT_S_CADENCE_LO], s[PLANT_S_CADENCE_HI]);
    return -1;
  }
  if (s[PLANT_S_BOOST_VIN_MIN] >= s[PLANT_S_BOOST_VIN_MAX]) {
    snprintf(err, errlen, "boost_vin_min_v: %g V must be below boost_vin_max_v (%g V)", s[PLANT_S_BOOST_VIN_MIN],
             s[PLANT_S_BOOST_VIN_MAX]);
    return -1;
  }
  if (s[PLANT_S_STOP_LOW_ON] != 0.0 && s[PLANT_S_STOP_HIGH_ON] != 0.0 && s[PLANT_S_STOP_LOW] >= s[PLANT_S_STOP_HIGH]) {
    snprintf(err, errlen, "stop_below_v: %g V must be below stop_above_v (%g V) when both limits are on",
             s[PLANT_S_STOP_LOW], s[PLANT_S_STOP_HIGH]);
    return -1;
  }
  return 0;
}

void road_settings_changed(road *r, int wind_from_changed) {
  const double m_old = r->d.veh.m_eff_kg, c1_old = r->d.bat.c1;
  derive(r);
  r->mode_gen++;
  set_tolerances(r);
  const double v = state_speed(r, &r->m, r->y.x);
  /* A mass change keeps the speed; the kinetic-energy baseline takes the jump, so the
   * ledger stays a balance of powers (as the thesis plant does). Likewise the RC pair's C1. */
  r->ke0 += 0.5 * (r->d.veh.m_eff_kg - m_old) * v * v;
  r->ec0 += 0.5 * (r->d.bat.c1 - c1_old) * r->y.x[XVRC] * r->y.x[XVRC];
  if (wind_from_changed) rebuild_wind(r);
  if (r->status == PLANT_STALLED) r->status = PLANT_RUNNING;
  if (r->m.rstate == RS_HELD) r->m.rstate = RS_RIDE;
  classify(r);
  check_status(r);
  refresh_outputs(r);
}

/* ---- tables ----------------------------------------------------------------------------------- */

int road_set_grade_table(road *r, const double *x_m, const double *a, int n) {
  if (dist_table_set(&r->grade, x_m, a, n, &GRADE_SPEC, r->err, sizeof r->err) != 0) return -1;
  r->hint_grade = DIST_HINT_START;
  free(r->gslope);
  free(r->gtrig);
  r->gslope = n > 0 ? (double *)malloc(sizeof(double) * (size_t)n) : NULL;
  r->gtrig = n > 0 ? (double *)malloc(sizeof(double) * 2 * (size_t)n) : NULL;
  if (n > 0 && (!r->gslope || !r->gtrig)) {
    free(r->gslope);
    free(r->gtrig);
    r->gslope = r->gtrig = NULL;
    dist_table_free(&r->grade);
    snprintf(r->err, sizeof r->err, "grade table: out of memory for %d points", n);
    return -1;
  }
  for (int k = 0; k < n; ++k) {
    r->gslope[k] = (k + 1 < n && x_m[k + 1] > x_m[k]) ? (a[k + 1] - a[k]) / (x_m[k + 1] - x_m[k]) : 0.0;
    r->gtrig[2 * k] = det_sin(r->grade.v[k]);
    r->gtrig[2 * k + 1] = det_cos(r->grade.v[k]);
  }
  int ns = 0;
  for (int k = 1; k < n; ++k)
    if (x_m[k] == x_m[k - 1]) ns++;
  free(r->gsteps);
  r->gsteps = NULL;
  r->ngsteps = 0;
  if (ns > 0) {
    r->gsteps = (double *)malloc(sizeof(double) * (size_t)ns);
    if (!r->gsteps) {
      snprintf(r->err, sizeof r->err, "grade table: out of memory for %d steps", ns);
      return -1;
    }
    for (int k = 1; k < n; ++k)
      if (x_m[k] == x_m[k - 1]) r->gsteps[r->ngsteps++] = x_m[k];
  }
  classify(r);
  refresh_outputs(r);
  return 0;
}

int road_set_heading_table(road *r, const double *x_m, const double *h, int n) {
  static const dist_table_spec spec = {"heading table", "heading", "rad", -1e3, 1e3};
  if (dist_table_set(&r->heading, x_m, h, n, &spec, r->err, sizeof r->err) != 0) return -1;
  if (rebuild_wind(r) != 0) return -1;
  r->mode_gen++;
  hy_invalidate(&r->y);
  refresh_outputs(r);
  return 0;
}

int road_set_surface_table(road *r, const double *x_m, const double *crr, int n) {
  static const dist_table_spec spec = {"surface table", "crr", "", 0.0, 0.5};
  if (dist_table_set(&r->surface, x_m, crr, n, &spec, r->err, sizeof r->err) != 0) return -1;
  classify(r);
  refresh_outputs(r);
  return 0;
}

int road_set_stops(road *r, const double *x_m, int n) {
  if (n < 0 || n > DIST_TABLE_MAX_ROWS) {
    snprintf(r->err, sizeof r->err, "stops: count %d is out of range", n);
    return -1;
  }
  for (int k = 0; k < n; ++k) {
    if (!isfinite(x_m[k])) {
      snprintf(r->err, sizeof r->err, "stops: stop %d is not a finite number", k);
      return -1;
    }
    if (k > 0 && !(x_m[k] > x_m[k - 1])) {
      snprintf(r->err, sizeof r->err, "stops: distances must increase (stop %d at %g m after %g m)", k, x_m[k],
               x_m[k - 1]);
      return -1;
    }
  }
  double *st = NULL;
  if (n > 0) {
    st = (double *)malloc(sizeof(double) * (size_t)n);
    if (!st) {
      snprintf(r->err, sizeof r->err, "stops: out of memory for %d stops", n);
      return -1;
    }
    for (int k = 0; k < n; ++k) st[k] = x_m[k];
  }
  free(r->stops);
  r->stops = st;
  r->nstops = n;
  r->m.stop_k = 0;
  if (r->m.brake == BR_STOP) r->m.brake = BR_NONE;
  classify(r);
  refresh_outputs(r);
  return 0;
}

/* ---- stepping -------------------------------------------------------------------------------- */


/* hy_illinois_update with Anderson and Björck's factor: the end kept twice in a row has its value
 * scaled by 1 − g_new/g_replaced (0.5 where that is not in (0, 1)). */
static inline void road_ab_update(double p, double gm, double *lo, double *hi, double *glo, double *ghi, int *side) {
  if (gm < 0.0) {
    if (*side == -1) {
      const double m = 1.0 - gm / *ghi;
      *glo *= (m > 0.0 && m < 1.0) ? m : 0.5;
    }
    *hi = p;
    *ghi = gm;
    *side = -1;
  } else {
    if (*side == 1) {
      const double m = 1.0 - gm / *glo;
      *ghi *= (m > 0.0 && m < 1.0) ? m : 0.5;
    }
    *lo = p;
    *glo = gm;
    *side = 1;
  }
}

/*
 * Events whose time is known before the step (adaptive steps only): the step is cut to land on
 * the first of them, which then counts as crossed at the step's end, with no crossing attempt,
 * root-finding or re-step. Braking to a stop sign at the planned deceleration (v̇ = −a exactly,
 * checked on the step's first stage), v falls linearly, so the bike comes to rest at t + v/a and
 * the chain leaves its input window, V_oc = Ke·v/r − 2V_d = V_in,min, at t + (V_oc − V_in,min)·r/(Ke·a);
 * the time limit is a time. Returns the time to it (s) and the guard, or INFINITY and −1.
 */
/* eval_at's sw[K_TAUP] at speed v (riding forward under the full drive), the same arithmetic. */
static double rider_taup_sw(const road *r, double v) {
  const double omega = v * r->d.veh.inv_r, w_c = omega / rr_gear(&r->d.rid, omega);
  const double wc = w_c > 0.0 ? w_c : 0.0;
  return rr_legs_torque(&r->d.rid, wc) * wc - r->d.rid.power_w;
}

/* v̇ under the current modes at the present state with the speed set to v and the position moved on
 * by dx (the grade, wind and surface there; the battery's and winding's states as they are). */
static double accel_at(road *r, double v, double dx) {
  double xq[HY_MAX_STATES];
  hy_copy(xq, r->y.x, NXC);
  xq[XX] += dx;
  xq[XV] = v;
  road_eval e;
  /* (The table walks' hints stay where the steps are: this point is metres on.) */
  const int hg = r->hint_grade, hw = r->hint_wind;
  eval_at(r, &r->m, xq, v, 0, &e);
  r->hint_grade = hg, r->hint_wind = hw;
  return e.accel;
}

/* The time from speed v0 (v̇ = a0 there) up to speed lv under the full drive, t = ∫ dv/v̇(v): v̇ is
 * evaluated at the midpoint speed and at lv (each where the bike will be by then, from the guess
 * tz), the quadratic through the three is integrated by 4-point Gauss–Legendre. v̇(v) is smooth
 * and nearly linear on this branch, so this is good to ~1e-4 of t, where a cubic in time
 * extrapolated from the last step was off by up to 10 %. Returns tz where v̇ is not positive. */
static double level_time(road *r, double lv, double v0, double a0, double tz) {
  const double vm = 0.5 * (v0 + lv);
  const double am = accel_at(r, vm, 0.5 * (v0 + vm) * 0.5 * tz);
  const double al = accel_at(r, lv, vm * tz);
  if (!(al > 0.0) || !(am > 0.0)) return tz;
  static const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  static const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  double t = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double s = 0.5 * (1.0 + gx[i]); /* (v − v0)/(lv − v0) at the node */
    const double a = a0 * (2.0 * s - 1.0) * (s - 1.0) - 4.0 * am * s * (s - 1.0) + al * s * (2.0 * s - 1.0);
    if (!(a > 0.0)) return tz;
    t += gw[i] / a;
  }
  return 0.5 * (lv - v0) * t;
}

/* h_try: the step about to be tried (the level's quadrature is spent only when the level is near). */
static double landing_dt(road *r, int *guard, double h_try) {
  const road_modes *m = &r->m;
  const hy_state *y = &r->y;
  double dt = INFINITY;
  *guard = -1;
  if (m->rstate == RS_RIDE && m->motion > 0 && m->brake == BR_STOP) {
    const double a = m->a_brake, v = y->x[XV];
    if (a > 0.0 && v > 0.0 && fabs(y->st.k[0][XV] + a) <= 1e-12 * a) {
      dt = v / a;
      *guard = G_MOTION;
      if (chain_usable(r) && m->chain) {
        const double kr = r->d.mot.ke * r->d.veh.inv_r;
        const double voc = rg_open_v(&r->d.chn, r->d.mot.ke * (v * r->d.veh.inv_r));
        const double lo = voc - r->d.chn.vin_min, hi = r->d.chn.vin_max - voc;
        if (lo > 0.0 && lo < hi && lo / (kr * a) < dt) dt = lo / (kr * a), *guard = G_CHAIN;
      }
    }
  }
  /* Held on a level, v is constant (v̇ = 0 to rounding, checked on the first stage), so braking for
   * the next stop sign starts where v² = 2·a_stop·(x_s − x), at a known time. */
  if (m->rstate == RS_RIDE && m->motion > 0 && m->brake == BR_NONE && (m->zone == Z_HOLD_T || m->zone == Z_HOLD_L) &&
      m->stop_k < r->nstops) {
    const double v = y->x[XV];
    if (v > 0.0 && fabs(y->st.k[0][XV]) <= 1e-12 * v) {
      const double dts = (r->stops[m->stop_k] - v * v / (2.0 * r->d.rid.a_stop) - y->x[XX]) / v;
      if (dts > 0.0 && dts < dt) dt = dts, *guard = G_STOP;
    }
  }
  /* Riding up to a level under the full drive: the time v reaches it, by quadrature (level_time)
   * once the guess (the cubic through the last plain step's start and this one's speed and v̇,
   * Hermite's, solved by Newton; the linear guess after an event) puts it within two steps. The
   * hold that starts there is taken back onto the level along its rates (snap_to_level), so the
   * prediction need only be good to ZONE_LAND_RTOL·rtol of the level: the step ends on it and the
   * hold starts with no crossing attempt, root-finding or re-step. The aim is half that tolerance
   * past the level, and only a step that reaches the level counts as landed (landed()): the snap
   * then only ever goes back in time, never on past the run's end or a guard. */
  if (m->rstate == RS_RIDE && m->motion > 0 && m->brake == BR_NONE && m->zone == Z_FULL) {
    const double lv = rr_first_level(&r->d.rid) * (1.0 + 0.5 * ZONE_LAND_RTOL * y->rtol), v = y->x[XV];
    const double a = y->st.k[0][XV];
    if (lv > v && a > 0.0) {
      const double H = r->zone_a_prev_h, dv = lv - v;
      double tz = dv / a;
      if (H > 0.0) {
        const double c3 = (2.0 * (r->zone_v_prev - v) + (a + r->zone_a_prev) * H) / (H * H * H);
        const double c2 = (a - r->zone_a_prev + 3.0 * c3 * H * H) / (2.0 * H);
        for (int it = 0; it < 4; ++it) {
          const double f = tz * (a + tz * (c2 + tz * c3)) - dv, fp = a + tz * (2.0 * c2 + 3.0 * tz * c3);
          if (!(fp > 0.0)) break;
          tz -= f / fp;
        }
      }
      /* (Only where the guess lands within the step: wider gates spent two evaluations a pull-away for
       * landings that did not happen.) */
      if (tz > 0.0 && tz < dt && tz < h_try) {
        if (r->level_t_at != y->t || r->level_v_at != v || r->level_gen != r->mode_gen) {
          r->level_t = level_time(r, lv, v, a, tz);
          r->level_t_at = y->t, r->level_v_at = v, r->level_gen = r->mode_gen;
          r->prof.level_quads++;
        }
        tz = r->level_t;
      }
      if (tz > 0.0 && tz < dt) dt = tz, *guard = G_ZONE;
    }
  }
  const double dtt = r->set[PLANT_S_MAX_TIME] - y->t;
  if (dtt > 0.0 && dtt < dt) dt = dtt, *guard = G_TMAX;
  if (!(dt > 1e-9 * (1.0 + fabs(y->t)))) dt = INFINITY, *guard = -1;
  return dt;
}

/* The landed guard is within rounding of zero at the step's end: the prediction held. */
static int landed(const road *r, int guard, const double *x0, const double *g1) {
  if (guard == G_MOTION) return fabs(g1[G_MOTION]) <= 1e-9 * x0[XV];
  if (guard == G_CHAIN) return fabs(g1[G_CHAIN]) <= 1e-9 * (r->d.chn.vin_min + 1.0);
  if (guard == G_STOP) return fabs(g1[G_STOP]) <= 1e-9 * (x0[XV] * x0[XV] + 1.0);
  if (guard == G_ZONE) return g1[G_ZONE] <= 0.0 && -g1[G_ZONE] <= ZONE_LAND_RTOL * r->y.rtol * rr_first_level(&r->d.rid);
  return guard == G_TMAX && fabs(g1[G_TMAX]) <= 1e-9 * (1.0 + fabs(r->y.t));
}

/*
 * One step of at most h (hybrid.h's hy_attempt, but events are located on the step's
 * continuous extension instead of by re-stepping: a route has stop signs, walks and chain
 * switches by the dozen, and each probe then costs one guard evaluation, not six
 * stages). The event state is the 4th-order extension at the root, as accurate as the step.
 * Returns HY_REJECTED, HY_STEP, HY_EVENT (crossed[] set) or HY_NONFINITE.
 */
static int road_attempt(road *r, double h, int adaptive, double *h_taken, double *h_suggest, int *crossed) {
  const hy_system *s = &ROAD_SYSTEM;
  hy_state *y = &r->y;
  hy_stages *st = &y->st;
  double x1[HY_MAX_STATES], g0[NG], g1[NG], err = 0.0;
  r->prof.attempts++;
  if (!y->k1_valid) {
    r->prof.restarts++;
    rhs_cb(r, y->x, st->k[0]);
    y->k1_valid = 1;
  }
  /* The guards at the start, now, while the evaluation f(x0) just made is the cached one (after the
   * stages it would have to be made again), and kept for a rejected step's retry. */
  if (y->k1_valid != 2) {
    guards_cb(r, y->t, y->x, y->g_start);
    y->k1_valid = 2;
  }
  int land = -1;
  if (adaptive) {
    const double dt_land = landing_dt(r, &land, h);
    if (land >= 0 && dt_land <= h)
      h = dt_land;
    else
      land = -1;
  }
  hy_dp_step(s, r, y, st, h, x1, 1, adaptive ? &err : NULL);
  if (adaptive) {
    double fac;
    if (!isfinite(err)) err = 1e10;
    /* err^(−1/5) from the table-driven exp and log (hybrid.h's Newton iteration, eight
     * dependent divisions, cost ~5 % of a ride; the two agree to about an ulp). */
    fac = (err <= 1e-30) ? 5.0 : 0.9 * det_exp(-0.2 * det_log(err));
    if (fac > 5.0) fac = 5.0;
    if (fac < 0.2) fac = 0.2;
    *h_suggest = h * fac;
    if (err > 1.0 || !hy_all_finite(x1, NX)) {
      r->prof.rejected++;
      return HY_REJECTED;
    }
  }
  if (!adaptive && !hy_all_finite(x1, NX)) { /* (adaptive: checked with the error above) */
    *h_taken = 0.0;
    return HY_NONFINITE;
  }
  hy_copy(g0, y->g_start, NG);
  guards_cb(r, y->t + h, x1, g1);
  const int land_ok = land >= 0 && g0[land] >= 0.0 && landed(r, land, y->x, g1);
  if (land_ok && !(g1[land] < 0.0)) g1[land] = -0.0 - 1e-300;
  /* The live guards hold at the start; those of them below zero at the end crossed. Only
   * these enter the root-finding: a guard that stays positive would flatten the minimum and
   * stall the secant. */
  int live[NG], hunt[NG], any = 0;
  double g0min = 1e300, g1min = 1e300;
  for (int j = 0; j < NG; ++j) {
    live[j] = g0[j] >= 0.0;
    hunt[j] = live[j] && g1[j] < 0.0;
    if (!hunt[j]) continue;
    any = 1;
    if (g0[j] < g0min) g0min = g0[j];
    if (g1[j] < g1min) g1min = g1[j];
  }
  double x0[HY_MAX_STATES];
  const double t0 = y->t;
  hy_copy(x0, y->x, NX);
  /* The level's prediction reads the last plain step (an event's step may straddle a kink). */
  r->zone_a_prev_h = 0.0;
  if (!any) {
    r->zone_a_prev = st->k[0][XV];
    r->zone_v_prev = x0[XV];
    r->zone_a_prev_h = h;
    hy_copy(y->x, x1, NX);
    y->t += h;
    *h_taken = h;
    y->steps++;
    after_step(r, x0, t0, x1, h);
    hy_copy(st->k[0], st->k[6], NX); /* first same as last */
    hy_copy(y->g_start, g1, NG);
    y->k1_valid = 2;
    return HY_STEP;
  }
  /* Regula falsi with Anderson and Björck's factor (road_ab_update) on the step fraction for
   * F = min of the live guards along the extension. */
  double xs[HY_MAX_STATES], gs[NG], xh[HY_MAX_STATES], gh[NG];
  hy_copy(xh, x1, NX);
  hy_copy(gh, g1, NG);
  double lo = 0.0, hi = 1.0, glo = g0min, ghi = g1min;
  int side = 0, probe_eval = 0;
  for (int j = 0; j < NG; ++j) {
    gs[j] = 1.0;
    if (hunt[j] && guard_needs_eval(j)) probe_eval = 1;
  }
  /* Located to 0.1 s × rtol (3 µs at the bench's 3e-5, 10 ps at the default 1e-10): the state
   * is taken at the located time whatever it is, so this only moves the switch a little, and
   * a kink moved by δt changes the state by O(δt²). */
  const double tol = (4.0 * DBL_EPSILON * fabs(y->t + h) + 1e-12 + 0.1 * y->rtol) / h;
  /* Only the landed guard crossed: its event is the step's end. */
  int only_land = land_ok && hunt[land];
  for (int j = 0; only_land && j < NG; ++j) only_land = j == land || !hunt[j];
  if (only_land) lo = hi;
  /* One gear clamp alone crossed while the bike speeds up: its switching function is linear in v
   * on its branch (ω/ω_hi, ω/ω_lo against g_set or the limits), so along the extension it is the
   * linear interpolation in v of its two end values, and the probes need only the extension's v,
   * not the elements. */
  int vlin = -1, nhunt = 0;
  for (int j = 0; j < NG; ++j)
    if (hunt[j]) nhunt++, vlin = j;
  if (nhunt != 1 || !(vlin >= G_K0 + K_GLO && vlin <= G_K0 + K_GMAX) || r->m.rstate != RS_RIDE || r->m.motion <= 0 ||
      !(x0[XV] > 0.0 && x1[XV] > x0[XV]))
    vlin = -1;
  for (int k = 0; vlin >= 0 && k < 7; ++k)
    if (!(st->k[k][XV] > 0.0)) vlin = -1;
  /* The power bound alone crossed under the full drive: its switching function is one of v alone
   * (rider_taup_sw), so the probes need only the extension's v, not the elements. */
  const int taup = nhunt == 1 && hunt[G_K0 + K_TAUP] && r->m.rstate == RS_RIDE && r->m.motion > 0 &&
                   r->m.brake == BR_NONE && r->m.zone == Z_FULL && r->d.rid.power_w > 0.0;
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    double th = hi - ghi * (hi - lo) / (ghi - glo);
    if (th != th) th = 0.5 * (lo + hi);
    /* Keep a tolerance's distance from the ends: once the secant has landed on the root
     * (a linear guard, the dwell's clock, does so at once), the next probe lands across it
     * and closes the bracket, where a bisection would crawl on for forty halvings. */
    if (th - lo < 0.5 * tol) th = lo + 0.5 * tol;
    if (hi - th < 0.5 * tol) th = hi - 0.5 * tol;
    r->prof.probes++;
    if (vlin >= 0) {
      hy_dense_n(x0, x1, st, h, th, xs, XV + 1);
      const double gm = g0[vlin] + (g1[vlin] - g0[vlin]) * ((xs[XV] - x0[XV]) / (x1[XV] - x0[XV]));
      road_ab_update(th, gm, &lo, &hi, &glo, &ghi, &side);
      continue; /* the event state and its guards come from the re-step (or are x1's) */
    }
    if (taup) {
      hy_dense_n(x0, x1, st, h, th, xs, XV + 1);
      road_ab_update(th, r->m.kside[K_TAUP] * rider_taup_sw(r, xs[XV]), &lo, &hi, &glo, &ghi, &side);
      continue;
    }
    hy_dense_n(x0, x1, st, h, th, xs, NXC); /* the guards read only the controlled states */
    project_cb(r, xs);
    guards_of(r, t0 + th * h, xs, gs, probe_eval);
    double gm = 1e300;
    for (int j = 0; j < NG; ++j)
      if (hunt[j] && gs[j] < gm) gm = gs[j];
    road_ab_update(th, gm, &lo, &hi, &glo, &ghi, &side);
    if (gm < 0.0) {
      hy_copy(xh, xs, NXC); /* the rest comes from the re-step below */
      hy_copy(gh, gs, NG);
    }
  }
  /* The event state from a Runge–Kutta step of its own length (5th order, like every other
   * step end, so the energy ledger keeps its accuracy; the extension between step ends is
   * not error-controlled and can be far off where the solution is rough). A guard the
   * extension found crossed counts as crossed even if the re-step leaves it a rounding
   * above zero: on_events_cb then switches its mode explicitly, not by classification. */
  if (hi < 1.0) {
    int hunted_neg[NG];
    for (int j = 0; j < NG; ++j) hunted_neg[j] = hunt[j] && gh[j] < 0.0;
    hy_stages st_full;
    hy_copy(st_full.k[0], st->k[0], NX);
    hy_dp_step(s, r, y, &st_full, hi * h, xh, 0, NULL);
    guards_cb(r, t0 + hi * h, xh, gh);
    for (int j = 0; j < NG; ++j)
      if (hunted_neg[j] && !(gh[j] < 0.0)) gh[j] = -0.0 - 1e-300;
  }
  for (int j = 0; j < NG; ++j) crossed[j] = live[j] && gh[j] < 0.0;
  hy_copy(y->x, xh, NX);
  y->t = hi >= 1.0 ? t0 + h : t0 + hi * h;
  *h_taken = y->t - t0;
  y->steps++;
  after_step(r, x0, t0, x1, h);
  y->k1_valid = 0;
  return HY_EVENT;
}

/*
 * Standing at a stop sign, in closed form: the drive is off and the bike at rest, so no current
 * flows (I_b = 0) and every ledger rate is zero; what evolves is linear with constant
 * coefficients, v̇_rc = −v_rc/τ and C_th·Ṫ_w = −(T_w − T_air)/R_th. One exact exponential jump
 * to the first of the dwell's end, t_end and the time limit (or to where the relaxing terminal
 * voltage V_e = OCV − v_rc crosses a voltage limit), instead of integration steps and a located
 * dwell end. Returns 1 when it moved the run (the caller then goes on with the next step).
 */
static double stand_vrc(const road *r, double vrc0, double dt) { return vrc0 * det_exp(-dt * r->d.bat.inv_tau); }
static double stand_tw(const road *r, double tw0, double dt) {
  const rm_params *mp = &r->d.mot;
  return mp->t_air + (tw0 - mp->t_air) * det_exp(-dt * mp->rth_inv * mp->cth_inv);
}

static void stand_state(const road *r, const double *x0, double dt, double *x1) {
  hy_copy(x1, x0, NX);
  x1[XVRC] = stand_vrc(r, x0[XVRC], dt);
  x1[XTW] = stand_tw(r, x0[XTW], dt);
}

static int road_stand(road *r, double t_end) {
  if (r->m.rstate != RS_STAND || r->status != PLANT_RUNNING) return 0;
  hy_state *y = &r->y;
  const double *s = r->set;
  int crossed[NG];
  for (int j = 0; j < NG; ++j) crossed[j] = 0;
  double t1 = r->m.t_go;
  int which = G_STOP;
  if (t_end < t1) t1 = t_end, which = -1;
  if (s[PLANT_S_MAX_TIME] <= t1) t1 = s[PLANT_S_MAX_TIME], which = G_TMAX;
  if (!(t1 > y->t)) {
    if (which < 0) return 0; /* nothing to advance */
    t1 = y->t;
  }
  double x0[HY_MAX_STATES], x1[HY_MAX_STATES];
  hy_copy(x0, y->x, NX);
  const double t0 = y->t;
  /* V_e = OCV − v_rc is monotone here (soc holds): a limit is crossed at most once. */
  const double ocv = rb_ocv(&r->d.bat, x0[XSOC]);
  const double vrc_end = stand_vrc(r, x0[XVRC], t1 - t0), ve_end = ocv - vrc_end;
  int vg = -1;
  double lim = 0.0;
  if (s[PLANT_S_STOP_LOW_ON] != 0.0 && ve_end < s[PLANT_S_STOP_LOW] && ocv - x0[XVRC] >= s[PLANT_S_STOP_LOW])
    vg = G_VLOW, lim = s[PLANT_S_STOP_LOW];
  else if (s[PLANT_S_STOP_HIGH_ON] != 0.0 && ve_end > s[PLANT_S_STOP_HIGH] && ocv - x0[XVRC] <= s[PLANT_S_STOP_HIGH])
    vg = G_VHIGH, lim = s[PLANT_S_STOP_HIGH];
  if (vg >= 0) {
    /* ocv − v_rc0·e^{−dt/τ} = lim. */
    const double dt = -r->d.bat.tau * det_log((ocv - lim) / x0[XVRC]);
    if (dt < t1 - t0) t1 = t0 + (dt > 0.0 ? dt : 0.0), which = vg;
  }
  stand_state(r, x0, t1 - t0, x1);
  hy_copy(y->x, x1, NX);
  y->t = t1;
  y->steps++;
  r->prof.stand_jumps++;
  sample_stats(r, y->x, y->t);
  /* Rows due in (t0, t1], each at its own time from the same closed form. */
  while (r->sinterval > 0.0 && r->snext <= t1) {
    double xs[HY_MAX_STATES];
    stand_state(r, x0, r->snext - t0 > 0.0 ? r->snext - t0 : 0.0, xs);
    if (series_append(r, r->snext, xs) != 0) {
      r->sinterval = 0.0;
      snprintf(r->err, sizeof r->err, "series: out of memory after %d rows; recording stopped", r->srows);
      break;
    }
    r->snext_k += 1.0;
    r->snext = r->snext_k * r->sinterval;
  }
  hy_invalidate(y);
  if (which >= 0) {
    crossed[which] = 1;
    on_events_cb(r, y, crossed);
  }
  return 1;
}

static void numeric_error(road *r, const char *what) {
  r->status = PLANT_NUMERIC_ERROR;
  snprintf(r->err, sizeof r->err, "numeric error at t = %g s: %s", r->y.t, what);
}

int road_advance_fixed(road *r, double dt_s, int n) {
  if (!(dt_s > 0.0) || !isfinite(dt_s)) {
    snprintf(r->err, sizeof r->err, "dt: %g s is not a positive finite step", dt_s);
    return r->status;
  }
  /* An explicit step is stable only for h below about 3× the fastest time constant. */
  const double tf = r->d.tau_fast_s;
  int nsub = 1;
  if (dt_s > tf) nsub = dt_s / tf >= MAX_SUBSTEPS ? MAX_SUBSTEPS : (int)ceil(dt_s / tf);
  int crossed[NG];
  for (int k = 0; k < n && r->status == PLANT_RUNNING; ++k) {
    const double t_start = r->y.t;
    for (int j = 1; j <= nsub && r->status == PLANT_RUNNING; ++j) {
      const double t_end = j == nsub ? t_start + dt_s : t_start + dt_s * ((double)j / nsub);
      for (int ev = 0; ev < MAX_EVENTS_PER_STEP && r->status == PLANT_RUNNING; ++ev) {
        if (road_stand(r, t_end)) {
          if (r->y.t >= t_end) break;
          continue;
        }
        const double h = t_end - r->y.t;
        double taken = 0.0, sug = 0.0;
        if (h <= 4.0 * DBL_EPSILON * fabs(t_end)) break;
        const int rc = road_attempt(r, h, 0, &taken, &sug, crossed);
        if (rc == HY_NONFINITE) {
          numeric_error(r, "the state became non-finite (step too large?)");
          break;
        }
        if (rc == HY_EVENT) on_events_cb(r, &r->y, crossed);
        if (taken == h) break;
      }
    }
  }
  series_close(r);
  refresh_outputs(r);
  return r->status;
}

int road_advance_adaptive(road *r, double t_end_s) {
  hy_state *y = &r->y;
  int crossed[NG];
  const double max_step = r->set[PLANT_S_MAX_STEP];
  long budget = MAX_STEPS_PER_CALL;
  if (y->h_next <= 0.0) y->h_next = y->x[XV] == 0.0 ? PULL_AWAY_STEP_S : 1e-3; /* from rest as every pull-away */
  while (r->status == PLANT_RUNNING && y->t < t_end_s) {
    if (--budget < 0) {
      numeric_error(r, "adaptive integrator: too many steps (stiff settings?)");
      break;
    }
    if (road_stand(r, t_end_s)) {
      /* The dwell over, the pull-away starts from a fixed first step, not from the step
       * before the stop (~10 s, rejected again and again at the pull-away's kinks). */
      if (r->m.rstate != RS_STAND) y->h_next = PULL_AWAY_STEP_S;
      continue;
    }
    const double rest = t_end_s - y->t;
    const int clipped = y->h_next >= rest;
    const double h = clipped ? rest : y->h_next;
    double taken = 0.0, sug = h;
    const int rc = road_attempt(r, h, 1, &taken, &sug, crossed);
    if (rc == HY_REJECTED) {
      y->h_next = sug;
      if (y->h_next < 1e-12 * fmax(1.0, fabs(y->t))) numeric_error(r, "adaptive integrator: step size underflow");
      continue;
    }
    if (rc == HY_NONFINITE) {
      numeric_error(r, "the state became non-finite");
      break;
    }
    const int zone_before = r->m.zone;
    if (rc == HY_EVENT) on_events_cb(r, y, crossed);
    const int hold_entered = r->m.zone != zone_before && (r->m.zone == Z_HOLD_T || r->m.zone == Z_HOLD_L);
    /* As hybrid.h: after an event the next step grows from the length taken (letting it
     * keep the attempted length saves a few steps but, on the bench's ride, costs an order
     * of magnitude in distance error: the step after the stop-sign plan and the pull-away's
     * kinks are where the lag builds up); a step clipped to land on t_end does not shrink
     * the next. */
    /* (An event at the step's very start, two guards meeting at one state, takes nothing: the next
     * step still has a length.) */
    if (taken < h) sug = fmin(sug, fmax(5.0 * taken, 1e-9 * (1.0 + fabs(y->t))));
    /* A hold leaves the battery's RC pair and the winding's heat as the fastest dynamics: its first
     * step starts from half the faster of their time constants, not from the pull-away's last. */
    if (hold_entered && sug < r->d.tau_hold_s) sug = r->d.tau_hold_s;
    /* (An event inside a clipped step still limits the next: clipped or not, the step after an event
     * grows from the length taken.) */
    if (!clipped || rc == HY_EVENT || sug > y->h_next) y->h_next = sug;
    if (y->h_next > max_step) y->h_next = max_step;
    if (clipped && taken == h) y->t = t_end_s;
  }
  series_close(r);
  refresh_outputs(r);
  return r->status;
}

int road_hold_stalled(road *r, double dt_s) {
  if (r->status != PLANT_STALLED) return r->status;
  if (!(dt_s > 0.0) || !isfinite(dt_s)) {
    snprintf(r->err, sizeof r->err, "dt: %g s is not a positive finite step", dt_s);
    return r->status;
  }
  double t1 = r->y.t + dt_s;
  const double tmax = r->set[PLANT_S_MAX_TIME];
  if (t1 >= tmax) {
    t1 = tmax > r->y.t ? tmax : r->y.t;
    r->status = PLANT_STOP_TIME;
    r->events++;
  }
  /* Held, the bike's states stand still (the battery's and winding's slow relaxation is
   * left out while nothing can move the bike). */
  while (r->sinterval > 0.0 && r->snext <= t1) {
    if (series_append(r, r->snext, r->y.x) != 0) {
      r->sinterval = 0.0;
      snprintf(r->err, sizeof r->err, "series: out of memory after %d rows; recording stopped", r->srows);
      break;
    }
    r->snext_k += 1.0;
    r->snext = r->snext_k * r->sinterval;
  }
  r->y.t = t1;
  hy_invalidate(&r->y);
  if (r->status == PLANT_STOP_TIME) series_close(r);
  refresh_outputs(r);
  return r->status;
}

int road_record(road *r, double interval_s) {
  if (!(interval_s >= 0.0) || !isfinite(interval_s)) {
    snprintf(r->err, sizeof r->err, "record interval: %g s is not a finite number ≥ 0", interval_s);
    return -1;
  }
  r->srows = 0;
  r->sinterval = interval_s;
  r->snext_k = 0.0;
  r->snext = 0.0;
  r->sclosed = 0;
  if (interval_s > 0.0) {
    r->snext_k = ceil(r->y.t / interval_s);
    r->snext = r->snext_k * interval_s;
    if (r->snext == r->y.t) {
      series_append(r, r->y.t, r->y.x);
      r->snext_k += 1.0;
      r->snext = r->snext_k * interval_s;
    }
  }
  return 0;
}

const road_profile *road_get_profile(const road *r) { return &r->prof; }

const char *road_guard_name(int k) {
  static const char *const names[] = {"v_low", "v_high", "x_max", "t_max", "surface", "grade_step", "stop",
                                        "walk", "chain", "motion", "empty", "full", "zone", "k_gear_lo", "k_gear_hi",
                                        "k_gear_min", "k_gear_max", "k_tau_power", "k_tau_zero", "k_pas", "k_cmd",
                                        "k_pos", "k_phase", "k_batt", "k_hold_t0", "k_hold_t_full", "k_hold_l_top",
                                        "k_brake", "k_rgate"};
  /* A name per guard: a missing one read as NULL and dropped k_rgate from the event counts' names. */
  _Static_assert(sizeof names / sizeof names[0] == NG, "one name per guard");
  return k >= 0 && k < NG ? names[k] : "";
}

const double *road_series(const road *r) { return r->series; }
int road_series_rows(const road *r) { return r->srows; }
int road_status(const road *r) { return r->status; }
const double *road_outputs(const road *r) { return r->out; }
const char *road_error(const road *r) { return r->err; }

double road_battery_ocv(const road *r, double soc) { return rb_ocv(&r->d.bat, soc); }

void road_motor_point(const road *r, double omega_radps, double current_a, double *out4) {
  rm_point(&r->d.mot, r->y.x[XTW], omega_radps, current_a, out4);
}

/* ---- the hook for performance curves (road_steady.c, road_steady.h) ---------------------------- */
/* Included here, not above, so the whole hook is one block at the end of this file. */
#include "road_steady.h"

void road_eval_point(road *r, double v_mps, int hold, const road_point_state *st, road_point *o) {
  road_modes m = r->m;
  m.rstate = RS_RIDE;
  m.brake = BR_NONE;
  m.motion = 1;
  double x[NX];
  for (int j = 0; j < NX; ++j) x[j] = r->y.x[j];
  x[XV] = v_mps;
  if (st) x[XSOC] = st->soc, x[XVRC] = st->v_rc_v, x[XTW] = st->t_winding_c;
  m.chain = 0;
  if (chain_usable(r)) {
    const double voc = rg_open_v(&r->d.chn, r->d.mot.ke * v_mps * r->d.veh.inv_r);
    m.chain = voc > r->d.chn.vin_min && voc <= r->d.chn.vin_max;
  }
  const rr_params rid = r->d.rid;
  if (hold) r->d.rid.v_target = v_mps, r->d.rid.v_limit = v_mps;
  /* (Within 1e-7 of a level is on it: a run holds the level to the event location's precision.) */
  m.zone = zone_by_speed(&r->d.rid, v_mps, 1e-7 * rr_first_level(&r->d.rid));
  road_eval e;
  eval_at(r, &m, x, v_mps, 0, &e);
  r->d.rid = rid;
  *o = (road_point){.v = e.v, .omega = e.omega, .theta = e.theta, .rho = e.rho, .v_air = e.v_air,
                    .m_eff = r->d.veh.m_eff_kg, .r_wheel = r->d.veh.r, .f_drag = e.f_drag, .f_roll = e.f_roll,
                    .f_rear = e.f_rear, .f_front = e.f_front, .f_iron = e.f_iron, .f_grade = e.f_grade,
                    .t_loss = e.t_loss, .f_motor = e.f_motor, .f_chain = e.f_chain, .f_regen = e.f_regen,
                    .f_rider = e.f_rider, .f_brake = e.f_brake, .accel = e.accel, .i_m = e.i_m, .i_b = e.i_b,
                    .i_in = e.i_in, .i_chg = e.i_chg, .v_bus = e.v_bus, .v_m = e.v_m, .e = e.e, .ocv = e.ocv,
                    .duty = e.duty, .gear = e.gear, .w_c = e.w_c, .tau_c = e.tau_c, .p_crank = e.p_crank, .p_cu = e.p_cu,
                    .p_iron = e.p_iron, .p_ctrl = e.p_ctrl, .p_rect = e.p_rect, .p_conv = e.p_conv,
                    .p_bint = e.p_bint, .p_chem = e.p_chem, .p_regen = e.p_regen, .limited = e.limited};
}

void road_point_state_now(const road *r, road_point_state *st) {
  st->soc = r->y.x[XSOC];
  st->v_rc_v = r->y.x[XVRC];
  st->t_winding_c = r->y.x[XTW];
}
