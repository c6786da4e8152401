/**
 * The engine's verdict on each kind of answer, and the hint for it. Nothing here knows the right
 * answers by heart: causality is compared with assignCausality (SCAP, §3.4), the states with the
 * derivation's, an equation is evaluated against the derived row of ẋ = A·x + B·u at random
 * parameter, state and input points (the graph re-derived with those parameters), and a time
 * constant against the eigenvalues of A (eigen.ts), within the tolerance the exercise states.
 *
 * Equations are read by the project's rules expression language (src/sim/rules: a parser to a
 * syntax tree and a bounded tree walk; no eval, no Function). "·", "×" and "−" are accepted for
 * "*" and "-", one character for one, so the parser's column numbers still point into the text typed.
 *
 * An equation is accepted when it agrees at every one of EQUATION_POINTS points to a relative
 * EQUATION_REL_TOL of the sum of the magnitudes of the terms: two different rational expressions
 * in the parameters agree at random points with probability zero, and round-off in the derivation
 * is ~1e-15. Parameters are drawn in [0.5, 2]× their values (positive, as the laws need), states and
 * inputs in [−1, 1].
 */
import type { Causality, CausalStep } from '../causality.ts';
import { deriveStateSpace, type StateSpace } from '../derive.ts';
import { modes } from '../eigen.ts';
import type { BondGraph } from '../types.ts';
import { walkthroughSteps } from '../walkthrough.ts';
import { evaluateExpression, parseExpression, RuleError, type Expression } from '../../rules/index.ts';
import { mulberry32 as random } from '../../seededRandom.ts';
import { asciiLetter, type ExerciseNames } from './names.ts';

export interface CheckResult {
  correct: boolean;
  /** What was right or wrong, in words, with the numbers that show it. */
  feedback: string;
}

export interface Hint {
  text: string;
  /** The SCAP log entries the hint was drawn from (empty for a hint from the eigenvalues only). */
  from: CausalStep[];
}

export const EQUATION_POINTS = 6;
export const EQUATION_REL_TOL = 1e-9;

const STEP_WORDS: Record<CausalStep['step'], string> = {
  source: 'a source',
  propagate: 'propagation through a junction or two-port',
  'storage-integral': 'a storage taking integral causality',
  'storage-derivative': 'a storage forced into derivative causality',
  resistor: 'an R element chosen arbitrarily (an algebraic loop)',
  arbitrary: 'an arbitrary choice',
  conflict: 'a causal conflict',
};

const fmt = (x: number) => (x === 0 ? '0' : Math.abs(x) >= 1e-3 && Math.abs(x) < 1e5 ? String(Number(x.toPrecision(6))) : x.toExponential(4)).replace(/^-/, '−');

// ---- causality --------------------------------------------------------------------------------

export function checkCausality(c: Causality, bond: number, strokeAt: string): CheckResult {
  const b = c.bonds.find((x) => x.number === bond);
  if (!b) return { correct: false, feedback: `There is no bond ${bond} in this graph.` };
  if (strokeAt !== b.from && strokeAt !== b.to) return { correct: false, feedback: `Bond ${bond} joins ${b.from} and ${b.to}; the stroke goes at one of them, not at ${strokeAt}.` };
  if (strokeAt === b.strokeAt) {
    return { correct: true, feedback: `Right: the causal stroke of bond ${bond} is at ${strokeAt}, so ${strokeAt} receives the effort and ${strokeAt === b.from ? b.to : b.from} the flow.` };
  }
  return { correct: false, feedback: `Not this way: with the stroke at ${strokeAt}, ${strokeAt} would receive the effort of bond ${bond}; the procedure gives it the flow. Try the hint.` };
}

/** Which SCAP step fixed the bond's stroke, and why (the log's own words). */
export function causalityHint(c: Causality, bond: number): Hint {
  const steps = walkthroughSteps(c);
  const k = steps.findIndex((s) => s.bond === bond);
  if (k < 0) return { text: `No step of the procedure assigned bond ${bond}.`, from: [] };
  const [first, ...rest] = steps[k].entries;
  const text =
    `Step ${k + 1} of ${steps.length} of the procedure fixes bond ${bond}, by ${STEP_WORDS[first.step]} (${first.element}): ${first.explanation}.` +
    rest.map((e) => ` Then ${e.explanation}.`).join('');
  return { text, from: steps[k].entries };
}

// ---- states -----------------------------------------------------------------------------------

/** "p2, p6" or "I2 I6": state names or the storages' element ids, separated by commas or spaces. */
export function checkStates(graph: BondGraph, c: Causality, ss: StateSpace, answer: string): CheckResult {
  const words = answer.split(/[\s,;]+/).filter(Boolean);
  if (!words.length) return { correct: false, feedback: 'Name the states, e.g. "p2, q5" (p for an I element’s momentum, q for a C element’s displacement, then its bond number).' };
  const byElement = new Map(ss.stateElements.map((e, i) => [e, ss.states[i]]));
  const given = new Set<string>();
  const wrong: string[] = [];
  const twice = new Set<string>();
  for (const w of words) {
    const s = byElement.get(w) ?? w;
    if (!ss.states.includes(s)) wrong.push(w);
    else if (given.has(s)) twice.add(s);
    else given.add(s);
  }
  if (!wrong.length && !twice.size && given.size === ss.states.length) return { correct: true, feedback: `Right: the states are ${ss.states.join(', ')}, one for each storage in integral causality.` };
  const why = wrong.map((w) => {
    const storage = graph.elements.find((e) => (e.type === 'I' || e.type === 'C') && (e.id === w || storageState(graph, e.id) === w));
    if (storage && c.derivativeCausality.includes(storage.id)) return `${w} is not a state: ${storage.id} is in derivative causality`;
    if (storage) return `${w} is not a state`;
    return `${w} is not the momentum or displacement of a storage in this graph`;
  });
  const missing = ss.states.length - given.size;
  // A state named twice would be a second row of A for the same storage: the count of states is the point.
  const repeated = [...twice].map((st) => `${st} is named twice (one state for each storage)`);
  const parts = [...why, ...repeated, ...(missing > 0 ? [`${missing} state${missing > 1 ? 's are' : ' is'} missing`] : [])];
  return { correct: false, feedback: `Not yet: ${parts.join('; ')}.` };
}

function storageState(graph: BondGraph, id: string): string | undefined {
  const el = graph.elements.find((e) => e.id === id);
  const bond = graph.bonds.filter((b) => b.from === id || b.to === id).map((b) => b.number)[0];
  return el && bond !== undefined ? `${el.type === 'I' ? 'p' : 'q'}${bond}` : undefined;
}

/** Every storage's causality, as the log put it. */
export function statesHint(graph: BondGraph, c: Causality): Hint {
  const storages = graph.elements.filter((e) => e.type === 'I' || e.type === 'C').map((e) => e.id);
  const from = c.log.filter((s) => (s.step === 'storage-integral' || s.step === 'storage-derivative') && storages.includes(s.element));
  const text =
    `A storage in integral causality contributes its energy variable (p of an I, q of a C) as a state; one in derivative causality does not. ` +
    from.map((s) => `${s.explanation}.`).join(' ');
  return { text, from };
}

// ---- equations --------------------------------------------------------------------------------

/** The typographic signs a student may type, one character each. */
export const normaliseTyped = (s: string) => s.replace(/[·×]/g, '*').replace(/[−–]/g, '-');

/**
 * What the parser reads from a typed equation: the typographic signs as ASCII, a Greek letter as
 * the name the exercise lists for it (α, as the equations view typesets it, is `alpha`), and a
 * leading "dp6/dt =" dropped; with, for each character read, the column it was typed at, so a
 * parse error still points into the text the student sees.
 */
function forParser(source: string): { text: string; typedColumn: (column: number) => number } {
  let text = '';
  const from: number[] = [];
  [...normaliseTyped(source)].forEach((c, i, all) => {
    const offset = all.slice(0, i).join('').length;
    const a = asciiLetter(c);
    text += a;
    for (let k = 0; k < a.length; k++) from.push(offset);
  });
  const lead = /^\s*d\w+\s*\/\s*dt\s*=/.exec(text)?.[0].length ?? 0;
  const kept = from.slice(lead);
  return { text: text.slice(lead), typedColumn: (column) => (column >= 1 && column <= kept.length ? kept[column - 1] + 1 : source.length + 1) };
}

/** The graph with its parameters replaced, named as the exercise names them. */
function withParameters(graph: BondGraph, names: ExerciseNames, values: Map<string, number>): BondGraph {
  const byElement = new Map(names.parameters.map((p) => [p.element, p]));
  return {
    ...graph,
    elements: graph.elements.map((e) => {
      const p = byElement.get(e.id);
      return p ? { ...e, parameters: { ...e.parameters, [p.parameter]: values.get(p.name)! } } : e;
    }),
  };
}

interface Point {
  env: Map<string, number>;
  reference: number;
  scale: number;
}

function pointAt(graph: BondGraph, c: Causality, names: ExerciseNames, row: number, rnd: () => number, nominal: boolean): Point {
  const env = new Map<string, number>();
  for (const p of names.parameters) env.set(p.name, nominal ? p.value : p.value * (0.5 + 1.5 * rnd()));
  const ss = nominal ? deriveStateSpace(graph, c) : deriveStateSpace(withParameters(graph, names, env), c);
  let reference = 0;
  let scale = 0;
  ss.states.forEach((s, j) => {
    const x = 2 * rnd() - 1;
    env.set(s, x);
    reference += ss.A[row][j] * x;
    scale += Math.abs(ss.A[row][j] * x);
  });
  ss.inputs.forEach((u, j) => {
    const v = 2 * rnd() - 1;
    env.set(u, v);
    reference += ss.B[row][j] * v;
    scale += Math.abs(ss.B[row][j] * v);
  });
  return { env, reference, scale };
}

export function parseEquation(names: ExerciseNames, source: string): Expression | CheckResult {
  const { text, typedColumn } = forParser(source);
  try {
    return parseExpression(text, names.all);
  } catch (e) {
    if (!(e instanceof RuleError)) throw e;
    const where = e.line > 0 ? `${e.problem} at ${e.line}:${typedColumn(e.column)}` : e.message;
    return { correct: false, feedback: `Cannot read the expression: ${where}. Use ${names.all.join(', ')} with + − * / ^ and parentheses.` };
  }
}

/** Checks the right-hand side of d(state)/dt typed by the student. */
export function checkEquation(graph: BondGraph, c: Causality, names: ExerciseNames, state: string, source: string, seed = 1): CheckResult {
  const row = names.states.indexOf(state);
  if (row < 0) return { correct: false, feedback: `${state} is not a state of this graph.` };
  const expr = parseEquation(names, source);
  if ('correct' in expr) return expr;
  const rnd = random(seed);
  const evaluate = (p: Point): number | string => {
    try {
      return evaluateExpression(expr, p.env);
    } catch (e) {
      if (e instanceof RuleError) return e.problem;
      throw e;
    }
  };
  const agrees = (p: Point, v: number) => Math.abs(v - p.reference) <= EQUATION_REL_TOL * Math.max(p.scale, Math.abs(v)) + 1e-300;
  const show = (p: Point) => [...p.env].map(([k, v]) => `${k} = ${fmt(v)}`).join(', ');
  const nominalPoint = pointAt(graph, c, names, row, rnd, true);
  const atNominal = evaluate(nominalPoint);
  let failures = 0;
  for (let k = 0; k < EQUATION_POINTS; k++) {
    const p = pointAt(graph, c, names, row, rnd, false);
    const v = evaluate(p);
    if (typeof v === 'string') {
      // A division by a difference that happens to vanish: try another point, but not for ever.
      if (++failures > EQUATION_POINTS) return { correct: false, feedback: `The expression cannot be evaluated at ${show(p)}: ${v}.` };
      k--;
      continue;
    }
    if (!agrees(p, v)) {
      const nominalToo = typeof atNominal === 'number' && agrees(nominalPoint, atNominal);
      return {
        correct: false,
        feedback: nominalToo
          ? `It matches this graph's numbers, but not as a law: with other parameter values (${show(p)}) it gives ${fmt(v)} where d${state}/dt = ${fmt(p.reference)}. Write it with the parameter names instead of their values.`
          : `Not yet: at ${show(p)} the expression gives ${fmt(v)}, but the derived d${state}/dt is ${fmt(p.reference)}.`,
      };
    }
  }
  return { correct: true, feedback: `Right: it equals the derived d${state}/dt at ${EQUATION_POINTS} random points of parameters, states and inputs (to ${EQUATION_REL_TOL} relative).` };
}

/** The state's storage as SCAP set it, the laws on its bond, and the equation with this graph's numbers. */
export function equationHint(graph: BondGraph, c: Causality, ss: StateSpace, state: string): Hint {
  const i = ss.states.indexOf(state);
  const element = ss.stateElements[i];
  const bond = Number(state.slice(1));
  const from = c.log.filter((s) => s.element === element || (s.bond === bond && s.step !== 'storage-derivative'));
  const word = new RegExp(`\\b[ef]${bond}\\b`);
  const laws = ss.equations.filter((e) => word.test(e));
  const text =
    `d${state}/dt is the ${state[0] === 'p' ? 'effort' : 'flow'} on bond ${bond}. ${from.map((s) => `${s.explanation}.`).join(' ')} ` +
    `Laws on bond ${bond}: ${laws.join('; ')}. With this graph's numbers the result is ${ss.stateEquations[i] ?? ''}; write it with the parameter names.`;
  return { text, from };
}

// ---- time constants ---------------------------------------------------------------------------

export interface TimeConstantTarget {
  tau_s: number;
  /** The state that dominates the mode (participation), e.g. "p6". */
  state: string;
  eigenvalue: { re: number; im: number };
}

/** The slowest stable mode dominated by `state` (any state when undefined): τ = −1/Re λ. */
export function timeConstantTarget(ss: StateSpace, state?: string): TimeConstantTarget | undefined {
  const all = modes(ss.A).filter((m) => m.eigenvalue.re < 0 && Number.isFinite(m.timeConstant_s));
  const pick = all.filter((m) => state === undefined || ss.states[m.dominantState] === state).sort((a, b) => b.timeConstant_s - a.timeConstant_s)[0];
  return pick && { tau_s: pick.timeConstant_s, state: ss.states[pick.dominantState], eigenvalue: pick.eigenvalue };
}

/** Seconds per unit a time may be typed in: an electrical mode is naturally microseconds. */
const TIME_UNITS: Record<string, number> = { s: 1, ms: 1e-3, 'µs': 1e-6, 'μs': 1e-6, us: 1e-6, min: 60 };

/** "0.08", "0.08 s", "80 ms", "500 µs" (or us), "8e-2": seconds. A decimal comma is refused, not misread. */
export function parseSeconds(text: string): number | string {
  const t = text.trim();
  if (/^[+-]?\d+,\d+/.test(t)) return `"${t}": write the decimal point as ".", not ","`;
  const m = /^([+-]?(?:\d+\.?\d*|\.\d+)(?:e[+-]?\d+)?)\s*(ms|[µμu]s|s|min)?$/i.exec(t);
  if (!m) return `"${t}" is not a time: write a number of seconds, e.g. 0.08, 80 ms or 500 µs`;
  const v = Number(m[1]) * (m[2] ? TIME_UNITS[m[2].toLowerCase()] : 1);
  if (!(v > 0) || !Number.isFinite(v)) return `a time constant is a positive, finite time; "${t}" is not`;
  return v;
}

export function checkTimeConstant(ss: StateSpace, state: string | undefined, tolerance: number, answer: string): CheckResult {
  const target = timeConstantTarget(ss, state);
  if (!target) return { correct: false, feedback: 'This graph has no decaying mode, so it has no time constant to predict.' };
  const v = parseSeconds(answer);
  if (typeof v === 'string') return { correct: false, feedback: `Cannot read the answer: ${v}.` };
  const off = (v - target.tau_s) / target.tau_s;
  const pct = `${(100 * Math.abs(off)).toFixed(1)} %`;
  if (Math.abs(off) <= tolerance) {
    return { correct: true, feedback: `Right: the eigenvalue λ = ${fmt(target.eigenvalue.re)} 1/s gives τ = −1/λ = ${fmt(target.tau_s)} s; ${fmt(v)} s is within ${pct} (the tolerance is ${100 * tolerance} %).` };
  }
  return { correct: false, feedback: `Not within ${100 * tolerance} %: ${fmt(v)} s is ${pct} too ${off > 0 ? 'long' : 'short'}.` };
}

/** How the mode's time constant follows from A (not its value: that is the answer). */
export function timeConstantHint(ss: StateSpace, c: Causality, state: string | undefined, extra?: string): Hint {
  const target = timeConstantTarget(ss, state);
  const from = c.log.filter((s) => s.step === 'storage-integral');
  const text =
    `The states are ${ss.states.join(', ')} (${from.map((s) => s.element).join(', ')} in integral causality, so A is ${ss.states.length}×${ss.states.length}). ` +
    `τ = −1/Re λ for the eigenvalue λ of A whose mode ${target?.state ?? 'the state'} dominates; a state's own entry of A is only its rate without the coupling to the others.` +
    (extra ? ` ${extra}` : '');
  return { text, from };
}
