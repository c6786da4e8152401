/**
 * Messages between the analysis panel and the plant-step worker (plantStepWorker.ts): the graph
 * on screen (its JSON text), the source to step and the sample times of the linear model's step
 * response; the answer is the plant's Δy per unit step (plantStep.ts) or why there is none.
 */
import type { PlantStepResult } from './plantStep.ts';

export interface PlantStepRequest {
  id: number;
  json: string;
  fileName: string;
  /** The stepped source's element id (Se1, Se4, Se8, Se12). */
  element: string;
  t_s: number[];
  /** The linear model's output names (StateSpace.outputs), to be matched to the plant's. */
  outputs: string[];
}

export type PlantStepReply = { id: number; ok: true; result: PlantStepResult; cpu_ms: number } | { id: number; ok: false; reason: string };
