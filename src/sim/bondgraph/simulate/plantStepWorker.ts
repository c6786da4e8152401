/**
 * The plant's step response off the main thread: two adaptive runs of the C plant cost
 * O(horizon·|λ|max) steps, a few ms for the shipped figures but seconds for a stiff edit (a tiny
 * inertia or resistance). Loads the wasm and figure 4.15 (the plant's bond directions) once, and
 * trusts nothing it is sent: the graph is parsed and matched to the plant again.
 */
import { loadEbikeBrowser } from '../../wasm/loadBrowser.ts';
import { parseBondGraph } from '../parse.ts';
import { planPlantStep, plantStepResponse } from './plantStep.ts';
import type { PlantStepReply, PlantStepRequest } from './plantStepProtocol.ts';

const ready = Promise.all([
  loadEbikeBrowser(),
  fetch(`${import.meta.env.BASE_URL}bondgraphs/fig4-15.json`).then(async (r) => {
    if (!r.ok) throw new Error(`could not load figure 4.15 (HTTP ${r.status})`);
    return parseBondGraph(await r.text(), 'fig4-15.json');
  }),
]);

const scope = self as unknown as { onmessage: ((e: MessageEvent<PlantStepRequest>) => void) | null; postMessage(r: PlantStepReply): void };

scope.onmessage = (ev) => {
  const { id, json, fileName, element, t_s, outputs } = ev.data;
  void ready.then(
    ([core, plantGraph]) => {
      const t0 = performance.now();
      let reply: PlantStepReply;
      try {
        const plan = planPlantStep(parseBondGraph(json, fileName), plantGraph, outputs);
        if (!plan.ok) reply = { id, ok: false, reason: plan.reason };
        else if (!plan.inputs.has(element)) reply = { id, ok: false, reason: `the plant has no counterpart of the source ${element}` };
        else reply = { id, ok: true, result: plantStepResponse(core, plan, element, t_s), cpu_ms: performance.now() - t0 };
      } catch (e) {
        reply = { id, ok: false, reason: (e as Error).message };
      }
      scope.postMessage(reply);
    },
    (e: Error) => scope.postMessage({ id, ok: false, reason: `the plant could not be loaded: ${e.message}` }),
  );
};
