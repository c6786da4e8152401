/*
 * road_rider.h — a rider who pedals like a person (road model).
 *
 *   g       = gear ratio, wheel speed / pedal speed (CVT 1.2–4.6); with rider_shifts_cvt
 *             g = clamp(g_set, ω/ω_hi, ω/ω_lo) within [1.2, 4.6] (continuous in ω)
 *   ω_c     = ω/g                                     crank speed, rad/s
 *   τ_c     = τ_max·max(0, 1 − ω_c/ω_cmax)            what the legs can do, N·m
 *   τ       = min(τ_c, P/ω_c)                         the chosen effort P (W) bounds the power
 *   F_rider = η_dt·τ/(g·r)                            at the wheel, N;  crank power τ·ω_c
 * Speed rules, held exactly (road.c's zones, switched at events): with a target speed v_t and/or a
 *   speed limit v_lim, the first level reached from below is v_ref = v_t if v_t < v_lim (or no
 *   limit), else v_lim. Below it the drive is the full drive F_full (rider and motor as above).
 *   On it the drive is the resistance F_res, so v̇ = 0 exactly: motor current and crank torque
 *   scale by one factor s ∈ [0, 1] on the target (drive between 0 and F_full); on the limit the
 *   drive may also turn into a brake demand −F_res (regeneration first, then friction), and a rider
 *   whose target lies below the limit only brakes there. The hold ends where the drive it needs
 *   leaves those bounds (a climb beyond F_full: the full drive, v falls; a descent on the target:
 *   coasting, v rises to the limit). Between a target and a higher limit the rider coasts; above
 *   the limit (a set-up or a change mid-ride) the rider brakes at a_stop down to it. The hold starts
 *   on the level exactly: the hair of kinetic energy the event state is off it is an exact ledger
 *   entry (road.c snap_to_level).
 * The drive's kinks (gear clamps, torque bounds, the controller's command and limits) are events
 *   in road.c (K_*) while they move v̇ (under the full drive), so no step straddles one.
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

#define RR_GEAR_MIN 1.2
#define RR_GEAR_MAX 4.6

typedef struct {
  double tau_max, inv_w_cmax, power_w, g_set, inv_w_lo, inv_w_hi, eta_dt, inv_r;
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
 * the shifting rider sits in the lowest gear. */
static inline double rr_gear(const rr_params *p, double omega) {
  double g = p->g_set;
  if (p->shifts) {
    const double w = omega > 0.0 ? omega : 0.0;
    const double g_lo = w * p->inv_w_hi, g_hi = w * p->inv_w_lo;
    if (g < g_lo) g = g_lo;
    if (g > g_hi) g = g_hi;
    if (g < RR_GEAR_MIN) g = RR_GEAR_MIN;
    if (g > RR_GEAR_MAX) g = RR_GEAR_MAX;
  }
  return g;
}

/* The crank speed the rider really turns (rad/s, ≥ 0): ω_c while pushing with τ_c > 0, else 0
 * (coasting on the freewheel). */
static inline double rr_cadence(double w_c, double tau_c) { return tau_c > 0.0 && w_c > 0.0 ? w_c : 0.0; }

/* What the legs can do at crank speed w_c ≥ 0, τ_max·(1 − ω_c/ω_cmax), N·m (negative past ω_cmax). */
static inline double rr_legs_torque(const rr_params *p, double w_c) { return p->tau_max * (1.0 - w_c * p->inv_w_cmax); }

/* Crank torque (N·m) at crank speed w_c ≥ 0 with effort power_w. */
static inline double rr_crank_torque(const rr_params *p, double w_c, double power_w) {
  if (!(power_w > 0.0)) return 0.0;
  double tau = rr_legs_torque(p, w_c);
  if (tau < 0.0) tau = 0.0;
  if (tau * w_c > power_w) tau = power_w / w_c;
  return tau;
}

#endif
