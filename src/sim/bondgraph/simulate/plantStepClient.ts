/**
 * The page's side of the plant-step worker (plantStepWorker.ts): one worker, started on first use
 * and kept (it holds the loaded wasm). A newer request supersedes an older one: the older resolves
 * with reason "superseded", and if it is still running the worker is terminated (a stiff run
 * cannot be interrupted otherwise) and a fresh one started. A worker that does not answer within
 * PLANT_STEP_BUDGET_MS is terminated and the request answered with the reason.
 */
import type { PlantStepReply, PlantStepRequest } from './plantStepProtocol.ts';

export const PLANT_STEP_BUDGET_MS = 20_000;

let worker: Worker | undefined;
let next = 1;
let waiting: { id: number; done: (r: PlantStepReply) => void; timer: ReturnType<typeof setTimeout> } | undefined;

function spawn(): Worker {
  const w = new Worker(new URL('./plantStepWorker.ts', import.meta.url), { type: 'module' });
  w.onmessage = (ev: MessageEvent<PlantStepReply>) => {
    if (waiting?.id !== ev.data.id) return;
    const { done, timer } = waiting;
    waiting = undefined;
    clearTimeout(timer);
    done(ev.data);
  };
  w.onerror = (ev) => {
    ev.preventDefault?.();
    finish(`the plant-step worker failed: ${ev.message || 'it could not be started'}`, true);
  };
  return w;
}

function finish(reason: string, kill: boolean): void {
  const w = waiting;
  waiting = undefined;
  if (kill) {
    worker?.terminate();
    worker = undefined;
  }
  if (!w) return;
  clearTimeout(w.timer);
  w.done({ id: w.id, ok: false, reason });
}

/** The plant's response to a unit step on `element` at the times t_s, or why there is none. */
export function plantStepInWorker(json: string, fileName: string, element: string, t_s: number[], outputs: string[]): Promise<PlantStepReply> {
  if (waiting) finish('superseded', true);
  worker ??= spawn();
  const id = next++;
  const req: PlantStepRequest = { id, json, fileName, element, t_s, outputs };
  return new Promise((resolve) => {
    const timer = setTimeout(() => finish(`the plant did not answer within ${PLANT_STEP_BUDGET_MS / 1000} s (a very stiff graph?) and was stopped`, true), PLANT_STEP_BUDGET_MS);
    waiting = { id, done: resolve, timer };
    worker!.postMessage(req);
  });
}
