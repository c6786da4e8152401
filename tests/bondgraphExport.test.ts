/**
 * The exported scripts reproduce the page's run: each graph is simulated here (simulateBondGraph, the
 * code the panel's worker runs) and exported as Python (SciPy's solve_ivp, DOP853) and, where GNU
 * Octave is installed, as an Octave script (ode45); the script is run and its printed final states and
 * outputs must equal the run's to 1e-6 relative (of the value, or of the largest value that state or
 * output took, for one that ends near zero). CI installs python3-scipy (.ci/run), so there the Python
 * half always runs; locally it is skipped, saying so, only when SciPy is missing.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { exportScript } from '../src/sim/bondgraph/export/index.ts';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { simulateBondGraph, type SimulateOptions, type SimulationResult } from '../src/sim/bondgraph/simulate/index.ts';
import { plantColumns, plantReplay, PLANT_SOURCE_OUTPUTS } from '../src/sim/bondgraph/simulate/plantRun.ts';
import { textbookGraph } from '../src/sim/bondgraph/textbook/index.ts';
import type { BondGraph } from '../src/sim/bondgraph/types.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { core } from './helpers.ts';

const PYTHON = '/usr/bin/python3';
const haveScipy = spawnSync(PYTHON, ['-c', 'import scipy.integrate'], { stdio: 'ignore' }).status === 0;
const haveOctave = spawnSync('octave', ['--version'], { stdio: 'ignore' }).status === 0;
if (!haveScipy) console.warn(`bondgraphExport: SKIPPING the Python export runs: ${PYTHON} cannot import scipy (apt-get install python3-scipy; CI installs it)`);

const shipped = (name: string) => parseBondGraph(readFileSync(fileURLToPath(new URL(`../public/bondgraphs/${name}`, import.meta.url)), 'utf8'), name);
const textbook = (id: string) => parseBondGraph(textbookGraph(id)!.json, `${id}.json`);
const dir = mkdtempSync(join(tmpdir(), 'bg-export-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

function cases(): [string, BondGraph, SimulateOptions][] {
  const s1 = findScenario('thesis-s1-battery-70')!;
  const run = plantColumns(core, { ...s1.settings, rtol: 1e-13 }, { distance_m: [0], angle_rad: [0] }, 1000, 100, [...PLANT_SOURCE_OUTPUTS]);
  const fig415 = shipped('fig4-15.json');
  const modulated: BondGraph = { ...fig415, elements: fig415.elements.map((e) => (e.id === 'MTF_g' ? { ...e, law: '1.2 + 0.4 * t / 60' } : e)) };
  return [
    ['fig4-15 replaying the plant (table sources)', fig415, { t_end_s: 1000, plant: run, ...plantReplay(fig415, 50), outputs: ['f7', 'q7', 'e16'] }],
    ['fig4-11 with a 12 V step', shipped('fig4-11.json'), { t_end_s: 2, sources: { Se1: { kind: 'step', at_s: 0.05, before: 0, after: 12 }, Se8: { kind: 'ramp', at_s: 1, start: 0, slope_per_s: -0.5 } } }],
    ['the geared DC motor (derivative causality)', textbook('dc-motor-gear'), {}],
    ['the Coulomb block (a nonlinear R)', textbook('coulomb-mass'), { outputs: ['f2', 'q2'] }],
    ['the hydraulic line (an R law of e)', textbook('hydraulic-line'), { t_end_s: 0.2 }],
    ['figure 4.15 with a modulated CVT (an MTF law of t)', modulated, { t_end_s: 30, initial: { q16: 43200 }, sources: { Se1: { kind: 'sine', amplitude: 20, frequency_hz: 0.2 } } }],
  ];
}

function expectSame(printed: { states: Record<string, number>; outputs: Record<string, number> }, sim: SimulationResult, what: string) {
  const scaleOf = (series: number[] | undefined, v: number) => Math.max(Math.abs(v), ...(series ?? []).map(Math.abs), 1e-300);
  for (const [k, name] of sim.states.entries()) {
    const v = sim.final.states[name];
    expect(Math.abs(printed.states[name] - v) / scaleOf(sim.stateSeries[k], v), `${what}: state ${name}`).toBeLessThan(1e-6);
  }
  for (const [k, name] of sim.outputs.entries()) {
    const v = sim.final.outputs[name];
    expect(printed.outputs[name], `${what}: output ${name} printed`).toBeTypeOf('number');
    expect(Math.abs(printed.outputs[name] - v) / scaleOf(sim.outputSeries[k], v), `${what}: output ${name}`).toBeLessThan(1e-6);
  }
}

describe.skipIf(!haveScipy)('the Python export reproduces the page run (needs python3-scipy)', () => {
  for (const [what, graph, opt] of cases()) {
    it(what, () => {
      const sim = simulateBondGraph(graph, opt);
      const file = join(dir, `${what.replace(/\W+/g, '_')}.py`);
      writeFileSync(file, exportScript(graph, 'python', opt));
      const printed = JSON.parse(execFileSync(PYTHON, [file], { encoding: 'utf8', timeout: 120_000 }));
      expect(printed.t_end_s).toBe(sim.t_end_s);
      expectSame(printed, sim, what);
    }, 130_000);
  }
});

describe.skipIf(!haveOctave)('the Octave export reproduces the page run (where GNU Octave is installed)', () => {
  for (const [what, graph, opt] of cases().filter(([w]) => !/hydraulic/.test(w))) {
    it(what, () => {
      const sim = simulateBondGraph(graph, opt);
      const file = join(dir, `${what.replace(/\W+/g, '_')}.m`);
      writeFileSync(file, exportScript(graph, 'octave', opt));
      const text = execFileSync('octave', ['--no-gui', '--quiet', '--no-window-system', file], { encoding: 'utf8', timeout: 300_000 });
      const values = Object.fromEntries([...text.matchAll(/^(\w+) = (\S+)$/gm)].map((m) => [m[1], Number(m[2])]));
      const states = Object.fromEntries(sim.states.map((s) => [s, values[s]]));
      expectSame({ states, outputs: values }, sim, what);
    }, 310_000);
  }
});

describe('the Octave script is also a MATLAB script (R2016b+)', () => {
  // MATLAB refuses a script whose functions come before its code, and Octave one whose functions
  // come after it; so the script has none, only anonymous functions. MATLAB is not installed here:
  // this checks the constructs that are Octave-only, the run itself is checked in Octave above.
  for (const [what, graph, opt] of cases()) {
    it(`${what}: no function blocks and no Octave-only syntax`, () => {
      const m = exportScript(graph, 'octave', opt);
      const code = m.split('\n').filter((l) => !/^\s*%/.test(l)).join('\n');
      expect(code).not.toMatch(/^\s*function\b/m);
      expect(code).not.toMatch(/^1;$/m);
      expect(code).not.toMatch(/(?<!f)printf\(/);
      expect(code).not.toMatch(/\bend(if|for|while|function)\b|!=|\+=|\+\+|^\s*#|\bglobal\b|"/m);
      // every anonymous function is defined before the line that first calls it
      const defined = new Map([...code.matchAll(/^(\w+) = @/gm)].map((d) => [d[1], code.slice(0, d.index).split('\n').length]));
      for (const [name, line] of defined) {
        const first = code.split('\n').findIndex((l) => new RegExp(`\\b${name}\\(`).test(l) && !l.startsWith(`${name} = `));
        if (first >= 0) expect(first + 1, `${what}: ${name} used before it is defined`).toBeGreaterThan(line);
      }
    });
  }
});

describe.skipIf(!haveOctave)('the Octave script names a modulus that its causality divides by when it is 0', () => {
  it("figure 4.15 with MTF_g's modulus law 0: the run stops with MTF_g named", () => {
    const fig415 = shipped('fig4-15.json');
    const zero: BondGraph = { ...fig415, elements: fig415.elements.map((e) => (e.id === 'MTF_g' ? { ...e, law: '0 * t' } : e)) };
    const file = join(dir, 'zero_modulus.m');
    writeFileSync(file, exportScript(zero, 'octave', { t_end_s: 1, initial: { q16: 43200 }, sources: { Se1: { kind: 'constant', value: 10 } } }));
    const r = spawnSync('octave', ['--no-gui', '--quiet', '--no-window-system', file], { encoding: 'utf8', timeout: 120_000 });
    expect(r.stdout).not.toMatch(/^p3 = /m);
    expect(r.stderr).toContain("MTF_g's modulus is 0, and its causality divides by it");
  }, 130_000);
});

describe('the scripts say what they are', () => {
  it('the Octave script states A, B, C, D as Appendix B.2 does, and both name the states and outputs', () => {
    const g = shipped('fig4-15.json');
    const m = exportScript(g, 'octave', { initial: { q16: 43200 } });
    expect(m).toMatch(/^A = reshape\(\[/m);
    expect(m).toMatch(/states x: p3, q16/);
    expect(m).toMatch(/dp3\/dt = /);
    const py = exportScript(g, 'python', { initial: { q16: 43200 } });
    expect(py).toMatch(/solve_ivp/);
    expect(py).toMatch(/outputs \(f1, f7, f16, q16\)/);
    // no eval of anything: laws are transcribed, not interpreted
    expect(py).not.toMatch(/\beval\(|\bexec\(/);
  });
});
