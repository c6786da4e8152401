/**
 * The minimal page: pick a thesis scenario, run it to the end in the wasm plant,
 * and show the summary and the speed and voltage against time. Views only:
 * every number comes from src/sim.
 */
import { DRIVE_MODES } from '../sim/plant.ts';
import { parseRouteText } from '../sim/routes.ts';
import { runRide, type RunResult } from '../sim/run.ts';
import { SCENARIOS } from '../sim/scenarios.ts';
import { loadEbikeBrowser } from '../sim/wasm/loadBrowser.ts';
import { plotSeries } from './plotSeries.ts';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const scenarioSelect = $<HTMLSelectElement>('scenario');
const modelSelect = $<HTMLSelectElement>('model');
const runButton = $<HTMLButtonElement>('run');
const status = $<HTMLParagraphElement>('status');

for (const s of SCENARIOS) scenarioSelect.add(new Option(`${s.id} — ${s.title}`, s.id));

function showSummary(id: string, result: RunResult): void {
  const s = result.summary;
  const rows: [string, string][] = [
    ['scenario', id],
    ['model / mode', `${s.model} / ${s.mode}`],
    ['ended by', s.stop_reason],
    ['distance', `${s.distance_mi.toFixed(2)} mi`],
    ['duration', `${s.duration_min.toFixed(1)} min`],
    ['mean current', `${s.mean_current_a.toFixed(3)} A`],
    ['final voltage', `${s.final_voltage_v.toFixed(2)} V`],
    ['speed after launch', `${s.min_speed_mph.toFixed(2)} – ${s.max_speed_mph.toFixed(2)} mph`],
    ['max pedal speed', `${s.max_pedal_rpm.toFixed(0)} rpm`],
    ['battery out / in', `${s.energy_wh.battery_out.toFixed(1)} / ${s.energy_wh.battery_in.toFixed(1)} Wh`],
    ['energy balance error', s.energy_balance_rel_error.toExponential(1)],
  ];
  const table = $<HTMLTableElement>('summary');
  table.replaceChildren(
    ...rows.map(([k, v]) => {
      const tr = document.createElement('tr');
      const th = document.createElement('th');
      const td = document.createElement('td');
      th.textContent = k;
      td.textContent = v;
      tr.append(th, td);
      return tr;
    }),
  );
}

async function start(): Promise<void> {
  const core = await loadEbikeBrowser();
  status.textContent = 'Plant loaded. Pick a scenario and run it.';
  runButton.disabled = false;
  $<HTMLFormElement>('controls').addEventListener('submit', async (event) => {
    event.preventDefault();
    const scenario = SCENARIOS.find((s) => s.id === scenarioSelect.value)!;
    runButton.disabled = true;
    status.classList.remove('error');
    status.textContent = `Running ${scenario.id}…`;
    try {
      const response = await fetch(`${import.meta.env.BASE_URL}routes/${scenario.routeId}.json`);
      if (!response.ok) throw new Error(`route ${scenario.routeId}: HTTP ${response.status}`);
      const route = parseRouteText(await response.text(), `${scenario.routeId}.json`);
      const t0 = performance.now();
      const result = runRide(core, { ...scenario.settings, model_variant: Number(modelSelect.value) }, route.grade, {
        record_interval_s: 10,
      });
      const ms = performance.now() - t0;
      showSummary(scenario.id, result);
      plotSeries($<HTMLCanvasElement>('plot'), result.series!);
      status.textContent = `${scenario.id}: ${DRIVE_MODES[scenario.settings.drive_mode ?? 0]} mode, ran in ${ms.toFixed(1)} ms.`;
    } catch (e) {
      status.classList.add('error');
      status.textContent = (e as Error).message;
    } finally {
      runButton.disabled = false;
    }
  });
}

runButton.disabled = true;
start().catch((e: Error) => {
  status.classList.add('error');
  status.textContent = `Could not start the plant: ${e.message}`;
});
