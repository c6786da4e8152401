/**
 * Round-off in the transfer function's coefficients (transfer.ts, COEFFICIENT_ROUNDOFF_TOL). On
 * figure 4.15, det A = A11·A22 − A12·A21 is exactly 0 by the closed form (A11 = −α²/(Re·Jr·bt),
 * A22 = −1/(Re·Cb), A12 = α/(Re·Cb·bt), A21 = α/(Re·Jr): both products are α²/(Re²·Jr·Cb·bt)), so
 * Δ(s) = s² + a1·s with no constant term, which the modes table shows as λ = 0; LeVerrier's
 * subtraction leaves −1.9e−20 there. The battery current's numerator is −(α/(Re·Jr))·b1·s, again
 * with no constant term (the current dies out as the bike and battery rebalance). The constant
 * terms that are real (the speed's, b1·(r/Jr)·(1/(Re·Cb)), 1.1e−7) and a stiff system's small but
 * genuine coefficients must stay.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { analyseBondGraph } from '../src/sim/bondgraph/index.ts';
import { transferFunction } from '../src/sim/bondgraph/transfer.ts';

const fig415 = analyseBondGraph(readFileSync(fileURLToPath(new URL('../public/bondgraphs/fig4-15.json', import.meta.url)), 'utf8'), 'fig4-15.json').stateSpace!;
const [alpha, Re, Jr, Jf, Cb, r, M] = [4.971, 20.0853, 0.1194, 0.1012, 864, 0.3345, 1094.92117];
const bt = 1 + (M * r * r) / Jr + Jf / Jr;

describe('transfer-function coefficients that are round-off are 0, the real ones stay', () => {
  it('figure 4.15: Δ(s) = s² + (α²/(Re·Jr·bt) + 1/(Re·Cb))·s, with no constant term', () => {
    const input = fig415.inputs.indexOf('e1');
    const tf = transferFunction(fig415.A, fig415.B, fig415.C, fig415.D, input, fig415.outputs.indexOf('f7'));
    expect(tf.denominator.length).toBe(3);
    expect(tf.denominator[0]).toBe(1);
    expect(tf.denominator[1]).toBeCloseTo(alpha ** 2 / (Re * Jr * bt) + 1 / (Re * Cb), 12);
    expect(tf.denominator[2]).toBe(0);
  });

  it('figure 4.15: battery current from pedal torque is −(α/(Re·Jr))·b1·s / Δ(s): its constant term is 0', () => {
    const input = fig415.inputs.indexOf('e1');
    const b1 = fig415.B[0][input];
    expect(b1 * 1.4 * bt).toBeCloseTo(1, 9); // B.2: e1 enters ṗ3 as (1/g)/bt, g = 1.4 wheel over pedal speed
    const tf = transferFunction(fig415.A, fig415.B, fig415.C, fig415.D, input, fig415.outputs.indexOf('f16'));
    expect(tf.numerator.length).toBe(2);
    expect(tf.numerator[0]).toBeCloseTo((-alpha / (Re * Jr)) * b1, 12);
    expect(tf.numerator[1]).toBe(0);
  });

  it('figure 4.15: the speed’s numerator keeps its small real constant term (r/Jr)·b1/(Re·Cb)', () => {
    const input = fig415.inputs.indexOf('e1');
    const b1 = fig415.B[0][input];
    const tf = transferFunction(fig415.A, fig415.B, fig415.C, fig415.D, input, fig415.outputs.indexOf('f7'));
    expect(tf.numerator.length).toBe(2);
    expect(tf.numerator[0]).toBeCloseTo((r / Jr) * b1, 12);
    expect(tf.numerator[1] / ((r / Jr) * b1 / (Re * Cb))).toBeCloseTo(1, 9);
  });

  it('a stiff system keeps genuine small coefficients: λ = −1e−6 and −1e4 give Δ(s) = s² + (1e4 + 1e−6)·s + 0.01', () => {
    const A = [
      [-1e-6, 0],
      [0, -1e4],
    ];
    const tf = transferFunction(A, [[1], [1]], [[1, 0]], [[0]], 0, 0);
    // LeVerrier forms it as a difference of terms near 1e8, so about 1e−8 of it is round-off: kept, not zeroed.
    expect(tf.denominator[2] / 0.01).toBeCloseTo(1, 5);
    expect(tf.denominator[1]).toBeCloseTo(1e4 + 1e-6, 9);
    // N(s) = s + 1e4: the output sees the slow state only.
    expect(tf.numerator).toEqual([1, 1e4]);
  });
});
