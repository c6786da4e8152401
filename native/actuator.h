/*
 * actuator.h — the CVT shift actuator of Kalolia (2012), §6.7: a 24 V permanent-
 * magnet DC motor behind an LMD18200 H-bridge, a reduction gear train, and a
 * 5 kΩ potentiometer on the output read by the PIC's ADC.
 *
 * States (SI): armature current i (A), motor speed ω (rad/s), output angle θ (rad).
 *   v     = ±Vs·duty/1023   (sign/magnitude PWM averaged: the PWM period, 64 µs at
 *                             15.6 kHz, is far below L/R, so only the mean matters)
 *   v     = 0 while the LMD18200 brakes (both low-side switches on: motor shorted)
 *   L·di/dt = v − R·i − Ke·ω                      (6.2, Eg = Ke·ω)
 *   J·dω/dt = Kt·i − b·ω − Tc·sgn ω               (6.4, Tg = Kt·i; Kt = Ke in SI)
 *             with ω held at 0 while |Kt·i| ≤ Ts  (stiction of the CVT shift cable)
 *   dθ/dt = ω/N;   θ stops at 0 and θmax (the pot's end stops)
 *   Vpot  = Vref·θ/θmax                           (6.10, Vo/Vr = θa/θm)
 * Parameters are not in the thesis; they are fitted to chapter VII's step
 * responses (see firmware/README.md). Pure C, no globals that change.
 */
#ifndef EBIKE_ACTUATOR_H
#define EBIKE_ACTUATOR_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* X(ID, name, default, min, max, unit, description) */
#define ACTUATOR_SETTINGS(X) \
  X(SUPPLY, supply_v, 24.0, 0.0, 60.0, "V", "H-bridge supply (§6.6: 24 V for the actuator)") \
  X(R, r_ohm, 6.0, 0.01, 1000.0, "Ω", "Armature resistance Ra") \
  X(L, l_h, 1.5e-3, 1e-6, 1.0, "H", "Armature inductance") \
  X(KE, ke_vs_per_rad, 0.045, 1e-4, 10.0, "V·s/rad", "Back-emf constant Ke = torque constant Kt (SI)") \
  X(J, j_kgm2, 7.0e-5, 1e-9, 1.0, "kg·m²", "Inertia at the motor shaft, gear train and CVT reflected") \
  X(B, b_nms_per_rad, 0.0, 0.0, 1.0, "N·m·s/rad", "Viscous friction at the motor shaft") \
  X(TC, tc_nm, 1.0e-3, 0.0, 1.0, "N·m", "Coulomb friction at the motor shaft") \
  X(TS, ts_nm, 1.5e-3, 0.0, 1.0, "N·m", "Static friction at the motor shaft (≥ Tc)") \
  X(N, gear_ratio, 200.0, 1.0, 1e5, "1", "Motor turns per output turn") \
  X(POT_RANGE, pot_range_rad, 5.236, 0.1, 100.0, "rad", "Potentiometer electrical travel θmax (300°)") \
  X(POT_R, pot_ohm, 5000.0, 1.0, 1e6, "Ω", "Potentiometer track resistance (§6.7.3: 0–5 kΩ)") \
  X(VREF, vref_v, 4.913, 1.0, 5.5, "V", "Pot excitation = ADC reference; 150 counts ↔ 2.889 V in §7.1") \
  X(START, start_frac, 0.3926, 0.0, 1.0, "1", "Output position at reset as a fraction of θmax (reads 100 on the 8-bit ADC)") \
  X(SUBSTEP, substep_s, 2e-5, 1e-7, 1e-3, "s", "Internal integration step")

typedef enum {
#define ACT_X_ENUM(id, name, def, lo, hi, unit, desc) ACT_S_##id,
  ACTUATOR_SETTINGS(ACT_X_ENUM)
#undef ACT_X_ENUM
  ACT_NSETTINGS
} actuator_setting_id;

typedef struct {
  double p[ACT_NSETTINGS];
  double i_a, omega_radps, theta_rad, time_s;
} actuator;

void actuator_init(actuator *a); /* defaults, then reset */
void actuator_reset(actuator *a); /* i = ω = 0, θ = start_frac·θmax, t = 0 */
/* Returns 0, or −1 when id or value is out of the table's range (nothing changes). */
int actuator_set(actuator *a, int id, double value);
double actuator_get(const actuator *a, int id);

/* Hold the LMD18200 inputs for dt_s seconds. */
void actuator_step(actuator *a, uint16_t pwm_duty, int direction, int brake, double dt_s);

double actuator_pot_v(const actuator *a);
double actuator_position_frac(const actuator *a);
/* The PIC's conversion of the wiper voltage: floor(V·1024/Vref) ≤ 1023, or its upper 8 bits. */
uint16_t actuator_adc(const actuator *a, int bits);
/* Source impedance the ADC sees (R_wiper ∥ rest); the PIC16F877A wants ≤ 2.5 kΩ. */
double actuator_pot_source_ohm(const actuator *a);

const char *actuator_setting_name(int id);
const char *actuator_setting_unit(int id);
double actuator_setting_default(int id);

#ifdef __cplusplus
}
#endif
#endif
