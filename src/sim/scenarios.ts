/**
 * The thesis's simulation scenarios (chapter V) as data: a route from
 * public/routes plus plant settings. Adding a scenario is adding an entry here.
 */
import { DRIVE_MODES, type DriveMode, type Settings } from './plant.ts';

export interface Scenario {
  id: string;
  title: string;
  /** Where in the thesis it comes from. */
  thesis: string;
  routeId: string;
  settings: Settings;
}

const mode = (m: DriveMode): number => DRIVE_MODES.indexOf(m);

/** Battery and regeneration runs start full and end below 40 V (§5.1.1, §5.1.2). */
const DISCHARGE: Settings = { start_voltage_v: 50, stop_below_on: 1, stop_below_v: 40, stop_above_on: 0 };
/** The charging run goes from 40 V to 50 V (§5.1.3, figure 5.4). */
const CHARGE: Settings = { start_voltage_v: 40, stop_below_on: 0, stop_above_on: 1, stop_above_v: 50 };

/**
 * Scenarios 2 and 3 fed Simulink a "Repeating Sequence Stair" pedal torque whose
 * values the thesis never gives; these runs assume no pedalling (0 N·m), the
 * constant drawn beside the pedal-torque input in figures 5.2 and 5.3.
 * docs/validation.md states what this gives and which torque the tables imply.
 */
export const S23_PEDAL_TORQUE_NM = 0;

export const SCENARIOS: readonly Scenario[] = [
  {
    id: 'thesis-s1-battery-70',
    title: 'Scenario 1, flat road, battery mode, 700 N ("70 kg") rider',
    thesis: '§5.2.1, figures 5.5–5.8, Table 5.1',
    routeId: 'thesis-s1-flat',
    settings: { ...DISCHARGE, rider_weight_n: 700, gear_ratio: 1.4, drive_mode: mode('battery'), pedal_torque_nm: 0 },
  },
  {
    id: 'thesis-s1-battery-80',
    title: 'Scenario 1, flat road, battery mode, 800 N ("80 kg") rider',
    thesis: '§5.2.1, figures 5.5–5.8, Table 5.1',
    routeId: 'thesis-s1-flat',
    settings: { ...DISCHARGE, rider_weight_n: 800, gear_ratio: 1.4, drive_mode: mode('battery'), pedal_torque_nm: 0 },
  },
  {
    id: 'thesis-s1-manual-g1.2',
    title: 'Scenario 1, flat road, charging by pedalling 20 N·m at gear 1.2',
    thesis: '§5.2.1 manual mode, figures 5.9–5.13, Table 5.2',
    routeId: 'thesis-s1-flat',
    settings: { ...CHARGE, rider_weight_n: 700, gear_ratio: 1.2, drive_mode: mode('manual'), pedal_torque_nm: 20 },
  },
  {
    id: 'thesis-s1-manual-g1.8',
    title: 'Scenario 1, flat road, charging by pedalling 20 N·m at gear 1.8',
    thesis: '§5.2.1 manual mode, figures 5.9–5.13, Table 5.2',
    routeId: 'thesis-s1-flat',
    settings: { ...CHARGE, rider_weight_n: 700, gear_ratio: 1.8, drive_mode: mode('manual'), pedal_torque_nm: 20 },
  },
  {
    id: 'thesis-s2-battery',
    title: 'Scenario 2 profile, battery mode (no regeneration)',
    thesis: '§5.2.2, figures 5.14–5.19, Table 5.3',
    routeId: 'thesis-s2',
    settings: { ...DISCHARGE, rider_weight_n: 700, gear_ratio: 1.4, drive_mode: mode('battery'), pedal_torque_nm: S23_PEDAL_TORQUE_NM },
  },
  {
    id: 'thesis-s2-regen',
    title: 'Scenario 2 profile, regeneration mode',
    thesis: '§5.2.2, figures 5.14–5.19, Table 5.3',
    routeId: 'thesis-s2',
    settings: { ...DISCHARGE, rider_weight_n: 700, gear_ratio: 1.4, drive_mode: mode('regen'), pedal_torque_nm: S23_PEDAL_TORQUE_NM },
  },
  {
    id: 'thesis-s3-battery',
    title: 'Scenario 3 profile, battery mode (no regeneration)',
    thesis: '§5.2.3, Appendix B.3, figures 5.20–5.26',
    routeId: 'thesis-s3',
    settings: { ...DISCHARGE, rider_weight_n: 700, gear_ratio: 1.4, drive_mode: mode('battery'), pedal_torque_nm: S23_PEDAL_TORQUE_NM },
  },
  {
    id: 'thesis-s3-regen',
    title: 'Scenario 3 profile, regeneration mode',
    thesis: '§5.2.3, Appendix B.3, figures 5.20–5.26',
    routeId: 'thesis-s3',
    settings: { ...DISCHARGE, rider_weight_n: 700, gear_ratio: 1.4, drive_mode: mode('regen'), pedal_torque_nm: S23_PEDAL_TORQUE_NM },
  },
];

export function findScenario(id: string): Scenario | undefined {
  return SCENARIOS.find((s) => s.id === id);
}
