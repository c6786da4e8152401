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
  /** A shipped graph id (public/bondgraphs/ID.json). */
  graph: string;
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
    intro:
      'The wheel inertia J and the body mass M are rigidly coupled by the radius r. Only one of them can be a state: find which, and write its equation with the other eliminated.',
    tasks: [{ kind: 'causality' }, { kind: 'states' }, { kind: 'equation', state: 'p3' }],
  },
  {
    id: 'ebike',
    title: 'Figure 4.15: the e-bike',
    graph: 'fig4-15',
    names: { TF_inv_r: 'rinv' },
    intro:
      'The thesis plant: pedals through the gear, three rigidly coupled inertias, the hub motor and the battery. Three inertias but how many states? Then the battery equation and the bike’s speed time constant.',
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
    names: { TF_inv_r: 'rinv' },
    intro: 'The same bike with the electrical half-arrows drawn charging. Does turning half-arrows around change the causality or the states?',
    tasks: [{ kind: 'causality' }, { kind: 'states' }],
  },
];
