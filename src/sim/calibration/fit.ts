/**
 * Weighted least squares of a few road-model settings against a road test's figures, by ml-levenberg-marquardt
 * (deterministic: finite-difference Jacobians, fixed damping schedule, no random restarts).
 *
 * Residuals r_i = (model_i − measured_i)/σ_i. Parameters are fitted as q = p/p_scale so that one step size
 * and one damping suit all of them. The covariance is (JᵀJ)⁻¹ of the weighted residuals at the optimum (J by
 * central differences), i.e. the measurement σ carried to the parameters; with as many residuals as
 * parameters there are no degrees of freedom left to rescale it by the residual variance, and it is not.
 */
import { levenbergMarquardt } from 'ml-levenberg-marquardt';
import type { SettingName } from '../plant.ts';

export interface FitParameter {
  name: SettingName;
  initial: number;
  min: number;
  max: number;
  unit: string;
  why: string;
}

export interface Observable<O> {
  name: string;
  measured: number;
  sigma: number;
  of: (outcome: O) => number;
}

export interface FitResult<O> {
  values: number[];
  /** One standard deviation from the covariance. */
  sigma: number[];
  correlation: number[][];
  residuals: { name: string; measured: number; model: number; sigma: number; weighted: number }[];
  /** Σ r_i² at the optimum. */
  objective: number;
  iterations: number;
  evaluations: number;
  outcome: O;
}

const FD_STEP = 1e-3; // in q = p/p_scale: 0.1 % of each parameter's initial value

/** Inverse of a small symmetric positive-definite matrix (Gauss–Jordan with partial pivoting). */
export function invert(a: number[][]): number[][] {
  const n = a.length;
  const m = a.map((row, i) => [...row, ...Array.from({ length: n }, (_, j) => (i === j ? 1 : 0))]);
  for (let c = 0; c < n; c++) {
    let piv = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(m[r][c]) > Math.abs(m[piv][c])) piv = r;
    if (m[piv][c] === 0) throw new Error('fit: the Jacobian is singular (a parameter has no effect on any residual)');
    [m[c], m[piv]] = [m[piv], m[c]];
    const d = m[c][c];
    for (let j = 0; j < 2 * n; j++) m[c][j] /= d;
    for (let r = 0; r < n; r++) {
      if (r === c) continue;
      const f = m[r][c];
      for (let j = 0; j < 2 * n; j++) m[r][j] -= f * m[c][j];
    }
  }
  return m.map((row) => row.slice(n));
}

export function fitRoadTest<O>(
  params: readonly FitParameter[],
  observables: readonly Observable<O>[],
  ride: (values: number[]) => O,
  start: readonly number[] = params.map((p) => p.initial),
): FitResult<O> {
  const scale = params.map((p) => p.initial);
  let evaluations = 0;
  const cache = new Map<string, number[]>();
  const weighted = (q: readonly number[]): number[] => {
    const key = q.join(',');
    let r = cache.get(key);
    if (!r) {
      evaluations++;
      const outcome = ride(q.map((v, i) => v * scale[i]));
      r = observables.map((o) => (o.of(outcome) - o.measured) / o.sigma);
      cache.set(key, r);
    }
    return r;
  };
  const result = levenbergMarquardt(
    { x: observables.map((_, i) => i), y: observables.map(() => 0) },
    (q: number[]) => (i: number) => weighted(q)[i],
    {
      initialValues: start.map((v, i) => v / scale[i]),
      minValues: params.map((p, i) => p.min / scale[i]),
      maxValues: params.map((p, i) => p.max / scale[i]),
      gradientDifference: FD_STEP,
      centralDifference: true,
      damping: 1e-2,
      maxIterations: 60,
      errorTolerance: 1e-8, // Σr² well below any σ: a tenth of a thousandth of a σ on each residual
      improvementThreshold: 1e-6,
    },
  );
  const q = result.parameterValues;
  const r0 = weighted(q);
  // J[i][j] = ∂r_i/∂q_j, central differences.
  const J = observables.map(() => params.map(() => 0));
  params.forEach((_, j) => {
    const up = [...q];
    const dn = [...q];
    up[j] += FD_STEP;
    dn[j] -= FD_STEP;
    const ru = weighted(up);
    const rd = weighted(dn);
    observables.forEach((_, i) => (J[i][j] = (ru[i] - rd[i]) / (2 * FD_STEP)));
  });
  const JtJ = params.map((_, a) => params.map((_, b) => observables.reduce((s, _o, i) => s + J[i][a] * J[i][b], 0)));
  const covQ = invert(JtJ);
  const values = q.map((v, i) => v * scale[i]);
  const sigma = covQ.map((row, i) => Math.sqrt(row[i]) * scale[i]);
  const correlation = covQ.map((row, a) => row.map((c, b) => c / Math.sqrt(covQ[a][a] * covQ[b][b])));
  const outcome = ride(values);
  return {
    values,
    sigma,
    correlation,
    residuals: observables.map((o, i) => ({ name: o.name, measured: o.measured, model: o.of(outcome), sigma: o.sigma, weighted: r0[i] })),
    objective: r0.reduce((s, r) => s + r * r, 0),
    iterations: result.iterations,
    evaluations,
    outcome,
  };
}

/** ∂f/∂p_j by central differences at `values` (steps as in the fit), for carrying the covariance to a prediction. */
export function gradient(f: (values: number[]) => number, values: readonly number[], scale: readonly number[]): number[] {
  return values.map((_, j) => {
    const up = [...values];
    const dn = [...values];
    up[j] += FD_STEP * scale[j];
    dn[j] -= FD_STEP * scale[j];
    return (f(up) - f(dn)) / (2 * FD_STEP * scale[j]);
  });
}

/** σ of a prediction with gradient g under parameter σ and correlation ρ: √(gᵀ Σ g). */
export function propagate(g: readonly number[], sigma: readonly number[], correlation: readonly number[][]): number {
  let v = 0;
  for (let a = 0; a < g.length; a++) for (let b = 0; b < g.length; b++) v += g[a] * g[b] * sigma[a] * sigma[b] * correlation[a][b];
  return Math.sqrt(v);
}
