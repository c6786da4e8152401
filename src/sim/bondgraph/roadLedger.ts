/**
 * The road model's energy ledger as two stacked bars, and the road graph's element ↔ ledger
 * table. The road model books (docs/model.md, "The road model")
 *
 *     battery out − battery in + rider work + walking work
 *       = drag + rolling + brakes + bearings + drivetrain + motor copper + motor iron + controller
 *         + rectifier + converter + battery internal + ΔPE + ΔKE
 *
 * battery out and in are the cells' energy at the open-circuit voltage, so the losses in R0 and
 * the RC pair are a sink of their own. Each entry goes to the side where it is positive; the bars
 * are equally high to the plant's energy_balance_rel_error once the energy the RC pair's capacitor
 * holds, ½·C1·v_rc² (the plant's battery_internal_loss_j is the pair's dissipation only, and v_rc
 * is 0 at reset), is a sink too; that part needs the ride's settings for C1. Regenerated energy (what the passive
 * chain or the controller's regeneration delivered to the battery) is part of battery in; it is
 * shown beside the balance, not in it, so nothing is counted twice.
 */
import type { OutputName } from '../plant.ts';
import { outputId } from '../plant.ts';
import type { ElementLedger, LedgerBars, LedgerPart } from './ledger.ts';
import { packR1_ohm, type RoadSettings } from './roadGraph.ts';

const SINKS: readonly [OutputName | OutputName[], string, string][] = [
  ['drag_loss_j', 'drag_loss_j', 'air drag'],
  ['rolling_loss_j', 'rolling_loss_j', 'rolling'],
  ['brake_loss_j', 'brake_loss_j', 'friction brakes'],
  [['friction_rear_j', 'friction_front_hub_j'], 'bearing_loss_j', 'hub bearings'],
  ['drivetrain_loss_j', 'drivetrain_loss_j', 'drivetrain'],
  ['motor_copper_loss_j', 'motor_copper_loss_j', 'motor copper (winding R·I²)'],
  ['motor_iron_loss_j', 'motor_iron_loss_j', 'motor iron and no-load loss'],
  ['controller_loss_j', 'controller_loss_j', 'controller'],
  ['rectifier_loss_j', 'rectifier_loss_j', 'rectifier'],
  ['converter_loss_j', 'converter_loss_j', 'boost converter'],
  ['battery_internal_loss_j', 'battery_internal_loss_j', 'battery internal (R0, RC pair)'],
];

export interface RoadLedgerBars extends LedgerBars {
  /** Regenerated into the battery: a part of battery in, outside the balance. */
  regenerated_j: number;
}

/** Energy in the RC pair's capacitor, ½·C1·v_rc², J (0 without the pair). */
export function rcStored_j(outputs: ArrayLike<number>, s: RoadSettings): number {
  const r1 = packR1_ohm(s);
  const vrc = outputs[outputId('battery_rc_v')];
  return r1 > 0 ? (0.5 * (s.battery_rc_tau_s / r1) * vrc * vrc) : 0;
}

export function roadLedgerBars(outputs: ArrayLike<number>, settings?: RoadSettings): RoadLedgerBars {
  const v = (k: OutputName) => outputs[outputId(k)];
  const dPE = v('potential_change_j');
  const dKE = v('kinetic_change_j');
  const sources: LedgerPart[] = [
    { key: 'battery_out_j', label: 'battery out', value_j: v('battery_out_j') },
    { key: 'pedal_work_j', label: 'rider work (pedals)', value_j: v('pedal_work_j') },
    { key: 'walking_work_j', label: 'walking (pushing the bike)', value_j: v('walking_work_j') },
    { key: 'potential_released_j', label: 'descending (potential released)', value_j: Math.max(0, -dPE) },
    { key: 'kinetic_released_j', label: 'slowing down (kinetic released)', value_j: Math.max(0, -dKE) },
  ];
  const sinks: LedgerPart[] = [
    ...SINKS.map(([k, key, label]) => ({ key, label, value_j: Array.isArray(k) ? k.reduce((s, x) => s + v(x), 0) : v(k) })),
    ...(settings ? [{ key: 'battery_rc_stored_j', label: 'battery RC pair (energy held)', value_j: rcStored_j(outputs, settings) }] : []),
    { key: 'potential_gained_j', label: 'climbing (potential gained)', value_j: Math.max(0, dPE) },
    { key: 'kinetic_gained_j', label: 'speeding up (kinetic gained)', value_j: Math.max(0, dKE) },
    { key: 'battery_in_j', label: 'charged into the battery', value_j: v('battery_in_j') },
  ];
  const total = (parts: LedgerPart[]) => parts.reduce((s, p) => s + p.value_j, 0);
  return { sources, sinks, sources_j: total(sources), sinks_j: total(sinks), regenerated_j: v('regen_energy_j') };
}

const KINETIC: ElementLedger = {
  entries: ['kinetic_change_j'],
  meaning: 'kinetic energy of the bike and its wheels, one entry for the rigidly coupled I_m and I_w',
};
const INTERNAL: ElementLedger = { entries: ['battery_internal_loss_j'], meaning: 'the battery\'s internal loss, R(soc)·I² and V_rc²/R1 together' };

/** Ledger entries by road-graph bond number (roadGraph.ts); two-ports and junctions conserve power. */
export const LEDGER_BY_ROAD_BOND: Readonly<Record<number, ElementLedger>> = {
  1: { entries: ['battery_out_j', 'battery_in_j'], meaning: 'the cells\' energy at the open-circuit voltage, out while discharging and in while charging' },
  2: INTERNAL,
  4: INTERNAL,
  7: { entries: ['controller_loss_j'], meaning: 'the controller\'s loss, (1 − η) of the power through it' },
  12: { entries: ['rectifier_loss_j'], meaning: 'the bridge rectifier\'s diode loss' },
  13: { entries: ['converter_loss_j'], meaning: 'the boost converter\'s loss, (1 − η) of its input' },
  15: { entries: ['regen_energy_j'], meaning: 'the energy the passive chain delivered to the battery (regenerated)' },
  16: { entries: ['motor_copper_loss_j'], meaning: 'the winding\'s copper loss, ∫R(T)·I² dt' },
  19: { entries: ['motor_iron_loss_j'], meaning: 'the motor\'s no-load loss, ∫(T0 + Kv·ω)·ω dt' },
  21: { entries: ['pedal_work_j'], meaning: 'the rider\'s work at the cranks (a source)' },
  22: { entries: ['drivetrain_loss_j'], meaning: 'the drivetrain\'s loss, (1 − η) of the rider\'s power' },
  25: KINETIC,
  26: { entries: ['friction_rear_j', 'friction_front_hub_j'], meaning: 'the hub bearings\' friction, rear and front' },
  29: KINETIC,
  30: { entries: ['drag_loss_j'], meaning: 'work against air drag, ∫F_drag·v dt' },
  31: { entries: ['drag_loss_j'], meaning: 'work against air drag, ∫F_drag·v dt (the wind supplies the rest of F_drag·v_air)' },
  33: { entries: ['rolling_loss_j'], meaning: 'rolling loss, ∫Crr·m·g·cos θ·v dt' },
  34: { entries: ['potential_change_j'], meaning: 'the change in potential energy, m·g·Δh' },
  35: { entries: ['brake_loss_j'], meaning: 'heat in the friction brakes, ∫F_brake·v dt' },
  36: { entries: ['walking_work_j'], meaning: 'the rider\'s work pushing the bike while walking (a source)' },
};
