/**
 * Golden-data check that gcc's native build and Emscripten's wasm build of the
 * same C agree bit for bit on every scenario: all outputs and the recorded series.
 */
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { OUTPUTS } from '../src/sim/plantLayout.generated.ts';
import { Plant, type Settings } from '../src/sim/plant.ts';
import { SCENARIOS } from '../src/sim/scenarios.ts';
import { core } from './helpers.ts';

const nativeDir = fileURLToPath(new URL('../native/', import.meta.url));
const host = `${nativeDir}build/plant_host`;

beforeAll(() => {
  execFileSync('make', ['-s', '-C', nativeDir, 'build/plant_host'], { stdio: 'inherit' });
});

interface Golden {
  outputs: Map<string, number>;
  series: number[][];
}

function runNative(settings: Settings, grade: { distance_m: number[]; angle_rad: number[] }, run: string): Golden {
  const script = [
    ...Object.entries(settings).map(([k, v]) => `set ${k} ${v}`),
    `grade ${grade.distance_m.length}`,
    ...grade.distance_m.map((x, i) => `${x} ${grade.angle_rad[i]}`),
    'reset',
    'record 60',
    run,
    'print',
  ].join('\n');
  const text = execFileSync(host, { input: script, encoding: 'utf8' });
  const lines = text.trim().split('\n');
  const outputs = new Map<string, number>();
  const series: number[][] = [];
  let inSeries = false;
  for (const line of lines) {
    if (line.startsWith('series ')) inSeries = true;
    else if (line === 'error' || line.startsWith('error ')) inSeries = false;
    else if (inSeries) series.push(line.split(' ').map(Number));
    else {
      const [name, value] = line.split(' ');
      outputs.set(name, Number(value));
    }
  }
  return { outputs, series };
}

function runWasm(settings: Settings, grade: { distance_m: number[]; angle_rad: number[] }, run: string): Golden {
  const plant = new Plant(core, settings);
  plant.setGradeTable(grade.distance_m, grade.angle_rad);
  plant.reset();
  plant.record(60);
  if (run === 'adaptive') plant.advanceAdaptive();
  else while (plant.status === 'running') plant.advanceFixed(Number(run.split(' ')[1]), 1000);
  const outputs = new Map(OUTPUTS.map((name) => [name as string, plant.read(name)]));
  const s = plant.series();
  const series = Array.from({ length: s.rows }, (_, r) =>
    Array.from(s.data.subarray(r * s.columns.length, (r + 1) * s.columns.length)),
  );
  plant.destroy();
  return { outputs, series };
}

const cases = SCENARIOS.flatMap((s) =>
  [0, 1].flatMap((model) => ['adaptive', 'fixed 0.05'].map((run) => [s.id, model, run] as const)),
);

describe('native (gcc) and wasm (emcc) agree bit for bit', () => {
  it.each(cases)('%s, variant %d, %s', (id, model, run) => {
    const scenario = SCENARIOS.find((s) => s.id === id)!;
    const settings = { ...scenario.settings, model_variant: model };
    const grade = loadLibraryRoute(scenario.routeId).grade;
    const native = runNative(settings, grade, run);
    const wasm = runWasm(settings, grade, run);
    expect(native.outputs.size).toBe(OUTPUTS.length);
    for (const [name, value] of native.outputs) {
      expect(Object.is(wasm.outputs.get(name), value), `${name}: wasm ${wasm.outputs.get(name)} native ${value}`).toBe(
        true,
      );
    }
    expect(wasm.series.length).toBe(native.series.length);
    expect(wasm.series.length).toBeGreaterThan(10);
    for (let r = 0; r < native.series.length; r++) {
      for (let c = 0; c < native.series[r].length; c++) {
        if (!Object.is(wasm.series[r][c], native.series[r][c])) {
          expect.fail(`series row ${r} column ${c}: wasm ${wasm.series[r][c]} native ${native.series[r][c]}`);
        }
      }
    }
  });
});
