/**
 * The state equations derived from figure 4.15's graph, integrated exactly, against
 * the C plant over thesis-s1-battery-70 (flat, battery mode: the current stays
 * positive and the bike never stops, so the plant's clamps and Coulomb signs never
 * act and the model is exactly the graph's linear one).
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { analyseBondGraph } from '../src/sim/bondgraph/index.ts';
import { Plant } from '../src/sim/plant.ts';
import { core, relDiff } from './helpers.ts';

type M = number[][];
const mul = (a: M, b: M): M => a.map((row) => b[0].map((_, j) => row.reduce((s, v, k) => s + v * b[k][j], 0)));
const add = (a: M, b: M): M => a.map((row, i) => row.map((v, j) => v + b[i][j]));
const scale = (a: M, c: number): M => a.map((row) => row.map((v) => v * c));
const eye = (n: number): M => Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === j ? 1 : 0)));

/** e^A by scaling and squaring with a 30-term Taylor series (ample for these 3×3 matrices). */
function expm(a: M): M {
  const norm = Math.max(...a.map((r) => r.reduce((s, v) => s + Math.abs(v), 0)));
  const s = Math.max(0, Math.ceil(Math.log2(norm / 0.25)));
  const as = scale(a, 2 ** -s);
  let term = eye(a.length), sum = eye(a.length);
  for (let k = 1; k <= 30; k++) {
    term = scale(mul(term, as), 1 / k);
    sum = add(sum, term);
  }
  for (let k = 0; k < s; k++) sum = mul(sum, sum);
  return sum;
}

describe('figure 4.15 derived equations vs the C plant', () => {
  it('agree to 1e-9 relative over thesis-s1-battery-70', () => {
    const file = fileURLToPath(new URL('../public/bondgraphs/fig4-15.json', import.meta.url));
    const ss = analyseBondGraph(JSON.parse(readFileSync(file, 'utf8')), 'fig4-15.json').stateSpace!;
    expect(ss.states).toEqual(['p3', 'q16']);
    expect(ss.inputs).toEqual(['e1', 'e4', 'e8', 'e12']);
    const M_n = 40.257 * 9.81 + 700;
    const u = [0, -0.2806, -M_n * 0.0045, -0.58115]; // pedal, −Tfr, −Fh on the flat, −Tff
    const Bu = ss.B.map((row) => row.reduce((s, v, k) => s + v * u[k], 0));
    // x(t) = e^{Aug·t} [x0; 1] with Aug = [[A, B·u], [0, 0]]: exact for constant inputs.
    const aug: M = [[...ss.A[0], Bu[0]], [...ss.A[1], Bu[1]], [0, 0, 0]];
    const x0 = [[0], [50 * 864], [1]];
    const plant = new Plant(core, { rider_weight_n: 700, gear_ratio: 1.4, drive_mode: 0, rtol: 1e-13 });
    plant.setGradeTable([0], [0]);
    plant.reset();
    for (const t of [60, 600, 5000, 15000]) {
      plant.advanceAdaptive(t);
      expect(plant.status).toBe('running');
      const x = mul(expm(scale(aug, t)), x0);
      const p3 = plant.read('wheel_omega_radps') * 0.1194;
      const q16 = plant.read('voltage_v') * 864;
      expect(relDiff(p3, x[0][0]), `p3 at ${t} s`).toBeLessThan(1e-9);
      expect(relDiff(q16, x[1][0]), `q16 at ${t} s`).toBeLessThan(1e-9);
    }
    plant.destroy();
  });
});
