/**
 * Linear responses of ẋ = A·x + B·u, y = C·x + D·u from one input j to one output i:
 *
 *   transfer function  G(s) = C(sI − A)⁻¹B + D = N(s)/Δ(s), Δ(s) = det(sI − A), by Faddeev–LeVerrier:
 *                      adj(sI − A) = Σₖ Mₖ·s^(n−k), so N(s) = Σₖ (C Mₖ B)·s^(n−k) + D·Δ(s);
 *   frequency response G(jω) by a complex solve of (jωI − A)·X = B at each ω (exact, any n);
 *   step response      y(t) for a unit step on input j from x(0) = x0, by the exact discretisation
 *                      [Φ Γ; 0 1] = expm([A B; 0 0]·Δt) (mathjs expm, Padé with scaling and squaring),
 *                      so stiff graphs (the DC motor's 2 ms electrical mode) need no small steps.
 *
 * Round-off: a coefficient that is the difference of nearly equal products (figure 4.15's
 * Δ(0) = det A, exactly 0 because battery and bike balance at any speed, comes out as −1.9e−20) is
 * set to 0 when it is at most COEFFICIENT_ROUNDOFF_TOL of the same recurrence run on |A|, |B|, |C|,
 * |D| (the size of the products it sums): otherwise the page would show a constant term, a pole
 * at +1e−18 and a zero at −5e−19 that the modes table calls λ = 0.
 *
 * Units: ω in rad/s, magnitude in output units per input unit (and dB = 20·log10), phase in
 * degrees, t in s. Cost: LeVerrier O(n⁴) (bounded by TRANSFER_LIMITS.leverrierStates, where it
 * is also numerically sound), Bode O(n³) per frequency, step O(n³) once plus O(n²) per sample.
 */
import { expm, matrix } from 'mathjs';
import type { Matrix } from './linalg.ts';

export const TRANSFER_LIMITS = {
  /** States for which the polynomial coefficients are computed (LeVerrier loses digits beyond). */
  leverrierStates: 12,
  /**
   * States for the Bode and step plots, computed on the page: 120 complex n×n solves cost about
   * 120·(4/3)·n³ flops, some 35 million at 60 states, well inside a 200 ms task on a slow machine;
   * a 200-element graph with more states is told so instead of freezing the page.
   */
  responseStates: 60,
} as const;

/** Polynomials with the highest power first: [1, a1, a0] is s² + a1·s + a0. */
export interface TransferFunction {
  input: number;
  output: number;
  numerator: number[];
  denominator: number[];
}

/**
 * A coefficient at most this fraction of the magnitude of the products it sums is round-off (0).
 * The same bound as a free mode's |λ| against the fastest (eigen.ts, FREE_MODE_TOL): Δ's last
 * coefficient is Πλ, so a mode the modes table calls λ = 0 leaves a constant term this small.
 */
export const COEFFICIENT_ROUNDOFF_TOL = 1e-12;

/**
 * Characteristic polynomial and the adjugate coefficients Mₖ (k = 1..n) of sI − A. With
 * `magnitudes`, the recurrence on |A| with |cₖ|: each result bounds the sum of the magnitudes of
 * the products that make the corresponding coefficient, the scale its round-off is judged by.
 */
export function leverrier(A: Matrix, magnitudes = false): { c: number[]; M: Matrix[] } {
  const n = A.length;
  const a = magnitudes ? A.map((row) => row.map(Math.abs)) : A;
  const c = [1];
  const M: Matrix[] = [];
  let Mk: Matrix = Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === j ? 1 : 0)));
  for (let k = 1; k <= n; k++) {
    M.push(Mk);
    const AM = mul(a, Mk);
    let tr = 0;
    for (let i = 0; i < n; i++) tr += AM[i][i];
    const ck = magnitudes ? tr / k : -tr / k;
    c.push(ck);
    Mk = AM.map((row, i) => row.map((v, j) => v + (i === j ? ck : 0)));
  }
  return { c, M };
}

/** N(s) = C·adj(sI − A)·B + D·Δ(s) from LeVerrier's c and Mₖ (with magnitudes: its scale). */
function numeratorOf(c: number[], M: Matrix[], C: Matrix, B: Matrix, D: Matrix, input: number, output: number, magnitudes: boolean): number[] {
  const abs = magnitudes ? Math.abs : (x: number) => x;
  const num = c.map((ck) => abs(D[output][input]) * ck);
  for (let k = 1; k < c.length; k++) {
    let v = 0;
    for (let i = 0; i < c.length - 1; i++) for (let l = 0; l < c.length - 1; l++) v += abs(C[output][i]) * M[k - 1][i][l] * abs(B[l][input]);
    num[k] += v;
  }
  return num;
}

/** Each coefficient set to 0 where it is round-off against its scale (COEFFICIENT_ROUNDOFF_TOL). */
const snapRoundOff = (p: number[], scale: number[]) => p.map((x, k) => (Math.abs(x) <= COEFFICIENT_ROUNDOFF_TOL * scale[k] ? 0 : x));

export function transferFunction(A: Matrix, B: Matrix, C: Matrix, D: Matrix, input: number, output: number): TransferFunction {
  const n = A.length;
  if (n > TRANSFER_LIMITS.leverrierStates) throw new Error(`${n} states: polynomial transfer functions are computed for up to ${TRANSFER_LIMITS.leverrierStates}`);
  const { c, M } = leverrier(A);
  const size = leverrier(A, true);
  const num = snapRoundOff(numeratorOf(c, M, C, B, D, input, output, false), numeratorOf(size.c, size.M, C, B, D, input, output, true));
  return { input, output, numerator: trimLeading(num), denominator: snapRoundOff(c, size.c) };
}

/** Drops leading coefficients that are round-off against the largest (|c| ≤ 1e-12·max). */
function trimLeading(p: number[]): number[] {
  const big = Math.max(...p.map(Math.abs));
  let k = 0;
  while (k < p.length - 1 && Math.abs(p[k]) <= 1e-12 * big) k++;
  return p.slice(k);
}

export function polyAt(p: number[], re: number, im: number): [number, number] {
  let a = 0;
  let b = 0;
  for (const c of p) [a, b] = [a * re - b * im + c, a * im + b * re];
  return [a, b];
}

export interface FrequencyPoint {
  omega_radps: number;
  magnitude: number;
  magnitude_db: number;
  phase_deg: number;
}

/** G(jω) for each ω; the phase is unwrapped along ω so a plot has no 360° jumps. */
export function frequencyResponse(A: Matrix, B: Matrix, C: Matrix, D: Matrix, input: number, output: number, omegas: number[]): FrequencyPoint[] {
  const n = A.length;
  const out: FrequencyPoint[] = [];
  let prevPhase: number | undefined;
  for (const w of omegas) {
    // (jωI − A)·X = b, real and imaginary parts kept separately.
    const re = A.map((row) => row.map((v) => -v));
    const im = A.map((row, i) => row.map((_, j) => (i === j ? w : 0)));
    const [xr, xi] = complexSolve(re, im, B.map((r) => r[input]), new Array<number>(n).fill(0));
    let gr = D[output][input];
    let gi = 0;
    for (let k = 0; k < n; k++) {
      gr += C[output][k] * xr[k];
      gi += C[output][k] * xi[k];
    }
    const mag = Math.hypot(gr, gi);
    let ph = (Math.atan2(gi, gr) * 180) / Math.PI;
    if (prevPhase !== undefined) while (ph - prevPhase > 180) ph -= 360;
    if (prevPhase !== undefined) while (ph - prevPhase < -180) ph += 360;
    prevPhase = ph;
    out.push({ omega_radps: w, magnitude: mag, magnitude_db: 20 * Math.log10(mag), phase_deg: ph });
  }
  return out;
}

/** Gaussian elimination with partial pivoting on (Ar + j·Ai)·x = br + j·bi. */
function complexSolve(Ar: Matrix, Ai: Matrix, br: number[], bi: number[]): [number[], number[]] {
  const n = Ar.length;
  const ar = Ar.map((r) => [...r]);
  const ai = Ai.map((r) => [...r]);
  const xr = [...br];
  const xi = [...bi];
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.hypot(ar[r][c], ai[r][c]) > Math.hypot(ar[p][c], ai[p][c])) p = r;
    [ar[c], ar[p], ai[c], ai[p], xr[c], xr[p], xi[c], xi[p]] = [ar[p], ar[c], ai[p], ai[c], xr[p], xr[c], xi[p], xi[c]];
    const pr = ar[c][c];
    const pi = ai[c][c];
    const d = pr * pr + pi * pi;
    if (d === 0) throw new Error('jωI − A is singular at this frequency (a pole on the imaginary axis)');
    for (let r = c + 1; r < n; r++) {
      // f = a[r][c] / a[c][c]
      const fr = (ar[r][c] * pr + ai[r][c] * pi) / d;
      const fi = (ai[r][c] * pr - ar[r][c] * pi) / d;
      if (fr === 0 && fi === 0) continue;
      for (let k = c; k < n; k++) {
        ar[r][k] -= fr * ar[c][k] - fi * ai[c][k];
        ai[r][k] -= fr * ai[c][k] + fi * ar[c][k];
      }
      xr[r] -= fr * xr[c] - fi * xi[c];
      xi[r] -= fr * xi[c] + fi * xr[c];
    }
  }
  for (let c = n - 1; c >= 0; c--) {
    let sr = xr[c];
    let si = xi[c];
    for (let j = c + 1; j < n; j++) {
      sr -= ar[c][j] * xr[j] - ai[c][j] * xi[j];
      si -= ar[c][j] * xi[j] + ai[c][j] * xr[j];
    }
    const d = ar[c][c] * ar[c][c] + ai[c][c] * ai[c][c];
    xr[c] = (sr * ar[c][c] + si * ai[c][c]) / d;
    xi[c] = (si * ar[c][c] - sr * ai[c][c]) / d;
  }
  return [xr, xi];
}

/** n log-spaced frequencies from lo to hi rad/s. */
export function logspace(lo: number, hi: number, n: number): number[] {
  const a = Math.log10(lo);
  const b = Math.log10(hi);
  return Array.from({ length: n }, (_, k) => 10 ** (a + ((b - a) * k) / Math.max(1, n - 1)));
}

export interface StepResponse {
  t_s: number[];
  /** y[i][k]: output i at t_s[k]. */
  y: number[][];
}

/** Response to u_j(t) = amplitude for t ≥ 0 (other inputs 0), from x0 (zero by default). */
export function stepResponse(A: Matrix, B: Matrix, C: Matrix, D: Matrix, input: number, tEnd_s: number, samples = 400, amplitude = 1, x0?: number[]): StepResponse {
  const n = A.length;
  const dt = tEnd_s / (samples - 1);
  const aug = Array.from({ length: n + 1 }, (_, i) => Array.from({ length: n + 1 }, (_, j) => (i < n ? (j < n ? A[i][j] : B[i][input]) * dt : 0)));
  const E = (expm(matrix(aug)) as unknown as { toArray(): number[][] }).toArray();
  let x = x0 ? [...x0] : new Array<number>(n).fill(0);
  const t_s: number[] = [];
  const y: number[][] = C.map(() => []);
  for (let k = 0; k < samples; k++) {
    t_s.push(k * dt);
    C.forEach((row, i) => {
      let v = D[i][input] * amplitude;
      for (let l = 0; l < n; l++) v += row[l] * x[l];
      y[i].push(v);
    });
    const next = new Array<number>(n).fill(0);
    for (let i = 0; i < n; i++) {
      let v = E[i][n] * amplitude;
      for (let l = 0; l < n; l++) v += E[i][l] * x[l];
      next[i] = v;
    }
    x = next;
  }
  return { t_s, y };
}

/**
 * A plot horizon: 5 of the slowest stable time constants, or `fallback_s` when a mode does not
 * decay. Modes marked `neutral` (λ = 0: a free integrator, such as the charge figure 4.15 conserves)
 * are left out: their response is a ramp at every horizon, and the others set how long it takes
 * to settle into it; only when no mode decays is the fallback used.
 */
export function stepHorizon(timeConstants_s: number[], fallback_s = 10, neutral: readonly boolean[] = []): number {
  const kept = timeConstants_s.filter((_, i) => !neutral[i]);
  const finite = kept.filter((t) => Number.isFinite(t) && t > 0);
  if (finite.length === 0 || finite.length < kept.length) return fallback_s;
  return 5 * Math.max(...finite);
}

function mul(a: Matrix, b: Matrix): Matrix {
  const n = a.length;
  const cols = b[0]?.length ?? 0;
  const out = Array.from({ length: n }, () => new Array<number>(cols).fill(0));
  for (let i = 0; i < n; i++) for (let k = 0; k < b.length; k++) {
    const v = a[i][k];
    if (v !== 0) for (let j = 0; j < cols; j++) out[i][j] += v * b[k][j];
  }
  return out;
}
