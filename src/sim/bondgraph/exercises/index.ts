/**
 * Guided bond-graph exercises (issue 13, Build 6): the catalogue, an exercise prepared for its
 * graph with checked tasks and SCAP hints, and the progress store. docs/bondgraph.md, "Exercises".
 */
export { EXERCISES, type Exercise, type TaskSpec } from './catalogue.ts';
export { prepareExercise, ExerciseGraphError, type PreparedExercise, type PreparedTask, type TaskKind } from './prepare.ts';
export { EQUATION_POINTS, EQUATION_REL_TOL, type CheckResult, type Hint } from './checks.ts';
export * from './progress.ts';
