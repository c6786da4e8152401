/**
 * Live effort and flow of every road-graph bond (roadGraph.ts) from the road model's outputs
 * and the ride's settings. A bond gets the plant's own number where the plant outputs one (speed,
 * drag force, motor current and torque, terminal and open-circuit voltage, RC voltage, duty,
 * rectified voltage, brake force, rider power); the rest follow from the element laws with the
 * ride's settings (m·a, crr·m·g·cos θ, R(T)·I, Ke·ω), and only a few are the remainder of a
 * junction: the controller's loss current at the bus, the force the wheel passes to the bike
 * (from the wheel's torques), the walking push while walking, and the rectifier's and boost's
 * efforts on the chain's loop. So the junction sums the tests evaluate are the plant's
 * equations, not identities, everywhere else: at the battery (OCV − R(soc)·I − V_rc = V), the
 * motor's electrical loop (d·V = Ke·ω + R(T)·I while the controller conducts), the motor shaft
 * (T = Ke·I − T0 − Kv·ω) and the bike's momentum (m·a + Jw·a/r² = F_wheel − drag − rolling −
 * grade − brake), and the CVT's speeds (ω = g·ω_crank).
 *
 * Which path a motor current takes is decided by its sign: motoring always through the
 * controller; generating through the passive chain when it is on (the prototype's relays), else
 * through the controller (its regeneration).
 */
import { outputId, type OutputName } from '../plant.ts';
import type { Domain } from './plantBonds.ts';
import { packR1_ohm, packRseries_ohm, roadMass_kg, type RoadSettings } from './roadGraph.ts';
import { LEDGER_BY_ROAD_BOND } from './roadLedger.ts';
import type { BondGraph } from './types.ts';
import type { LiveTarget } from './viewAnalysis.ts';

export interface EffortFlow {
  effort: number;
  flow: number;
}

/** Energy domain of each road bond number, for units. */
export function roadBondDomain(k: number): Domain {
  return k <= 17 ? 'electrical' : k <= 27 ? 'rotation' : 'translation';
}

/**
 * Efforts and flows by bond number, for every bond the road graph can have; the view picks the
 * ones its graph has. `outputs` is a plant output vector (OUTPUTS order).
 */
export function roadBondValues(outputs: ArrayLike<number>, s: RoadSettings): Map<number, EffortFlow> {
  const o = (k: OutputName) => outputs[outputId(k)];
  const v = o('speed_mps');
  const w = o('wheel_omega_radps');
  // The plant's direction of motion (+1 also while walking, 0 at rest): frictions act against it.
  const motion = o('motion');
  const a = o('accel_mps2');
  const r = s.wheel_radius_m;
  const m = roadMass_kg(s);
  const theta = o('grade_rad');
  const g = s.gravity_mps2;
  const J = s.jr_kgm2 + s.jf_kgm2;

  // Battery.
  const V = o('voltage_v');
  const Ib = o('current_a');
  const Vrc = o('battery_rc_v');
  const r1 = packR1_ohm(s);
  const iR1 = r1 > 0 ? Vrc / r1 : 0;

  // Motor.
  const Im = o('motor_current_a');
  const Ke = s.motor_ke_vs_per_rad;
  const E = Ke * w;
  // Copper's resistance never falls below 5 % of R20, however cold (road_motor.h).
  const Rt = s.motor_r_ohm * Math.max(1 + s.motor_temp_coeff_per_k * (o('motor_temp_c') - 20), 0.05);
  const Vm = E + Rt * Im;
  const Tnl = motion * (s.motor_loss_const_nm + s.motor_loss_visc_nms * Math.abs(w));
  const Tshaft = o('motor_torque_nm');

  // Which path the motor current takes: the chain conducts only in the regeneration and
  // pedal-charging modes (drive_mode 1, 2); otherwise a generating current is the controller's.
  const chain = s.regen_chain_on >= 0.5;
  const mode = o('drive_mode');
  const viaChain = chain && Im < 0 && (mode === 1 || mode === 2);
  const Icm = viaChain ? 0 : Im;
  const Ich = viaChain ? -Im : 0;
  const Vrect = o('rectifier_v');
  const etaB = s.boost_efficiency;
  const Iout = V !== 0 ? (etaB * Vrect * Ich) / V : 0;
  // The road model reports a duty while motoring; regenerating through the controller it has
  // none, and the MTF's ratio is then the motor's terminal voltage over the bus voltage.
  const duty = o('controller_duty');
  const d = Icm < 0 && V !== 0 ? Vm / V : duty;

  // Rider. The crank junction's flow is the drivetrain's crank side, ω/g, the MTF's own kinematics:
  // this graph has no freewheel element. The rider's cadence (pedal_rpm) is 0 while coasting
  // (native/road_rider.h), and then Tc = 0, so bonds 21–24 carry no power either way.
  const wc = w / o('gear_ratio');
  // The road model puts the crank torque on the thesis's pedal bond e1 (it is e1's meaning there).
  const Tc = o('e1');
  const etaD = s.drivetrain_efficiency;
  const gear = o('gear_ratio');
  const Twheel_rider = (etaD * Tc) / gear;

  // The bike.
  const Fdrag = o('drag_force_n');
  const vAir = o('air_speed_mps');
  const Froll = motion * o('crr_now') * m * g * Math.cos(theta);
  const Fgrade = m * g * Math.sin(theta);
  const Fbrake = o('brake_force_n');
  const Tbear = motion * (s.tfr_nm + s.tff_nm);
  const Fi = m * a;
  const Tiw = (J * a) / r;
  // The wheel's drive torque: what reaches the wheel from motor and rider, less bearings and
  // the wheels' own inertia, passed through TF r to the bike.
  const Fwheel = (Tshaft + (s.rider_power_w > 0 ? Twheel_rider : 0) - (s.tfr_nm + s.tff_nm > 0 ? Tbear : 0) - (J > 0 ? Tiw : 0)) / r;
  const drag = s.cda_m2 > 0 ? Fdrag : 0;
  const roll = s.crr > 0 ? Froll : 0;
  // Walking: the rider pushes the bike at walking speed; the push is what balances the bike.
  const walking = s.rider_walks >= 0.5 && o('rider_state') === RIDER_STATE_WALKING;
  const Fwalk = walking ? Fi + drag + roll + Fgrade + Fbrake - Fwheel : 0;

  const ctrlLoss = Ib + (chain ? Iout : 0) - d * Icm;
  const out = new Map<number, EffortFlow>([
    [1, { effort: o('battery_ocv_v'), flow: Ib }],
    [2, { effort: packRseries_ohm(s, o('soc'), Ib) * Ib, flow: Ib }],
    [3, { effort: Vrc, flow: Ib }],
    [4, { effort: Vrc, flow: iR1 }],
    [5, { effort: Vrc, flow: Ib - iR1 }],
    [6, { effort: V, flow: Ib }],
    [7, { effort: V, flow: ctrlLoss }],
    [8, { effort: V, flow: d * Icm }],
    // The controller's side of the motor terminal: d·V while it conducts; with no current
    // through it the terminal floats at the motor's own voltage.
    [9, { effort: Icm !== 0 ? d * V : Vm, flow: Icm }],
    [10, { effort: Vm, flow: Im }],
    [11, { effort: Vm, flow: Ich }],
    [12, { effort: Vm - Vrect, flow: Ich }],
    [13, { effort: (1 - etaB) * Vrect, flow: Ich }],
    [14, { effort: etaB * Vrect, flow: Ich }],
    [15, { effort: V, flow: Iout }],
    [16, { effort: Rt * Im, flow: Im }],
    [17, { effort: E, flow: Im }],
    [18, { effort: Ke * Im, flow: w }],
    [19, { effort: Tnl, flow: w }],
    [20, { effort: Tshaft, flow: w }],
    [21, { effort: Tc, flow: wc }],
    [22, { effort: (1 - etaD) * Tc, flow: wc }],
    [23, { effort: etaD * Tc, flow: wc }],
    [24, { effort: Twheel_rider, flow: w }],
    [25, { effort: Tiw, flow: w }],
    [26, { effort: Tbear, flow: w }],
    [27, { effort: Fwheel * r, flow: w }],
    [28, { effort: Fwheel, flow: v }],
    [29, { effort: Fi, flow: v }],
    [30, { effort: Fdrag, flow: v }],
    [31, { effort: Fdrag, flow: vAir }],
    [32, { effort: Fdrag, flow: v - vAir }],
    [33, { effort: Froll, flow: v }],
    [34, { effort: Fgrade, flow: v }],
    [35, { effort: Fbrake, flow: v }],
    [36, { effort: Fwalk, flow: v }],
  ]);
  return out;
}

/** rider_state while the rider walks beside the bike (native/road.c's rider states). */
export const RIDER_STATE_WALKING = 1;

/** The road graph as the running plant, for the view's live mapping (viewAnalysis.ts). */
export function roadLiveTarget(graph: BondGraph, settings: RoadSettings): LiveTarget {
  return {
    graph,
    known: graph.bonds.map((b) => b.number),
    source: (outputs) => roadBondValues(outputs, settings),
    domainOf: roadBondDomain,
    ledger: LEDGER_BY_ROAD_BOND,
  };
}
