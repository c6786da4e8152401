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
 * Every setting the plant takes: X(ID, name, default, min, max, unit, models, group, description).
 * models is a bit mask of the variants that read it (1 thesis, 2 corrected, 4 road); group
 * is the dashboard section it belongs to.
 * This table is the single source of truth; TypeScript reads it from the wasm at
 * load time and docs are generated from it.
 */
#define PLANT_SETTINGS(X) \
  X(ALPHA, alpha_nm_per_a, 4.971, 0.01, 20.0, "N·m/A", 3, "thesis", "Motor torque constant α (§4.2.1)") \
  X(RE, re_ohm, 20.0853, 0.05, 1000.0, "Ω", 3, "thesis", "Equivalent electrical resistance Re (§4.3.2)") \
  X(CB, cb_f, 864.0, 1.0, 1e9, "F", 3, "thesis", "Battery capacitance Cb (App. A)") \
  X(RADIUS, wheel_radius_m, 0.3345, 0.1, 1.0, "m", 7, "vehicle", "Tire radius r (App. A)") \
  X(JR, jr_kgm2, 0.1194, 0.01, 10.0, "kg·m²", 7, "vehicle", "Rear-wheel inertia Jr (App. B.2)") \
  X(JF, jf_kgm2, 0.1012, 0.0, 10.0, "kg·m²", 7, "vehicle", "Front-wheel inertia Jf = (0.1014+0.1010)/2 (App. B.2)") \
  X(TFR, tfr_nm, 0.2806, 0.0, 20.0, "N·m", 7, "vehicle", "Rear-wheel friction torque Tfr (App. B.2)") \
  X(TFF, tff_nm, 0.58115, 0.0, 20.0, "N·m", 7, "vehicle", "Front hub friction torque Tff = (0.7383+0.4240)/2 (App. B.2)") \
  X(CRR, rolling_coeff, 0.0045, 0.0, 0.1, "1", 3, "thesis", "Rolling resistance coefficient (§4.1.1)") \
  X(BIKE_MASS, bike_mass_kg, 40.257, 1.0, 500.0, "kg", 7, "vehicle", "Bicycle mass without rider (§4.1.5)") \
  X(GRAVITY, gravity_mps2, 9.81, 1.0, 30.0, "m/s²", 7, "vehicle", "Gravity (App. B.2)") \
  X(RIDER_WEIGHT, rider_weight_n, 700.0, 0.0, 5000.0, "N", 3, "thesis", "Rider weight in newtons (the thesis gives 700 N and 800 N)") \
  X(MODEL, model_variant, 0.0, 0.0, 2.0, "enum", 7, "run", "0 = thesis (weight in N inside bt, App. B.2), 1 = corrected (mass in kg), 2 = road (drag, rider, motor, controller, battery: native/road.h)") \
  X(MODE, drive_mode, 0.0, 0.0, 3.0, "enum", 7, "run", "0 = battery (i ≥ 0), 1 = regeneration (i free; road: regeneration when braking), 2 = manual/charging (i ≤ 0; road: pedal charging through the regeneration path), 3 = open circuit (relays open): i = 0") \
  X(GEAR, gear_ratio, 1.4, 1.2, 4.6, "1", 7, "vehicle", "CVT ratio g = wheel speed / pedal speed (§4.1.4)") \
  X(PEDAL_TORQUE, pedal_torque_nm, 0.0, 0.0, 200.0, "N·m", 3, "thesis", "Rider's pedal torque e1") \
  X(START_VOLTAGE, start_voltage_v, 50.0, 0.0, 200.0, "V", 3, "thesis", "Battery voltage at reset") \
  X(START_SPEED, start_speed_mps, 0.0, -50.0, 50.0, "m/s", 7, "run", "Bike speed at reset") \
  X(STOP_LOW_ON, stop_below_on, 1.0, 0.0, 1.0, "bool", 7, "run", "End the run when the voltage falls below stop_below_v") \
  X(STOP_LOW, stop_below_v, 40.0, 0.0, 200.0, "V", 7, "run", "Lower voltage limit (chapter V: 40 V)") \
  X(STOP_HIGH_ON, stop_above_on, 0.0, 0.0, 1.0, "bool", 7, "run", "End the run when the voltage rises above stop_above_v") \
  X(STOP_HIGH, stop_above_v, 50.0, 0.0, 200.0, "V", 7, "run", "Upper voltage limit (chapter V: 50 V)") \
  X(MAX_DISTANCE, max_distance_m, 1e9, 0.0, 1e9, "m", 7, "run", "End the run at this distance (a route's end)") \
  X(MAX_TIME, max_time_s, 1e6, 0.0, 1e9, "s", 7, "run", "End the run at this time") \
  X(RTOL, rtol, 1e-10, 1e-14, 1e-3, "1", 7, "integrator", "Adaptive integrator: relative tolerance") \
  X(ATOL_SCALE, atol_scale, 1e-10, 1e-16, 1e-3, "1", 7, "integrator", "Adaptive integrator: absolute tolerance as a fraction of each state's nominal size") \
  X(MAX_STEP, max_step_s, 600.0, 1e-3, 1e5, "s", 7, "integrator", "Adaptive integrator: longest step") \
  /* ---- road model only (model_variant 2). Defaults are the thesis prototype as measured; sources in docs/model.md. */ \
  X(RIDER_MASS, rider_mass_kg, 75.0, 0.0, 300.0, "kg", 4, "vehicle", "Rider mass (assumption: the road tests do not state it; the thesis's riders are 700–800 N)") \
  X(CARGO_MASS, cargo_mass_kg, 0.0, 0.0, 200.0, "kg", 4, "vehicle", "Luggage and cargo") \
  X(CDA, cda_m2, 0.55, 0.0, 3.0, "m²", 4, "vehicle", "Drag area Cd·A (upright commuter 0.5–0.6 m², Wilson, Bicycling Science; calibrated on road test 1)") \
  X(CRR_ROAD, crr, 0.0065, 0.0, 0.5, "1", 4, "vehicle", "Rolling coefficient on the default surface (bicycle tyres on asphalt 0.004–0.008; calibrated); a route's surface table overrides it per segment") \
  X(DRIVETRAIN_EFF, drivetrain_efficiency, 0.88, 0.01, 1.0, "1", 4, "vehicle", "Pedal-to-wheel efficiency of chain and CVT (assumption: CVT hubs 0.85–0.9)") \
  X(AIR_DENSITY_AUTO, air_density_auto, 1.0, 0.0, 1.0, "bool", 4, "vehicle", "Air density from altitude and temperature (1) or fixed (0)") \
  X(AIR_DENSITY, air_density_kgm3, 1.204, 0.5, 1.5, "kg/m³", 4, "vehicle", "Air density when fixed (ISA at 20 °C, sea level)") \
  X(ALTITUDE, start_altitude_m, 200.0, -500.0, 6000.0, "m", 4, "vehicle", "Altitude above sea level at the start (Cleveland ≈ 200 m); the route's elevation gain adds to it") \
  X(AIR_TEMP, air_temp_c, 20.0, -40.0, 50.0, "°C", 4, "vehicle", "Air temperature (also the motor's ambient)") \
  X(HEADWIND, headwind_mps, 0.0, -30.0, 30.0, "m/s", 4, "vehicle", "Plain headwind (negative: tailwind), whatever the heading") \
  X(WIND_SPEED, wind_speed_mps, 0.0, 0.0, 30.0, "m/s", 4, "vehicle", "Wind speed over the map, taken against the route's heading where it has geometry") \
  X(WIND_FROM, wind_from_deg, 0.0, 0.0, 360.0, "°", 4, "vehicle", "Direction the wind blows from (compass: 0 north, 90 east)") \
  X(BRAKE_DECEL_MAX, brake_decel_max_mps2, 3.0, 0.1, 10.0, "m/s²", 4, "vehicle", "Most the friction brakes can decelerate the bike (rim or disc brakes, dry: 3–5 m/s²)") \
  X(MOTOR_KE, motor_ke_vs_per_rad, 1.295, 0.05, 10.0, "V·s/rad", 4, "motor", "Back-EMF and torque constant (§4.3.2 no-load point: (51 V − 0.85 A·R)/39.06 rad/s)") \
  X(MOTOR_R, motor_r_ohm, 0.5, 0.01, 20.0, "Ω", 4, "motor", "Winding resistance at 20 °C (assumption: 48 V direct-drive hubs 0.3–0.6 Ω)") \
  X(MOTOR_T0, motor_loss_const_nm, 0.26, 0.0, 10.0, "N·m", 4, "motor", "No-load loss torque, constant part (half of the §4.3.2 no-load loss beyond the hub friction Tff; assumption on the split)") \
  X(MOTOR_KV, motor_loss_visc_nms, 0.00666, 0.0, 1.0, "N·m·s/rad", 4, "motor", "No-load loss torque, viscous part (the other half at 39.06 rad/s)") \
  X(MOTOR_RTH, motor_rth_kpw, 1.5, 0.01, 50.0, "K/W", 4, "motor", "Winding-to-air thermal resistance (assumption: hub motors 1–2 K/W)") \
  X(MOTOR_CTH, motor_cth_jpk, 2500.0, 10.0, 1e6, "J/K", 4, "motor", "Winding thermal capacitance (assumption: about 5 kg of copper and iron)") \
  X(MOTOR_TEMP_COEF, motor_temp_coeff_per_k, 0.00393, 0.0, 0.01, "1/K", 4, "motor", "Resistance temperature coefficient (copper)") \
  X(MOTOR_START_TEMP, motor_start_temp_c, 20.0, -40.0, 150.0, "°C", 4, "motor", "Winding temperature at reset") \
  X(CTRL_BATT_MAX, ctrl_batt_current_max_a, 20.0, 0.1, 200.0, "A", 4, "controller", "Battery current limit (assumption for the prototype's 48 V controller)") \
  X(CTRL_PHASE_MAX, ctrl_phase_current_max_a, 35.0, 0.1, 400.0, "A", 4, "controller", "Motor (phase) current limit (assumption)") \
  X(CTRL_EFF, ctrl_efficiency, 0.95, 0.01, 1.0, "1", 4, "controller", "Controller efficiency, either direction (assumption)") \
  X(THROTTLE, throttle, 1.0, 0.0, 1.0, "1", 4, "controller", "Throttle 0–1 (PWM duty); the prototype's relays give full voltage") \
  X(PAS_LEVEL, pas_level, 0.0, 0.0, 5.0, "1", 4, "controller", "Pedal-assist level 0 (off) to 5") \
  X(PAS_GAIN, pas_assist_per_level, 0.5, 0.0, 5.0, "1", 4, "controller", "Motor power per unit of rider power, per assist level") \
  X(CTRL_REGEN_ON, ctrl_regen_on, 0.0, 0.0, 1.0, "bool", 4, "controller", "The controller regenerates on the brake (1); the prototype has no such controller (0)") \
  X(CTRL_REGEN_MAX, ctrl_regen_current_max_a, 10.0, 0.0, 200.0, "A", 4, "controller", "Regeneration current limit, battery side") \
  X(CHAIN_ON, regen_chain_on, 1.0, 0.0, 1.0, "bool", 4, "regen_chain", "The prototype's passive chain (chapter VI): motor → 3-phase bridge rectifier → boost converter → battery") \
  X(DIODE_DROP, rectifier_diode_drop_v, 0.8, 0.0, 3.0, "V", 4, "regen_chain", "Forward drop of one bridge diode; two conduct in series (SKD 25, §6.2; assumption at these currents)") \
  X(RECT_R, rectifier_source_r_ohm, 2.9, 0.0, 100.0, "Ω", 4, "regen_chain", "Source resistance the generator shows behind the bridge beyond the winding's (commutation overlap, phase reactance at generator speeds), lumped; fitted to figure 6.5: ≈ 65–70 W at 300 rpm into 15 Ω") \
  X(BOOST_VIN_MIN, boost_vin_min_v, 10.0, 0.0, 100.0, "V", 4, "regen_chain", "Boost converter's minimum input (§6.5: 10–60 V)") \
  X(BOOST_VIN_MAX, boost_vin_max_v, 60.0, 1.0, 200.0, "V", 4, "regen_chain", "Boost converter's maximum input (§6.5)") \
  X(BOOST_VOUT, boost_vout_v, 52.0, 1.0, 200.0, "V", 4, "regen_chain", "Boost output set point (§6.5: 52 V)") \
  X(BOOST_PMAX, boost_power_max_w, 600.0, 1.0, 10000.0, "W", 4, "regen_chain", "Boost power rating (§6.5: 600 W)") \
  X(BOOST_IIN_MAX, boost_iin_max_a, 10.0, 0.1, 100.0, "A", 4, "regen_chain", "Boost input current limit (assumption: 600 W modules limit near 10 A)") \
  X(BOOST_EFF, boost_efficiency, 0.88, 0.01, 1.0, "1", 4, "regen_chain", "Boost converter efficiency (assumption)") \
  X(BATT_CHEM, battery_chemistry, 0.0, 0.0, 2.0, "enum", 4, "battery", "0 = VRLA lead-acid, 1 = Li-ion NMC, 2 = LiFePO4 (open-circuit curve per cell)") \
  X(BATT_SERIES, battery_series_cells, 24.0, 1.0, 1000.0, "1", 4, "battery", "Cells in series (prototype: four 12 V blocks of 6 cells, series for 48 V, chapter II)") \
  X(BATT_PARALLEL, battery_parallel_strings, 1.0, 1.0, 100.0, "1", 4, "battery", "Strings in parallel") \
  X(BATT_CAP, battery_capacity_ah, 10.0, 0.01, 1000.0, "A·h", 4, "battery", "Capacity of one string at its rated rate (B.B. Battery 12 V 10 Ah, 20 h rate)") \
  X(BATT_RATED_H, battery_rated_hours, 20.0, 0.1, 100.0, "h", 4, "battery", "Discharge time at which the capacity is rated (Peukert's reference)") \
  X(PEUKERT, battery_peukert, 1.15, 1.0, 1.6, "1", 4, "battery", "Peukert exponent (VRLA 1.1–1.25; Li-ion ≈ 1.0)") \
  X(BATT_R0, battery_cell_r0_ohm, 0.003, 0.0, 1.0, "Ω", 4, "battery", "Series resistance of one cell (VRLA 12 V 10 Ah: ≈ 18 mΩ a block)") \
  X(BATT_R1, battery_cell_r1_ohm, 0.002, 0.0, 1.0, "Ω", 4, "battery", "RC-pair resistance of one cell (sag and recovery; assumption)") \
  X(BATT_TAU, battery_rc_tau_s, 60.0, 0.1, 1e5, "s", 4, "battery", "RC-pair time constant R1·C1 (assumption)") \
  X(START_SOC, start_soc, 1.0, 0.0, 1.0, "1", 4, "battery", "State of charge at reset (road test 1 starts full at 51.5 V)") \
  X(RIDER_POWER, rider_power_w, 0.0, 0.0, 2000.0, "W", 4, "rider", "Pedalling effort the rider holds (0: no pedalling, as in road test 1)") \
  X(RIDER_TORQUE_MAX, rider_torque_max_nm, 60.0, 1.0, 300.0, "N·m", 4, "rider", "Crank torque at zero cadence (torque falls linearly with cadence)") \
  X(RIDER_CADENCE_MAX, rider_cadence_max_rpm, 130.0, 20.0, 250.0, "rpm", 4, "rider", "Cadence at which the rider's torque reaches zero") \
  X(SHIFT_ON, rider_shifts_cvt, 0.0, 0.0, 1.0, "bool", 4, "rider", "Shift the CVT (1.2–4.6) to keep the cadence in the band below") \
  X(CADENCE_LO, rider_cadence_lo_rpm, 60.0, 10.0, 200.0, "rpm", 4, "rider", "Lower edge of the cadence band") \
  X(CADENCE_HI, rider_cadence_hi_rpm, 90.0, 10.0, 250.0, "rpm", 4, "rider", "Upper edge of the cadence band") \
  X(TARGET_SPEED, rider_target_speed_mps, 0.0, 0.0, 30.0, "m/s", 4, "rider", "Cruising speed the rider holds by easing off throttle and pedals (0: off)") \
  X(SPEED_LIMIT, rider_speed_limit_mps, 0.0, 0.0, 40.0, "m/s", 4, "rider", "Speed the rider brakes to on descents, regeneration first (0: off)") \
  X(STOP_DECEL, rider_stop_decel_mps2, 1.5, 0.1, 8.0, "m/s²", 4, "rider", "Deceleration the rider plans for a stop sign") \
  X(STOP_DWELL, rider_stop_dwell_s, 10.0, 0.0, 600.0, "s", 4, "rider", "Time standing at each stop sign") \
  X(WALK_ON, rider_walks, 1.0, 0.0, 1.0, "bool", 4, "rider", "On a climb too steep to ride, walk (1) or end the ride there (0)") \
  X(WALK_SPEED, rider_walk_speed_mps, 1.3, 0.1, 3.0, "m/s", 4, "rider", "Walking speed pushing the bike") \
  X(ROLLBACK, allow_rollback, 0.0, 0.0, 1.0, "bool", 4, "rider", "Let the bike roll backwards (1); otherwise the rider holds it") \
  X(BATT_RPOL, battery_cell_rpol_ohm, 0.001875, 0.0, 1.0, "Ω", 4, "battery", "Polarization resistance K of one cell at full charge, K/soc as the pack empties (Shepherd; Tremblay & Dessaint 2009): the end-of-discharge knee. Default an assumption: a 12 V 10 Ah VRLA block at C/2 (5 A) reaches 10.5 V, the datasheets' 1.75 V a cell end of discharge, at 5 % charge; 0 turns it off") \
  X(REGEN_WHEN, regen_when, 0.0, 0.0, 5.0, "enum", 4, "regen_strategy", "When braking may regenerate (road_strategy.h): 0 = whenever braking, 1 = above regen_above_speed_mps, 2 = on descents steeper than regen_descent_grade_pct, 3 = braking for stop signs only, 4 = braking to the speed limit only (holding it downhill), 5 = while regen_gate_on (switched by the host: the keypad, custom rules)") \
  X(REGEN_ABOVE_SPEED, regen_above_speed_mps, 2.68224, 0.0, 40.0, "m/s", 4, "regen_strategy", "regen_when = 1: regenerate only above this speed (default 6 mph: the thesis finds charging worth it above 6 mph)") \
  X(REGEN_DESCENT_GRADE, regen_descent_grade_pct, 1.5, 0.0, 100.0, "%", 4, "regen_strategy", "regen_when = 2: regenerate only where the road falls more steeply than this grade") \
  X(REGEN_GATE, regen_gate_on, 1.0, 0.0, 1.0, "bool", 4, "regen_strategy", "regen_when = 5: regeneration allowed now; the host switches it mid-ride (keypad places, custom rules)") \
  X(REGEN_CURRENT_MAX, regen_motor_current_max_a, 0.0, 0.0, 200.0, "A", 4, "regen_strategy", "Cap on the generator (motor) current while regenerating, any strategy (0: none beyond the controller's or chain's own)")

typedef enum {
#define PLANT_X_ENUM(id, name, def, lo, hi, unit, models, group, desc) PLANT_S_##id,
  PLANT_SETTINGS(PLANT_X_ENUM)
#undef PLANT_X_ENUM
  PLANT_NSETTINGS
} plant_setting_id;

enum { PLANT_MODEL_THESIS = 0, PLANT_MODEL_CORRECTED = 1, PLANT_MODEL_ROAD = 2 };
enum { PLANT_MODELS_THESIS = 1, PLANT_MODELS_CORRECTED = 2, PLANT_MODELS_ROAD = 4 };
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
  X(MEAN_CURRENT, mean_current_a) X(STEPS, steps) X(RHS_EVALS, rhs_evals) X(EVENTS, events) \
  /* Road model only (the thesis variants leave them 0). */ \
  X(SOC, soc) X(BATT_OCV, battery_ocv_v) X(BATT_RC_V, battery_rc_v) X(ENERGY_LEFT, energy_left_j) \
  X(MOTOR_TEMP, motor_temp_c) X(MOTOR_CURRENT, motor_current_a) X(MOTOR_TORQUE, motor_torque_nm) \
  X(MOTOR_POWER, motor_power_w) X(MOTOR_EFF, motor_efficiency) X(DUTY, controller_duty) \
  X(RIDER_POWER_OUT, rider_power_w) X(RIDER_STATE, rider_state) X(BRAKE_FORCE, brake_force_n) \
  X(REGEN_CURRENT, regen_current_a) X(RECT_V, rectifier_v) X(PHASE_PEAK_V, phase_peak_v) \
  X(AIR_SPEED, air_speed_mps) X(DRAG_FORCE, drag_force_n) X(AIR_DENSITY_NOW, air_density_now_kgm3) X(CRR_NOW, crr_now) \
  X(STOPS_MADE, stops_made) X(WALK_TIME, walk_time_s) X(WALK_DISTANCE, walk_distance_m) X(WALK_COUNT, walk_count) \
  X(MAX_MOTOR_TEMP, max_motor_temp_c) X(MIN_VOLTAGE, min_voltage_v) \
  X(DRAG_LOSS, drag_loss_j) X(BRAKE_LOSS, brake_loss_j) X(DRIVETRAIN_LOSS, drivetrain_loss_j) \
  X(COPPER_LOSS, motor_copper_loss_j) X(IRON_LOSS, motor_iron_loss_j) X(CTRL_LOSS, controller_loss_j) \
  X(RECT_LOSS, rectifier_loss_j) X(CONV_LOSS, converter_loss_j) X(BATT_LOSS, battery_internal_loss_j) \
  X(WALK_WORK, walking_work_j) X(REGEN_ENERGY, regen_energy_j) X(BRAKE_POWER, brake_power_w)

typedef enum {
#define PLANT_X_OUT(id, name) PLANT_O_##id,
  PLANT_OUTPUTS(PLANT_X_OUT)
#undef PLANT_X_OUT
  PLANT_NOUTPUTS
} plant_output_id;

/* Columns of the recorded time series (plant_record). */
#define PLANT_SERIES(X) \
  X(TIME, time_s) X(DISTANCE, distance_m) X(SPEED, speed_mps) X(PEDAL_RPM, pedal_rpm) X(VOLTAGE, voltage_v) \
  X(CURRENT, current_a) X(GRADE, grade_rad) X(ELEVATION, elevation_m) X(MODE, drive_mode) \
  X(GEAR, gear_ratio) X(SOC, soc) X(MOTOR_TEMP, motor_temp_c) X(RIDER_POWER, rider_power_w) \
  X(MOTOR_POWER, motor_power_w) X(BRAKE_POWER, brake_power_w) X(RIDER_STATE, rider_state)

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
  PLANT_NUMERIC_ERROR = 6, /* a non-finite value appeared; the last finite state is kept */
  PLANT_STOP_WALK = 7      /* road: a climb too steep to ride and rider_walks = 0 */
} plant_status;

typedef struct plant plant;

plant *plant_create(void);
void plant_destroy(plant *p);

/* Returns 0, or -1 with plant_error() naming the setting and the allowed range. */
int plant_set(plant *p, int id, double value);
/* Several settings as one change (a preset, a mode with its stop rules): all or nothing. Every
 * value is checked as plant_set checks it, and the cross-field rules on the settings as they will
 * be, before any is stored; the model then sees the change once, so no stop rule or mode is
 * judged on a half-changed combination. A later repeat of an id wins. Returns 0, or -1 with
 * plant_error() naming the first refused setting (then nothing is stored). plant_set is
 * plant_set_many of one. */
int plant_set_many(plant *p, const int *ids, const double *values, int n);
double plant_get(const plant *p, int id);
/* Every setting, PLANT_NSETTINGS doubles in id order, as plant_get gives them: read only, and
 * valid for the plant's life (the array is the plant's own, so it moves only if memory does). */
const double *plant_settings(const plant *p);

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

/* Road model (model_variant 2) only; the thesis variants accept and ignore them.
 * Heading of travel (rad, compass: 0 north, π/2 east) against distance, piecewise linear,
 * for the geographic wind (wind_speed_mps, wind_from_deg). */
int plant_set_heading_table(plant *p, const double *x_m, const double *heading_rad, int n);
/* Surface: rolling coefficient crr[k] holds from x_m[k] to x_m[k+1] (the last to the end);
 * before x_m[0] the setting crr applies. */
int plant_set_surface_table(plant *p, const double *x_m, const double *crr, int n);
/* Stop signs at these distances (m, increasing): the rider brakes to a stop at each and waits
 * rider_stop_dwell_s. */
int plant_set_stops(plant *p, const double *x_m, int n);
/* The pack's open-circuit voltage at a state of charge, with the present settings
 * (to turn a measured rest voltage into start_soc). */
double plant_battery_ocv(const plant *p, double soc);
/* The motor at a wheel speed and motor current at its present winding temperature:
 * out[0] torque N·m (after no-load losses), out[1] mechanical power W, out[2] electrical power W,
 * out[3] efficiency (0..1, of whichever direction power flows). For efficiency maps. */
void plant_motor_point(const plant *p, double omega_radps, double current_a, double *out4);
/* Road model only: performance curves (native/road_steady.h). plant_steady_point writes
 * plant_steady_count() values (names: plant_steady_name) for riding at speed_mps with the present
 * settings, road and state; flags: 1 hold the speed (target speed and limit = speed_mps), 2 the
 * battery's RC pair at its present voltage instead of settled. Returns 0, or -1 (not the road
 * model, or the speed not in (0, 100] m/s; see plant_error).
 * plant_steady_speed: the lowest speed up to v_max_mps where drive meets load, its point in out;
 * returns 1 found, 0 none (the bike slows at every speed), 2 still faster at v_max_mps, -1 as above. */
int plant_steady_point(plant *p, double speed_mps, int flags, double *out);
int plant_steady_speed(plant *p, double v_max_mps, int flags, double *out);
int plant_steady_count(void);
const char *plant_steady_name(int k);

/* Introspection of the tables above. */
int plant_setting_models(int id); /* bit mask: PLANT_MODELS_* */
const char *plant_setting_group(int id);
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
