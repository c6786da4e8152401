/**
 * The sticky readout bar: Play, Pause, the status line and the present values, on screen in
 * every view and at the top of a phone's screen while the map or a chart is below it. Play and
 * Pause are commands on the bus, which the ride view carries out (it checks its fields first);
 * their enabled state follows the ride's status.
 */
import { showReadouts, type RestContext } from '../readouts.ts';
import { isTerminalStatus } from '../rideStatusText.ts';
import type { ViewContext } from './context.ts';

const READOUTS: [id: string, label: string][] = [
  ['speed', 'Speed'], ['rpm', 'Cadence'], ['voltage', 'Voltage'], ['current', 'Current'], ['power', 'Power'],
  ['soc', 'Charge'], ['motor-temp', 'Motor'], ['rider', 'Rider'], ['distance', 'Distance'], ['time', 'Time'],
];

// Static markup: labels from the table above, no user data.
const BAR_MARKUP = `
<div class="ride-bar-buttons">
  <button id="run" type="button" data-testid="run">Play</button>
  <button id="pause" type="button" data-testid="pause">Pause</button>
</div>
<p id="status" role="status" aria-live="polite"></p>
<section class="readouts" aria-label="Present values">
${READOUTS.map(([id, label]) => `  <div><span>${label}</span><output id="readout-${id}" data-testid="readout-${id}" title="No ride yet: press Play, Step or To the end.">—</output></div>`).join('\n')}
</section>`;

export function mountRideBar(el: HTMLElement, ctx: ViewContext): () => void {
  el.innerHTML = BAR_MARKUP;
  const run = el.querySelector<HTMLButtonElement>('#run')!;
  const pause = el.querySelector<HTMLButtonElement>('#pause')!;
  const status = el.querySelector<HTMLElement>('#status')!;
  const sayLine = (line: { text: string; error: boolean }) => {
    status.textContent = line.text;
    status.classList.toggle('error', line.error);
  };
  sayLine(ctx.bus.lastLine);
  // Route work longer than 200 ms shows its progress and Cancel under the status line.
  ctx.ride.showRouteProgress?.(status);
  const onRun = () => ctx.bus.command('play');
  const onPause = () => ctx.bus.command('pause');
  run.addEventListener('click', onRun);
  pause.addEventListener('click', onPause);
  /** The last status event's settings and board: a bike at rest is worded by them (atRest.ts). */
  let rest: RestContext = {};
  const off = [
    ctx.bus.observeStatusLine(sayLine),
    ctx.bus.observeStatus((s) => {
      rest = { settings: s.settings, board: s.firmware !== undefined };
      run.disabled = s.playing || isTerminalStatus(s.plantStatus);
      pause.disabled = !s.playing;
    }),
    ctx.bus.observeSnapshots((snap) => showReadouts(el, snap.outputs, ctx.units(), ctx.ride.state?.().model === 'road', rest)),
  ];
  return () => {
    for (const stop of off) stop();
    el.replaceChildren();
  };
}
