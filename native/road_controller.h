/*
 * road_controller.h — quasi-static PWM hub-motor controller (road model).
 *
 * Motoring, duty d (throttle or pedal assist), battery at V_e = OCV − v_rc behind R0:
 *   I_nat(d) = (d·V_e − E)/(R_w + d²·R0/η)        the motor current the duty gives, A
 *   I_m      = max(0, min_w(min(I_cmd, I_nat(1)), I_phase_max))   (no reverse current while motoring)
 *   V_m      = E + R_w·I_m,  P_m = V_m·I_m          motor terminal voltage and power
 *   η·V_bus·I_b = P_m,  V_bus = V_e − R0·I_b  ⇒  I_b = 2(P_m/η)/(V_e + √(V_e² − 4R0·P_m/η))
 *   I_b' = min_w(I_b, I_batt_max); if I_b' < I_b: P_m = η·V_bus·I_b', I_m = 2P_m/(E + √(E² + 4R_w·P_m))
 *   (the balance stays exact: I_m follows from the battery current used)
 * min_w is road_blend.h's C² smooth minimum over ± RC_PHASE_BLEND·I_phase_max and
 * ± RC_BATT_BLEND·I_batt_max (exactly min outside; never above either argument), so these two
 * limits have no kink and need no event; the command against I_nat(1) and max(0, ·) stay exact.
 * Regeneration (on the brake, ctrl_regen_on), generator current I_g ≥ 0 against the motion:
 *   I_g ≤ I_req, I_phase_max, E/(2R_w) (beyond it more current gives less power)
 *   P_b = η·(E − R_w·I_g)·I_g into the battery; I_chg = 2P_b/(V_e + √(V_e² + 4R0·P_b))
 *   I_chg ≤ ctrl_regen_current_max_a and ≤ (V_charge_max − V_e)/R0 (taper near full)
 * Every other limit is a continuous min/max; road.c locates motoring's kinks (rc_out.sw_cmd, sw_pos)
 * as events.
 * Controller loss = battery terminal power − motor terminal power (either direction).
 */
#ifndef EBIKE_ROAD_CONTROLLER_H
#define EBIKE_ROAD_CONTROLLER_H

/* The blends' widths, assumptions (docs/model.md "Smooth limits"): a hub controller's current
 * loop limits softly, not at a corner; ±10 % of each limit. A width of zero is the exact limit,
 * whose kink road.c then locates as an event. */
#ifndef RC_PHASE_BLEND
#define RC_PHASE_BLEND 0.1
#endif
#ifndef RC_BATT_BLEND
#define RC_BATT_BLEND 0.1
#endif

typedef struct {
  double iph_max, ib_max, eta, inv_eta, ireg_max;
  double w_ph, w_ib; /* blend widths, A */
} rc_params;

typedef struct {
  double i_m;   /* motor current, A (≥ 0: motoring; for regen the generator current) */
  double i_b;   /* battery current, A (> 0 discharging, < 0 charging) */
  double v_m;   /* motor terminal voltage, V */
  double v_bus; /* battery terminal voltage, V */
  int limited;  /* a current limit holds */
  /* Motoring's switching functions, each zero where a min/max changes branch (a kink the
   * road model locates as an event): I_cmd − I_nat(1), I_m − I_phase_max, I_b − I_batt_max, and min(I_cmd, I_nat(1)) (the max(0, ·)). */
  double sw_cmd, sw_ph, sw_ib, sw_pos;
} rc_out;

void rc_derive(rc_params *p, const double *set);

/* I_nat(d): the current duty d drives, before limits. */
double rc_duty_current(const rc_params *p, double d, double ve, double e, double rw, double r0);
void rc_motoring(const rc_params *p, double ve, double e, double rw, double r0, double i_cmd, rc_out *o);
/* The same with I_nat(1) = rc_duty_current(p, 1, …) given (a full throttle has already computed it). */
void rc_motoring_nat(const rc_params *p, double ve, double e, double rw, double r0, double i_cmd, double inat,
                     rc_out *o);
/* Motoring at a motor current i_m the limits already allow (rc_motoring's own I_m scaled down by
 * a speed rule): the battery side only, no limit applied again. */
void rc_motoring_at(const rc_params *p, double ve, double e, double rw, double r0, double i_m, rc_out *o);
void rc_regen(const rc_params *p, double ve, double e, double rw, double r0, double v_charge_max, double i_req,
              rc_out *o);

#endif
