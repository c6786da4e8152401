/**
 * `npm run bondgraph -- simulate` and `-- export`: the thesis's figure 4.15 simulated from the command
 * line ends at the C plant's voltage and distance; the JSON names states and outputs; usage, refusals
 * and exit codes are those --help states.
 */
import { execFile } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { Plant } from '../src/sim/plant.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { core, relDiff } from './helpers.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const tsx = `${root}node_modules/.bin/tsx`;
const dir = mkdtempSync(join(tmpdir(), 'bg-cli-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

function run(...args: string[]): Promise<{ code: number; out: string; err: string }> {
  return new Promise((resolve) => {
    execFile(tsx, [`${root}src/cli/bondgraph.ts`, ...args], { cwd: root, encoding: 'utf8', timeout: 120_000 }, (error, out, err) => {
      resolve({ code: error ? Number(error.code) : 0, out, err });
    });
  });
}

describe.concurrent('bondgraph simulate / export', () => {
  it('simulate fig4-15.json --t-end 3000 --json: the C16 voltage and the distance are the C plant\'s', async () => {
    const r = await run('simulate', 'public/bondgraphs/fig4-15.json', '--t-end', '3000', '--json', '--outputs', 'f7,q7,e16');
    expect(r.code, r.err).toBe(0);
    const out = JSON.parse(r.out);
    expect(out.plantScenario).toBe('thesis-s1-battery-70');
    expect(Object.keys(out.states)).toEqual(['p3', 'q16']);
    const s = findScenario('thesis-s1-battery-70')!;
    const plant = new Plant(core, { ...s.settings, rtol: 1e-13 });
    plant.setGradeTable([0], [0]);
    plant.reset();
    plant.advanceAdaptive(3000);
    expect(relDiff(out.voltage_v, plant.read('voltage_v'))).toBeLessThan(1e-6);
    expect(relDiff(out.outputs.q7, plant.read('distance_m'))).toBeLessThan(1e-6);
    expect(relDiff(out.outputs.f7, plant.read('speed_mps'))).toBeLessThan(1e-6);
    plant.destroy();
    expect(out.ledger.residualRel).toBeLessThan(1e-8);
  });

  it('simulate prints a readable report by default, with the C16 voltage', async () => {
    const r = await run('simulate', 'public/bondgraphs/fig4-16.json', '--t-end', '60');
    expect(r.code, r.err).toBe(0);
    expect(r.out).toMatch(/^Final states:\n {2}p3 = /m);
    expect(r.out).toMatch(/^C16 voltage: 49\.\d+ V$/m);
    expect(r.out).toMatch(/Energy ledger: sources .* relative\)/);
  });

  it('simulate --initial and a textbook file; export --format python prints the script', async () => {
    const r = await run('simulate', 'src/sim/bondgraph/textbook/coulomb-mass.json', '--initial', 'p2=10', '--json');
    expect(r.code, r.err).toBe(0);
    // v0 = 1 m/s: stops at m·v0²/(2·Fc) = 10/(2·29.43)
    expect(relDiff(JSON.parse(r.out).displacements.q2, 10 / (2 * 29.43))).toBeLessThan(1e-5);
    const py = await run('export', 'public/bondgraphs/fig4-11.json', '--format', 'python');
    expect(py.code).toBe(0);
    expect(py.out).toMatch(/^#!\/usr\/bin\/env python3\n/);
    expect(py.out).toMatch(/solve_ivp/);
    const m = await run('export', 'public/bondgraphs/fig4-11.json', '--format', 'octave');
    expect(m.out).toMatch(/ode45/);
  });

  it('--help for each, and usage errors exit 2', async () => {
    for (const c of ['simulate', 'export']) {
      const h = await run(c, '--help');
      expect(h.code).toBe(0);
      expect(h.out).toMatch(new RegExp(`^usage: npm run --silent bondgraph -- ${c} FILE`));
    }
    expect((await run('bondgraph-typo')).code).toBe(2);
    const bad = await run('simulate', 'public/bondgraphs/fig4-11.json', '--t-end', 'soon');
    expect(bad.code).toBe(2);
    expect(bad.err).toMatch(/--t-end must be a number \(got "soon"\)/);
    expect((await run('export', 'public/bondgraphs/fig4-11.json')).err).toMatch(/--format python\|octave is required/);
    expect((await run('simulate', 'public/bondgraphs/fig4-11.json', '--plant-scenario', 'nope')).err).toMatch(/unknown --plant-scenario "nope"/);
  });

  it('a graph that cannot be simulated exits 1 with the element named', async () => {
    const file = join(dir, 'loop.json');
    writeFileSync(
      file,
      JSON.stringify({
        elements: [
          { id: 'Se1', type: 'Se', position: { x: 0, y: 0 } },
          { id: 'J1', type: '1', position: { x: 1, y: 0 } },
          { id: 'Ra', type: 'R', parameters: { resistance: 2 }, position: { x: 2, y: 0 } },
          { id: 'J0', type: '0', position: { x: 3, y: 0 } },
          { id: 'Rb', type: 'R', parameters: { resistance: 3 }, position: { x: 4, y: 0 } },
          { id: 'Rc', type: 'R', parameters: { resistance: 6 }, position: { x: 5, y: 0 } },
        ],
        bonds: [[1, 'Se1', 'J1'], [2, 'J1', 'Ra'], [3, 'J1', 'J0'], [4, 'J0', 'Rb'], [5, 'J0', 'Rc']].map(([number, from, to]) => ({ number, from, to })),
      }),
    );
    const r = await run('simulate', file);
    expect(r.code).toBe(1);
    expect(r.err).toMatch(/algebraic loop at Ra/);
    expect(r.out).toBe('');
  });
});
