/**
 * The C plant's own step response, for the analysis panel's overlay on the plant's graphs
 * (figures 4.15, 4.16): the thesis plant (native/thesis.c, model_variant "thesis") run twice from
 * one operating point, once as it is and once with one source raised by δ, and
 *
 *     Δy(t) = (y_step(t) − y_base(t)) / δ          (output unit per input unit, e.g. m/s per N·m)
 *
 * for every output of the graph that the plant has. While the plant stays in one mode (moving
 * forward, battery current not clamped by the mode's diode) it is linear in these inputs, so Δy is
 * the zero-state unit-step response the linear model (stepResponse) draws, whatever δ and the
 * operating point: the overlay is the plant's check on the graph's equations, not a copy of them.
 * A run that leaves the mode (comes to rest, clamps, stops) is reported with the time it did.
 *
 * How each source is posed to the plant, as a change of its settings (native/plant.h), with s the
 * sign of the graph's effort against the plant's e_k (plantBonds.ts, from the equations):
 *   Se1  e1 = pedal torque (N·m)            pedal_torque_nm += s·δ,  δ = 1 N·m
 *   Se4  e4 = −Tfr while moving forward      tfr_nm −= s·δ,           δ = 0.1 N·m (less than Tfr)
 *   Se12 e12 = −Tff while moving forward     tff_nm −= s·δ,           δ = 0.1 N·m
 *   Se8  e8 = −Fh = −M·(sin θ + crr·cos θ)   the road angle θ solving M·(sin θ + crr·cos θ) = Fh0 − s·δ
 *        (exactly, so −Fh rises by δ = 1 N with crr and M as they are)
 * The plant is set from the graph's parameters: α (GY_alpha), Re (R15), Cb (C16), r (TF_r, with
 * TF_inv_r = 1/r), Jr (I3), Jf (I11), the gear ratio (MTF_g), and I7 = M, the weight in N that
 * the thesis variant uses as the mass (rider_weight_n = I7 − bike mass·g). A parameter the plant
 * cannot take (out of its range, or TF_inv_r ≠ 1/r) is named and nothing is overlaid.
 *
 * Operating point: a steady cruise on a level road, the speed where the drive meets the friction
 * (ω = (V0 + Re·(P/g − Tf)/α)/α, Tf = Tfr + Tff + r·M·crr). A graph whose f16 is the battery's
 * discharge current (figure 4.15) cruises as thesis-s1-battery-70 does (battery mode, 50 V, no
 * pedalling); one whose f16 is the charging current (figure 4.16) as thesis-s1-manual-g1.2 does
 * (manual mode, 40 V, 20 N·m pedalling, the battery charging). The runs use rtol 1e-12, no voltage
 * stops. Cost: two adaptive plant runs over the horizon, O(horizon·|λ|max) steps; the page runs it
 * in a worker (plantStepWorker.ts).
 */
import { Plant, type OutputName, type PlantStatus, type SettingName, type Settings, DRIVE_MODES, settingInfo } from '../../plant.ts';
import type { EbikeCore } from '../../wasm/ebikeCore.ts';
import { mapToPlant, type BondSign } from '../plantBonds.ts';
import type { BondGraph } from '../types.ts';
import { hasLaws } from './nonlinearModel.ts';

/** How one of the graph's sources is stepped in the plant. */
export interface PlantStepInput {
  element: string;
  /** Step size δ in the source's unit. */
  size: number;
  unit: string;
  /** The settings and road angle of the stepped run (over the base run's). */
  settings: Settings;
  grade_rad: number;
  /** What the step is in the plant's terms, for the page. */
  posed: string;
}

/** A graph output as plant outputs: scale · plant[output]. */
interface OutputMap {
  output: OutputName;
  scale: number;
}

export interface PlantStepSetup {
  ok: true;
  /** Settings of the base run (thesis variant, the graph's parameters, the operating point). */
  settings: Settings;
  grade_rad: number;
  /** Which cruise, in words (the scenario it follows). */
  operatingPoint: string;
  inputs: Map<string, PlantStepInput>;
  outputs: Map<string, OutputMap>;
}

export type PlantStepPlan = PlantStepSetup | { ok: false; reason: string };

/** Step sizes (source unit): small beside the cruise so neither run leaves its mode. */
export const PLANT_STEP_SIZES = { Se1: 1, Se4: 0.1, Se8: 1, Se12: 0.1 } as const;

const THESIS_RTOL = 1e-12;

function param(graph: BondGraph, id: string, name: string): number {
  return graph.elements.find((e) => e.id === id)!.parameters[name];
}

/** A setting the plant takes, or the reason it does not (naming the element it came from). */
function inRange(name: SettingName, value: number, from: string): string | undefined {
  const s = settingInfo(name);
  if (!Number.isFinite(value) || value < s.min || value > s.max) {
    return `${from} gives the plant's ${name} = ${value} ${s.unit}, outside its range ${s.min}–${s.max} ${s.unit}`;
  }
  return undefined;
}

/**
 * Whether the graph is the plant's, and how to pose its sources and read its outputs in the plant.
 * plantGraph: figure 4.15 as shipped (public/bondgraphs/fig4-15.json), the plant's own directions.
 * outputNames: the outputs to map (the derivation's, which default when the file names none).
 */
export function planPlantStep(graph: BondGraph, plantGraph: BondGraph, outputNames: readonly string[] = graph.outputs ?? []): PlantStepPlan {
  if (hasLaws(graph)) return { ok: false, reason: 'the graph has nonlinear laws of its own, and the C plant has none of them' };
  const mapping = mapToPlant(graph, plantGraph);
  if (!mapping.live) return { ok: false, reason: `the graph is not the plant's: ${mapping.reason}` };
  const signs = mapping.signs;
  const r = param(graph, 'TF_r', 'modulus');
  const invR = param(graph, 'TF_inv_r', 'modulus');
  if (Math.abs(invR * r - 1) > 1e-9) return { ok: false, reason: `TF_inv_r's modulus ${invR} is not 1/r = ${1 / r} (TF_r): the plant's front wheel turns at v/r` };
  const defaults = (n: SettingName) => settingInfo(n).default;
  const weight_n = param(graph, 'I7', 'inertance');
  const base: Settings = {
    model_variant: 0,
    alpha_nm_per_a: param(graph, 'GY_alpha', 'modulus'),
    re_ohm: param(graph, 'R15', 'resistance'),
    cb_f: param(graph, 'C16', 'capacitance'),
    wheel_radius_m: r,
    jr_kgm2: param(graph, 'I3', 'inertance'),
    jf_kgm2: param(graph, 'I11', 'inertance'),
    gear_ratio: param(graph, 'MTF_g', 'modulus'),
    rider_weight_n: weight_n - defaults('bike_mass_kg') * defaults('gravity_mps2'),
  };
  const from: Partial<Record<SettingName, string>> = {
    alpha_nm_per_a: 'GY_alpha',
    re_ohm: 'R15',
    cb_f: 'C16',
    wheel_radius_m: 'TF_r',
    jr_kgm2: 'I3',
    jf_kgm2: 'I11',
    gear_ratio: 'MTF_g',
    rider_weight_n: `I7 (M = bike mass·g + rider weight, the thesis's weight in N)`,
  };
  for (const [name, value] of Object.entries(base)) {
    const problem = from[name as SettingName] && inRange(name as SettingName, value, from[name as SettingName]!);
    if (problem) return { ok: false, reason: problem };
  }
  // The graph's discharge or charge convention picks the cruise (the sign of its f16 against the plant's i).
  const charging = signs.get(16)!.flow === -1;
  const V0 = charging ? 40 : 50;
  const pedal = charging ? 20 : 0;
  const mode = charging ? 'manual' : 'battery';
  const alpha = base.alpha_nm_per_a!, Re = base.re_ohm!, g = base.gear_ratio!;
  const Tfr = defaults('tfr_nm'), Tff = defaults('tff_nm'), crr = defaults('rolling_coeff');
  const Tf = Tfr + Tff + r * weight_n * crr;
  const omega0 = (V0 + (Re * (pedal / g - Tf)) / alpha) / alpha;
  if (!(omega0 > 0)) return { ok: false, reason: `with these parameters the bike does not cruise forward at ${V0} V (ω = ${omega0} rad/s), and the plant is linear only in forward motion` };
  const settings: Settings = {
    ...base,
    drive_mode: DRIVE_MODES.indexOf(mode),
    start_voltage_v: V0,
    pedal_torque_nm: pedal,
    start_speed_mps: r * omega0,
    stop_below_on: 0,
    stop_above_on: 0,
    max_time_s: settingInfo('max_time_s').max,
    max_distance_m: settingInfo('max_distance_m').max,
    rtol: THESIS_RTOL,
  };
  const speedProblem = inRange('start_speed_mps', settings.start_speed_mps!, 'the cruise speed');
  if (speedProblem) return { ok: false, reason: speedProblem };
  const operatingPoint = charging
    ? `a level cruise charging the battery, as thesis-s1-manual-g1.2 (manual mode, 40 V, pedal torque 20 N·m, ${fmt(settings.start_speed_mps!)} m/s)`
    : `a level cruise on the battery, as thesis-s1-battery-70 (battery mode, 50 V, no pedalling, ${fmt(settings.start_speed_mps!)} m/s)`;
  const s = (k: number) => signs.get(k)!.effort;
  const inputs = new Map<string, PlantStepInput>();
  const d1 = PLANT_STEP_SIZES.Se1, d4 = PLANT_STEP_SIZES.Se4, d8 = PLANT_STEP_SIZES.Se8, d12 = PLANT_STEP_SIZES.Se12;
  inputs.set('Se1', { element: 'Se1', size: d1, unit: 'N·m', settings: { pedal_torque_nm: pedal + s(1) * d1 }, grade_rad: 0, posed: `pedal torque ${pedal} → ${pedal + s(1) * d1} N·m` });
  inputs.set('Se4', { element: 'Se4', size: d4, unit: 'N·m', settings: { tfr_nm: Tfr - s(4) * d4 }, grade_rad: 0, posed: `rear friction Tfr ${Tfr} → ${fmt(Tfr - s(4) * d4)} N·m (e4 = −Tfr while the bike moves forward)` });
  inputs.set('Se12', { element: 'Se12', size: d12, unit: 'N·m', settings: { tff_nm: Tff - s(12) * d12 }, grade_rad: 0, posed: `front hub friction Tff ${Tff} → ${fmt(Tff - s(12) * d12)} N·m (e12 = −Tff while the bike moves forward)` });
  // M·(sin θ + crr·cos θ) = √(1 + crr²)·M·sin(θ + atan crr): the angle giving Fh0 − s·δ exactly.
  const Fh = weight_n * crr - s(8) * d8;
  const theta = Math.asin(Fh / (weight_n * Math.hypot(1, crr))) - Math.atan(crr);
  inputs.set('Se8', { element: 'Se8', size: d8, unit: 'N', settings: {}, grade_rad: theta, posed: `road angle 0 → ${fmt(theta)} rad, so Fh = M·(sin θ + crr·cos θ) goes from ${fmt(weight_n * crr)} to ${fmt(Fh)} N` });
  for (const [id, inp] of inputs) {
    for (const [name, value] of Object.entries(inp.settings)) {
      const problem = inRange(name as SettingName, value, `the step on ${id}`);
      if (problem) return { ok: false, reason: problem };
    }
  }
  const outputs = new Map<string, OutputMap>();
  for (const o of outputNames) {
    const m = /^([efpq])(\d+)$/.exec(o);
    if (!m) continue;
    const k = Number(m[2]);
    const sign: BondSign | undefined = signs.get(k);
    if (!sign) continue;
    if (m[1] === 'e' || m[1] === 'f') {
      outputs.set(o, { output: o as OutputName, scale: m[1] === 'e' ? sign.effort : sign.flow });
      continue;
    }
    // A storage's state from its co-energy variable: p = I·s·f (s = +1 when the bond points into it), q = C·e.
    const b = graph.bonds.find((x) => x.number === k)!;
    const el = [b.from, b.to].map((id) => graph.elements.find((e) => e.id === id)!).find((e) => e.type === (m[1] === 'p' ? 'I' : 'C'))!;
    if (m[1] === 'p') outputs.set(o, { output: `f${k}` as OutputName, scale: el.parameters.inertance * (b.to === el.id ? 1 : -1) * sign.flow });
    else outputs.set(o, { output: `e${k}` as OutputName, scale: el.parameters.capacitance * sign.effort });
  }
  return { ok: true, settings, grade_rad: 0, operatingPoint, inputs, outputs };
}

const fmt = (x: number) => String(Number(x.toPrecision(6)));

export interface PlantStepResult {
  element: string;
  size: number;
  unit: string;
  posed: string;
  operatingPoint: string;
  t_s: number[];
  /** Δy per unit input for each graph output the plant has, by output name; cut short where a run stopped. */
  y: Record<string, number[]>;
  /** The first sample where a run had left the mode in which the plant is linear (came to rest, clamped, stopped). */
  leftLinear?: { t_s: number; why: string };
}

const MOTION_WHY = 'the bike stopped moving forward (friction then holds it, not a constant torque)';

/** One plant run sampled at t_s: the mapped outputs, and the first sample where it left its mode. */
function runPlant(core: EbikeCore, settings: Settings, grade_rad: number, t_s: readonly number[], outs: Map<string, OutputMap>) {
  const plant = new Plant(core, settings);
  try {
    plant.setGradeTable([0], [grade_rad]);
    plant.reset();
    const cols: Record<string, number[]> = Object.fromEntries([...outs.keys()].map((n) => [n, []]));
    let left: { t_s: number; why: string } | undefined;
    for (const t of t_s) {
      let status: PlantStatus = plant.status;
      if (t > 0) status = plant.advanceAdaptive(t);
      const why =
        status !== 'running' ? `the plant stopped (${status})` : plant.read('motion') !== 1 ? MOTION_WHY : plant.read('current_clamped') !== 0 ? 'the battery current was clamped by the drive mode (its diode)' : undefined;
      if (why && !left) left = { t_s: t, why };
      // A stopped plant has no value at t; one that only left its mode runs on (the curves part there).
      if (status !== 'running') break;
      for (const [n, m] of outs) cols[n].push(m.scale * plant.read(m.output));
    }
    return { cols, left };
  } finally {
    plant.destroy();
  }
}

/** Δy(t) per unit step on `element`, sampled at t_s (s, from 0, increasing). */
export function plantStepResponse(core: EbikeCore, setup: PlantStepSetup, element: string, t_s: readonly number[]): PlantStepResult {
  const input = setup.inputs.get(element);
  if (!input) throw new Error(`the plant has no counterpart of the source ${element}`);
  const base = runPlant(core, setup.settings, setup.grade_rad, t_s, setup.outputs);
  const step = runPlant(core, { ...setup.settings, ...input.settings }, input.grade_rad, t_s, setup.outputs);
  const n = Math.min(...[...setup.outputs.keys()].map((o) => Math.min(base.cols[o].length, step.cols[o].length)), t_s.length);
  const y: Record<string, number[]> = {};
  for (const o of setup.outputs.keys()) y[o] = Array.from({ length: n }, (_, k) => (step.cols[o][k] - base.cols[o][k]) / input.size);
  const lefts = [base.left, step.left].filter((l) => l !== undefined);
  const leftLinear = lefts.sort((a, b) => a.t_s - b.t_s)[0];
  return { element, size: input.size, unit: input.unit, posed: input.posed, operatingPoint: setup.operatingPoint, t_s: t_s.slice(0, n), y, ...(leftLinear ? { leftLinear } : {}) };
}
