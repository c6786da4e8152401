/**
 * The road model's bond graph (src/sim/bondgraph/roadGraph.ts, roadBonds.ts, roadLedger.ts):
 * the causality procedure accepts it for any in-range settings, the element set follows the
 * settings, and with the road model's outputs every 0- and 1-junction law holds to 1e-9 relative
 * and the bond powers are the ledger's rates. The outputs come from two independent places: a
 * reference operating point computed here from the road model's stated equations (native/road_*.h)
 * and, when public/wasm/ebike.wasm has the road model, the plant itself.
 */
import { describe, expect, it } from 'vitest';
import { loadEbikeNode } from '../src/sim/node/loadWasm.ts';
import { assignCausality, deriveStateSpace, parseBondGraph } from '../src/sim/bondgraph/index.ts';
import { docFromGraph, docToJson } from '../src/sim/bondgraph/editableGraph.ts';
import { junctionChecks } from '../src/sim/bondgraph/junctionLaws.ts';
import { mapToPlant, liveBondValues } from '../src/sim/bondgraph/plantBonds.ts';
import { RIDER_STATE_WALKING, roadBondValues, roadLiveTarget, type EffortFlow } from '../src/sim/bondgraph/roadBonds.ts';
import { readFileSync } from 'node:fs';
import { ALL_ON, buildRoadGraph, packR1_ohm, roadElementsOn, roadMass_kg, roadSettings, type RoadSettings } from '../src/sim/bondgraph/roadGraph.ts';
import { LEDGER_BY_ROAD_BOND, rcStored_j, roadLedgerBars } from '../src/sim/bondgraph/roadLedger.ts';
import { analyseForView } from '../src/sim/bondgraph/viewAnalysis.ts';
import { MODELS } from '../src/sim/models.ts';
import { OUTPUTS, SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { outputId, type OutputName, type Settings } from '../src/sim/plant.ts';
import type { BondGraph } from '../src/sim/bondgraph/types.ts';
import { seeded } from './seeded.ts';

const reparse = (g: BondGraph) => parseBondGraph(docToJson(docFromGraph(g)), g.fileName);
const ids = (g: BondGraph) => new Set(g.elements.map((e) => e.id));

describe('the road graph follows the settings', () => {
  it('with the defaults: a valid file, causality without conflicts, I_m dependent on I_w as figure 4.15 has I7 on I3', () => {
    const g = reparse(buildRoadGraph());
    const c = assignCausality(g);
    expect(c.conflicts).toEqual([]);
    expect(c.integralStorages).toEqual(['C_1', 'I_w']);
    expect(c.derivativeCausality).toEqual(['I_m']);
    const ss = deriveStateSpace(g, c);
    expect(ss.states).toEqual(['q5', 'p25']);
    // The wheels and the mass move together: M's p25 row is 1 + m·r²/Jw, the road's m_eff·r²/Jw.
    const s = roadSettings();
    const jw = s.jr_kgm2 + s.jf_kgm2;
    expect(ss.effectiveInertia[1][1]).toBeCloseTo(1 + (roadMass_kg(s) * s.wheel_radius_m ** 2) / jw, 9);
  });

  const cases: [string, Settings, string[], string[]][] = [
    ['no drag area', { cda_m2: 0 }, [], ['R_drag', 'J_air', 'Sf_wind']],
    ['a headwind', { headwind_mps: 3 }, ['R_drag', 'J_air', 'Sf_wind'], []],
    ['wind over the map', { wind_speed_mps: 4 }, ['J_air', 'Sf_wind'], []],
    ['no rolling coefficient', { crr: 0 }, [], ['R_roll']],
    ['frictionless hubs', { tfr_nm: 0, tff_nm: 0 }, [], ['R_bear']],
    ['a pedalling rider', { rider_power_w: 120 }, ['Se_rider', 'J_crank', 'MTF_g', 'R_dt'], []],
    ['a lossless drivetrain', { rider_power_w: 120, drivetrain_efficiency: 1 }, ['Se_rider', 'MTF_g'], ['R_dt']],
    ['no rider effort', { rider_power_w: 0 }, [], ['Se_rider', 'J_crank', 'MTF_g', 'R_dt']],
    ['no passive chain', { regen_chain_on: 0 }, [], ['J_mt', 'J_ch', 'R_rect', 'R_conv', 'MTF_boost']],
    ['an ideal boost', { boost_efficiency: 1 }, ['R_rect', 'MTF_boost'], ['R_conv']],
    ['an ideal controller', { ctrl_efficiency: 1 }, ['MTF_ctrl'], ['R_ctrl']],
    ['no series resistance', { battery_cell_r0_ohm: 0, battery_cell_rpol_ohm: 0 }, [], ['R_0']],
    ['polarization alone', { battery_cell_r0_ohm: 0 }, ['R_0'], []],
    ['no RC pair', { battery_cell_r1_ohm: 0 }, [], ['J_rc', 'R_1', 'C_1']],
    ['a rider who will not walk', { rider_walks: 0 }, [], ['Se_walk']],
    ['massless wheels', { jr_kgm2: 0, jf_kgm2: 0 }, [], ['I_w']],
    ['a lossless motor', { motor_loss_const_nm: 0, motor_loss_visc_nms: 0 }, [], ['R_iron']],
  ];
  it('public/bondgraphs/road-all-on.json is the builder\'s graph with every element on (npx tsx scripts/gen-road-bondgraph.ts)', () => {
    const file = parseBondGraph(readFileSync(new URL('../public/bondgraphs/road-all-on.json', import.meta.url), 'utf8'), 'road-all-on.json');
    const built = buildRoadGraph(ALL_ON);
    expect(Object.values(roadElementsOn(roadSettings(ALL_ON))).every(Boolean)).toBe(true);
    // Structure, labels and layout; the parameters follow the settings' defaults, which calibration may move.
    const shape = (g: BondGraph) => ({ elements: g.elements.map((e) => [e.id, e.type, e.position.x, e.position.y, e.label]), bonds: g.bonds });
    expect(shape(file)).toEqual(shape(built));
  });

  it.each(cases)('%s', (_name, settings, present, absent) => {
    const g = reparse(buildRoadGraph(settings));
    const have = ids(g);
    for (const id of present) expect(have.has(id), id).toBe(true);
    for (const id of absent) expect(have.has(id), id).toBe(false);
    // The motor, controller, mass, grade and battery are always there.
    for (const id of ['Se_ocv', 'MTF_ctrl', 'GY_ke', 'R_w', 'TF_r', 'I_m', 'Se_grade', 'R_brake']) expect(have.has(id), id).toBe(true);
    expect(assignCausality(g).conflicts).toEqual([]);
  });

  it('300 random in-range settings: every graph parses, causality accepts it, it derives, and it has exactly the elements that are on', () => {
    const rand = seeded(9);
    const toggled = ['cda_m2', 'headwind_mps', 'wind_speed_mps', 'crr', 'tfr_nm', 'tff_nm', 'rider_power_w', 'drivetrain_efficiency', 'regen_chain_on',
      'boost_efficiency', 'ctrl_efficiency', 'battery_cell_r0_ohm', 'battery_cell_r1_ohm', 'rider_walks', 'jr_kgm2', 'jf_kgm2', 'motor_loss_const_nm',
      'motor_loss_visc_nms', 'rectifier_diode_drop_v', 'throttle', 'gear_ratio'];
    for (let k = 0; k < 300; k++) {
      const settings: Settings = {};
      for (const name of toggled) {
        const info = SETTINGS.find((s) => s.name === name)!;
        const u = rand();
        // A third of the time at an end of the range, so "off" (0) and "ideal" (1) come up often.
        const x = u < 0.17 ? info.min : u < 0.34 ? info.max : info.min + rand() * (info.max - info.min);
        settings[name as keyof Settings] = info.unit === 'bool' ? Math.round(x) : x;
      }
      const s = roadSettings(settings);
      const g = reparse(buildRoadGraph(settings));
      const c = assignCausality(g);
      expect(c.conflicts, JSON.stringify(settings)).toEqual([]);
      expect(() => deriveStateSpace(g, c), JSON.stringify(settings)).not.toThrow();
      const on = roadElementsOn(s);
      const have = ids(g);
      expect(have.has('R_drag')).toBe(on.drag);
      expect(have.has('Sf_wind')).toBe(on.wind);
      expect(have.has('R_roll')).toBe(on.rolling);
      expect(have.has('R_bear')).toBe(on.bearings);
      expect(have.has('Se_rider')).toBe(on.rider);
      expect(have.has('R_dt')).toBe(on.drivetrain);
      expect(have.has('MTF_boost')).toBe(on.chain);
      expect(have.has('R_conv')).toBe(on.converterLoss);
      expect(have.has('R_ctrl')).toBe(on.controllerLoss);
      expect(have.has('C_1')).toBe(on.rcPair);
      expect(have.has('Se_walk')).toBe(on.walking);
      expect(have.has('I_w')).toBe(on.wheelInertia);
    }
  });
});

/**
 * A reference operating point from the road model's equations as native/road_*.h state them
 * (written out here, not taken from roadBonds.ts): the controller (road_controller.h), the
 * passive chain (road_regen_chain.h), the battery (road_battery.h), the motor (road_motor.h),
 * the rider (road_rider.h) and the lumped mass (road_vehicle.h).
 */
interface Point {
  settings: Settings;
  v: number;
  theta: number;
  ocv: number;
  soc: number;
  vrc: number;
  tw: number;
  /** Motoring: the duty; regenerating: the generator current (A) through controller or chain. */
  duty?: number;
  generator_a?: number;
  brake_n?: number;
  walking?: boolean;
}

function reference(p: Point): { outputs: Float64Array; s: RoadSettings; rates: Record<string, number> } {
  const s = roadSettings(p.settings);
  const out = new Float64Array(OUTPUTS.length);
  const set = (k: OutputName, x: number) => (out[outputId(k)] = x);
  const r = s.wheel_radius_m;
  const m = roadMass_kg(s);
  const mEff = m + (s.jr_kgm2 + s.jf_kgm2) / r ** 2;
  const g = s.gravity_mps2;
  const w = p.v / r;
  const E = s.motor_ke_vs_per_rad * w;
  const rw = s.motor_r_ohm * (1 + s.motor_temp_coeff_per_k * (p.tw - 20));
  // Series resistance with Shepherd's polarization term: R0 + K/soc discharging, R0 + K/(1.1 − soc) charging.
  const cells = s.battery_series_cells / s.battery_parallel_strings;
  const rDis = cells * (s.battery_cell_r0_ohm + s.battery_cell_rpol_ohm / p.soc);
  const rChg = cells * (s.battery_cell_r0_ohm + s.battery_cell_rpol_ohm / (1.1 - p.soc));
  const r0 = p.duty !== undefined ? rDis : rChg;
  const ve = p.ocv - p.vrc;
  const eta = s.ctrl_efficiency;
  const tLoss = s.motor_loss_const_nm + s.motor_loss_visc_nms * w;
  let im = 0; // signed motor current
  let ib = 0;
  let vm = E;
  let duty = 0;
  let vrect = E - 2 * s.rectifier_diode_drop_v;
  let iin = 0;
  const rates: Record<string, number> = {};
  if (p.duty !== undefined) {
    const d = p.duty;
    im = (d * ve - E) / (rw + (d * d * r0) / eta);
    vm = E + rw * im;
    const pm = vm * im;
    ib = (2 * (pm / eta)) / (ve + Math.sqrt(ve * ve - (4 * r0 * pm) / eta));
    duty = vm / (ve - r0 * ib);
  } else if (p.generator_a !== undefined && s.regen_chain_on >= 0.5) {
    iin = p.generator_a;
    const rs = rw + ((s as Record<string, number>).rectifier_source_r_ohm ?? 0);
    vrect = E - 2 * s.rectifier_diode_drop_v - rs * iin;
    const pb = s.boost_efficiency * vrect * iin;
    const ichg = (2 * pb) / (ve + Math.sqrt(ve * ve + 4 * r0 * pb));
    ib = -ichg;
    im = -iin;
    rates.rectifier_loss_j = (2 * s.rectifier_diode_drop_v + (rs - rw) * iin) * iin;
    rates.converter_loss_j = (1 - s.boost_efficiency) * vrect * iin;
  } else if (p.generator_a !== undefined) {
    const ig = p.generator_a;
    vm = E - rw * ig;
    const pb = eta * vm * ig;
    const ichg = (2 * pb) / (ve + Math.sqrt(ve * ve + 4 * r0 * pb));
    ib = -ichg;
    im = -ig;
  }
  const vbus = ve - r0 * ib;
  const wc = w / s.gear_ratio;
  const riding = !p.walking;
  let tau = riding && s.rider_power_w > 0 ? s.rider_torque_max_nm * Math.max(0, 1 - wc / ((s.rider_cadence_max_rpm * Math.PI) / 30)) : 0;
  if (tau * wc > s.rider_power_w) tau = s.rider_power_w / wc;
  const vAir = p.v + s.headwind_mps;
  const rho = s.air_density_kgm3;
  const fDrag = 0.5 * rho * s.cda_m2 * vAir * Math.abs(vAir);
  const fRoll = s.crr * m * g * Math.cos(p.theta);
  const fGrade = m * g * Math.sin(p.theta);
  const fBear = (s.tfr_nm + s.tff_nm) / r;
  const fBrake = p.brake_n ?? 0;
  const torque = s.motor_ke_vs_per_rad * im - tLoss;
  const accel = p.walking ? 0 : ((s.motor_ke_vs_per_rad * im) / r + (s.drivetrain_efficiency * tau) / (s.gear_ratio * r) - fDrag - fRoll - fGrade - fBear - tLoss / r - fBrake) / mEff;
  set('speed_mps', p.v);
  set('wheel_omega_radps', w);
  set('accel_mps2', accel);
  set('grade_rad', p.theta);
  set('motion', 1);
  set('drive_mode', s.drive_mode);
  set('voltage_v', vbus);
  set('current_a', ib);
  set('battery_ocv_v', p.ocv);
  set('soc', p.soc);
  set('battery_rc_v', p.vrc);
  set('motor_temp_c', p.tw);
  set('motor_current_a', im);
  set('motor_torque_nm', torque);
  set('controller_duty', duty);
  set('e1', tau);
  set('pedal_rpm', (wc * 30) / Math.PI);
  set('rider_power_w', tau * wc);
  set('gear_ratio', s.gear_ratio);
  set('drag_force_n', fDrag);
  set('air_speed_mps', vAir);
  set('crr_now', s.crr);
  set('brake_force_n', fBrake);
  set('rectifier_v', vrect);
  set('rider_state', p.walking ? RIDER_STATE_WALKING : 0);
  Object.assign(rates, {
    motor_copper_loss_j: rw * im * im,
    motor_iron_loss_j: tLoss * w,
    drag_loss_j: fDrag * p.v,
    rolling_loss_j: fRoll * p.v,
    potential_change_j: fGrade * p.v,
    brake_loss_j: fBrake * p.v,
    drivetrain_loss_j: (1 - s.drivetrain_efficiency) * tau * wc,
    pedal_work_j: tau * wc,
    battery_internal_loss_j: r0 * ib * ib + p.vrc * ib,
    walking_work_j: p.walking ? (fDrag + fRoll + fGrade + fBear + tLoss / r) * p.v : 0,
    controller_loss_j: iin > 0 ? 0 : Math.abs(vbus * ib - vm * im),
  });
  return { outputs: out, s, rates };
}

const power = (values: Map<number, EffortFlow>, k: number) => values.get(k)!.effort * values.get(k)!.flow;

/** The two-ports whose moduli are the plant's own kinematics: v = r·ω (TF r) and ω = g·ω_crank (MTF g). */
function expectKinematics(g: BondGraph, values: Map<number, EffortFlow>, s: RoadSettings, gear: number): void {
  const f = (k: number) => values.get(k)!.flow;
  expect(Math.abs(f(28) - s.wheel_radius_m * f(27))).toBeLessThan(1e-9 * Math.max(1, Math.abs(f(28))));
  if (g.bonds.some((b) => b.number === 24)) expect(Math.abs(f(24) - gear * f(23))).toBeLessThan(1e-9 * Math.max(1, Math.abs(f(24))));
}

/** Ledger rate ↔ bond powers of the road graph (its half-arrows point into the sinks). */
const RATE_BONDS: Record<string, number[]> = {
  motor_copper_loss_j: [16],
  motor_iron_loss_j: [19],
  drag_loss_j: [30],
  rolling_loss_j: [33],
  potential_change_j: [34],
  brake_loss_j: [35],
  drivetrain_loss_j: [22],
  pedal_work_j: [21],
  battery_internal_loss_j: [2, 3],
  walking_work_j: [36],
  controller_loss_j: [7],
  rectifier_loss_j: [12],
  converter_loss_j: [13],
};

const SYNTHETIC: [string, Point][] = [
  ['motoring up a 3 % grade into a headwind, the rider pedalling 120 W', { settings: { rider_power_w: 120, headwind_mps: 3, gear_ratio: 2.5 }, v: 6.5, theta: 0.03, ocv: 50.4, soc: 0.8, vrc: 0.31, tw: 48, duty: 0.7 }],
  ['regenerating through the passive chain on a descent, friction brakes helping', { settings: { drive_mode: 1 }, v: 7.5, theta: -0.05, ocv: 49.8, soc: 0.6, vrc: -0.12, tw: 35, generator_a: 4.2, brake_n: 30 }],
  ['regenerating through the controller (chain off)', { settings: { drive_mode: 1, regen_chain_on: 0, ctrl_regen_on: 1 }, v: 8, theta: -0.04, ocv: 51, soc: 0.9, vrc: -0.2, tw: 30, generator_a: 6 }],
  ['walking up a 20 % climb', { settings: { rider_power_w: 100 }, v: 1.3, theta: 0.2, ocv: 48, soc: 0.3, vrc: 0.05, tw: 60, walking: true }],
];

describe('junction laws and ledger rates with a reference operating point of the road equations', () => {
  it.each(SYNTHETIC)('%s', (_name, point) => {
    const { outputs, s, rates } = reference(point);
    const g = buildRoadGraph(point.settings);
    const values = roadBondValues(outputs, s);
    for (const j of junctionChecks(g, values)) expect(j.relative, `${j.element}: Σ = ${j.sum}, spread ${j.spread}`).toBeLessThan(1e-9);
    expectKinematics(g, values, s, s.gear_ratio);
    // Conservation over the whole graph: the power into every one-port sums to zero.
    let total = 0;
    let scale = 0;
    for (const e of g.elements.filter((x) => ['Se', 'Sf', 'MSe', 'I', 'C', 'R'].includes(x.type))) {
      const b = g.bonds.find((x) => x.from === e.id || x.to === e.id)!;
      const p = (b.to === e.id ? 1 : -1) * power(values, b.number);
      total += p;
      scale = Math.max(scale, Math.abs(p));
    }
    expect(Math.abs(total) / scale).toBeLessThan(1e-9);
    const present = new Set(g.bonds.map((b) => b.number));
    for (const [key, bonds] of Object.entries(RATE_BONDS)) {
      if (!(key in rates) || !bonds.every((k) => present.has(k))) continue;
      const p = bonds.reduce((a, k) => a + power(values, k), 0);
      expect(p, key).toBeCloseTo(rates[key], 9);
    }
  });

  it('the RC pair held energy uses C1 = τ/R1 of the pack', () => {
    const s = roadSettings();
    const out = new Float64Array(OUTPUTS.length);
    out[outputId('battery_rc_v')] = 0.5;
    expect(rcStored_j(out, s)).toBeCloseTo(0.5 * (s.battery_rc_tau_s / packR1_ohm(s)) * 0.25, 12);
  });

  it('every ledger entry the road graph names is a term of the road ledger bars', () => {
    const bars = roadLedgerBars(new Float64Array(OUTPUTS.length), roadSettings());
    const keys = new Set([...bars.sources, ...bars.sinks].map((p) => p.key));
    for (const [k, entry] of Object.entries(LEDGER_BY_ROAD_BOND)) {
      for (const e of entry.entries) {
        // Changes of stored energy show on the side where they are positive; the two hub frictions
        // as one bar; the regenerated energy beside the balance.
        const as: Record<string, string[]> = {
          kinetic_change_j: ['kinetic_gained_j', 'kinetic_released_j'],
          potential_change_j: ['potential_gained_j', 'potential_released_j'],
          friction_rear_j: ['bearing_loss_j'],
          friction_front_hub_j: ['bearing_loss_j'],
        };
        const shown = e === 'regen_energy_j' || (as[e] ?? [e]).every((x) => keys.has(x));
        expect(shown, `bond ${k}: ${e}`).toBe(true);
      }
    }
  });

  it('the thesis graphs are not live on a road ride, and the road graph is live only against itself', () => {
    const road = buildRoadGraph();
    const target = roadLiveTarget(road, roadSettings());
    const mine = analyseForView(docFromGraph(road), 'road', target);
    expect(mine.mapping?.live).toBe(true);
    const reason = 'the ride uses the road model';
    expect(analyseForView(docFromGraph(road), 'road', reason).mapping).toEqual({ live: false, reason });
    // A road graph with the chain off is not the ride's graph with the chain on.
    expect(mapToPlant(buildRoadGraph({ regen_chain_on: 0 }), road, target.known).live).toBe(false);
  });
});

/** The road model in the committed wasm, or why it is not there yet. */
function roadPlantOrReason(): string | undefined {
  try {
    const core = loadEbikeNode();
    const p = MODELS.road.create(core, {});
    p.advanceFixed(0.01, 1);
    p.destroy();
    return undefined;
  } catch (e) {
    return (e as Error).message;
  }
}
const notBuilt = roadPlantOrReason();

describe.skipIf(notBuilt !== undefined)(`with the road model's own outputs${notBuilt ? ` (skipped: ${notBuilt})` : ''}`, () => {
  const core = loadEbikeNode();
  const RIDES: [string, Settings, [number[], number[]]][] = [
    ['motoring with a rider into a headwind, over a climb and a descent', { rider_power_w: 100, headwind_mps: 2 }, [[0, 1000, 3000, 1e6], [0.02, -0.06, 0, 0]]],
    ['regenerating through the chain to a speed limit on a descent', { drive_mode: 1, rider_speed_limit_mps: 6 }, [[0, 500, 4000, 1e6], [0, -0.06, 0, 0]]],
    ['regenerating through the controller', { drive_mode: 1, regen_chain_on: 0, ctrl_regen_on: 1, rider_speed_limit_mps: 6 }, [[0, 500, 4000, 1e6], [0, -0.06, 0, 0]]],
    ['walking up a wall', { rider_power_w: 60, throttle: 0.3 }, [[0, 200, 600, 1e6], [0, 0.25, 0, 0]]],
    ['charging by pedalling through the chain (test drive 3)', { drive_mode: 2, rider_power_w: 150, start_soc: 0.5 }, [[0, 1e6], [0, 0]]],
    ['braking for stop signs on the flat', { rider_power_w: 80 }, [[0, 1e6], [0, 0]]],
  ];
  const STOPS_M = [250, 700, 1200, 2500];
  it.each(RIDES)('%s: junction laws to 1e-9 while moving, bond powers = ledger rates, bars balance', (_name, settings, [x, angle]) => {
    const p = MODELS.road.create(core, settings);
    p.setGradeTable(x, angle);
    if (_name.startsWith('braking')) p.setStops(STOPS_M);
    const s = roadSettings({ ...settings, model_variant: 2 });
    const g = buildRoadGraph(s);
    const view = () => p.outputs;
    let moving = 0;
    let walked = 0;
    for (let k = 0; k < 60; k++) {
      p.advanceFixed(0.01, 997);
      const before = Float64Array.from(view());
      p.advanceFixed(1e-3, 1);
      const after = Float64Array.from(view());
      const o = before;
      if (o[outputId('motion')] === 0) continue;
      moving++;
      if (o[outputId('rider_state')] === RIDER_STATE_WALKING) walked++;
      const values = roadBondValues(o, s);
      for (const j of junctionChecks(g, values)) expect(j.relative, `t = ${o[outputId('time_s')]}: ${j.element}`).toBeLessThan(1e-9);
      if (o[outputId('rider_state')] !== RIDER_STATE_WALKING) expectKinematics(g, values, s, o[outputId('gear_ratio')]);
      // Over one 1 ms step a ledger term grows by its rate (the mean of the two ends' bond powers).
      const v2 = roadBondValues(after, s);
      const present = new Set(g.bonds.map((b) => b.number));
      const dt = after[outputId('time_s')] - before[outputId('time_s')];
      if (dt <= 0 || after[outputId('rider_state')] !== o[outputId('rider_state')]) continue;
      for (const [key, bonds] of Object.entries(RATE_BONDS)) {
        if (!bonds.every((b) => present.has(b))) continue;
        const rate = (after[outputId(key as OutputName)] - before[outputId(key as OutputName)]) / dt;
        const bondP = bonds.reduce((a, b) => a + 0.5 * (power(values, b) + power(v2, b)), 0);
        // The RC pair's capacitor: battery_internal_loss_j is its dissipation only.
        const held = key === 'battery_internal_loss_j' ? (rcStored_j(after, s) - rcStored_j(before, s)) / dt : 0;
        expect(Math.abs(rate + held - bondP), `t = ${o[outputId('time_s')]}: ${key} ${rate} vs ${bondP}`).toBeLessThan(1e-4 * Math.max(1, Math.abs(bondP)));
      }
      const bars = roadLedgerBars(o, s);
      expect(Math.abs(bars.sources_j - bars.sinks_j) / bars.sources_j).toBeLessThan(1e-9 + 2 * o[outputId('energy_balance_rel_error')]);
    }
    expect(moving).toBeGreaterThan(20);
    if (settings.throttle === 0.3) expect(walked).toBeGreaterThan(0);
    // Each ride exercised what it is about.
    const final = p.outputs;
    if (settings.drive_mode === 2) expect(final[outputId('battery_in_j')]).toBeGreaterThan(0);
    if (_name.startsWith('braking')) expect(final[outputId('brake_loss_j')]).toBeGreaterThan(0);
    if (settings.drive_mode === 1) expect(final[outputId('regen_energy_j')]).toBeGreaterThan(0);
    // The values the view shows are these, through the mapping.
    const target = roadLiveTarget(g, s);
    const m = mapToPlant(g, g, target.known);
    expect(m.live).toBe(true);
    if (m.live) expect(liveBondValues({ ...m, source: target.source }, view()).length).toBe(g.bonds.length);
    p.destroy();
  });

});
