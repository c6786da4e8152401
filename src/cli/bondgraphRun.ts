/**
 * npm run bondgraph -- simulate FILE [options] and -- export FILE --format python|octave [options]:
 * the bond-graph simulator (src/sim/bondgraph/simulate) and its script export from the command line.
 * For the plant's graphs (figures 4.15, 4.16: Se1, Se4, Se8, Se12 and C:Cb on bond 16) the sources
 * replay a thesis scenario run in the C plant unless --plant-scenario none says otherwise, and q16
 * starts at the scenario's start voltage times Cb, so `simulate fig4-15.json` is the thesis's run.
 * Exit codes: 0 done, 1 the graph cannot be simulated (the message names the element), 2 a bad file or usage.
 */
import { parseBondGraph, BondGraphError } from '../sim/bondgraph/index.ts';
import { exportScript } from '../sim/bondgraph/export/index.ts';
import { simulateBondGraph, SimulationError, type SimulateOptions } from '../sim/bondgraph/simulate/index.ts';
import { isPlantGraph, PLANT_SOURCE_OUTPUTS, plantColumns, plantReplay } from '../sim/bondgraph/simulate/plantRun.ts';
import { loadEbikeNode } from '../sim/node/loadWasm.ts';
import { findScenario, SCENARIOS } from '../sim/scenarios.ts';

export const SIMULATE_USAGE = `usage: npm run --silent bondgraph -- simulate FILE [--t-end S] [--json] [options]

Simulates the bond graph in FILE (JSON, as public/bondgraphs/*.json or the panel's export) from t = 0
to --t-end with an adaptive Dormand-Prince 5(4) integrator, and prints the final states and outputs by
name, the energy ledger, and for the plant's graphs (figures 4.15, 4.16) the C16 battery voltage.
  --t-end S               end time in seconds (default: the file's simulation.t_end_s, else 10)
  --json                  one JSON object (states, outputs, displacements q<k>, voltage_v, ledger, stats)
  --initial NAME=VALUE    an initial state, e.g. --initial p2=20 (repeatable; over the file's)
  --outputs a,b,c         outputs to print: e<k>, f<k>, states, q<k> = integral of f<k> (default: the file's)
  --rtol R                relative tolerance (default 1e-9)
  --plant-scenario ID     for the plant's graphs: replay this scenario's bond efforts e1, e4, e8, e12 from
                          the C plant and start q16 at its start voltage (default thesis-s1-battery-70;
                          "none" uses the file's sources)
  --help                  this text
Exit codes: 0 simulated, 1 the graph cannot be simulated (the element is named), 2 a bad file or usage.`;

export const EXPORT_USAGE = `usage: npm run --silent bondgraph -- export FILE --format python|octave [options]

Prints the graph's model as a runnable script that reproduces "simulate" with the same options: Python
(NumPy, SciPy's solve_ivp) or GNU Octave (ode45), printing the same final states and outputs.
  --format python|octave  the script's language (required)
  --t-end S, --initial NAME=VALUE, --outputs a,b,c, --plant-scenario ID   as for simulate
  --help                  this text
Exit codes: 0 printed, 1 the graph cannot be simulated (the element is named), 2 a bad file or usage.`;

class Usage extends Error {}

interface RunArgs {
  file: string;
  json: boolean;
  format?: 'python' | 'octave';
  opt: SimulateOptions;
  plantScenario: string;
}

function parseArgs(args: string[], command: 'simulate' | 'export'): RunArgs {
  let file: string | undefined;
  let json = false;
  let format: RunArgs['format'];
  let plantScenario = 'thesis-s1-battery-70';
  const opt: SimulateOptions = {};
  const initial: Record<string, number> = {};
  const value = (k: number, name: string) => {
    const v = args[k + 1];
    if (v === undefined || v.startsWith('--')) throw new Usage(`${name} needs a value`);
    return v;
  };
  const number = (s: string, name: string) => {
    const v = Number(s);
    if (s.trim() === '' || !Number.isFinite(v)) throw new Usage(`${name} must be a number (got ${JSON.stringify(s)})`);
    return v;
  };
  for (let k = 0; k < args.length; k++) {
    const a = args[k];
    if (a === '--json' && command === 'simulate') json = true;
    else if (a === '--t-end') opt.t_end_s = number(value(k++, a), a);
    else if (a === '--rtol' && command === 'simulate') {
      opt.rtol = number(value(k++, a), a);
      if (!(opt.rtol > 0 && opt.rtol < 0.1)) throw new Usage('--rtol must be in (0, 0.1)');
    } else if (a === '--initial') {
      const m = /^([pq]\d+)=(.+)$/.exec(value(k++, a));
      if (!m) throw new Usage('--initial takes NAME=VALUE with NAME a state such as p2 or q16');
      initial[m[1]] = number(m[2], `--initial ${m[1]}`);
    } else if (a === '--outputs') opt.outputs = value(k++, a).split(',').map((s) => s.trim()).filter(Boolean);
    else if (a === '--plant-scenario') plantScenario = value(k++, a);
    else if (a === '--format' && command === 'export') {
      const f = value(k++, a);
      if (f !== 'python' && f !== 'octave') throw new Usage(`--format is python or octave (got ${JSON.stringify(f)})`);
      format = f;
    } else if (a.startsWith('--')) throw new Usage(`unknown option ${a}`);
    else if (file === undefined) file = a;
    else throw new Usage(`one FILE only (got ${JSON.stringify(a)} too)`);
  }
  if (file === undefined) throw new Usage('FILE is missing');
  if (command === 'export' && !format) throw new Usage('--format python|octave is required');
  if (plantScenario !== 'none' && !findScenario(plantScenario)) {
    throw new Usage(`unknown --plant-scenario ${JSON.stringify(plantScenario)} (known: none, ${SCENARIOS.map((s) => s.id).join(', ')})`);
  }
  if (Object.keys(initial).length) opt.initial = initial;
  return { file, json, format, opt, plantScenario };
}

/** For the plant's graphs: the scenario's plant run as sources, and its start charge. */
function withPlant(graph: ReturnType<typeof parseBondGraph>, a: RunArgs): SimulateOptions {
  if (a.plantScenario === 'none' || !isPlantGraph(graph)) return a.opt;
  const s = findScenario(a.plantScenario)!;
  const tEnd = a.opt.t_end_s ?? graph.simulation?.t_end_s ?? 10;
  const dt = Math.max(tEnd / 1000, 1e-3);
  const run = plantColumns(loadEbikeNode(), { ...s.settings, rtol: 1e-13 }, { distance_m: [0], angle_rad: [0] }, tEnd, dt, PLANT_SOURCE_OUTPUTS);
  const replay = plantReplay(graph, s.settings.start_voltage_v ?? 50);
  return { ...a.opt, plant: run, sources: replay.sources, initial: { ...replay.initial, ...(a.opt.initial ?? {}) } };
}

const fmt = (v: number) => (Math.abs(v) >= 1e-3 && Math.abs(v) < 1e7) || v === 0 ? v.toPrecision(10).replace(/\.?0+$/, '') : v.toExponential(9);

/** Runs a subcommand; returns the exit code. `text` is the graph file's content, `file` its name. */
export function runBondGraphCommand(command: 'simulate' | 'export', args: string[], read: (file: string) => string): number {
  if (args.includes('--help') || args.includes('-h')) {
    process.stdout.write(`${command === 'simulate' ? SIMULATE_USAGE : EXPORT_USAGE}\n`);
    return 0;
  }
  let a: RunArgs;
  try {
    a = parseArgs(args, command);
  } catch (e) {
    if (!(e instanceof Usage)) throw e;
    process.stderr.write(`${e.message}\n${command === 'simulate' ? SIMULATE_USAGE : EXPORT_USAGE}\n`);
    return 2;
  }
  let graph;
  try {
    graph = parseBondGraph(read(a.file), a.file);
  } catch (e) {
    if (!(e instanceof BondGraphError)) throw e;
    process.stderr.write(`${e.message}\n`);
    return 2;
  }
  try {
    const opt = withPlant(graph, a);
    if (command === 'export') {
      process.stdout.write(exportScript(graph, a.format!, opt));
      return 0;
    }
    const r = simulateBondGraph(graph, opt);
    const out = {
      file: a.file,
      name: r.name,
      t_end_s: r.t_end_s,
      states: r.final.states,
      outputs: r.final.outputs,
      ...(r.final.voltage_v !== undefined ? { voltage_v: r.final.voltage_v } : {}),
      displacements: r.final.displacements,
      ledger: r.ledger,
      stats: r.stats,
      ...(a.plantScenario !== 'none' && isPlantGraph(graph) ? { plantScenario: a.plantScenario } : {}),
    };
    if (a.json) {
      process.stdout.write(`${JSON.stringify(out, null, 2)}\n`);
      return 0;
    }
    const L = r.ledger;
    const lines = [
      `${r.name} (${a.file}), simulated to t = ${r.t_end_s} s${out.plantScenario ? `, sources replaying the plant's ${out.plantScenario}` : ''}`,
      '',
      'Final states:',
      ...Object.entries(r.final.states).map(([k, v]) => `  ${k} = ${fmt(v)}`),
      'Final outputs:',
      ...Object.entries(r.final.outputs).map(([k, v]) => `  ${k} = ${fmt(v)}`),
      ...(r.final.voltage_v !== undefined ? [`C16 voltage: ${fmt(r.final.voltage_v)} V`] : []),
      '',
      `Energy ledger: sources ${fmt(L.sourcesTotal_j)} J = dissipated ${fmt(L.dissipatedTotal_j)} J + stored ${fmt(L.storedTotal_j)} J (residual ${L.residual_j.toExponential(2)} J, ${L.residualRel.toExponential(2)} relative)`,
      `Integrator: ${r.stats.accepted} steps accepted, ${r.stats.rejected} rejected`,
    ];
    process.stdout.write(`${lines.join('\n')}\n`);
    return 0;
  } catch (e) {
    if (e instanceof SimulationError) {
      process.stderr.write(`${e.message}\n`);
      return 1;
    }
    if (e instanceof BondGraphError) {
      process.stderr.write(`${e.message}\n`);
      return 2;
    }
    throw e;
  }
}
