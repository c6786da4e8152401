/**
 * Plant runs as source signals: a thesis scenario run in the C plant (through the wasm core the
 * caller loaded), sampled at fixed times, gives the columns a "plant" source reads; and the
 * sources and initial state that make figure 4.15 or 4.16 the plant's own run: e1, e4, e8, e12 are
 * the plant's pedal torque, −Tfr, −Fh and −Tff bond efforts (native/plant.c), and q16 starts at
 * the scenario's start voltage times Cb (docs/model.md).
 */
import { OUTPUTS } from '../../plantLayout.generated.ts';
import { Plant, settingInfo, type OutputName, type Settings } from '../../plant.ts';
import type { EbikeCore } from '../../wasm/ebikeCore.ts';
import type { BondGraph, SourceSignal } from '../types.ts';
import type { PlantColumns } from './signals.ts';

/** The plant's outputs `names` at t = 0, dt, 2·dt, … up to t_end (or until the plant stops). */
export function plantColumns(core: EbikeCore, settings: Settings, grade: { distance_m: number[]; angle_rad: number[] }, t_end_s: number, dt_s: number, names: readonly string[]): PlantColumns & { t_s: number[]; columns: Record<string, number[]> } {
  for (const n of names) if (!(OUTPUTS as readonly string[]).includes(n)) throw new Error(`the plant has no output "${n}"`);
  const plant = new Plant(core, settings);
  try {
    plant.setGradeTable(grade.distance_m, grade.angle_rad);
    plant.reset();
    const t_s: number[] = [];
    const columns: Record<string, number[]> = Object.fromEntries(names.map((n) => [n, []]));
    const sample = (t: number) => {
      t_s.push(t);
      for (const n of names) columns[n].push(plant.read(n as OutputName));
    };
    sample(0);
    const steps = Math.ceil(t_end_s / dt_s - 1e-9);
    for (let k = 1; k <= steps; k++) {
      const t = Math.min(k * dt_s, t_end_s);
      plant.advanceAdaptive(t);
      if (plant.status !== 'running') break;
      sample(t);
    }
    return { t_s, columns };
  } finally {
    plant.destroy();
  }
}

/** True for the plant's graphs: Se1, Se4, Se8, Se12 as the inputs and C:Cb on bond 16. */
export function isPlantGraph(graph: Pick<BondGraph, 'elements'>): boolean {
  const ids = new Map(graph.elements.map((e) => [e.id, e.type]));
  return ['Se1', 'Se4', 'Se8', 'Se12'].every((id) => ids.get(id) === 'Se') && ids.get('C16') === 'C';
}

/** The plant outputs the plant graph's sources read. */
export const PLANT_SOURCE_OUTPUTS = ['e1', 'e4', 'e8', 'e12'] as const;

/** Sources that replay a plant run's bond efforts, and the initial charge for its start voltage. */
export function plantReplay(graph: BondGraph, startVoltage_v: number): { sources: Record<string, SourceSignal>; initial: Record<string, number> } {
  const cb = graph.elements.find((e) => e.id === 'C16')!.parameters.capacitance;
  return {
    sources: Object.fromEntries(PLANT_SOURCE_OUTPUTS.map((o) => [`Se${o.slice(1)}`, { kind: 'plant', output: o } as SourceSignal])),
    initial: { q16: startVoltage_v * cb },
  };
}

/**
 * The plant's source efforts on the thesis's level battery ride (thesis-s1-battery-70: no
 * pedalling, level road, moving forward, native/thesis.c): e1 = 0, e4 = −Tfr, e8 = −M·crr,
 * e12 = −Tff, with M the graph's I7 (the weight in N the thesis uses as the mass) and Tfr, Tff, crr
 * the plant's defaults (native/plant.h). While the bike moves forward these are exactly the
 * plant's e_k, so a graph run with them is the plant's own run of that scenario.
 */
export function levelRideEfforts(graph: Pick<BondGraph, 'elements'>): Record<(typeof PLANT_SOURCE_OUTPUTS)[number], { value: number; unit: string; what: string }> {
  const M = graph.elements.find((e) => e.id === 'I7')?.parameters.inertance ?? 40.257 * 9.81 + settingInfo('rider_weight_n').default;
  return {
    e1: { value: 0, unit: 'N·m', what: 'no pedalling' },
    e4: { value: -settingInfo('tfr_nm').default, unit: 'N·m', what: '−Tfr' },
    e8: { value: -M * settingInfo('rolling_coeff').default, unit: 'N', what: '−M·crr, level road' },
    e12: { value: -settingInfo('tff_nm').default, unit: 'N·m', what: '−Tff' },
  };
}

/**
 * Before a ride is recorded, a source that replays a plant output holds a constant instead: the
 * level-ride effort above for e1, e4, e8, e12 (times the source's scale), 0 for any other output.
 * Returns the sources with those constants and one line saying what each is held at, or no note
 * when no source reads the plant.
 */
export function withoutRide(graph: Pick<BondGraph, 'elements'>, sources: Record<string, SourceSignal>): { sources: Record<string, SourceSignal>; note?: string } {
  const efforts = levelRideEfforts(graph);
  const out: Record<string, SourceSignal> = {};
  const held: string[] = [];
  for (const [id, s] of Object.entries(sources)) {
    if (s.kind !== 'plant') {
      out[id] = s;
      continue;
    }
    const known = efforts[s.output as keyof typeof efforts] as (typeof efforts)['e1'] | undefined;
    const value = (known?.value ?? 0) * (s.scale ?? 1);
    out[id] = { kind: 'constant', value };
    const shown = Number(value.toPrecision(4)).toString().replace(/^-/, '−');
    held.push(known ? `${id} at ${shown} ${known.unit} (${known.what})` : `${id} at 0 (the plant's ${s.output} has no default)`);
  }
  if (!held.length) return { sources: out };
  const level = Object.values(sources).some((s) => s.kind === 'plant' && s.output in efforts);
  return {
    sources: out,
    note: `No ride recorded yet: ${held.join(', ')}${level ? ', as on the thesis\'s level battery ride (scenario 1)' : ''}; play a ride on the dashboard to drive ${held.length > 1 ? 'them' : 'it'} from the plant.`,
  };
}
