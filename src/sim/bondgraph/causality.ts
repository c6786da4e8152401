/**
 * Causality assignment by the sequential procedure of the thesis's §3.4 (SCAP, after Karnopp):
 * sources first, then storages in integral causality, then R elements, then any bond left, each
 * choice followed by propagation through the constraint elements (0, 1, TF, MTF, GY). Storages are
 * taken in bond-number order, so in a chain of rigidly coupled inertias the first keeps integral
 * causality and the others are forced into derivative causality — for figure 4.15, I3 stays a
 * state and I7, I11 become dependent, as §4.4 says. Every step is logged in plain words so the
 * assignment can be shown as a walkthrough; conflicts and algebraic loops are collected, not thrown,
 * so a broken graph can still be displayed with its problem named.
 *
 * Cost: each bond is assigned once and queues its two ends; a junction visit is O(its degree), so
 * the whole procedure is O(Σ degree²) ≤ O(N·max degree) for N bonds — O(N) for the usual graphs of
 * low-degree junctions, and bounded by the bond limit (limits.ts) for a star.
 */
import type { Bond, BondElement, BondGraph, CausalBond } from './types.ts';

export type CausalStepKind =
  | 'source'
  | 'propagate'
  | 'storage-integral'
  | 'storage-derivative'
  | 'resistor'
  | 'arbitrary'
  | 'conflict';

export interface CausalStep {
  step: CausalStepKind;
  bond: number;
  element: string;
  explanation: string;
}

export interface CausalProblem {
  element: string;
  bonds: number[];
  explanation: string;
}

export interface Causality {
  bonds: CausalBond[];
  log: CausalStep[];
  /** Storage element ids in integral causality, in bond order: their p or q are the states. */
  integralStorages: string[];
  /** Storage element ids forced into derivative causality (dependent energy variables). */
  derivativeCausality: string[];
  /** R elements whose causality had to be chosen arbitrarily: their equations are implicit. */
  algebraicLoops: CausalProblem[];
  /** Over- or under-constrained elements: no valid causal pattern exists there. */
  conflicts: CausalProblem[];
}

const CONSTRAINT_TYPES = new Set(['0', '1', 'TF', 'MTF', 'GY']);
const STORAGE_TYPES = new Set(['I', 'C']);

function describe(e: BondElement): string {
  const kind = e.type === '0' || e.type === '1' ? `${e.type}-junction` : e.type;
  return e.label ? `${kind} ${e.id} (${e.label})` : `${kind} ${e.id}`;
}

export function assignCausality(graph: BondGraph): Causality {
  const byId = new Map(graph.elements.map((e) => [e.id, e]));
  const sortedBonds = [...graph.bonds].sort((a, b) => a.number - b.number);
  const bondsOf = new Map<string, Bond[]>(graph.elements.map((e) => [e.id, []]));
  for (const b of sortedBonds) {
    bondsOf.get(b.from)!.push(b);
    bondsOf.get(b.to)!.push(b);
  }
  const other = (b: Bond, id: string) => (b.from === id ? b.to : b.from);
  /** Bond number → element at the stroke end (the one that receives effort). */
  const stroke = new Map<number, string>();
  const log: CausalStep[] = [];
  const conflicts: CausalProblem[] = [];
  const conflictSeen = new Set<string>();
  const algebraicLoops: CausalProblem[] = [];
  const queue: string[] = [];

  function conflict(element: string, bonds: number[], explanation: string): void {
    if (conflictSeen.has(element)) return;
    conflictSeen.add(element);
    conflicts.push({ element, bonds, explanation });
    log.push({ step: 'conflict', bond: bonds[0] ?? 0, element, explanation });
  }

  /** Bond number → element whose rule set its stroke (to name the over-constrained element). */
  const setBy = new Map<number, string>();

  /** Sets bond b's stroke at `at`; false (and a conflict) if it was already set the other way. */
  function assign(b: Bond, at: string, step: CausalStepKind, by: string, why: string): boolean {
    const current = stroke.get(b.number);
    if (current !== undefined) {
      if (current === at) return true;
      const setter = byId.get(setBy.get(b.number)!)!;
      if (setter.type === '0' || setter.type === '1') {
        const word = setter.type === '0' ? 'effort' : 'flow';
        const setters = bondsOf.get(setter.id)!.filter((x) => x.number !== b.number && (stroke.get(x.number) === setter.id) === (setter.type === '0'));
        const from = setters.map((x) => `bond ${x.number} from ${other(x, setter.id)}`).join(', ');
        conflict(
          setter.id,
          [...setters.map((x) => x.number), b.number],
          `${describe(setter)} is over-constrained: its common ${word} is already set by ${from || 'another bond'}, ` +
            `and ${describe(byId.get(by)!)} wants to set it too through bond ${b.number}; a ${setter.type}-junction has one ${word}, ` +
            'so only one bond may set it',
        );
      } else {
        conflict(
          by,
          [b.number],
          `${describe(byId.get(by)!)} needs the causal stroke of bond ${b.number} at ${at}, but ${describe(setter)} already put it at ` +
            `${current}: two elements want to set the same variable`,
        );
      }
      return false;
    }
    setBy.set(b.number, by);
    stroke.set(b.number, at);
    log.push({ step, bond: b.number, element: by, explanation: why });
    for (const end of [b.from, b.to]) if (CONSTRAINT_TYPES.has(byId.get(end)!.type)) queue.push(end);
    // A storage reached by propagation whose bond comes out the non-preferred way is dependent.
    const storageId = [b.from, b.to].find((id) => STORAGE_TYPES.has(byId.get(id)!.type) && id !== by);
    if (storageId !== undefined) {
      const s = byId.get(storageId)!;
      const integral = s.type === 'I' ? at === s.id : at !== s.id;
      if (!integral) {
        log.push({
          step: 'storage-derivative',
          bond: b.number,
          element: s.id,
          explanation:
            `${describe(s)} is forced into derivative causality: its ${s.type === 'I' ? 'flow' : 'effort'} is already fixed by ` +
            `the rest of the graph, so its ${s.type === 'I' ? 'momentum' : 'displacement'} is not an independent state`,
        });
      }
    }
    return true;
  }

  function propagateAt(id: string): void {
    const el = byId.get(id)!;
    const list = bondsOf.get(id)!;
    const atMe = list.filter((b) => stroke.get(b.number) === id);
    const away = list.filter((b) => stroke.has(b.number) && stroke.get(b.number) !== id);
    const open = list.filter((b) => !stroke.has(b.number));
    if (el.type === '0' || el.type === '1') {
      // At a 0-junction one bond brings the common effort (stroke at the junction); at a 1-junction
      // one bond brings the common flow (stroke away from it).
      const setters = el.type === '0' ? atMe : away;
      const word = el.type === '0' ? 'effort' : 'flow';
      if (setters.length > 1) {
        conflict(
          id,
          setters.map((b) => b.number),
          `${describe(el)} is over-constrained: bonds ${setters.map((b) => b.number).join(' and ')} each impose the junction's ` +
            `common ${word}, from ${setters.map((b) => other(b, id)).join(' and ')}; a ${el.type}-junction has one ${word}, so only one bond may set it`,
        );
        return;
      }
      if (setters.length === 1) {
        for (const b of open) {
          const at = el.type === '0' ? other(b, id) : id;
          assign(b, at, 'propagate', id, `${describe(el)} has its ${word} set by bond ${setters[0].number}, so it passes that ${word} on to bond ${b.number}`);
        }
        return;
      }
      if (open.length === 1) {
        const b = open[0];
        const at = el.type === '0' ? id : other(b, id);
        assign(b, at, 'propagate', id, `${describe(el)}: every other bond takes the ${word} from the junction, so bond ${b.number} must set it`);
        return;
      }
      if (open.length === 0) {
        conflict(
          id,
          list.map((b) => b.number),
          `${describe(el)} is under-determined: no bond sets its common ${word} — every connected element expects to receive it`,
        );
      }
      return;
    }
    // Two-ports: a TF passes effort through (stroke at it on one side, away on the other); a GY
    // turns a flow into an effort, so both strokes sit at it or both away.
    const [a, b] = list;
    const sameSide = el.type === 'GY';
    for (const [known, unknown] of [[a, b], [b, a]] as const) {
      if (!stroke.has(known.number)) continue;
      const knownAtMe = stroke.get(known.number) === id;
      const wantAtMe = sameSide ? knownAtMe : !knownAtMe;
      const at = wantAtMe ? id : other(unknown, id);
      if (!stroke.has(unknown.number)) {
        assign(unknown, at, 'propagate', id,
          `${describe(el)} ${knownAtMe ? 'receives effort' : 'receives flow'} on bond ${known.number}, so on bond ${unknown.number} it ` +
            `${wantAtMe ? 'receives effort' : 'receives flow'}${sameSide ? ' (a gyrator turns flow into effort)' : ' (a transformer passes effort and flow through)'}`);
      } else if (stroke.get(unknown.number) !== at) {
        conflict(id, [a.number, b.number],
          `${describe(el)} has inconsistent causality on bonds ${a.number} and ${b.number}: ` +
            (sameSide ? 'a gyrator needs both strokes at it or both away' : 'a transformer needs the stroke at it on exactly one side'));
      }
      return;
    }
  }

  // A read index instead of queue.shift(), which is O(queue length) per call.
  let head = 0;
  function propagate(): void {
    while (head < queue.length) propagateAt(queue[head++]);
    queue.length = 0;
    head = 0;
  }

  const ofType = (types: string[]) => graph.elements.filter((e) => types.includes(e.type));
  const bondOf = (e: BondElement) => bondsOf.get(e.id)![0];
  const byBond = (x: BondElement, y: BondElement) => bondOf(x).number - bondOf(y).number;

  // 1. Sources have fixed causality.
  for (const s of ofType(['Se', 'MSe', 'Sf']).sort(byBond)) {
    const b = bondOf(s);
    const effort = s.type !== 'Sf';
    const at = effort ? other(b, s.id) : s.id;
    if (assign(b, at, 'source', s.id, `${describe(s)} imposes ${effort ? 'effort' : 'flow'} on bond ${b.number}`)) propagate();
  }
  // 2. Storages in preferred (integral) causality, then propagate.
  for (const s of ofType(['I', 'C']).sort(byBond)) {
    const b = bondOf(s);
    if (stroke.has(b.number)) continue;
    const at = s.type === 'I' ? s.id : other(b, s.id);
    assign(b, at, 'storage-integral', s.id,
      `${describe(s)} takes integral causality: it receives ${s.type === 'I' ? 'effort and returns the flow p/I' : 'flow and returns the effort q/C'}, ` +
        `so its ${s.type === 'I' ? 'momentum' : 'displacement'} is a state`);
    propagate();
  }
  // 3. R elements still open: their causality is arbitrary, which means an algebraic loop.
  for (const r of ofType(['R']).sort(byBond)) {
    const b = bondOf(r);
    if (stroke.has(b.number)) continue;
    const explanation =
      `${describe(r)}'s causality follows neither from the sources nor from the storages, so it is chosen arbitrarily ` +
      `(R receives flow, returns e = R·f); the equations through ${r.id} are then implicit — an algebraic loop, solved here by ` +
      'the linear solve';
    algebraicLoops.push({ element: r.id, bonds: [b.number], explanation });
    assign(b, other(b, r.id), 'resistor', r.id, explanation);
    propagate();
  }
  // 4. Bonds between constraint elements still open: arbitrary.
  for (const b of sortedBonds) {
    if (stroke.has(b.number)) continue;
    assign(b, b.to, 'arbitrary', b.to, `bond ${b.number} is still open after sources, storages and R elements; its stroke is put at ${b.to} arbitrarily`);
    propagate();
  }
  // Junctions whose last bond was set from elsewhere have not been re-checked yet.
  for (const e of graph.elements) if (CONSTRAINT_TYPES.has(e.type)) propagateAt(e.id);

  const storages = ofType(['I', 'C']).sort(byBond);
  const isIntegral = (s: BondElement) => {
    const at = stroke.get(bondOf(s).number);
    return s.type === 'I' ? at === s.id : at !== s.id;
  };
  return {
    bonds: sortedBonds.map((b) => ({ ...b, strokeAt: stroke.get(b.number)! })),
    log,
    integralStorages: storages.filter(isIntegral).map((s) => s.id),
    derivativeCausality: storages.filter((s) => !isIntegral(s)).map((s) => s.id),
    algebraicLoops,
    conflicts,
  };
}
