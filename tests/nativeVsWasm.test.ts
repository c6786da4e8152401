/**
 * Golden-data check that gcc's native build and Emscripten's wasm build of the
 * same C agree bit for bit on every scenario: all outputs and the recorded series.
 */
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { OUTPUTS } from '../src/sim/plantLayout.generated.ts';
import { Board, eb1Line, Rig, type BoardKey } from '../src/sim/board.ts';
import { Plant, type SettingName, type Settings } from '../src/sim/plant.ts';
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

/* The road model (model_variant 2) on reconstructed test drive 1 with its stop signs, a
 * heading that turns through the compass, two surfaces and wind: every element on, in each
 * drive mode, adaptive and fixed. */
interface RoadTables {
  grade: Grade;
  stops: number[];
  heading: { distance_m: number[]; heading_rad: number[] };
  surface: { distance_m: number[]; crr: number[] };
}

function roadTables(): RoadTables {
  const route = loadLibraryRoute('reconstructed-test-drive-1');
  const length = route.length_m ?? 19000;
  const hx = Array.from({ length: 32 }, (_, k) => (length * k) / 31);
  return {
    grade: route.grade,
    stops: route.stops_m ?? [],
    heading: { distance_m: hx, heading_rad: hx.map((_, k) => 0.37 * k) },
    surface: { distance_m: [3000, 9000, 12000], crr: [0.009, 0.005, 0.012] },
  };
}

function runRoadNative(settings: Settings, t: RoadTables, run: string): Golden {
  const rows = (name: string, xs: number[], ys?: number[]) => [
    `${name} ${xs.length}`,
    ...xs.map((x, i) => (ys ? `${x} ${ys[i]}` : `${x}`)),
  ];
  const script = [
    ...Object.entries(settings).map(([k, v]) => `set ${k} ${v}`),
    ...rows('grade', t.grade.distance_m, t.grade.angle_rad),
    ...rows('stops', t.stops),
    ...rows('heading', t.heading.distance_m, t.heading.heading_rad),
    ...rows('surface', t.surface.distance_m, t.surface.crr),
    'reset',
    'record 60',
    run,
    'print',
  ].join('\n');
  const text = execFileSync(host, { input: script, encoding: 'utf8', maxBuffer: 1 << 26 });
  const outputs = new Map<string, number>();
  const series: number[][] = [];
  let inSeries = false;
  for (const line of text.trim().split('\n')) {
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

function runRoadWasm(settings: Settings, t: RoadTables, run: string): Golden {
  const plant = new Plant(core, settings);
  plant.setGradeTable(t.grade.distance_m, t.grade.angle_rad);
  plant.setStops(t.stops);
  plant.setHeadingTable(t.heading.distance_m, t.heading.heading_rad);
  plant.setSurfaceTable(t.surface.distance_m, t.surface.crr);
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

const roadCases = [0, 1, 2, 3].flatMap((mode) => ['adaptive', 'fixed 0.05'].map((run) => [mode, run] as const));

describe('road model: native (gcc) and wasm (emcc) agree bit for bit', () => {
  it.each(roadCases)('test drive 1, drive mode %d, %s', (mode, run) => {
    const t = roadTables();
    const settings = {
      model_variant: 2,
      drive_mode: mode,
      max_distance_m: loadLibraryRoute('reconstructed-test-drive-1').length_m ?? 19000,
      headwind_mps: 1,
      wind_speed_mps: 3,
      wind_from_deg: 250,
      rider_power_w: 100,
      pas_level: 1,
      rider_shifts_cvt: 1,
      rider_speed_limit_mps: 8,
      rider_target_speed_mps: 8.5,
      battery_capacity_ah: 4,
      stop_below_on: 0,
      ctrl_regen_on: mode === 0 ? 1 : 0,
      rtol: 1e-8,
    } as Settings;
    const native = runRoadNative(settings, t, run);
    const wasm = runRoadWasm(settings, t, run);
    expect(native.outputs.size).toBe(OUTPUTS.length);
    for (const [name, value] of native.outputs) {
      expect(Object.is(wasm.outputs.get(name), value), `${name}: wasm ${wasm.outputs.get(name)} native ${value}`).toBe(
        true,
      );
    }
    expect(native.outputs.get('stops_made')).toBeGreaterThan(0);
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

/* The board in the loop (native/rig.c, board.c, protocol.c): one ride natively (rig_host)
 * and in wasm (Board, Rig) with keys pressed on the board and sent over its UART, gear
 * changes, relay dead times, new gains and noise on the line. Every plant output, the
 * board's state and every byte it sent agree exactly. */
const rigHost = `${nativeDir}build/rig_host`;

type Grade = { distance_m: number[]; angle_rad: number[] };
type RigStep =
  | ['set', SettingName, number]
  | ['board', 8 | 10, number]
  | ['reset']
  | ['key', BoardKey]
  | ['rx', string]
  | ['run', number, number];

function runRigNative(steps: RigStep[], grade: Grade): Map<string, string> {
  const script = [
    `grade ${grade.distance_m.length}`,
    ...grade.distance_m.map((x, i) => `${x} ${grade.angle_rad[i]}`),
    ...steps.map((s) => s.join(' ')),
    'print',
  ].join('\n');
  const text = execFileSync(rigHost, { input: `${script}\n`, encoding: 'utf8', maxBuffer: 1 << 28 });
  const out = new Map<string, string>();
  for (const line of text.split('\n')) {
    if (!line) continue;
    const at = line.indexOf(' ');
    out.set(line.slice(0, at), line.slice(at + 1));
  }
  return out;
}

/** The same script through the wasm module, printed as rig_host prints (numbers compared as doubles below). */
function runRigWasm(steps: RigStep[], grade: Grade): Map<string, string> {
  const plant = new Plant(core);
  const board = new Board(core);
  const rig = new Rig(core);
  const tx: number[] = [];
  const take = () => tx.push(...board.takeTx());
  try {
    plant.setGradeTable(grade.distance_m, grade.angle_rad);
    for (const s of steps) {
      if (s[0] === 'set') plant.set(s[1], s[2]);
      else if (s[0] === 'board') board.reset({ adc_bits: s[1], start_gear: s[2] });
      else if (s[0] === 'reset') {
        plant.reset();
        rig.reset();
      } else if (s[0] === 'key') rig.pressKey(s[1]);
      else if (s[0] === 'rx') board.rx(eb1Line(s[1]));
      else {
        // rig_host's chunks: 16 steps, then the bytes, so the board's queue never overflows.
        for (let done = 0; done < s[2]; done += 16) {
          rig.advance(plant, board, s[1], Math.min(16, s[2] - done));
          take();
        }
      }
    }
    take();
    const out = new Map<string, string>(OUTPUTS.map((name) => [name as string, String(plant.read(name))]));
    out.set('rig_time_s', String(rig.time_s));
    out.set('rig_passes', String(rig.passes));
    for (const k of ['mode', 'portb', 'screen', 'gear', 'setpoint_adc', 'position_adc', 'cvt_ratio', 'plant_mode'] as const) {
      out.set(`board_${k}`, String(board[k]));
    }
    out.set('board_rx_bad', String(board.rxBad_lines));
    const [l0, l1] = board.lcdRows();
    out.set('lcd0', l0);
    out.set('lcd1', l1);
    out.set('tx', tx.map((b) => b.toString(16).padStart(2, '0')).join(''));
    return out;
  } finally {
    rig.dispose();
    board.dispose();
    plant.destroy();
  }
}

describe('native and wasm agree bit for bit with the board in the loop', () => {
  beforeAll(() => {
    execFileSync('make', ['-s', '-C', nativeDir, 'build/rig_host'], { stdio: 'inherit' });
  });

  const ride = (start: RigStep[]): RigStep[] => [
    ...start,
    ['run', 0.05, 100],
    ['rx', 'EBK,2'],
    ['run', 0.05, 600],
    ['key', '1'],
    ['key', '6'],
    ['run', 0.05, 400],
    ['rx', 'EBK,3'],
    ['rx', 'EBZ,garbage'],
    ['run', 0.05, 300],
    ['rx', 'EBP,32,2,4'],
    ['rx', 'EBK,1'],
    ['rx', 'EBK,2'],
    ['run', 0.05, 1200],
    ['key', '0'],
    ['run', 0.05, 400],
    ['rx', 'EBQ'],
    ['run', 0.01, 100],
  ];
  const s3 = loadLibraryRoute(SCENARIOS.find((s) => s.id === 'thesis-s3-regen')!.routeId).grade;
  const cases: [string, RigStep[], Grade][] = [
    ['thesis variant, 8-bit board, flat, pedalling', ride([['board', 8, 3], ['set', 'pedal_torque_nm', 8], ['reset']]), { distance_m: [0], angle_rad: [0] }],
    ['corrected variant, 10-bit board from gear 5, scenario 3 road', ride([['set', 'model_variant', 1], ['board', 10, 5], ['reset']]), s3],
  ];
  it.each(cases)('%s', (_name, steps, grade) => {
    const native = runRigNative(steps, grade);
    const wasm = runRigWasm(steps, grade);
    expect([...wasm.keys()].sort()).toEqual([...native.keys()].sort());
    const text = new Set(['lcd0', 'lcd1', 'tx']);
    for (const [name, value] of native) {
      const w = wasm.get(name)!;
      if (text.has(name)) expect(w, name).toBe(value);
      else expect(Object.is(Number(w), Number(value)), `${name}: wasm ${w} native ${value}`).toBe(true);
    }
    // The ride did what the script says: moved, changed gear, drew and regenerated current.
    expect(Number(native.get('distance_m'))).toBeGreaterThan(10);
    expect(native.get('board_gear')).toBe('2'); // '1', '6' on the keypad, then '1', '2' over the UART
    expect(Number(native.get('battery_out_j'))).toBeGreaterThan(0);
    expect(native.get('tx')!.length).toBeGreaterThan(10000);
  });
});
