/**
 * Linearisation about an operating point (x₀, u₀), for graphs whose laws are nonlinear:
 *
 *     δẋ ≈ A·δx + B·δu,  δy ≈ C·δx + D·δu,  A = ∂f/∂x, B = ∂f/∂u, C = ∂g/∂x, D = ∂g/∂u at (x₀, u₀)
 *
 * for any model given as callbacks ẋ = f(x, u) and y = g(x, u) (the interface a simulator of the
 * graph provides), by central differences with step hⱼ = 1e-6·max(|zⱼ|, scaleⱼ) — the error is
 * O(h²·f''') and the round-off O(ε·|f|/h), which balance near 1e-6 relative for smooth laws. A law
 * with a kink at the operating point (Coulomb friction at rest) has no derivative there: the two
 * one-sided slopes then differ, and a law with a jump there (sign(v)) has a slope that grows as the
 * step shrinks; either way the column is reported in `kinks`.
 *
 * `steadyState` finds the operating point for a steady cruise: x₀ with f(x₀, u₀) = 0 for given
 * inputs, by Newton's method on this Jacobian (damped, at most 50 iterations, stopping when
 * |f| ≤ 1e-12·(1 + |f(x_start)|), or when the Newton step is under 1e-13 of each state's size, which
 * is round-off); a state with no restoring law (a free integrator, e.g. the charge
 * of a battery that is only discharged) makes A singular, and such states are held at their start.
 *
 * A linear graph needs none of this: its derived A, B, C, D are the linearisation everywhere, and
 * `linearModel` wraps them as callbacks (the tests check the Jacobian gives them back).
 */
import { modes, type Mode } from './eigen.ts';
import type { Matrix } from './linalg.ts';
import { solve, SingularMatrixError } from './linalg.ts';
import type { Causality } from './causality.ts';
import { deriveStateSpace } from './derive.ts';
import type { BondElement, BondGraph } from './types.ts';

/** ẋ = f(x, u): the right-hand side of the state equations. */
export type RightHandSide = (x: readonly number[], u: readonly number[]) => number[];
/** y = g(x, u): the outputs. */
export type OutputFunction = (x: readonly number[], u: readonly number[]) => number[];

export interface NonlinearModel {
  states: string[];
  inputs: string[];
  outputs: string[];
  rhs: RightHandSide;
  output: OutputFunction;
  /** Typical magnitude of each state and input, for the difference step (1 when absent). */
  stateScale?: number[];
  inputScale?: number[];
}

export interface Linearisation {
  A: Matrix;
  B: Matrix;
  C: Matrix;
  D: Matrix;
  x0: number[];
  u0: number[];
  /** f(x₀, u₀): zero at an equilibrium; otherwise the linear model is about a moving point. */
  rate0: number[];
  y0: number[];
  /** Columns (state or input names) where the left and right slopes differ by over 1e-3 relative. */
  kinks: string[];
}

function finite(v: number[], what: string): number[] {
  v.forEach((x, i) => {
    if (!Number.isFinite(x)) throw new Error(`${what}[${i}] is ${x} at the operating point`);
  });
  return v;
}

export function linearise(model: NonlinearModel, x0: readonly number[], u0: readonly number[]): Linearisation {
  const n = model.states.length;
  const m = model.inputs.length;
  if (x0.length !== n || u0.length !== m) throw new Error(`operating point has ${x0.length} states and ${u0.length} inputs; the model has ${n} and ${m}`);
  const rate0 = finite(model.rhs(x0, u0), 'dx/dt');
  const y0 = finite(model.output(x0, u0), 'y');
  const kinks: string[] = [];
  const column = (z: readonly number[], j: number, scale: number, at: (z: number[]) => [number[], number[]], name: string) => {
    const h = 1e-6 * Math.max(Math.abs(z[j]), scale);
    const zp = [...z];
    const zm = [...z];
    zp[j] += h;
    zm[j] -= h;
    const [fp, gp] = at(zp);
    const [fm, gm] = at(zm);
    const [f0, g0] = [rate0, y0];
    const df = fp.map((v, i) => (v - fm[i]) / (2 * h));
    const dg = gp.map((v, i) => (v - gm[i]) / (2 * h));
    // A kink (|v|) shows as unequal one-sided slopes; a jump (sign(v), Coulomb friction at rest) as
    // a central slope that grows as the step shrinks, so the step is also tried an eighth as long.
    const zp8 = [...z];
    const zm8 = [...z];
    zp8[j] += h / 8;
    zm8[j] -= h / 8;
    const [fp8, gp8] = at(zp8);
    const [fm8, gm8] = at(zm8);
    const differs = (a: number, b: number) => Math.abs(a - b) > 1e-3 * Math.max(Math.abs(a), Math.abs(b), 1e-9);
    const kinked =
      [...fp.map((v, i) => [v, fm[i], f0[i]]), ...gp.map((v, i) => [v, gm[i], g0[i]])].some(([p, q, c]) => differs((p - c) / h, (c - q) / h)) ||
      fp8.some((v, i) => differs((v - fm8[i]) / (h / 4), df[i])) ||
      gp8.some((v, i) => differs((v - gm8[i]) / (h / 4), dg[i]));
    if (kinked) kinks.push(name);
    return { df: finite(df, `d(dx/dt)/d${name}`), dg: finite(dg, `dy/d${name}`) };
  };
  const A: Matrix = Array.from({ length: n }, () => new Array<number>(n).fill(0));
  const B: Matrix = Array.from({ length: n }, () => new Array<number>(m).fill(0));
  const C: Matrix = Array.from({ length: y0.length }, () => new Array<number>(n).fill(0));
  const D: Matrix = Array.from({ length: y0.length }, () => new Array<number>(m).fill(0));
  for (let j = 0; j < n; j++) {
    const { df, dg } = column(x0, j, model.stateScale?.[j] ?? 1, (x) => [model.rhs(x, u0), model.output(x, u0)], model.states[j]);
    df.forEach((v, i) => (A[i][j] = v));
    dg.forEach((v, i) => (C[i][j] = v));
  }
  for (let j = 0; j < m; j++) {
    const { df, dg } = column(u0, j, model.inputScale?.[j] ?? 1, (u) => [model.rhs(x0, u), model.output(x0, u)], model.inputs[j]);
    df.forEach((v, i) => (B[i][j] = v));
    dg.forEach((v, i) => (D[i][j] = v));
  }
  return { A, B, C, D, x0: [...x0], u0: [...u0], rate0, y0, kinks };
}

/** A derived linear state space as callbacks. */
export function linearModel(ss: { states: string[]; inputs: string[]; outputs: string[]; A: Matrix; B: Matrix; C: Matrix; D: Matrix }): NonlinearModel {
  const affine = (P: Matrix, Q: Matrix) => (x: readonly number[], u: readonly number[]) =>
    P.map((row, i) => row.reduce((s, a, j) => s + a * x[j], 0) + Q[i].reduce((s, b, j) => s + b * u[j], 0));
  return { states: ss.states, inputs: ss.inputs, outputs: ss.outputs, rhs: affine(ss.A, ss.B), output: affine(ss.C, ss.D) };
}

export interface SteadyState {
  x: number[];
  /** |f(x, u)| at the end. */
  residual: number;
  iterations: number;
  /** States held at their start because no law restores them (their column of A is zero). */
  held: string[];
  converged: boolean;
}

export function steadyState(model: NonlinearModel, u0: readonly number[], xStart: readonly number[]): SteadyState {
  let x = [...xStart];
  const norm = (v: number[]) => Math.max(0, ...v.map(Math.abs));
  const r0 = norm(model.rhs(x, u0));
  const tol = 1e-12 * (1 + r0);
  const held: string[] = [];
  for (let it = 0; it < 50; it++) {
    const f = model.rhs(x, u0);
    const r = norm(f);
    if (r <= tol) return { x, residual: r, iterations: it, held, converged: true };
    const { A } = linearise(model, x, u0);
    // States whose column is zero are free integrators: keep them, solve for the rest.
    const free = A.map((_, j) => A.every((row) => Math.abs(row[j]) <= 1e-14 * (1 + norm(row))));
    const keep = A.map((_, j) => j).filter((j) => !free[j]);
    model.states.forEach((s, j) => free[j] && !held.includes(s) && held.push(s));
    const rowsUsed = rowsOfRank(A, keep);
    let dx: number[];
    try {
      // Scaled by each state's typical size and each row's largest entry: a hydraulic line's
      // momenta and volumes differ by 1e16, which unscaled pivots would take for singular.
      const colScale = keep.map((j) => Math.max(Math.abs(x[j]), model.stateScale?.[j] ?? 1));
      const sub = rowsUsed.map((i) => keep.map((j, k) => A[i][j] * colScale[k]));
      const rowMax = sub.map((row) => Math.max(...row.map(Math.abs), 1e-300));
      dx = solve(sub.map((row, r) => row.map((a) => a / rowMax[r])), rowsUsed.map((i, r) => [-f[i] / rowMax[r]]), 1).map((r, k) => r[0] * colScale[k]);
    } catch (e) {
      if (!(e instanceof SingularMatrixError)) throw e;
      return { x, residual: r, iterations: it, held, converged: false };
    }
    // A Newton step beneath round-off is convergence too: |f| cannot fall below ε times its
    // largest term (1e7 Pa pumps give |ṗ| ≈ 2e-9 at the exact root).
    if (dx.every((d, k) => Math.abs(d) <= 1e-13 * Math.max(Math.abs(x[keep[k]]), model.stateScale?.[keep[k]] ?? 1))) {
      return { x, residual: r, iterations: it, held, converged: true };
    }
    let step = 1;
    for (; step > 1e-4; step /= 2) {
      const trial = [...x];
      keep.forEach((j, k) => (trial[j] += step * dx[k]));
      if (norm(model.rhs(trial, u0)) < r) {
        x = trial;
        break;
      }
    }
    if (step <= 1e-4) return { x, residual: r, iterations: it, held, converged: false };
  }
  const r = norm(model.rhs(x, u0));
  return { x, residual: r, iterations: 50, held, converged: r <= tol };
}

/** As many rows as kept columns, skipping rows that are zero on them (the free states' own rows). */
function rowsOfRank(A: Matrix, keep: number[]): number[] {
  const rows = A.map((_, i) => i).filter((i) => keep.some((j) => A[i][j] !== 0));
  return rows.slice(0, keep.length);
}

/** What a storage's energy is, read from its label's unit or words ("(H)", "battery"), for mode names. */
export function storageDomain(el: BondElement): 'electrical' | 'mechanical' {
  const label = el.label ?? '';
  return /\((?:H|F|Ω|V|A)\)|electr|battery|armature|induct|capacit/i.test(label) ? 'electrical' : 'mechanical';
}

export interface NamedMode extends Mode {
  /** "mechanical time constant" or "electrical oscillation". */
  kind: string;
  /** The dominant state and what it is: "p3 (I3: I:Jr rear-wheel inertia)". */
  state: string;
  /** Dependent storages that move with the dominant one (derivative causality on the same path). */
  carries: string[];
  /** λ = 0 within round-off (eigen.ts FREE_MODE_TOL, the `free` flag): a free integrator. */
  neutral: boolean;
}

/**
 * Each mode named by the state it mostly moves (participation, eigen.ts): a real pole is a time
 * constant, a complex pair an oscillation, in the domain of that state's storage. Storages in
 * derivative causality ride on the integral state they were eliminated into, which is why figure
 * 4.15's p3 mode is the whole bike's mechanical time constant, not the rear wheel's alone.
 */
export function namedModes(
  A: Matrix,
  states: string[],
  stateElements: string[],
  elements: readonly BondElement[],
  carried: ReadonlyMap<string, string[]> = new Map(),
): NamedMode[] {
  const byId = new Map(elements.map((e) => [e.id, e]));
  return modes(A).map((mode) => {
    const k = mode.dominantState;
    const el = byId.get(stateElements[k]);
    const domain = el ? storageDomain(el) : 'mechanical';
    const oscillates = Math.abs(mode.eigenvalue.im) > 1e-12 * Math.max(1, Math.abs(mode.eigenvalue.re));
    const neutral = mode.free;
    const kind = neutral
      ? `${domain} free mode (λ = 0 within round-off: a combination of states that nothing restores)`
      : mode.eigenvalue.re >= 0 && !oscillates
        ? `${domain} unstable mode (grows)`
        : oscillates
          ? `${domain} oscillation`
          : `${domain} time constant`;
    const what = el ? `${el.id}${el.label ? `: ${el.label}` : ''}` : stateElements[k];
    return { ...mode, kind, state: `${states[k]} (${what})`, carries: carried.get(stateElements[k]) ?? [], neutral };
  });
}

/**
 * Which state each storage in derivative causality rides on: its co-energy variable (an I's flow,
 * a C's effort) is a fixed combination of the states (derive.ts's Y), taken here as an output row;
 * the state with the largest coefficient carries it. Owner element id → dependent element ids.
 */
export function carriedStorages(graph: BondGraph, causality: Causality): Map<string, string[]> {
  const out = new Map<string, string[]>();
  const deps = graph.elements.filter((e) => causality.derivativeCausality.includes(e.id));
  if (!deps.length) return out;
  const bondOf = (id: string) => graph.bonds.filter((b) => b.from === id || b.to === id).sort((a, b) => a.number - b.number)[0];
  const outputs = deps.map((e) => `${e.type === 'I' ? 'f' : 'e'}${bondOf(e.id).number}`);
  const ss = deriveStateSpace({ ...graph, outputs }, causality);
  deps.forEach((e, i) => {
    const row = ss.C[i];
    let best = -1;
    row.forEach((c, j) => {
      if (c !== 0 && (best < 0 || Math.abs(c) > Math.abs(row[best]))) best = j;
    });
    if (best < 0) return;
    const owner = ss.stateElements[best];
    out.set(owner, [...(out.get(owner) ?? []), e.id]);
  });
  return out;
}

/**
 * A similarity transform x = S·z (S diagonal, Osborne's balancing: each state's row and column
 * sums made equal) that leaves poles, zeros and responses unchanged: a hydraulic line's A mixes
 * 1e12 and 1e-8, which the matrix exponential of the step response cannot scale for otherwise.
 */
export function balanced(ss: { A: number[][]; B: number[][]; C: number[][] }): { A: number[][]; B: number[][]; C: number[][] } {
  const n = ss.A.length;
  const d = new Array<number>(n).fill(1);
  let A = ss.A.map((r) => [...r]);
  for (let sweep = 0; sweep < 20; sweep++) {
    let changed = false;
    for (let i = 0; i < n; i++) {
      let r = 0;
      let c = 0;
      for (let k = 0; k < n; k++) {
        if (k === i) continue;
        r += Math.abs(A[i][k]);
        c += Math.abs(A[k][i]);
      }
      if (r === 0 || c === 0) continue;
      const f = Math.sqrt(r / c);
      if (Math.abs(Math.log(f)) < 1e-3) continue;
      changed = true;
      d[i] *= f;
      // z_i = x_i / d_i: row i divided by f, column i multiplied by f.
      for (let k = 0; k < n; k++) {
        A[i][k] /= f;
        A[k][i] *= f;
      }
    }
    if (!changed) break;
  }
  A = A.map((r) => [...r]);
  return { A, B: ss.B.map((row, i) => row.map((b) => b / d[i])), C: ss.C.map((row) => row.map((c, j) => c * d[j])) };
}
