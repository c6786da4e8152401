/**
 * The Simulate section before any ride is recorded: plant-output sources hold the level battery
 * ride's efforts (e1 = 0, e4 = −Tfr, e8 = −M·crr, e12 = −Tff). Checked against the plant's settings
 * table, and by running figure 4.15 with them against the C plant on thesis-s1-battery-70 (which
 * moves forward all the way, so its e_k are these constants): distance and voltage to 1e-6.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { plantColumns, plantReplay, withoutRide } from '../src/sim/bondgraph/simulate/plantRun.ts';
import { simulateBondGraph } from '../src/sim/bondgraph/simulate/index.ts';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { core, relDiff } from './helpers.ts';

const graph = parseBondGraph(readFileSync(fileURLToPath(new URL('../public/bondgraphs/fig4-15.json', import.meta.url)), 'utf8'), 'fig4-15.json');
const setting = (n: string) => SETTINGS.find((s) => s.name === n)!.default;

describe('plant sources with no ride recorded', () => {
  it('hold the thesis constants and say so in one line', () => {
    const { sources, note } = withoutRide(graph, plantReplay(graph, 50).sources);
    // App. B.2: Tfr 0.2806 N·m, Tff 0.58115 N·m; §4.1.1 crr 0.0045 times the weight M = 40.257·9.81 + 700 N
    expect(setting('tfr_nm')).toBe(0.2806);
    expect(sources).toEqual({
      Se1: { kind: 'constant', value: 0 },
      Se4: { kind: 'constant', value: -0.2806 },
      Se8: { kind: 'constant', value: -(40.257 * 9.81 + 700) * 0.0045 },
      Se12: { kind: 'constant', value: -0.58115 },
    });
    expect(sources.Se8).toEqual({ kind: 'constant', value: expect.closeTo(-4.92715, 5) });
    expect(note).toBe('No ride recorded yet: Se1 at 0 N·m (no pedalling), Se4 at −0.2806 N·m (−Tfr), Se8 at −4.927 N (−M·crr, level road), Se12 at −0.5812 N·m (−Tff), as on the thesis\'s level battery ride (scenario 1); play a ride on the dashboard to drive them from the plant.');
    expect(note).not.toContain('\n');
  });

  it('keep other signals, scale a scaled plant source, and hold an output with no default at 0', () => {
    const { sources, note } = withoutRide(graph, { Se1: { kind: 'step', at_s: 1, before: 0, after: 5 }, Se4: { kind: 'plant', output: 'e4', scale: -2 }, Se8: { kind: 'plant', output: 'f7' } });
    expect(sources).toEqual({ Se1: { kind: 'step', at_s: 1, before: 0, after: 5 }, Se4: { kind: 'constant', value: 0.5612 }, Se8: { kind: 'constant', value: 0 } });
    expect(note).toMatch(/Se8 at 0 \(the plant's f7 has no default\)/);
    expect(withoutRide(graph, { Se1: { kind: 'constant', value: 3 } }).note).toBeUndefined();
  });

  it('make figure 4.15 the C plant\'s own thesis-s1-battery-70 run (distance and voltage to 1e-6)', () => {
    const scenario = findScenario('thesis-s1-battery-70')!;
    const t_end = 600;
    const run = plantColumns(core, { ...scenario.settings, rtol: 1e-13 }, { distance_m: [0], angle_rad: [0] }, t_end, 60, ['distance_m', 'voltage_v', 'speed_mps']);
    expect(run.t_s.at(-1)).toBe(t_end);
    const replay = plantReplay(graph, scenario.settings.start_voltage_v!);
    const sim = simulateBondGraph(graph, { t_end_s: t_end, samples: 10, initial: replay.initial, sources: withoutRide(graph, replay.sources).sources, outputs: ['q7', 'e16'] });
    let worstD = 0, worstV = 0;
    for (let k = 1; k < sim.t_s.length; k++) {
      const j = run.t_s.indexOf(sim.t_s[k]);
      expect(j).toBeGreaterThan(0);
      worstD = Math.max(worstD, relDiff(sim.outputSeries[0][k], run.columns.distance_m[j]));
      worstV = Math.max(worstV, relDiff(sim.outputSeries[1][k], run.columns.voltage_v[j]));
    }
    expect(run.columns.distance_m.at(-1)!).toBeGreaterThan(1000); // the bike rides off
    expect(worstD).toBeLessThan(1e-6);
    expect(worstV).toBeLessThan(1e-6);
    expect(sim.ledger.residualRel).toBeLessThan(1e-7);
  });
});
