/**
 * Figure 4.15 simulated from its graph, with the sources replaying the C plant's own bond efforts
 * (plant-output sources e1, e4, e8, e12), against the C plant on thesis-s1-battery-70: distance
 * (q7 = ∫ f7 dt, the bike's displacement) and battery voltage (e16 = q16/Cb) over time, to 1e-6
 * relative. The plant integrates with its own RK45 (native/) at rtol 1e-13; the simulator knows
 * nothing of it but the columns it replays.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { isPlantGraph, PLANT_SOURCE_OUTPUTS, plantColumns, plantReplay } from '../src/sim/bondgraph/simulate/plantRun.ts';
import { simulateBondGraph } from '../src/sim/bondgraph/simulate/index.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { core, relDiff } from './helpers.ts';

const graphFile = (name: string) => parseBondGraph(readFileSync(fileURLToPath(new URL(`../public/bondgraphs/${name}`, import.meta.url)), 'utf8'), name);

describe('figure 4.15 simulated against the C plant', () => {
  for (const file of ['fig4-15.json', 'fig4-16.json']) {
    it(`${file} agrees in distance and voltage over thesis-s1-battery-70 to 1e-6 relative`, () => {
      const scenario = findScenario('thesis-s1-battery-70')!;
      const t_end = 15000;
      const run = plantColumns(core, { ...scenario.settings, rtol: 1e-13 }, { distance_m: [0], angle_rad: [0] }, t_end, 100, [...PLANT_SOURCE_OUTPUTS, 'distance_m', 'voltage_v']);
      expect(run.t_s.at(-1), 'the plant runs the whole horizon').toBe(t_end);
      const graph = graphFile(file);
      expect(isPlantGraph(graph)).toBe(true);
      const sim = simulateBondGraph(graph, { t_end_s: t_end, samples: 150, plant: run, ...plantReplay(graph, scenario.settings.start_voltage_v!), outputs: ['q7', 'e16'] });
      expect(sim.t_s.length).toBe(151);
      let worstD = 0, worstV = 0;
      for (let k = 1; k < sim.t_s.length; k++) {
        const j = run.t_s.indexOf(sim.t_s[k]);
        expect(j, `plant sample at ${sim.t_s[k]} s`).toBeGreaterThan(0);
        worstD = Math.max(worstD, relDiff(sim.outputSeries[0][k], run.columns.distance_m[j]));
        worstV = Math.max(worstV, relDiff(sim.outputSeries[1][k], run.columns.voltage_v[j]));
      }
      // the run is not trivial: the bike covers kilometres and the battery drains
      expect(run.columns.distance_m.at(-1)!).toBeGreaterThan(10_000);
      expect(run.columns.voltage_v.at(-1)!).toBeLessThan(49);
      expect(sim.final.voltage_v).toBeCloseTo(run.columns.voltage_v.at(-1)!, 6);
      expect(worstD).toBeLessThan(1e-6);
      expect(worstV).toBeLessThan(1e-6);
      // the energy ledger closes: battery out = Re loss + frictions + rolling + kinetic change
      expect(sim.ledger.residualRel).toBeLessThan(1e-7);
      console.log(file, { worstD, worstV, ledger: sim.ledger.residualRel, steps: sim.stats.accepted });
    });
  }
});
