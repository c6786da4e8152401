/**
 * Eigenvalues and modes of a state matrix A (ẋ = A·x), by mathjs's `eigs` (a maintained
 * Francis-QR routine; real and complex pairs). Each mode λ = σ + jω is given with
 *
 *     time constant τ = −1/σ [s] (stable, σ < 0), natural frequency ωn = |λ| [rad/s],
 *     damping ratio ζ = −σ/|λ| [-], and the participation of each state p_k = |v_k·w_k| / Σ|v·w|
 *
 * where v is the right and w the left eigenvector (w = row of V⁻¹). Participation factors are
 * dimensionless and do not change when a state is rescaled (momentum in kg·m/s vs charge in C),
 * which the raw eigenvector components would; the mode is named after the state that dominates it.
 * When A is defective (repeated λ without a full set of eigenvectors) the participations are
 * taken from the normalised right eigenvector magnitudes instead, and `participationExact` is false.
 *
 * A numerically zero eigenvalue, |λ| ≤ FREE_MODE_TOL · max|λ| (1e-12 of the fastest mode), is a
 * free mode (an integrator: a combination of states nothing restores) and is given as λ = 0
 * exactly, with no time constant (Infinity), ωn = 0 and no damping ratio (NaN): round-off leaves
 * such a λ at ±1e-18 or so, where ζ = −σ/|λ| would read ±1, which means nothing (figure 4.15's free
 * charge mode is 1.7e-18 against its 1.0e-2 mode: 1.7e-16 relative). Relative to the fastest mode,
 * not to max|A_ij|: a badly scaled linearisation (the hydraulic line: max|A_ij| = 3.8e12, modes of
 * 160–430 rad/s) has entries far above its eigenvalues. 1e-12, not nearer eps, for a zero resolved
 * a little worse than eps; not larger, because a real slow mode of a stiff graph (a battery's
 * hours against a winding's 0.1 ms) can be 1e-10 of the fastest and must keep its time constant.
 *
 * Cost: O(n³) for n states; callers bound n (BOND_GRAPH_LIMITS) or run it in the worker.
 */
import { complex, eigs, inv, type Complex, type MathNumericType } from 'mathjs';

export interface ComplexNumber {
  re: number;
  im: number;
}

export interface Mode {
  eigenvalue: ComplexNumber;
  /** −1/σ in s; Infinity for σ ≥ 0 (a free, marginal or unstable mode has no decay time). */
  timeConstant_s: number;
  naturalFrequency_radps: number;
  /** −σ/|λ|; 1 for a real stable pole, 0 for an undamped oscillation. NaN for a free mode (λ = 0). */
  dampingRatio: number;
  /** λ = 0 within FREE_MODE_TOL (then `eigenvalue` is exactly 0). */
  free: boolean;
  /** Share of each state in the mode, summing to 1 (same order as A's rows). */
  participation: number[];
  /** Index of the state that dominates the mode. */
  dominantState: number;
  participationExact: boolean;
}

/** |λ| at or below this fraction of the largest |λ| is λ = 0 (a free mode). */
export const FREE_MODE_TOL = 1e-12;

const toC = (z: MathNumericType | Complex | number): ComplexNumber =>
  typeof z === 'number' ? { re: z, im: 0 } : { re: (z as Complex).re ?? Number(z), im: (z as Complex).im ?? 0 };
const abs = (z: ComplexNumber) => Math.hypot(z.re, z.im);
const mul = (a: ComplexNumber, b: ComplexNumber): ComplexNumber => ({ re: a.re * b.re - a.im * b.im, im: a.re * b.im + a.im * b.re });

/** Eigenvalues only, sorted by real part descending (slowest decay first), conjugates with +ω first. */
export function eigenvalues(A: number[][]): ComplexNumber[] {
  if (A.length === 0) return [];
  if (A.length === 1) return [{ re: A[0][0], im: 0 }];
  const r = eigs(A, { eigenvectors: false });
  return sortModes((r.values as unknown as (number | Complex)[]).map(toC));
}

function sortModes(v: ComplexNumber[]): ComplexNumber[] {
  return [...v].sort((a, b) => b.re - a.re || b.im - a.im);
}

/** Eigenvalues with time constants and the state each mode mostly moves. */
export function modes(A: number[][]): Mode[] {
  const n = A.length;
  if (n === 0) return [];
  let pairs: { value: ComplexNumber; vector: ComplexNumber[] }[] = [];
  let exact = true;
  try {
    const r = eigs(A);
    pairs = r.eigenvectors.map((e) => ({ value: toC(e.value as number | Complex), vector: (e.vector as unknown as (number | Complex)[]).map(toC) }));
    if (pairs.length !== n) throw new Error('defective');
  } catch {
    exact = false;
    pairs = eigenvalues(A).map((value) => ({ value, vector: [] }));
  }
  let left: ComplexNumber[][] | undefined;
  if (exact) {
    try {
      // V has the eigenvectors as columns; the rows of V⁻¹ are the left eigenvectors.
      const V = Array.from({ length: n }, (_, i) => pairs.map((p) => complexOf(p.vector[i])));
      left = (inv(V as never) as unknown as (number | Complex)[][]).map((row) => row.map(toC));
      if (left.some((row) => row.some((z) => !Number.isFinite(z.re) || !Number.isFinite(z.im)))) left = undefined;
    } catch {
      left = undefined;
    }
    if (!left) exact = false;
  }
  const scale = Math.max(0, ...pairs.map((p) => abs(p.value)));
  const out = pairs.map((p, k): Mode => {
    const free = abs(p.value) <= FREE_MODE_TOL * scale;
    const lam = free ? { re: 0, im: 0 } : p.value;
    let part: number[];
    if (left && p.vector.length === n) part = p.vector.map((v, i) => abs(mul(v, left![k][i])));
    else if (p.vector.length === n) part = p.vector.map(abs);
    else part = new Array<number>(n).fill(1);
    const total = part.reduce((s, x) => s + x, 0) || 1;
    part = part.map((x) => x / total);
    const dominantState = part.reduce((best, x, i) => (x > part[best] * (1 + 1e-9) ? i : best), 0);
    const mag = abs(lam);
    return {
      eigenvalue: lam,
      timeConstant_s: lam.re < 0 ? -1 / lam.re : Infinity,
      naturalFrequency_radps: mag,
      dampingRatio: free ? NaN : -lam.re / mag,
      free,
      participation: part,
      dominantState,
      participationExact: exact,
    };
  });
  return out.sort((a, b) => b.eigenvalue.re - a.eigenvalue.re || b.eigenvalue.im - a.eigenvalue.im);
}

function complexOf(z: ComplexNumber): Complex | number {
  return z.im === 0 ? z.re : complex(z.re, z.im);
}
