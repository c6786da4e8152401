/**
 * Bikes for the road model. A preset sets every bike setting (vehicle, motor, controller,
 * regeneration chain, battery, low-voltage cut-off), so choosing one after another leaves
 * nothing of the first behind; the rider's own mass and the weather are left as they are.
 * Every value a preset sets has a source or says "assumption" (docs/model.md has the
 * references). The prototype's fitted values come from src/sim/calibratedPrototype.ts.
 */
import { CALIBRATED_PROTOTYPE } from './calibratedPrototype.ts';
import { SETTINGS } from './plantLayout.generated.ts';
import type { SettingName, Settings } from './plant.ts';

export const PRESET_IDS = ['prototype', 'geared-250w-36v', 'dd-500w-48v-regen', 'hub-750w-52v'] as const;
export type PresetId = (typeof PRESET_IDS)[number];
export const DEFAULT_PRESET_ID: PresetId = 'prototype';

export interface Preset {
  id: PresetId;
  label: string;
  description: string;
  /** Only what differs from the settings table's defaults. */
  settings: Settings;
  /** Where each value comes from (or "assumption: why"). */
  sources: Partial<Record<SettingName, string>>;
}

/** The rider and the weather: not part of a bike, so a preset leaves them alone. */
const NOT_THE_BIKE = new Set<string>([
  'rider_mass_kg', 'cargo_mass_kg', 'gravity_mps2', 'gear_ratio', 'air_density_auto', 'air_density_kgm3',
  'start_altitude_m', 'air_temp_c', 'headwind_mps', 'wind_speed_mps', 'wind_from_deg',
]);
const BIKE_GROUPS = new Set(['vehicle', 'motor', 'controller', 'regen_chain', 'battery', 'rider']);
const ROAD = 4;

/** The settings a preset owns: the road model's bike settings plus the low-voltage cut-off. */
export const PRESET_SETTING_NAMES: readonly SettingName[] = SETTINGS.filter(
  (s) => ((s.models & ROAD) !== 0 && BIKE_GROUPS.has(s.group) && !NOT_THE_BIKE.has(s.name)) || s.name === 'stop_below_on' || s.name === 'stop_below_v',
).map((s) => s.name);

const TABLE = 'native/plant.h default: ';
const tableSources = (): Partial<Record<SettingName, string>> =>
  Object.fromEntries(SETTINGS.filter((s) => PRESET_SETTING_NAMES.includes(s.name)).map((s) => [s.name, TABLE + s.description]));

/** 18650 NMC cell (Samsung INR18650-35E datasheet: 3.4 Ah at 0.2 C, about 35 mΩ AC impedance). */
const CELL_18650: Settings = {
  battery_chemistry: 1,
  battery_capacity_ah: 3.4,
  battery_rated_hours: 5,
  battery_peukert: 1.03,
  battery_cell_r0_ohm: 0.035,
  battery_cell_r1_ohm: 0.015,
  battery_rc_tau_s: 30,
  battery_cell_rpol_ohm: 0,
  start_soc: 1,
};
const CELL_18650_SOURCES: Partial<Record<SettingName, string>> = {
  battery_chemistry: 'Li-ion NMC, the usual e-bike pack',
  battery_capacity_ah: 'Samsung INR18650-35E datasheet: 3.4 Ah nominal at 0.2 C',
  battery_rated_hours: 'datasheet rating at 0.2 C (5 h)',
  battery_peukert: 'assumption: Li-ion is close to 1 (1.0–1.05)',
  battery_cell_r0_ohm: 'INR18650-35E datasheet: AC impedance ≤ 35 mΩ',
  battery_cell_r1_ohm: 'assumption: polarisation resistance about half the ohmic one',
  battery_rc_tau_s: 'assumption: Li-ion polarisation time constants are tens of seconds',
  battery_cell_rpol_ohm: 'off: the lead-acid knee (the default\'s 1.875 mΩ is fitted to a VRLA block); the NMC curve already falls steeply below 10 % charge',
  start_soc: 'assumption: a fully charged pack',
};
/** Li-ion controllers cut at about 3.0 V a cell. */
const lvc = (cells: number): Settings => ({ stop_below_on: 1, stop_below_v: 3.0 * cells });
const LVC_SOURCE = 'assumption: the controller cuts off at 3.0 V a cell (typical 36/48/52 V controllers)';

const PROTOTYPE: Preset = {
  id: 'prototype',
  label: 'The thesis prototype as measured',
  description:
    'The thesis bike (40.3 kg, 48 V hub, four 12 V 10 Ah VRLA blocks, the passive rectifier and boost chain of chapter VI), ' +
    'motor constants from the §4.3.2 no-load point and figures 6.4/6.5, stopping at the controller\'s low-voltage signal of road test 1.',
  settings: { stop_below_on: 1, stop_below_v: 43.6, start_soc: 1, battery_capacity_ah: 10, ...CALIBRATED_PROTOTYPE },
  sources: {
    ...tableSources(),
    stop_below_on: 'road test 1 ended at the controller\'s low-voltage signal (chapter VII)',
    stop_below_v: 'road test 1: 51.5 V → 43.6 V under load, at the low-voltage signal (chapter VII)',
    start_soc: 'road test 1 starts full at 51.5 V (chapter VII)',
    battery_capacity_ah: 'four B.B. Battery 12 V 10 Ah blocks in series (chapter II), rated at the 20 h rate; kept, not fitted',
    ...Object.fromEntries(Object.keys(CALIBRATED_PROTOTYPE).map((k) => [k, 'fitted to road test 1 by npm run calibrate (docs/validation.md)'])),
  },
};

const GEARED_250: Preset = {
  id: 'geared-250w-36v',
  label: '250 W geared hub, 36 V Li-ion, pedal assist',
  description: 'An EU-style city pedelec: 250 W geared rear hub, 36 V 10s4p NMC pack (490 Wh), pedal assist only, no regeneration.',
  settings: {
    bike_mass_kg: 22, wheel_radius_m: 0.349, jr_kgm2: 0.1, jf_kgm2: 0.08, tfr_nm: 0.05, tff_nm: 0.05,
    cda_m2: 0.5, crr: 0.006, drivetrain_efficiency: 0.95, brake_decel_max_mps2: 4,
    motor_ke_vs_per_rad: 1.2, motor_r_ohm: 0.35, motor_loss_const_nm: 0.3, motor_loss_visc_nms: 0.003,
    motor_rth_kpw: 2, motor_cth_jpk: 1200,
    ctrl_batt_current_max_a: 14, ctrl_phase_current_max_a: 30, ctrl_efficiency: 0.95,
    throttle: 0, pas_level: 2, pas_assist_per_level: 0.5, ctrl_regen_on: 0, regen_chain_on: 0,
    ...CELL_18650, battery_series_cells: 10, battery_parallel_strings: 4, ...lvc(10),
    rider_power_w: 100, rider_shifts_cvt: 1,
  },
  sources: {
    bike_mass_kg: 'assumption: 250 W geared-hub city e-bikes weigh 20–25 kg',
    wheel_radius_m: '700×38C tyre: ISO 622 mm rim + 2 × 38 mm = 698 mm diameter',
    jr_kgm2: 'assumption: a 700C wheel with a 2.5 kg geared hub',
    jf_kgm2: 'assumption: a 700C wheel',
    tfr_nm: 'assumption: sealed-bearing hub drag, a few hundredths of a N·m',
    tff_nm: 'assumption: sealed-bearing hub drag, a few hundredths of a N·m',
    cda_m2: 'upright city riding 0.5 m² (Wilson, Bicycling Science, 3rd ed., table 5.1 range 0.4–0.6)',
    crr: 'commuter tyre on asphalt ≈ 0.006 (src/sim/surfaces.ts)',
    drivetrain_efficiency: 'derailleur chain drive 0.95–0.98 (Spicer et al. 2001); 0.95 for a city bike',
    brake_decel_max_mps2: 'assumption: dry rim or disc brakes, 3–5 m/s²',
    motor_ke_vs_per_rad: 'assumption: no-load speed about 280 rpm at 36 V (typical 250 W geared hubs for 700C, 25 km/h cut-off)',
    motor_r_ohm: 'assumption: geared 36 V hubs 0.2–0.5 Ω phase to phase',
    motor_loss_const_nm: 'assumption: planetary gear and bearing drag',
    motor_loss_visc_nms: 'assumption: iron loss of a small high-speed motor seen at the wheel',
    motor_rth_kpw: 'assumption: small geared hubs heat faster than direct-drive ones, 2 K/W',
    motor_cth_jpk: 'assumption: about 2.5 kg of motor at ~480 J/(kg·K)',
    ctrl_batt_current_max_a: 'assumption: 36 V 250 W controllers limit at 14–15 A',
    ctrl_phase_current_max_a: 'assumption: phase current about twice the battery limit',
    ctrl_efficiency: 'assumption: MOSFET controllers 0.93–0.97',
    throttle: 'EN 15194 pedelec: no throttle, assist only while pedalling',
    pas_level: 'assumption: a middle assist level',
    pas_assist_per_level: 'assumption: 50 % of the rider\'s power per level',
    ctrl_regen_on: 'a geared hub freewheels on its clutch: no regeneration',
    regen_chain_on: 'no passive chain on a commercial bike',
    ...CELL_18650_SOURCES,
    battery_series_cells: '36 V nominal: 10 NMC cells in series (3.6 V each)',
    battery_parallel_strings: '10s4p: 13.6 Ah, 490 Wh, a common 36 V pack',
    stop_below_on: LVC_SOURCE,
    stop_below_v: LVC_SOURCE,
    rider_power_w: 'the issue\'s example effort, 100 W (a pedelec needs pedalling)',
    rider_shifts_cvt: 'assumption: the rider shifts to stay in the cadence band',
  },
};

const DD_500: Preset = {
  id: 'dd-500w-48v-regen',
  label: '500 W direct-drive hub, 48 V Li-ion, regeneration on the brake',
  description: 'A 500 W direct-drive rear hub on a 26" wheel, 48 V 13s4p NMC pack (650 Wh), throttle and assist, the controller regenerating on the brake lever.',
  settings: {
    bike_mass_kg: 30, wheel_radius_m: 0.333, jr_kgm2: 0.2, jf_kgm2: 0.1, tfr_nm: 0.05, tff_nm: 0.05,
    cda_m2: 0.55, crr: 0.007, drivetrain_efficiency: 0.95, brake_decel_max_mps2: 4,
    motor_ke_vs_per_rad: 1.2, motor_r_ohm: 0.3, motor_loss_const_nm: 0.5, motor_loss_visc_nms: 0.01,
    motor_rth_kpw: 1, motor_cth_jpk: 4000,
    ctrl_batt_current_max_a: 15, ctrl_phase_current_max_a: 40, ctrl_efficiency: 0.95,
    throttle: 1, pas_level: 2, pas_assist_per_level: 0.5, ctrl_regen_on: 1, ctrl_regen_current_max_a: 10, regen_chain_on: 0,
    ...CELL_18650, battery_series_cells: 13, battery_parallel_strings: 4, ...lvc(13),
    rider_power_w: 80, rider_shifts_cvt: 1,
  },
  sources: {
    bike_mass_kg: 'assumption: a conversion bike with a 6–7 kg direct-drive hub, about 30 kg',
    wheel_radius_m: '26×2.1 tyre: ISO 559 mm rim + 2 × 53 mm = 665 mm diameter',
    jr_kgm2: 'assumption: the heavy hub shell and magnets add about 0.1 kg·m² to a 26" wheel',
    jf_kgm2: 'assumption: a 26" wheel',
    tfr_nm: 'assumption: sealed-bearing hub drag',
    tff_nm: 'assumption: sealed-bearing hub drag',
    cda_m2: 'upright riding 0.55 m² (Wilson, Bicycling Science, 0.4–0.6)',
    crr: 'assumption: wider 26" tyre on asphalt ≈ 0.007',
    drivetrain_efficiency: 'derailleur chain drive 0.95–0.98 (Spicer et al. 2001)',
    brake_decel_max_mps2: 'assumption: dry disc brakes',
    motor_ke_vs_per_rad: 'assumption: no-load about 40 rad/s (48 km/h on 26") at 48 V, typical of 500 W direct-drive windings',
    motor_r_ohm: 'assumption: 48 V direct-drive hubs 0.2–0.4 Ω phase to phase',
    motor_loss_const_nm: 'assumption: cogging and eddy drag of a direct-drive hub, 0.5–1 N·m',
    motor_loss_visc_nms: 'assumption: eddy-current loss growing with speed',
    motor_rth_kpw: 'assumption: a large hub shell, 1 K/W',
    motor_cth_jpk: 'assumption: about 7 kg of hub at ~500 J/(kg·K), part of it coupled to the winding',
    ctrl_batt_current_max_a: 'assumption: 500 W 48 V controllers limit at 15 A (720 W peak)',
    ctrl_phase_current_max_a: 'assumption: phase limit 2–3 times the battery limit',
    ctrl_efficiency: 'assumption: MOSFET controllers 0.93–0.97',
    throttle: 'a throttle, full open when the rider asks',
    pas_level: 'assumption: a middle assist level',
    pas_assist_per_level: 'assumption: 50 % of the rider\'s power per level',
    ctrl_regen_on: 'direct-drive hubs have no clutch: the controller can regenerate on the brake',
    ctrl_regen_current_max_a: 'assumption: regeneration limit 10 A (0.7 C for this pack)',
    regen_chain_on: 'no passive chain on a commercial bike',
    ...CELL_18650_SOURCES,
    battery_series_cells: '48 V nominal: 13 NMC cells in series',
    battery_parallel_strings: '13s4p: 13.6 Ah, 650 Wh',
    stop_below_on: LVC_SOURCE,
    stop_below_v: LVC_SOURCE,
    rider_power_w: 'assumption: light pedalling with assist, 80 W',
    rider_shifts_cvt: 'assumption: the rider shifts to stay in the cadence band',
  },
};

const HUB_750: Preset = {
  id: 'hub-750w-52v',
  label: '750 W hub, 52 V Li-ion',
  description: 'A US-class 3 style 750 W rear hub on 26×2.4 tyres, 52 V 14s5p NMC pack (860 Wh), throttle and assist, no regeneration.',
  settings: {
    bike_mass_kg: 32, wheel_radius_m: 0.341, jr_kgm2: 0.18, jf_kgm2: 0.11, tfr_nm: 0.05, tff_nm: 0.05,
    cda_m2: 0.6, crr: 0.008, drivetrain_efficiency: 0.95, brake_decel_max_mps2: 4.5,
    motor_ke_vs_per_rad: 1.2, motor_r_ohm: 0.25, motor_loss_const_nm: 0.4, motor_loss_visc_nms: 0.008,
    motor_rth_kpw: 1.2, motor_cth_jpk: 3500,
    ctrl_batt_current_max_a: 20, ctrl_phase_current_max_a: 45, ctrl_efficiency: 0.95,
    throttle: 1, pas_level: 2, pas_assist_per_level: 0.5, ctrl_regen_on: 0, regen_chain_on: 0,
    ...CELL_18650, battery_series_cells: 14, battery_parallel_strings: 5, ...lvc(14),
    rider_power_w: 80, rider_shifts_cvt: 1,
  },
  sources: {
    bike_mass_kg: 'assumption: 750 W hub bikes weigh 28–35 kg',
    wheel_radius_m: '26×2.4 tyre: ISO 559 mm rim + 2 × 61 mm = 681 mm diameter',
    jr_kgm2: 'assumption: a 26" wheel with a 5 kg hub',
    jf_kgm2: 'assumption: a 26" wheel with a wide tyre',
    tfr_nm: 'assumption: sealed-bearing hub drag',
    tff_nm: 'assumption: sealed-bearing hub drag',
    cda_m2: 'assumption: upright on a wider bike, 0.6 m² (Wilson, Bicycling Science, 0.4–0.6 and more)',
    crr: 'assumption: 2.4" tyres on asphalt ≈ 0.008',
    drivetrain_efficiency: 'derailleur chain drive 0.95–0.98 (Spicer et al. 2001)',
    brake_decel_max_mps2: 'assumption: hydraulic disc brakes',
    motor_ke_vs_per_rad: 'assumption: no-load about 43 rad/s (53 km/h on 26") at 52 V',
    motor_r_ohm: 'assumption: 750 W hubs 0.15–0.3 Ω phase to phase',
    motor_loss_const_nm: 'assumption: gear and bearing drag',
    motor_loss_visc_nms: 'assumption: iron loss growing with speed',
    motor_rth_kpw: 'assumption: 1.2 K/W',
    motor_cth_jpk: 'assumption: about 5 kg of hub at ~480 J/(kg·K), part of it coupled to the winding',
    ctrl_batt_current_max_a: 'assumption: 52 V 750 W controllers limit at 20 A (1 kW peak)',
    ctrl_phase_current_max_a: 'assumption: phase limit about twice the battery limit',
    ctrl_efficiency: 'assumption: MOSFET controllers 0.93–0.97',
    throttle: 'a throttle, full open when the rider asks',
    pas_level: 'assumption: a middle assist level',
    pas_assist_per_level: 'assumption: 50 % of the rider\'s power per level',
    ctrl_regen_on: 'assumption: a geared 750 W hub that freewheels (no regeneration)',
    regen_chain_on: 'no passive chain on a commercial bike',
    ...CELL_18650_SOURCES,
    battery_series_cells: '52 V nominal: 14 NMC cells in series',
    battery_parallel_strings: '14s5p: 17 Ah, 860 Wh',
    stop_below_on: LVC_SOURCE,
    stop_below_v: LVC_SOURCE,
    rider_power_w: 'assumption: light pedalling with assist, 80 W',
    rider_shifts_cvt: 'assumption: the rider shifts to stay in the cadence band',
  },
};

export const PRESETS: readonly Preset[] = [PROTOTYPE, GEARED_250, DD_500, HUB_750];

export function isPresetId(id: string): id is PresetId {
  return (PRESET_IDS as readonly string[]).includes(id);
}

export function presetById(id: string): Preset {
  const p = PRESETS.find((x) => x.id === id);
  if (!p) throw new RangeError(`preset: "${id}" is not one of ${PRESET_IDS.join(', ')}`);
  return p;
}

/** Every setting the preset owns: the table's defaults with the preset's values over them. */
export function presetSettings(id: string): Settings {
  const preset = presetById(id);
  const out: Settings = {};
  for (const s of SETTINGS) if (PRESET_SETTING_NAMES.includes(s.name)) out[s.name] = s.default;
  return { ...out, ...preset.settings };
}

/** The source of one of a preset's values ("native/plant.h default: …" where the preset keeps the default). */
export function presetSource(id: string, name: SettingName): string | undefined {
  const preset = presetById(id);
  if (preset.sources[name]) return preset.sources[name];
  if (PRESET_SETTING_NAMES.includes(name)) return TABLE + SETTINGS.find((s) => s.name === name)!.description;
  return undefined;
}
