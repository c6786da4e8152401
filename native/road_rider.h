/*
 * road_rider.h — a rider who pedals like a person (road model).
 *
 *   g       = gear ratio, wheel speed / pedal speed (CVT 1.2–4.6); with rider_shifts_cvt
 *             g = clamp(g_set, ω/ω_hi, ω/ω_lo) within [1.2, 4.6] (continuous in ω)
 *   ω_c     = ω/g                                     crank speed, rad/s
 *   τ_c     = τ_max·max(0, 1 − ω_c/ω_cmax)            what the legs can do, N·m
 *   τ       = min(τ_c, P/ω_c)                         the chosen effort P (W) bounds the power
 *   F_rider = η_dt·τ/(g·r)                            at the wheel, N;  crank power τ·ω_c
 * Target speed v_t (optional): motor current and crank torque scale by one factor s ∈ [0, 1]
 *   so that the drive is min(F_full, max(0, F_res − m_eff·k·(v − v_t))), k = RR_TRACK_RATE_PER_S.
 * Speed limit v_lim (optional): the drive is capped at F_res − m_eff·k·(v − v_lim); below zero
 *   the cap is a brake demand (regeneration first, then friction). On target or limit v̇ = 0.
 *   Every branch change of these mins/maxes, the gear clamps and the torque bounds is an event
 *   in road.c (K_*), so no step straddles a kink.
 * Stop signs (road.c): once v² ≥ 2·a_stop·(x_s − x) the rider stops driving and brakes at a
 *   constant deceleration that stops at the sign.
 * Freewheel: the cranks turn with the wheel only while the rider pushes them. The cadence reported
 *   (pedal_rpm, its series column, max_pedal_rpm) is
 *     n = ω_c·60/2π  while τ > 0 (after the target-speed and limit scaling) and ω_c > 0,
 *     n = 0          otherwise: coasting,
 *   so n = 0 where ω_c ≥ ω_cmax (the wheel outruns the legs), with no effort (P = 0: throttle only),
 *   braking (a stop sign, the speed limit's brake), standing, held, walking or rolling back, and
 *   n < ω_cmax·60/2π always. Only this output changes: τ is already 0 in each of those cases, so
 *   the force, the crank power τ·ω_c and every state are the same whichever speed the cranks have.
 */
#ifndef EBIKE_ROAD_RIDER_H
#define EBIKE_ROAD_RIDER_H

#include "road_blend.h"

#define RR_GEAR_MIN 1.2
#define RR_GEAR_MAX 4.6
/* Smooth limits (road_blend.h, docs/model.md "Smooth limits"), assumptions: the shifting rider
 * eases into each gear clamp over ± RR_GEAR_BLEND of the clamp's ratio (g_set against the cadence
 * band, 1.2, 4.6); the legs' torque fades into zero over the last RR_TORQUE0_BLEND·τ_max. The power
 * bound min(τ, P/ω_c) is kept exact (RR_TORQUE_BLEND = 0) and event-located: P/ω_c is so steep
 * at the corner that any sensible blend lasts ~0.1 s, which a step straddles blind. A width of
 * zero is the exact kink, which road.c then locates as an event. */
#ifndef RR_GEAR_BLEND
#define RR_GEAR_BLEND 0.0
#endif
#ifndef RR_TORQUE_BLEND
#define RR_TORQUE_BLEND 0.0
#endif
#ifndef RR_TORQUE0_BLEND
#define RR_TORQUE0_BLEND 0.0
#endif

typedef struct {
  double tau_max, inv_w_cmax, power_w, g_set, inv_w_lo, inv_w_hi, eta_dt, inv_r;
  double w_gear, w_tau, w_tau0; /* blend widths: the cadence band's clamps (1), the power bound and zero torque (N·m) */
  int shifts;
  double v_target, v_limit, a_stop, dwell_s, v_walk;
  int walk_on, rollback;
} rr_params;

void rr_derive(rr_params *p, const double *set);

/* The limit is the first level reached from below unless a target lies below it; then the
 * rider drives only up to the target and at the limit only brakes. */
static inline int rr_target_first(const rr_params *p) {
  return p->v_target > 0.0 && (!(p->v_limit > 0.0) || p->v_target < p->v_limit);
}
static inline int rr_drives_at_limit(const rr_params *p) { return !rr_target_first(p); }
/* The first level the full drive rides up to, m/s (0: none). */
static inline double rr_first_level(const rr_params *p) { return rr_target_first(p) ? p->v_target : p->v_limit > 0.0 ? p->v_limit : 0.0; }

/* Continuous in ω, through ω = 0 too (a step's stages may probe a hair below zero): at rest
 * the shifting rider sits in the lowest gear. Each clamp is a smooth one of width
 * RR_GEAR_BLEND × the clamp's value (road_blend.h), so the gear has no kink. */
static inline double rr_gear(const rr_params *p, double omega) {
  double g = p->g_set;
  if (p->shifts) {
    const double w = omega > 0.0 ? omega : 0.0;
    const double g_lo = w * p->inv_w_hi, g_hi = w * p->inv_w_lo;
    g = bl_max(g, g_lo, p->w_gear);
    g = bl_min(g, g_hi, p->w_gear);
    g = bl_max(g, RR_GEAR_MIN, RR_GEAR_BLEND * RR_GEAR_MIN);
    g = bl_min(g, RR_GEAR_MAX, RR_GEAR_BLEND * RR_GEAR_MAX);
  }
  return g;
}

/* The crank speed the rider really turns (rad/s, ≥ 0): ω_c while pushing with τ_c > 0, else 0
 * (coasting on the freewheel). */
static inline double rr_cadence(double w_c, double tau_c) { return tau_c > 0.0 && w_c > 0.0 ? w_c : 0.0; }

/* Crank torque (N·m) at crank speed w_c ≥ 0 with effort power_w: zero torque blended one-sided
 * (w_tau0), the power bound blended over w_tau (exact at 0); road_blend.h. */
static inline double rr_crank_torque(const rr_params *p, double w_c, double power_w) {
  if (!(power_w > 0.0)) return 0.0;
  double tau = bl_pos(p->tau_max * (1.0 - w_c * p->inv_w_cmax), p->w_tau0);
  /* P/w_c is needed only near or above the power bound (τ − P/w_c > −w_tau). */
  if (w_c > 0.0 && (tau + p->w_tau) * w_c > power_w) tau = bl_min(tau, power_w / w_c, p->w_tau);
  return tau;
}

#endif
