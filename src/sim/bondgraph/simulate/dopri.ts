/**
 * Dormand–Prince 5(4) with error control (Hairer, Nørsett & Wanner, "Solving ODEs I", §II.4–5):
 * seven stages, first-same-as-last, the 5th-order solution advanced and the embedded 4th-order one
 * used for the error estimate
 *
 *     err = √( (1/n) Σ ((y5_i − y4_i) / (atol_i + rtol·max(|y_i|, |y5_i|)))² ),
 *
 * a step accepted when err ≤ 1 and the next h = h·min(5, max(0.2, 0.9·err^(−1/5))). Steps never
 * cross a stop time (a source's step or table point, an output sample), so a discontinuity in the
 * inputs is met at a step boundary and costs no step-size collapse. The state is plain arrays;
 * nothing here knows about bond graphs.
 */

export type Rhs = (t: number, y: Float64Array, dy: Float64Array) => void;

export interface DopriOptions {
  rtol: number;
  /** Absolute tolerance per component (same length as y). */
  atol: Float64Array;
  /** Most steps (accepted + rejected); past it `StepLimitError`. */
  maxSteps: number;
  /** Smallest step relative to |t|, below which the run stops as stiff or singular. */
  minStepRel?: number;
}

export class StepLimitError extends Error {
  constructor(
    message: string,
    readonly t: number,
  ) {
    super(message);
    this.name = 'StepLimitError';
  }
}

const C2 = 1 / 5, C3 = 3 / 10, C4 = 4 / 5, C5 = 8 / 9;
const A21 = 1 / 5;
const A31 = 3 / 40, A32 = 9 / 40;
const A41 = 44 / 45, A42 = -56 / 15, A43 = 32 / 9;
const A51 = 19372 / 6561, A52 = -25360 / 2187, A53 = 64448 / 6561, A54 = -212 / 729;
const A61 = 9017 / 3168, A62 = -355 / 33, A63 = 46732 / 5247, A64 = 49 / 176, A65 = -5103 / 18656;
const A71 = 35 / 384, A73 = 500 / 1113, A74 = 125 / 192, A75 = -2187 / 6784, A76 = 11 / 84;
// error coefficients: b5 − b4
const E1 = 71 / 57600, E3 = -71 / 16695, E4 = 71 / 1920, E5 = -17253 / 339200, E6 = 22 / 525, E7 = -1 / 40;

export class Dopri {
  readonly n: number;
  private readonly k: Float64Array[];
  private readonly tmp: Float64Array;
  private readonly ynew: Float64Array;
  private fsal = false;
  h = 0;
  accepted = 0;
  rejected = 0;

  constructor(
    private readonly f: Rhs,
    readonly y: Float64Array,
    public t: number,
    private readonly opt: DopriOptions,
  ) {
    this.n = y.length;
    this.k = Array.from({ length: 7 }, () => new Float64Array(this.n));
    this.tmp = new Float64Array(this.n);
    this.ynew = new Float64Array(this.n);
  }

  /** Forgets the stored first stage: the right-hand side jumps at the current time (an input's step). */
  restart(): void {
    this.fsal = false;
  }

  /** Hairer's starting step from the first derivative (ODEs I, §II.4). */
  private initialStep(span: number): number {
    const { y, n, opt } = this;
    this.f(this.t, y, this.k[0]);
    this.fsal = true;
    let d0 = 0, d1 = 0;
    for (let i = 0; i < n; i++) {
      const sc = opt.atol[i] + opt.rtol * Math.abs(y[i]);
      d0 += (y[i] / sc) ** 2;
      d1 += (this.k[0][i] / sc) ** 2;
    }
    d0 = Math.sqrt(d0 / Math.max(n, 1));
    d1 = Math.sqrt(d1 / Math.max(n, 1));
    const h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * (d0 / d1);
    return Math.min(h0, span);
  }

  /**
   * Advances to exactly tStop (≤ the next discontinuity). `onStep` sees each accepted step and may
   * throw to stop (a cancel or a budget).
   */
  advanceTo(tStop: number, onStep?: () => void): void {
    const { n, k, y, tmp, ynew, opt, f } = this;
    if (!(tStop > this.t)) return;
    if (this.h <= 0) this.h = this.initialStep(tStop - this.t);
    if (!this.fsal) {
      f(this.t, y, k[0]);
      this.fsal = true;
    }
    const minRel = opt.minStepRel ?? 1e-14;
    while (this.t < tStop) {
      if (tStop - this.t <= 1e-13 * Math.max(1, Math.abs(tStop))) {
        // closer than rounding: the state at t is the state at tStop
        this.t = tStop;
        break;
      }
      if (this.accepted + this.rejected >= opt.maxSteps) {
        throw new StepLimitError(`the integrator took ${opt.maxSteps.toLocaleString('en-US')} steps by t = ${this.t.toPrecision(6)} s (the limit): the graph is stiff there, or a law switches abruptly`, this.t);
      }
      const last = this.t + this.h * (1 + 1e-9) >= tStop;
      const h = last ? tStop - this.t : this.h;
      if (h <= minRel * Math.max(Math.abs(this.t), 1e-300) || h <= 0) {
        throw new StepLimitError(`the step size fell to ${h.toExponential(2)} s at t = ${this.t.toPrecision(6)} s: the equations are singular or stiff there`, this.t);
      }
      const t = this.t;
      for (let i = 0; i < n; i++) tmp[i] = y[i] + h * A21 * k[0][i];
      f(t + C2 * h, tmp, k[1]);
      for (let i = 0; i < n; i++) tmp[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
      f(t + C3 * h, tmp, k[2]);
      for (let i = 0; i < n; i++) tmp[i] = y[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
      f(t + C4 * h, tmp, k[3]);
      for (let i = 0; i < n; i++) tmp[i] = y[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
      f(t + C5 * h, tmp, k[4]);
      for (let i = 0; i < n; i++) tmp[i] = y[i] + h * (A61 * k[0][i] + A62 * k[1][i] + A63 * k[2][i] + A64 * k[3][i] + A65 * k[4][i]);
      f(t + h, tmp, k[5]);
      for (let i = 0; i < n; i++) ynew[i] = y[i] + h * (A71 * k[0][i] + A73 * k[2][i] + A74 * k[3][i] + A75 * k[4][i] + A76 * k[5][i]);
      f(t + h, ynew, k[6]);
      let err = 0;
      for (let i = 0; i < n; i++) {
        const e = h * (E1 * k[0][i] + E3 * k[2][i] + E4 * k[3][i] + E5 * k[4][i] + E6 * k[5][i] + E7 * k[6][i]);
        const sc = opt.atol[i] + opt.rtol * Math.max(Math.abs(y[i]), Math.abs(ynew[i]));
        err += (e / sc) ** 2;
      }
      err = Math.sqrt(err / Math.max(n, 1));
      if (!Number.isFinite(err)) err = 1e10;
      const factor = err === 0 ? 5 : Math.min(5, Math.max(0.2, 0.9 * err ** -0.2));
      if (err <= 1) {
        this.accepted++;
        y.set(ynew);
        k[0].set(k[6]);
        this.t = last ? tStop : t + h;
        // A step shortened to land on tStop says nothing about the step the solution allows.
        this.h = last && h < this.h ? this.h : h * factor;
        onStep?.();
      } else {
        this.rejected++;
        this.h = h * Math.max(0.2, factor);
      }
    }
  }
}
