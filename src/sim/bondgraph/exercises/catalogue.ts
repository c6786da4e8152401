/**
 * The guided exercises: on the panel's built-in figures (4.11, 4.3, 4.15, 4.16) and on textbook
 * graphs. Each lists its tasks; the answers are never written here — the engine (checks.ts) gets
 * them from the causality procedure, the derivation and the eigenvalues of the graph as loaded, so
 * an exercise stays right if a figure's file changes. Only the wording, the state asked for and
 * the stated tolerance of a time constant are the exercise's own.
 */

export type TaskSpec =
  | { kind: 'causality' }
  | { kind: 'states' }
  | { kind: 'equation'; state: string }
  | {
      kind: 'timeConstant';
      /** The state whose mode is meant (the mode it dominates); the slowest mode when absent. */
      state?: string;
      /** What the mode is called, in the question. */
      name: string;
      /** Relative tolerance stated to the student, e.g. 0.05 for 5 %. */
      tolerance: number;
      /** A physical hint, added to the one from the eigenvalues. */
      hint?: string;
    };

export interface Exercise {
  id: string;
  title: string;
  /** The graph's id: a shipped figure (public/bondgraphs/ID.json) or a textbook graph (../textbook). */
  graph: string;
  source: 'shipped' | 'textbook';
  intro: string;
  /** ASCII parameter names by element id, where the figure's symbol does not make one (names.ts). */
  names?: Readonly<Record<string, string>>;
  tasks: TaskSpec[];
}

export const EXERCISES: readonly Exercise[] = [
  {
    id: 'dc-motor',
    title: 'Figure 4.11: the DC motor',
    graph: 'fig4-11',
    source: 'shipped',
    intro:
      'An armature circuit (Vin, LA, RA) drives a shaft (J, Rb, load torque TL) through the gyrator α. Assign the causality, find the states, write the shaft equation and predict the two time constants.',
    tasks: [
      { kind: 'causality' },
      { kind: 'states' },
      { kind: 'equation', state: 'p6' },
      { kind: 'equation', state: 'p2' },
      {
        kind: 'timeConstant',
        state: 'p6',
        name: 'the mechanical time constant (the mode the shaft momentum p6 dominates)',
        tolerance: 0.05,
        hint: 'Through the gyrator the armature resistance brakes the shaft like a damper of α²/RA N·m·s, in parallel with Rb.',
      },
      {
        kind: 'timeConstant',
        state: 'p2',
        name: 'the electrical time constant (the mode the flux linkage p2 dominates)',
        tolerance: 0.05,
        hint: 'The armature current settles against its own resistance much faster than the shaft moves.',
      },
    ],
  },
  {
    id: 'wheel-slope',
    title: 'Figure 4.3: a wheel on a slope',
    graph: 'fig4-3',
    source: 'shipped',
    intro:
      'The wheel inertia J and the body mass M are rigidly coupled by the radius r. Only one of them can be a state: find which, and write its equation with the other eliminated.',
    tasks: [{ kind: 'causality' }, { kind: 'states' }, { kind: 'equation', state: 'p3' }],
  },
  {
    id: 'ebike',
    title: 'Figure 4.15: the e-bike',
    graph: 'fig4-15',
    source: 'shipped',
    names: { TF_inv_r: 'rinv' },
    intro:
      'The thesis plant: pedals through the gear, three rigidly coupled inertias, the hub motor and the battery. Three inertias but how many states? Then the battery equation and the bike’s speed time constant. (I7 holds the thesis’s weight in N where a mass belongs, as the thesis plant does, so this is the thesis model’s time constant.)',
    tasks: [
      { kind: 'causality' },
      { kind: 'states' },
      { kind: 'equation', state: 'q16' },
      {
        kind: 'timeConstant',
        state: 'p3',
        name: 'the time constant of the bike’s speed (the mode the rear-wheel momentum p3 dominates), coasting against the motor’s back-EMF',
        tolerance: 0.05,
        hint: 'The motor, shorted through Re by the battery, is a damper of α²/Re on the front wheel; all three inertias move together (the effective inertia bt·Jr).',
      },
    ],
  },
  {
    id: 'regen',
    title: 'Figure 4.16: regeneration',
    graph: 'fig4-16',
    source: 'shipped',
    names: { TF_inv_r: 'rinv' },
    intro: 'The same bike with the electrical half-arrows drawn charging. Does turning half-arrows around change the causality or the states?',
    tasks: [{ kind: 'causality' }, { kind: 'states' }],
  },
  {
    id: 'quarter-car',
    title: 'Textbook: a quarter-car suspension',
    graph: 'quarter-car',
    source: 'textbook',
    names: { C2: 'ct', C7: 'cs' },
    intro:
      'A road velocity drives a tyre spring (compliance ct = 1/kt), the wheel mass mu, the suspension spring (cs = 1/ks) and damper bs, and the quarter body ms. Four storages: are all four states? Then the body’s equation and the decay of its bounce.',
    tasks: [
      { kind: 'causality' },
      { kind: 'states' },
      { kind: 'equation', state: 'p10' },
      {
        kind: 'timeConstant',
        state: 'p10',
        name: 'the decay time constant of the body bounce (the mode the body momentum p10 dominates: its envelope e^(−t/τ))',
        tolerance: 0.2,
        hint: 'For a lightly damped mode λ = −ζωn ± jωd, so τ = 1/(ζωn). The body mass on the damper alone gives ζωn ≈ bs/(2·ms); the tyre in series with the spring changes it a little (hence 20 %).',
      },
    ],
  },
  {
    id: 'dc-motor-gear',
    title: 'Textbook: a DC motor with a gear train',
    graph: 'dc-motor-gear',
    source: 'textbook',
    intro:
      'The motor of figure 4.11 driving a load inertia JL through a gear of ratio n (load speed = n·motor speed). Rotor and load are rigidly geared: which inertia keeps its state, and what inertia does the motor feel?',
    tasks: [
      { kind: 'causality' },
      { kind: 'states' },
      { kind: 'equation', state: 'p6' },
      {
        kind: 'timeConstant',
        state: 'p6',
        name: 'the mechanical time constant (the mode the rotor momentum p6 dominates)',
        tolerance: 0.05,
        hint: 'The load inertia reflects to the motor shaft as n²·JL; the back-EMF brakes the shaft like a damper Ke²/Ra.',
      },
    ],
  },
  {
    id: 'hydraulic-line',
    title: 'Textbook: a hydraulic line',
    graph: 'hydraulic-line',
    source: 'textbook',
    intro:
      'A pump pressure drives oil through two pipe segments, each a laminar resistance, a fluid inertance and a compliance, into an orifice (taken at its linearised resistance R11, the slope of Δp = K·Q·|Q| at 0.1 L/s). Efforts are pressures, flows volume flows.',
    tasks: [{ kind: 'causality' }, { kind: 'states' }, { kind: 'equation', state: 'q10' }],
  },
];
