/*
 * road_regen_chain.h — the prototype's passive regeneration chain (chapter VI; road model):
 * hub motor as generator → three-phase bridge rectifier → boost converter → battery.
 *
 *   E       = Ke·ω: the DC-equivalent back EMF; the phase peak is V_peak = π·E/(3√3), so
 *             eq. 6.1 (V_dc = 3√3·V_peak/π) gives the rectifier's ideal no-load output E
 *   V_oc    = E − 2·V_d                   open-circuit rectified voltage (two diodes conduct), V
 *   V_rect  = V_oc − R_s·I_in,  R_s = R_w + R_rect     under load, V (R_rect: the bridge's
 *             commutation and the phases' reactance at generator speeds, lumped)
 *   the boost draws I_in ≥ 0, the largest that keeps every limit:
 *     I_in ≤ boost_iin_max;  V_rect ≥ boost_vin_min;  V_rect·I_in ≤ P_lim;  I_in ≤ I_req (braking demand)
 *     P_lim = min(boost_power_max, V_out·I_taper/η),  I_taper = max(0, (V_out − V_e)/R0)
 *             (the boost holds its output at boost_vout_v at most: charge current tapers near full)
 *   battery: η·V_rect·I_in = V_bus·I_chg, V_bus = V_e + R0·I_chg
 * It conducts only while boost_vin_min ≤ V_oc ≤ boost_vin_max: an event-guarded mode in
 * road.c, so no charge flows below the converter's minimum input.
 * Losses: copper R_w·I_in² (motor), rectifier 2·V_d·I_in + R_rect·I_in², converter (1 − η)·V_rect·I_in.
 */
#ifndef EBIKE_ROAD_REGEN_CHAIN_H
#define EBIKE_ROAD_REGEN_CHAIN_H

typedef struct {
  double vd2, r_rect, vin_min, vin_max, vout, pmax, iin_max, eta;
} rg_params;

typedef struct {
  double i_in, v_rect, i_chg, v_bus;
} rg_out;

void rg_derive(rg_params *p, const double *set);

static inline double rg_open_v(const rg_params *p, double e) { return e - p->vd2; }

/* The chain conducting at back EMF e (V), winding resistance rw, battery V_e behind r0,
 * drawing at most i_req (A; a large value for "all it can"). */
void rg_charge(const rg_params *p, double e, double rw, double ve, double r0, double i_req, rg_out *o);

/* The generator into a plain resistor R (figures 6.4/6.5's load test): current A. */
double rg_resistive_load_current(const rg_params *p, double e, double rw, double r_load);

#endif
