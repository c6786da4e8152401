/*
 * plant.h — the e-bike plant of Kalolia (2012), figures 4.15/4.16, as a hybrid ODE.
 *
 * States (SI):
 *   p3   rear-wheel angular momentum, N·m·s      (ω = p3/Jr)
 *   q16  battery charge, C                       (V = q16/Cb)
 *   x    distance along the route, m             (ẋ = r·ω)
 *   plus energy-ledger quadratures, J.
 *
 * Equations (4.15, 4.16, with the sign of q16 taken from the half-arrows: the
 * battery loses charge while it drives the motor, see docs/model.md):
 *   i    = (V − α·ω)/Re,  clamped to i ≥ 0 (battery) or i ≤ 0 (manual/charging),
 *          or held at exactly 0 (open circuit: the board's relays join the motor to nothing)
 *   ṗ3   = (e1/g + α·i − Tfr − Tff − r·Fh) / bt
 *   q̇16  = −i
 *   Fh   = M·(crr·cosθ + sinθ),  M = total weight in N
 *   bt   = 1 + Mi·r²/Jr + Jf/Jr,  Mi = M (variant "thesis", as Appendix B.2)
 *                                  Mi = M/g0 (variant "corrected", a mass in kg)
 * Frictions and rolling resistance oppose the direction of motion (Coulomb), and
 * hold the bike at rest while the driving torque is below them.
 *
 * Pure C: no I/O, no globals that change. Every plant is an independent object.
 */
#ifndef EBIKE_PLANT_H
#define EBIKE_PLANT_H

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Every setting the plant takes: X(ID, name, default, min, max, unit, description).
 * This table is the single source of truth; TypeScript reads it from the wasm at
 * load time and docs are generated from it.
 */
#define PLANT_SETTINGS(X) \
  X(ALPHA, alpha_nm_per_a, 4.971, 0.01, 20.0, "N·m/A", "Motor torque constant α (§4.2.1)") \
  X(RE, re_ohm, 20.0853, 0.05, 1000.0, "Ω", "Equivalent electrical resistance Re (§4.3.2)") \
  X(CB, cb_f, 864.0, 1.0, 1e9, "F", "Battery capacitance Cb (App. A)") \
  X(RADIUS, wheel_radius_m, 0.3345, 0.1, 1.0, "m", "Tire radius r (App. A)") \
  X(JR, jr_kgm2, 0.1194, 0.01, 10.0, "kg·m²", "Rear-wheel inertia Jr (App. B.2)") \
  X(JF, jf_kgm2, 0.1012, 0.0, 10.0, "kg·m²", "Front-wheel inertia Jf = (0.1014+0.1010)/2 (App. B.2)") \
  X(TFR, tfr_nm, 0.2806, 0.0, 20.0, "N·m", "Rear-wheel friction torque Tfr (App. B.2)") \
  X(TFF, tff_nm, 0.58115, 0.0, 20.0, "N·m", "Front hub friction torque Tff = (0.7383+0.4240)/2 (App. B.2)") \
  X(CRR, rolling_coeff, 0.0045, 0.0, 0.1, "1", "Rolling resistance coefficient (§4.1.1)") \
  X(BIKE_MASS, bike_mass_kg, 40.257, 1.0, 500.0, "kg", "Bicycle mass without rider (§4.1.5)") \
  X(GRAVITY, gravity_mps2, 9.81, 1.0, 30.0, "m/s²", "Gravity (App. B.2)") \
  X(RIDER_WEIGHT, rider_weight_n, 700.0, 0.0, 5000.0, "N", "Rider weight in newtons (the thesis gives 700 N and 800 N)") \
  X(MODEL, model_variant, 0.0, 0.0, 1.0, "enum", "0 = thesis (weight in N inside bt, App. B.2), 1 = corrected (mass in kg)") \
  X(MODE, drive_mode, 0.0, 0.0, 3.0, "enum", "0 = battery (i ≥ 0), 1 = regeneration (i free), 2 = manual/charging (i ≤ 0), 3 = open circuit (relays open): i = 0") \
  X(GEAR, gear_ratio, 1.4, 1.2, 4.6, "1", "CVT ratio g = wheel speed / pedal speed (§4.1.4)") \
  X(PEDAL_TORQUE, pedal_torque_nm, 0.0, 0.0, 200.0, "N·m", "Rider's pedal torque e1") \
  X(START_VOLTAGE, start_voltage_v, 50.0, 0.0, 200.0, "V", "Battery voltage at reset") \
  X(START_SPEED, start_speed_mps, 0.0, -50.0, 50.0, "m/s", "Bike speed at reset") \
  X(STOP_LOW_ON, stop_below_on, 1.0, 0.0, 1.0, "bool", "End the run when the voltage falls below stop_below_v") \
  X(STOP_LOW, stop_below_v, 40.0, 0.0, 200.0, "V", "Lower voltage limit (chapter V: 40 V)") \
  X(STOP_HIGH_ON, stop_above_on, 0.0, 0.0, 1.0, "bool", "End the run when the voltage rises above stop_above_v") \
  X(STOP_HIGH, stop_above_v, 50.0, 0.0, 200.0, "V", "Upper voltage limit (chapter V: 50 V)") \
  X(MAX_DISTANCE, max_distance_m, 1e9, 0.0, 1e9, "m", "End the run at this distance (a route's end)") \
  X(MAX_TIME, max_time_s, 1e6, 0.0, 1e9, "s", "End the run at this time") \
  X(RTOL, rtol, 1e-10, 1e-14, 1e-3, "1", "Adaptive integrator: relative tolerance") \
  X(ATOL_SCALE, atol_scale, 1e-10, 1e-16, 1e-3, "1", "Adaptive integrator: absolute tolerance as a fraction of each state's nominal size") \
  X(MAX_STEP, max_step_s, 600.0, 1e-3, 1e5, "s", "Adaptive integrator: longest step")

typedef enum {
#define PLANT_X_ENUM(id, name, def, lo, hi, unit, desc) PLANT_S_##id,
  PLANT_SETTINGS(PLANT_X_ENUM)
#undef PLANT_X_ENUM
  PLANT_NSETTINGS
} plant_setting_id;

enum { PLANT_MODEL_THESIS = 0, PLANT_MODEL_CORRECTED = 1 };
/* Drive modes. OPEN is the state of the prototype board (board.h) with every relay
 * open: at power-on, in its OFF mode and during the relay dead time. No current
 * flows, so the motor neither drives nor brakes and the battery keeps its charge;
 * the bike coasts on pedals, grade and friction alone. */
enum { PLANT_MODE_BATTERY = 0, PLANT_MODE_REGEN = 1, PLANT_MODE_MANUAL = 2, PLANT_MODE_OPEN = 3 };

/*
 * Outputs, refreshed after every step. Bond efforts/flows follow figure 4.15's
 * numbering and the junction equations of §4.4 (power positive in the direction
 * of the half-arrow; see docs/model.md for the chosen directions).
 */
#define PLANT_OUTPUTS(X) \
  X(TIME, time_s) X(DISTANCE, distance_m) X(SPEED, speed_mps) X(WHEEL_OMEGA, wheel_omega_radps) \
  X(PEDAL_RPM, pedal_rpm) X(VOLTAGE, voltage_v) X(CURRENT, current_a) X(GRADE, grade_rad) \
  X(ELEVATION, elevation_m) X(MODE, drive_mode) X(GEAR, gear_ratio) X(ACCEL, accel_mps2) \
  X(STATUS, status) X(MOTION, motion) X(CLAMPED, current_clamped) \
  X(E1, e1) X(E2, e2) X(E3, e3) X(E4, e4) X(E5, e5) X(E6, e6) X(E7, e7) X(E8, e8) \
  X(E9, e9) X(E10, e10) X(E11, e11) X(E12, e12) X(E13, e13) X(E14, e14) X(E15, e15) X(E16, e16) \
  X(F1, f1) X(F2, f2) X(F3, f3) X(F4, f4) X(F5, f5) X(F6, f6) X(F7, f7) X(F8, f8) \
  X(F9, f9) X(F10, f10) X(F11, f11) X(F12, f12) X(F13, f13) X(F14, f14) X(F15, f15) X(F16, f16) \
  X(BATT_OUT, battery_out_j) X(BATT_IN, battery_in_j) X(PEDAL_WORK, pedal_work_j) \
  X(RE_LOSS, re_loss_j) X(FRIC_REAR, friction_rear_j) X(FRIC_FRONT, friction_front_hub_j) \
  X(ROLLING, rolling_loss_j) X(DPE, potential_change_j) X(DKE, kinetic_change_j) \
  X(BALANCE, energy_balance_rel_error) X(CHARGE_OUT, charge_out_c) \
  X(MIN_SPEED, min_speed_mps) X(MAX_SPEED, max_speed_mps) X(MAX_PEDAL_RPM, max_pedal_rpm) \
  X(MEAN_CURRENT, mean_current_a) X(STEPS, steps) X(RHS_EVALS, rhs_evals) X(EVENTS, events)

typedef enum {
#define PLANT_X_OUT(id, name) PLANT_O_##id,
  PLANT_OUTPUTS(PLANT_X_OUT)
#undef PLANT_X_OUT
  PLANT_NOUTPUTS
} plant_output_id;

/* Columns of the recorded time series (plant_record). */
#define PLANT_SERIES(X) \
  X(TIME, time_s) X(DISTANCE, distance_m) X(SPEED, speed_mps) X(PEDAL_RPM, pedal_rpm) X(VOLTAGE, voltage_v) \
  X(CURRENT, current_a) X(GRADE, grade_rad) X(ELEVATION, elevation_m) X(MODE, drive_mode)

typedef enum {
#define PLANT_X_COL(id, name) PLANT_C_##id,
  PLANT_SERIES(PLANT_X_COL)
#undef PLANT_X_COL
  PLANT_NSERIES
} plant_series_col;

/* Why a run is no longer running. */
typedef enum {
  PLANT_RUNNING = 0,
  PLANT_STOP_VOLTAGE_LOW = 1,
  PLANT_STOP_VOLTAGE_HIGH = 2,
  PLANT_STOP_DISTANCE = 3,
  PLANT_STOP_TIME = 4,
  PLANT_STALLED = 5,      /* at rest and nothing changes until an input does */
  PLANT_NUMERIC_ERROR = 6 /* a non-finite value appeared; the last finite state is kept */
} plant_status;

typedef struct plant plant;

plant *plant_create(void);
void plant_destroy(plant *p);

/* Returns 0, or -1 with plant_error() naming the setting and the allowed range. */
int plant_set(plant *p, int id, double value);
double plant_get(const plant *p, int id);

/* Road angle θ (rad) against distance (m): piecewise linear, constant beyond the ends.
 * x must be non-decreasing; a repeated x makes a step. Returns 0 or -1 (see plant_error). */
int plant_set_grade_table(plant *p, const double *x_m, const double *angle_rad, int n);

/* Back to t = 0 with the start voltage and speed; the ledger and statistics restart. */
void plant_reset(plant *p);

/* One fixed step of dt seconds (split internally at events and grade breakpoints). */
int plant_step_fixed(plant *p, double dt);
/* n fixed steps; stops early when the run ends. Returns the status. */
int plant_advance_fixed(plant *p, double dt, int n);
/* While PLANT_STALLED (at rest, static friction holding, no current) every state is
 * constant, so only the clock moves: t += dt_s, recording rows on the way, up to
 * max_time_s (then PLANT_STOP_TIME). For a loop whose controller may still change an
 * input (rig.h): its sim time keeps running while the bike stands. Does nothing in
 * any other status. Returns the status. */
int plant_hold_stalled(plant *p, double dt_s);
/* Error-controlled integration up to time t_end_s or until the run ends. */
int plant_advance_adaptive(plant *p, double t_end_s);

/* Record a row every interval_s seconds of simulated time (0 stops recording),
 * interpolated from the integrator's dense output so the run itself is
 * unchanged, plus a final row when the run ends. Clears earlier rows. */
int plant_record(plant *p, double interval_s);
const double *plant_series(const plant *p);
int plant_series_rows(const plant *p);
int plant_series_cols(void);
const char *plant_series_col_name(int col);

int plant_status_of(const plant *p);
const double *plant_outputs(const plant *p);
const char *plant_error(const plant *p);

/* Introspection of the tables above. */
int plant_setting_count(void);
const char *plant_setting_name(int id);
/* The id of the setting with this name, or −1 (for hosts that read settings by name). */
int plant_setting_by_name(const char *name);
const char *plant_setting_unit(int id);
const char *plant_setting_description(int id);
double plant_setting_default(int id);
double plant_setting_min(int id);
double plant_setting_max(int id);
int plant_output_count(void);
const char *plant_output_name(int id);

#ifdef __cplusplus
}
#endif
#endif
