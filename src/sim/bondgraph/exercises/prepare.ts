/**
 * An exercise made concrete for one loaded graph: its tasks, each with a prompt, the choices where
 * there are some, a check and a hint (checks.ts). The causality task becomes one task per bond, in
 * bond-number order: the student fixes each stroke and the hint names the SCAP step that fixed it.
 */
import { assignCausality, type Causality } from '../causality.ts';
import { deriveStateSpace, type StateSpace } from '../derive.ts';
import type { BondGraph } from '../types.ts';
import {
  causalityHint,
  checkCausality,
  checkEquation,
  checkStates,
  checkTimeConstant,
  equationHint,
  statesHint,
  timeConstantHint,
  type CheckResult,
  type Hint,
} from './checks.ts';
import type { Exercise } from './catalogue.ts';
import { exerciseNames, type ExerciseNames } from './names.ts';

export type TaskKind = 'causality' | 'states' | 'equation' | 'timeConstant';

export interface PreparedTask {
  /** Stable within the exercise, the key of its progress: "causality-3", "states", "equation-p6", "tau-p6". */
  id: string;
  kind: TaskKind;
  prompt: string;
  /** Causality: the two ends of the bond (element ids). */
  choices?: { value: string; label: string }[];
  /** What the answer may use (equations) or look like, for the student. */
  help?: string;
  check(answer: string): CheckResult;
  hint(): Hint;
}

export interface PreparedExercise {
  exercise: Exercise;
  graph: BondGraph;
  causality: Causality;
  stateSpace: StateSpace;
  names: ExerciseNames;
  tasks: PreparedTask[];
}

export class ExerciseGraphError extends Error {}

export function prepareExercise(exercise: Exercise, graph: BondGraph): PreparedExercise {
  const causality = assignCausality(graph);
  if (causality.conflicts.length) {
    throw new ExerciseGraphError(`${exercise.title}: the graph has a causal conflict at ${causality.conflicts[0].element}, so it cannot be an exercise`);
  }
  const ss = deriveStateSpace(graph, causality);
  const names = exerciseNames(graph, ss, exercise.names);
  const label = (id: string) => {
    const e = graph.elements.find((x) => x.id === id)!;
    return e.label ? `${id} (${e.label})` : id;
  };
  const tasks: PreparedTask[] = [];
  for (const spec of exercise.tasks) {
    switch (spec.kind) {
      case 'causality':
        for (const b of [...graph.bonds].sort((x, y) => x.number - y.number)) {
          tasks.push({
            id: `causality-${b.number}`,
            kind: 'causality',
            prompt: `Bond ${b.number} (${b.from} → ${b.to}): at which end is the causal stroke, the end that receives the effort?`,
            choices: [b.from, b.to].map((id) => ({ value: id, label: label(id) })),
            check: (a) => checkCausality(causality, b.number, a),
            hint: () => causalityHint(causality, b.number),
          });
        }
        break;
      case 'states':
        tasks.push({
          id: 'states',
          kind: 'states',
          prompt: 'Name the state variables: the momentum p or displacement q of each storage that is a state, with its bond number (e.g. p2, q5).',
          help: 'Separate them with commas or spaces; element ids (I2) are accepted too.',
          check: (a) => checkStates(graph, causality, ss, a),
          hint: () => statesHint(graph, causality),
        });
        break;
      case 'equation': {
        const state = spec.state;
        if (!ss.states.includes(state)) throw new ExerciseGraphError(`${exercise.title}: ${state} is not a state of ${graph.fileName} (its states are ${ss.states.join(', ')})`);
        tasks.push({
          id: `equation-${state}`,
          kind: 'equation',
          prompt: `Write d${state}/dt as an expression of the states, the inputs and the parameters.`,
          help: `Names: ${describeNames(names)}. Operators + - * / ^ and parentheses, e.g. e1 - RA*p2/LA.`,
          check: (a) => checkEquation(graph, causality, names, state, a),
          hint: () => equationHint(graph, causality, ss, state),
        });
        break;
      }
      case 'timeConstant': {
        const pct = `${100 * spec.tolerance} %`;
        tasks.push({
          id: `tau-${spec.state ?? 'slowest'}`,
          kind: 'timeConstant',
          prompt: `Predict ${spec.name}, in seconds, within ${pct}.`,
          help: 'A number of seconds (0.08, 8e-2 or 80 ms).',
          check: (a) => checkTimeConstant(ss, spec.state, spec.tolerance, a),
          hint: () => timeConstantHint(ss, causality, spec.state, spec.hint),
        });
        break;
      }
    }
  }
  return { exercise, graph, causality, stateSpace: ss, names, tasks };
}

function describeNames(n: ExerciseNames): string {
  const params = n.parameters.map((p) => `${p.name} = ${p.value} (${p.element})`).join(', ');
  return `states ${n.states.join(', ')}; inputs ${n.inputs.join(', ')}; parameters ${params}`;
}
