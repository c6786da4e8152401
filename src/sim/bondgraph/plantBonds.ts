/**
 * Which graph the running plant is, and how a graph's bonds map onto the plant's bond outputs
 * e1…e16, f1…f16 (native/plant.c, docs/model.md). The plant is figure 4.15 with the bond
 * directions of public/bondgraphs/fig4-15.json. A graph is live when it is that graph up to the
 * direction of some half-arrows: the same elements (ids and types) and the same bond numbers
 * joining the same pairs. Bond k then shows the plant's e_k, f_k. Where a half-arrow is reversed
 * (figure 4.16 draws the electrical side the other way), power e·f changes sign, and which of e
 * and f does is decided by the equations, not guessed: both graphs are derived with the plant
 * graph's parameters and every bond variable is compared, as a function of the states and inputs,
 * with the plant graph's; each must be ±1 times it. Any other graph is not the running plant.
 */
import { OUTPUTS } from '../plantLayout.generated.ts';
import { outputId, type OutputName } from '../plant.ts';
import { assignCausality } from './causality.ts';
import { deriveStateSpace, type StateSpace } from './derive.ts';
import type { ElementLedger } from './ledger.ts';
import type { BondGraph } from './types.ts';

/** Bond numbers k whose effort e_k and flow f_k the plant outputs. */
export const PLANT_BONDS: readonly number[] = OUTPUTS.flatMap((o) => {
  const m = /^e(\d+)$/.exec(o);
  return m && (OUTPUTS as readonly string[]).includes(`f${m[1]}`) ? [Number(m[1])] : [];
});

export type Domain = 'rotation' | 'translation' | 'electrical';

/** The energy domain of each plant bond (docs/model.md's bond table): pedal and rear wheel, bike, front wheel, circuit. */
export const PLANT_BOND_DOMAIN: Readonly<Record<number, Domain>> = Object.fromEntries(
  PLANT_BONDS.map((k) => [k, k <= 5 ? 'rotation' : k <= 9 ? 'translation' : k <= 13 ? 'rotation' : 'electrical']),
);

export const DOMAIN_UNITS: Readonly<Record<Domain, { effort: string; flow: string }>> = {
  rotation: { effort: 'N·m', flow: 'rad/s' },
  translation: { effort: 'N', flow: 'm/s' },
  electrical: { effort: 'V', flow: 'A' },
};

export interface BondSign {
  effort: 1 | -1;
  flow: 1 | -1;
}

/** Efforts and flows by bond number from a plant output vector, in the reference graph's convention. */
export type BondSource = (outputs: ArrayLike<number>) => Map<number, { effort: number; flow: number }>;

export type LiveMapping =
  | {
      live: true;
      signs: Map<number, BondSign>;
      reversed: number[];
      /** Where the values come from; without it, the thesis plant's outputs e_k, f_k. */
      source?: BondSource;
      /** The energy domain of bond k, for units; without it, PLANT_BOND_DOMAIN. */
      domainOf?: (k: number) => Domain | undefined;
      /** Ledger entry by bond number; without it, the thesis plant's (ledger.ts). */
      ledger?: Readonly<Record<number, ElementLedger>>;
    }
  | { live: false; reason: string };

/** The domain of bond k under a mapping (undefined when not live or not known). */
export function mappingDomain(m: LiveMapping | undefined, k: number): Domain | undefined {
  if (!m?.live) return undefined;
  return m.domainOf ? m.domainOf(k) : PLANT_BOND_DOMAIN[k];
}

const pair = (a: string, b: string) => [a, b].sort().join(' – ');

/** Differences in elements and bond ends; undefined when the graph is the plant's up to directions. */
function structuralDifference(graph: BondGraph, plant: BondGraph, known: readonly number[]): string | undefined {
  const plantTypes = new Map(plant.elements.map((e) => [e.id, e.type]));
  const ids = new Set(graph.elements.map((e) => e.id));
  for (const e of graph.elements) {
    const t = plantTypes.get(e.id);
    if (t === undefined) return `element ${e.id} is not in the plant's graph`;
    if (t !== e.type) return `element ${e.id} is a ${e.type}; the plant's ${e.id} is a ${t}`;
  }
  const missing = plant.elements.find((e) => !ids.has(e.id));
  if (missing) return `the plant's element ${missing.id} is missing`;
  const plantBonds = new Map(plant.bonds.map((b) => [b.number, b]));
  for (const b of graph.bonds) {
    const p = plantBonds.get(b.number);
    if (!p) return `bond ${b.number} is not one of the plant's bonds`;
    if (pair(b.from, b.to) !== pair(p.from, p.to)) return `bond ${b.number} joins ${pair(b.from, b.to)}; the plant's joins ${pair(p.from, p.to)}`;
  }
  const numbers = new Set(graph.bonds.map((b) => b.number));
  const lost = plant.bonds.find((b) => !numbers.has(b.number));
  if (lost) return `the plant's bond ${lost.number} is missing`;
  const unknown = graph.bonds.find((b) => !known.includes(b.number));
  if (unknown) return `the plant outputs no e${unknown.number}, f${unknown.number}`;
  return undefined;
}

function deriveAllVariables(graph: BondGraph, plant: BondGraph): StateSpace {
  const parameters = new Map(plant.elements.map((e) => [e.id, e.parameters]));
  const g: BondGraph = {
    ...graph,
    elements: graph.elements.map((e) => ({ ...e, parameters: { ...parameters.get(e.id)! } })),
    outputs: [...graph.bonds].sort((a, b) => a.number - b.number).flatMap((b) => [`e${b.number}`, `f${b.number}`]),
  };
  return deriveStateSpace(g, assignCausality(g));
}

/** +1 or −1 when a = ±b (both as linear functions of x and u), undefined otherwise. */
function rowSign(a: number[], b: number[]): 1 | -1 | undefined {
  const scale = Math.max(0, ...a.map(Math.abs), ...b.map(Math.abs));
  if (scale === 0) return 1;
  const tol = 1e-9 * scale;
  if (a.every((v, i) => Math.abs(v - b[i]) <= tol)) return 1;
  if (a.every((v, i) => Math.abs(v + b[i]) <= tol)) return -1;
  return undefined;
}

/**
 * `known`: the bond numbers the plant has values for (the thesis plant's e_k, f_k by default;
 * a road graph passes its own bonds).
 */
export function mapToPlant(graph: BondGraph, plant: BondGraph, known: readonly number[] = PLANT_BONDS): LiveMapping {
  const diff = structuralDifference(graph, plant, known);
  if (diff) return { live: false, reason: diff };
  const plantDir = new Map(plant.bonds.map((b) => [b.number, b.from]));
  const reversed = graph.bonds.filter((b) => plantDir.get(b.number) !== b.from).map((b) => b.number).sort((a, b) => a - b);
  const signs = new Map<number, BondSign>(graph.bonds.map((b) => [b.number, { effort: 1, flow: 1 }]));
  if (reversed.length === 0) return { live: true, signs, reversed };
  let mine: StateSpace, ref: StateSpace;
  try {
    mine = deriveAllVariables(graph, plant);
    ref = deriveAllVariables(plant, plant);
  } catch (e) {
    return { live: false, reason: `its equations cannot be compared with the plant's: ${(e as Error).message}` };
  }
  if (mine.states.join() !== ref.states.join() || mine.inputs.join() !== ref.inputs.join()) {
    return { live: false, reason: `its states (${mine.states.join(', ')}) or inputs differ from the plant's (${ref.states.join(', ')})` };
  }
  const refRow = new Map(ref.outputs.map((o, i) => [o, [...ref.C[i], ...ref.D[i]]]));
  for (const [i, o] of mine.outputs.entries()) {
    const s = rowSign([...mine.C[i], ...mine.D[i]], refRow.get(o)!);
    if (s === undefined) return { live: false, reason: `its ${o} is not ± the plant's ${o}` };
    const k = Number(o.slice(1));
    const entry = signs.get(k)!;
    if (o[0] === 'e') entry.effort = s;
    else entry.flow = s;
  }
  return { live: true, signs, reversed };
}

/** Powers below this are drawn and reported as zero (sign 0): numerical dust, not a direction. */
export const POWER_ZERO_W = 1e-6;

export interface BondLive {
  bond: number;
  effort: number;
  flow: number;
  /** e·f in the graph's own convention: positive along its half-arrow. */
  power_w: number;
  sign: -1 | 0 | 1;
}

/** The graph's bond variables from a plant output vector (OUTPUTS order). */
export function bondValues(outputs: ArrayLike<number>, signs: Map<number, BondSign>, source?: BondSource): BondLive[] {
  const from = source?.(outputs);
  return [...signs.entries()]
    .sort(([a], [b]) => a - b)
    .map(([bond, s]) => {
      const ef = from?.get(bond);
      const effort = s.effort * (from ? (ef?.effort ?? 0) : outputs[outputId(`e${bond}` as OutputName)]);
      const flow = s.flow * (from ? (ef?.flow ?? 0) : outputs[outputId(`f${bond}` as OutputName)]);
      const power_w = effort * flow;
      const sign = Math.abs(power_w) < POWER_ZERO_W ? 0 : power_w > 0 ? 1 : -1;
      return { bond, effort, flow, power_w, sign };
    });
}

/** The live values of a mapping's bonds (empty when not live). */
export function liveBondValues(m: LiveMapping | undefined, outputs: ArrayLike<number>, only?: (k: number) => boolean): BondLive[] {
  if (!m?.live) return [];
  const signs = only ? new Map([...m.signs].filter(([k]) => only(k))) : m.signs;
  return bondValues(outputs, signs, m.source);
}
