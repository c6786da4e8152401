/*
 * road_steady.h — performance curves of the road model: every element at a chosen speed, as the
 * integrator's right-hand side sees it (road.c's eval_at, through road_eval_point), and the steady
 * speed where drive meets load.
 *
 * At speed v with the present settings, road (grade and wind at the present distance) and state
 * (state of charge, winding temperature; the RC pair settled, v_rc = R1·I_b, unless asked for
 * its present value), riding forward, not braking for a stop:
 *
 *   load     F_load  = F_drag + F_roll + F_grade + F_bearings      road load, N (P_load = F_load·v)
 *   motor    F_motor = (Ke·I_m − T_loss)/r  − F_regen − F_chain     net force the motor puts on the road, N
 *   drive    F_drive = F_motor + F_rider − F_brake
 *   balance  m_eff·v̇ = F_drive − F_load                             (v̇ is road.c's, not recomputed)
 *   battery  P_batt  = V_bus·I_b  (> 0 discharging)
 *   system efficiency  F_motor·v / P_batt motoring,  −P_batt/(−F_motor·v) regenerating, else 0
 *   motor efficiency   rm_point's (road_motor.h), of whichever way power flows
 *
 * "hold": the rider eases throttle and pedals, or brakes (regeneration first), to hold v — the
 * target speed and the speed limit both set to v — so the point is what cruising at v costs.
 * The steady speed solves v̇(v) = 0 for the drive as set (bisection to the last bit on a bracket
 * found by a scan from 0.05 m/s; v̇ is continuous in v).
 *
 * Road model only; pure C, no I/O, nothing kept between calls.
 */
#ifndef EBIKE_ROAD_STEADY_H
#define EBIKE_ROAD_STEADY_H

#include "road.h"

/* The state a point is evaluated at (road.c fills the rest from the present state). */
typedef struct {
  double soc, v_rc_v, t_winding_c;
} road_point_state;

/* road.c's evaluation at one speed, raw (forces N, currents A, voltages V, powers W). */
typedef struct {
  double v, omega, theta, rho, v_air, m_eff, r_wheel;
  double f_drag, f_roll, f_rear, f_front, f_iron, f_grade, t_loss;
  double f_motor, f_chain, f_regen, f_rider, f_brake, accel;
  double i_m, i_b, i_in, i_chg, v_bus, v_m, e, ocv, duty, gear, w_c, tau_c, p_crank;
  double p_cu, p_iron, p_ctrl, p_rect, p_conv, p_bint, p_chem, p_regen;
  int limited;
} road_point;

/* In road.c (the one hook there): eval_at at speed v_mps riding forward with state st (NULL: the
 * present state); hold: target speed and speed limit = v_mps. */
void road_eval_point(road *r, double v_mps, int hold, const road_point_state *st, road_point *out);
/* The present state of charge, RC voltage and winding temperature. */
void road_point_state_now(const road *r, road_point_state *st);

#define ROAD_STEADY_FIELDS(X) \
  X(SPEED, speed_mps) X(ACCEL, accel_mps2) X(LOAD, load_force_n) X(LOAD_POWER, load_power_w) \
  X(DRAG, drag_force_n) X(ROLLING, rolling_force_n) X(GRADE, grade_force_n) X(BEARING, bearing_force_n) \
  X(MOTOR_THRUST, motor_thrust_n) X(WHEEL_TORQUE, wheel_torque_nm) X(MOTOR_LOSS, motor_loss_force_n) \
  X(RIDER_THRUST, rider_thrust_n) X(BRAKE, brake_force_n) X(DRIVE, drive_force_n) X(DRIVE_POWER, drive_power_w) \
  X(BATT_CURRENT, battery_current_a) X(BATT_VOLTAGE, battery_voltage_v) X(BATT_POWER, battery_power_w) \
  X(MOTOR_CURRENT, motor_current_a) X(MOTOR_MECH, motor_mech_power_w) X(MOTOR_ELEC, motor_elec_power_w) \
  X(MOTOR_EFF, motor_efficiency) X(SYSTEM_EFF, system_efficiency) X(DUTY, controller_duty) \
  X(LIMITED, current_limited) X(RIDER_POWER, rider_power_w) X(GEAR, gear_ratio) X(PEDAL_RPM, pedal_rpm) \
  X(REGEN_POWER, regen_power_w) X(COPPER_LOSS, copper_loss_w) X(CTRL_LOSS, controller_loss_w) \
  X(BATT_LOSS, battery_loss_w) X(AIR_SPEED, air_speed_mps) X(AIR_DENSITY, air_density_kgm3) \
  X(GRADE_RAD, grade_rad) X(SOC, soc) X(RC_V, battery_rc_v) X(MOTOR_TEMP, motor_temp_c)

typedef enum {
#define ROAD_X_STEADY(id, name) ROAD_ST_##id,
  ROAD_STEADY_FIELDS(ROAD_X_STEADY)
#undef ROAD_X_STEADY
  ROAD_NSTEADY
} road_steady_field;

/* Flags of road_steady_point / road_steady_speed. */
enum { ROAD_STEADY_HOLD = 1, ROAD_STEADY_RC_PRESENT = 2 };
/* road_steady_speed's answers. */
enum { ROAD_STEADY_FOUND = 1, ROAD_STEADY_NONE = 0, ROAD_STEADY_ABOVE = 2 };
/* Speeds the steady-speed search covers, m/s. */
#define ROAD_STEADY_V_MIN 0.05
#define ROAD_STEADY_SCAN_DV 0.25

/* ROAD_NSTEADY values at v_mps into out. set: the plant's settings (for the RC pair). */
void road_steady_point(road *r, const double *set, double v_mps, int flags, double *out);
/* The lowest speed in [ROAD_STEADY_V_MIN, v_max_mps] where v̇ changes from > 0 to ≤ 0, with its
 * point in out (ROAD_NSTEADY values). NONE: v̇ ≤ 0 already at ROAD_STEADY_V_MIN (out at that
 * speed); ABOVE: v̇ > 0 up to v_max_mps (out at v_max_mps). */
int road_steady_speed(road *r, const double *set, double v_max_mps, int flags, double *out);
const char *road_steady_name(int k);

#endif
