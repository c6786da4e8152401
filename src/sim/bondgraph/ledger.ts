/**
 * The plant's energy ledger (native/plant.c, docs/model.md "Energy ledger") as two stacked bars,
 * and which ledger entry each element of the plant's graph corresponds to. The plant books
 *
 *     out − in + pedal = Re + rear friction + front-hub friction + rolling + ΔPE + ΔKE
 *
 * so with every entry moved to the side where it is positive,
 *
 *     sources: battery out, pedal work, potential released (−ΔPE > 0), kinetic released (−ΔKE > 0)
 *     sinks:   Re, frictions, rolling, climbing (ΔPE > 0), speeding up (ΔKE > 0), regenerated (in)
 *
 * and the two bars are equally high up to the plant's energy_balance_rel_error.
 */
import { outputId, type OutputName } from '../plant.ts';

export type LedgerOutput = Extract<
  OutputName,
  | 'battery_out_j'
  | 'battery_in_j'
  | 'pedal_work_j'
  | 're_loss_j'
  | 'friction_rear_j'
  | 'friction_front_hub_j'
  | 'rolling_loss_j'
  | 'potential_change_j'
  | 'kinetic_change_j'
>;

export interface LedgerPart {
  key: string;
  label: string;
  value_j: number;
}

export interface LedgerBars {
  sources: LedgerPart[];
  sinks: LedgerPart[];
  sources_j: number;
  sinks_j: number;
}

/** Parts in a fixed order (the chart's legend stays put while values change). */
export function ledgerBars(outputs: ArrayLike<number>): LedgerBars {
  const v = (k: LedgerOutput) => outputs[outputId(k)];
  const dPE = v('potential_change_j');
  const dKE = v('kinetic_change_j');
  const sources: LedgerPart[] = [
    { key: 'battery_out_j', label: 'battery out', value_j: v('battery_out_j') },
    { key: 'pedal_work_j', label: 'pedal work', value_j: v('pedal_work_j') },
    { key: 'potential_released_j', label: 'descending (potential released)', value_j: Math.max(0, -dPE) },
    { key: 'kinetic_released_j', label: 'slowing down (kinetic released)', value_j: Math.max(0, -dKE) },
  ];
  const sinks: LedgerPart[] = [
    { key: 're_loss_j', label: 'Re loss (motor and wiring)', value_j: v('re_loss_j') },
    { key: 'friction_rear_j', label: 'rear-wheel friction', value_j: v('friction_rear_j') },
    { key: 'friction_front_hub_j', label: 'front-hub friction', value_j: v('friction_front_hub_j') },
    { key: 'rolling_loss_j', label: 'rolling', value_j: v('rolling_loss_j') },
    { key: 'potential_gained_j', label: 'climbing (potential gained)', value_j: Math.max(0, dPE) },
    { key: 'kinetic_gained_j', label: 'speeding up (kinetic gained)', value_j: Math.max(0, dKE) },
    { key: 'battery_in_j', label: 'regenerated into the battery', value_j: v('battery_in_j') },
  ];
  const total = (parts: LedgerPart[]) => parts.reduce((s, p) => s + p.value_j, 0);
  return { sources, sinks, sources_j: total(sources), sinks_j: total(sinks) };
}

export interface ElementLedger {
  entries: OutputName[];
  /** What the element's share is, in words. */
  meaning: string;
}

/**
 * Ledger entries by the plant's bond number of a one-port (figure 4.15's numbering). Two-ports and
 * junctions conserve power and have none. The three inertias move rigidly together (I7 and I11 are
 * in derivative causality), so the plant keeps one kinetic entry for them: ½·Jr·bt·(ω² − ω0²).
 */
export const LEDGER_BY_PLANT_BOND: Readonly<Record<number, ElementLedger>> = {
  1: { entries: ['pedal_work_j'], meaning: "the rider's pedal work, ∫e1·f1 dt (a source)" },
  3: { entries: ['kinetic_change_j'], meaning: 'kinetic energy, shared by the rigidly coupled I3, I7 and I11 (one entry in the plant)' },
  4: { entries: ['friction_rear_j'], meaning: 'rear-wheel friction loss, ∫Tfr·ω dt' },
  7: { entries: ['kinetic_change_j'], meaning: 'kinetic energy, shared by the rigidly coupled I3, I7 and I11 (one entry in the plant)' },
  8: { entries: ['rolling_loss_j', 'potential_change_j'], meaning: 'rolling loss (the cos θ part of Fh) and the change in potential energy (the sin θ part)' },
  11: { entries: ['kinetic_change_j'], meaning: 'kinetic energy, shared by the rigidly coupled I3, I7 and I11 (one entry in the plant)' },
  12: { entries: ['friction_front_hub_j'], meaning: 'front-hub friction loss, ∫Tff·ω dt' },
  15: { entries: ['re_loss_j'], meaning: 'the Re loss, ∫Re·i² dt (motor and wiring)' },
  16: { entries: ['battery_out_j', 'battery_in_j'], meaning: 'battery energy out while motoring and in while regenerating (∫V·i dt split by the sign of i)' },
};

export function ledgerValue(outputs: ArrayLike<number>, key: OutputName): number {
  return outputs[outputId(key)];
}
