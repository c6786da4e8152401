/**
 * The road model (model_variant 2, native/road*.c) as a bond graph, built from its settings:
 * only the elements that are on are drawn. The graph is in the ordinary file format
 * (types.ts), so the causality procedure, the derivation, the editor and the drawing take it
 * as they take figure 4.15.
 *
 * Bond numbers are fixed by role (bond 30 is always the drag bond, bond 16 always the winding
 * resistance), so a number means the same thing whichever elements are on; the numbers of the
 * elements that are off are simply missing. Half-arrows point the way power flows while the
 * battery drives the bike: battery → controller → motor → wheel → bike → road, rider → crank →
 * wheel, and motor → rectifier → boost → battery for the prototype's passive chain.
 *
 * The file format is linear, the road model is not. Each nonlinear element is given the
 * secant e/f of its law at one nominal point (NOMINAL below) so that causality and the
 * derivation run; the live values on the drawing are the plant's own (roadBonds.ts). Which
 * settings switch which element on is in roadElementsOn.
 */
import { SETTINGS } from '../plantLayout.generated.ts';
import type { SettingName, Settings } from '../plant.ts';
import type { Bond, BondElement, BondGraph, ElementType } from './types.ts';

export type RoadSettings = Record<SettingName, number>;

/** Every setting, the ride's where given and the table's default otherwise. */
export function roadSettings(given: Settings = {}): RoadSettings {
  return Object.fromEntries(SETTINGS.map((s) => [s.name, given[s.name as SettingName] ?? s.default])) as RoadSettings;
}

/** Settings that switch every element on (the defaults do, but for wind and the rider). */
export const ALL_ON: Settings = { headwind_mps: 3, rider_power_w: 100 };

/** The operating point the linear parameters are secants at: 5 m/s (11 mph), 5 A. */
export const NOMINAL = { speed_mps: 5, current_a: 5, rider_power_w: 100 } as const;

/** Rectifier secant floor (V at NOMINAL.current_a) so a chain of ideal diodes stays solvable. */
const RECTIFIER_FLOOR_V = 0.01;

/** Nominal open-circuit voltage of one cell by battery_chemistry, for the controller's secant only. */
const CELL_NOMINAL_V = [2.1, 3.6, 3.2];

export interface RoadElementsOn {
  drag: boolean;
  wind: boolean;
  rolling: boolean;
  bearings: boolean;
  /** Always: brake_decel_max_mps2 cannot be 0, and the rider brakes for stops and limits. */
  brakes: boolean;
  wheelInertia: boolean;
  rider: boolean;
  drivetrain: boolean;
  motorNoLoad: boolean;
  controllerLoss: boolean;
  chain: boolean;
  converterLoss: boolean;
  batteryR0: boolean;
  rcPair: boolean;
  walking: boolean;
}

export function roadElementsOn(s: RoadSettings): RoadElementsOn {
  const drag = s.cda_m2 > 0;
  const rider = s.rider_power_w > 0;
  const chain = s.regen_chain_on >= 0.5;
  return {
    drag,
    wind: drag && (s.headwind_mps !== 0 || s.wind_speed_mps > 0),
    rolling: s.crr > 0,
    bearings: s.tfr_nm + s.tff_nm > 0,
    brakes: true,
    wheelInertia: s.jr_kgm2 + s.jf_kgm2 > 0,
    rider,
    drivetrain: rider && s.drivetrain_efficiency < 1,
    motorNoLoad: s.motor_loss_const_nm + s.motor_loss_visc_nms > 0,
    controllerLoss: s.ctrl_efficiency < 1,
    chain,
    converterLoss: chain && s.boost_efficiency < 1,
    batteryR0: s.battery_cell_r0_ohm + s.battery_cell_rpol_ohm > 0,
    rcPair: s.battery_cell_r1_ohm > 0,
    walking: s.rider_walks >= 0.5,
  };
}

/** Total mass that moves with the bike, kg. */
export const roadMass_kg = (s: RoadSettings) => s.bike_mass_kg + s.rider_mass_kg + s.cargo_mass_kg;
/** Pack series resistance and RC-pair resistance, Ω: cells in series add, strings in parallel divide. */
export const packR0_ohm = (s: RoadSettings) => (s.battery_cell_r0_ohm * s.battery_series_cells) / s.battery_parallel_strings;
export const packR1_ohm = (s: RoadSettings) => (s.battery_cell_r1_ohm * s.battery_series_cells) / s.battery_parallel_strings;
/** Pack polarization resistance at full charge K, Ω (Shepherd's end-of-discharge knee, road_battery.h). */
export const packKpol_ohm = (s: RoadSettings) => (s.battery_cell_rpol_ohm * s.battery_series_cells) / s.battery_parallel_strings;
/** Charge below which K/soc stops rising (road_battery.h's RB_SOC_FLOOR). */
const SOC_FLOOR = 0.01;
/**
 * The pack's series resistance at state of charge `soc` for a current `current_a` (> 0
 * discharging): R0 + K/soc discharging, R0 + K/(1.1 − soc) charging (road_battery.h).
 */
export function packRseries_ohm(s: RoadSettings, soc: number, current_a: number): number {
  const k = packKpol_ohm(s);
  if (k === 0) return packR0_ohm(s);
  return packR0_ohm(s) + (current_a >= 0 ? k / Math.max(soc, SOC_FLOOR) : k / (1.1 - Math.min(soc, 1)));
}

interface ElementSpec {
  id: string;
  type: ElementType;
  x: number;
  y: number;
  label: string;
  parameters?: Record<string, number>;
}

/** The graph of the road model with the elements `settings` switch on. */
export function buildRoadGraph(given: Settings = {}): BondGraph {
  const s = roadSettings(given);
  const on = roadElementsOn(s);
  const r = s.wheel_radius_m;
  const m = roadMass_kg(s);
  const v0 = NOMINAL.speed_mps;
  const w0 = v0 / r;
  const i0 = NOMINAL.current_a;
  const wc0 = w0 / s.gear_ratio;
  const packV = s.battery_series_cells * CELL_NOMINAL_V[Math.round(s.battery_chemistry)];
  const rho = s.air_density_kgm3;

  const el: ElementSpec[] = [];
  const bonds: Bond[] = [];
  const add = (e: ElementSpec) => el.push(e);
  const bond = (number: number, from: string, to: string) => bonds.push({ number, from, to });

  // Battery: OCV(soc) behind R0 and one RC pair.
  add({ id: 'Se_ocv', type: 'Se', x: 0, y: 1, label: 'Se: OCV(soc) battery open-circuit voltage (V)' });
  add({ id: 'J_batt', type: '1', x: 1, y: 1, label: '1-junction: battery current' });
  bond(1, 'Se_ocv', 'J_batt');
  if (on.batteryR0) {
    add({ id: 'R_0', type: 'R', x: 1, y: 0, label: 'R:R0 battery series resistance R0 + K/soc (Ω)', parameters: { resistance: packRseries_ohm(s, s.start_soc, 1) } });
    bond(2, 'J_batt', 'R_0');
  }
  if (on.rcPair) {
    const r1 = packR1_ohm(s);
    add({ id: 'J_rc', type: '0', x: 1, y: 2, label: '0-junction: RC-pair voltage' });
    add({ id: 'R_1', type: 'R', x: 0.4, y: 2.9, label: 'R:R1 RC-pair resistance (Ω)', parameters: { resistance: r1 } });
    add({ id: 'C_1', type: 'C', x: 1.6, y: 2.9, label: 'C:C1 RC-pair capacitance τ/R1 (F)', parameters: { capacitance: s.battery_rc_tau_s / r1 } });
    bond(3, 'J_batt', 'J_rc');
    bond(4, 'J_rc', 'R_1');
    bond(5, 'J_rc', 'C_1');
  }
  add({ id: 'J_bus', type: '0', x: 2, y: 1, label: '0-junction: battery terminal voltage V' });
  bond(6, 'J_batt', 'J_bus');

  // Controller: PWM duty d, V_motor = d·V; its loss drawn as a conductance across the bus.
  if (on.controllerLoss) {
    const loss_a = (1 - s.ctrl_efficiency) * i0;
    add({ id: 'R_ctrl', type: 'R', x: 2, y: 0, label: 'R:Rc controller loss (across the bus)', parameters: { resistance: packV / loss_a } });
    bond(7, 'J_bus', 'R_ctrl');
  }
  add({ id: 'MTF_ctrl', type: 'MTF', x: 3, y: 1, label: 'MTF 1/d: controller, PWM duty d (V_motor = d·V)', parameters: { modulus: 1 / Math.max(s.throttle, 0.05) } });
  bond(8, 'J_bus', 'MTF_ctrl');

  // Motor as a DC machine: winding R(T) in series, Ke as a gyrator, no-load loss on the shaft.
  add({ id: 'J_me', type: '1', x: 5, y: 1, label: '1-junction: motor current I' });
  if (on.chain) {
    add({ id: 'J_mt', type: '0', x: 4, y: 1, label: '0-junction: motor terminal voltage' });
    bond(9, 'MTF_ctrl', 'J_mt');
    bond(10, 'J_mt', 'J_me');
    const vin0 = s.motor_ke_vs_per_rad * w0;
    add({ id: 'J_ch', type: '1', x: 4, y: 2.1, label: '1-junction: regeneration-chain current' });
    // Two diode drops and the source resistance behind the bridge (road_regen_chain.h).
    const sourceR = (s as Record<string, number>).rectifier_source_r_ohm ?? 0;
    const rect = Math.max(2 * s.rectifier_diode_drop_v, RECTIFIER_FLOOR_V) / i0 + sourceR;
    add({ id: 'R_rect', type: 'R', x: 4.9, y: 2.9, label: 'R:Rrec bridge rectifier: two diode drops and its source resistance', parameters: { resistance: rect } });
    add({ id: 'MTF_boost', type: 'MTF', x: 3, y: 2.1, label: 'MTF nb: boost converter (10–60 V in, 52 V out)', parameters: { modulus: vin0 / s.boost_vout_v } });
    bond(11, 'J_mt', 'J_ch');
    bond(12, 'J_ch', 'R_rect');
    if (on.converterLoss) {
      add({ id: 'R_conv', type: 'R', x: 4, y: 3.1, label: 'R:Rcv boost converter loss', parameters: { resistance: ((1 - s.boost_efficiency) * vin0) / i0 } });
      bond(13, 'J_ch', 'R_conv');
    }
    bond(14, 'J_ch', 'MTF_boost');
    bond(15, 'MTF_boost', 'J_bus');
  } else {
    bond(9, 'MTF_ctrl', 'J_me');
  }
  add({ id: 'R_w', type: 'R', x: 5, y: 0, label: 'R:Rw winding resistance R(T) (Ω)', parameters: { resistance: s.motor_r_ohm } });
  bond(16, 'J_me', 'R_w');
  add({ id: 'GY_ke', type: 'GY', x: 6, y: 1, label: 'GY Ke: back-EMF and torque constant (V·s/rad)', parameters: { modulus: s.motor_ke_vs_per_rad } });
  bond(17, 'J_me', 'GY_ke');
  add({ id: 'J_mm', type: '1', x: 7, y: 1, label: '1-junction: motor shaft ω (direct-drive hub)' });
  bond(18, 'GY_ke', 'J_mm');
  if (on.motorNoLoad) {
    add({ id: 'R_iron', type: 'R', x: 7, y: 0, label: 'R:Rm motor no-load loss T0 + Kv·ω', parameters: { resistance: s.motor_loss_const_nm / w0 + s.motor_loss_visc_nms } });
    bond(19, 'J_mm', 'R_iron');
  }
  add({ id: 'J_w', type: '1', x: 8, y: 1, label: '1-junction: wheel angular velocity ω' });
  bond(20, 'J_mm', 'J_w');

  // Rider: crank torque at the cadence, through the drivetrain and the CVT to the wheel.
  if (on.rider) {
    add({ id: 'Se_rider', type: 'Se', x: 6.2, y: -0.9, label: 'Se: Tc rider crank torque (N·m)' });
    add({ id: 'J_crank', type: '1', x: 7.2, y: -0.9, label: '1-junction: crank cadence' });
    add({ id: 'MTF_g', type: 'MTF', x: 8, y: -0.1, label: 'MTF g: CVT ratio, wheel speed / pedal speed', parameters: { modulus: s.gear_ratio } });
    bond(21, 'Se_rider', 'J_crank');
    if (on.drivetrain) {
      const tc0 = NOMINAL.rider_power_w / wc0;
      add({ id: 'R_dt', type: 'R', x: 8.2, y: -1.1, label: 'R:Rdt drivetrain loss (1 − η)·Tc', parameters: { resistance: ((1 - s.drivetrain_efficiency) * tc0) / wc0 } });
      bond(22, 'J_crank', 'R_dt');
    }
    bond(23, 'J_crank', 'MTF_g');
    bond(24, 'MTF_g', 'J_w');
  }
  if (on.wheelInertia) {
    add({ id: 'I_w', type: 'I', x: 8.9, y: 0.4, label: 'I:Jw wheels Jr + Jf (kg·m²)', parameters: { inertance: s.jr_kgm2 + s.jf_kgm2 } });
    bond(25, 'J_w', 'I_w');
  }
  if (on.bearings) {
    add({ id: 'R_bear', type: 'R', x: 7.2, y: 2.1, label: 'R:Rbr hub bearings Tfr + Tff', parameters: { resistance: (s.tfr_nm + s.tff_nm) / w0 } });
    bond(26, 'J_w', 'R_bear');
  }
  add({ id: 'TF_r', type: 'TF', x: 8, y: 2.2, label: 'TF r: wheel radius (m), v = r·ω', parameters: { modulus: r } });
  bond(27, 'J_w', 'TF_r');

  // The bike on the road: lumped mass, air, tyres, grade, brakes, walking.
  add({ id: 'J_v', type: '1', x: 8, y: 3.4, label: '1-junction: bike velocity v' });
  bond(28, 'TF_r', 'J_v');
  add({ id: 'I_m', type: 'I', x: 8.9, y: 3.4, label: 'I:m bike, rider and cargo (kg)', parameters: { inertance: m } });
  bond(29, 'J_v', 'I_m');
  if (on.drag) {
    const drag = { resistance: 0.5 * rho * s.cda_m2 * v0 };
    const dragLabel = 'R:Rd aerodynamic drag ½·ρ·CdA·v_air·|v_air|';
    if (on.wind) {
      add({ id: 'J_air', type: '0', x: 7, y: 3.4, label: '0-junction: drag force; air speed = v + headwind' });
      add({ id: 'R_drag', type: 'R', x: 6, y: 3.4, label: dragLabel, parameters: drag });
      add({ id: 'Sf_wind', type: 'Sf', x: 6.4, y: 2.5, label: 'Sf: wind tailwind speed v − v_air (m/s)' });
      bond(30, 'J_v', 'J_air');
      bond(31, 'J_air', 'R_drag');
      bond(32, 'J_air', 'Sf_wind');
    } else {
      add({ id: 'R_drag', type: 'R', x: 7, y: 3.4, label: dragLabel, parameters: drag });
      bond(30, 'J_v', 'R_drag');
    }
  }
  if (on.rolling) {
    add({ id: 'R_roll', type: 'R', x: 7.1, y: 4.7, label: 'R:Rr rolling resistance Crr·m·g·cos θ', parameters: { resistance: (s.crr * m * s.gravity_mps2) / v0 } });
    bond(33, 'J_v', 'R_roll');
  }
  add({ id: 'Se_grade', type: 'Se', x: 8, y: 5, label: 'Se: Fg grade force m·g·sin θ (N)' });
  bond(34, 'J_v', 'Se_grade');
  if (on.brakes) {
    // Nominally released: the rider's brake force is a decision, its secant at rest is 0.
    add({ id: 'R_brake', type: 'R', x: 8.9, y: 4.7, label: 'R:Rbk friction brakes (released: 0)', parameters: { resistance: 0 } });
    bond(35, 'J_v', 'R_brake');
  }
  if (on.walking) {
    add({ id: 'Se_walk', type: 'Se', x: 8.9, y: 2.4, label: 'Se: Fw walking push (N)' });
    bond(36, 'Se_walk', 'J_v');
  }

  const elements: BondElement[] = el.map((e) => ({ id: e.id, type: e.type, parameters: e.parameters ?? {}, position: { x: e.x, y: e.y }, label: e.label }));
  const off = Object.entries(on).filter(([, v]) => !v).map(([k]) => k);
  return {
    fileName: 'road (elements on)',
    name: 'Road model: the elements that are on',
    notes:
      'Built from the ride\'s settings (src/sim/bondgraph/roadGraph.ts). Nonlinear laws are given as secants e/f at 5 m/s and 5 A ' +
      '(drag, rolling, bearings, no-load loss, rectifier, converter, controller loss), the brakes at rest (0); MTF_ctrl at 1/throttle, ' +
      'MTF_boost at the back EMF at 5 m/s over the boost output. Live values are the plant\'s own. ' +
      (off.length ? `Off, so not drawn: ${off.join(', ')}.` : 'Every element is on.'),
    elements,
    bonds,
  };
}
