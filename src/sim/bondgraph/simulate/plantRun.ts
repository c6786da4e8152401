/**
 * Plant runs as source signals: a thesis scenario run in the C plant (through the wasm core the
 * caller loaded), sampled at fixed times, gives the columns a "plant" source reads; and the
 * sources and initial state that make figure 4.15 or 4.16 the plant's own run: e1, e4, e8, e12 are
 * the plant's pedal torque, −Tfr, −Fh and −Tff bond efforts (native/plant.c), and q16 starts at
 * the scenario's start voltage times Cb (docs/model.md).
 */
import { OUTPUTS } from '../../plantLayout.generated.ts';
import { Plant, type OutputName, type Settings } from '../../plant.ts';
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
