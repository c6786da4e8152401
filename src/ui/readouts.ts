/**
 * The present values in the readout bar (src/ui/shell/rideBar.ts), looked up under its element. The road model adds state of charge, motor
 * temperature and what the rider is doing; the thesis variants have none of these,
 * so their readouts say so instead of showing zeros. A value outside the plausibility bounds
 * (sim/plausibility.ts) reads "… ⚠", its reason in the tooltip (the bar has room for a number, not a sentence).
 */
import { outputId, type OutputName } from '../sim/plant.ts';
import { cadenceFlag, packVoltageFlag, speedFlag, windingFlag } from '../sim/plausibility.ts';
import { riderStateText } from './bike/riderState.ts';
import { atRest, type AtRestInput } from './atRest.ts';
import { formatRideTime } from './rideTime.ts';
import type { Units } from './unitSystem.ts';

const IDS = ['speed', 'rpm', 'voltage', 'current', 'power', 'soc', 'motor-temp', 'rider', 'distance', 'time'];

/** The status event's settings and whether the board is in the loop: what a bike at rest is (atRest.ts) depends on them. */
export type RestContext = Pick<AtRestInput, 'settings' | 'board'>;

export function showReadouts(root: ParentNode, o: Float64Array, u: Units, road: boolean, rest: RestContext = {}): void {
  const $ = (id: string) => root.querySelector<HTMLElement>(`#${id}`)!;
  const get = (name: OutputName) => o[outputId(name)];
  // Before the first step the outputs are the plant's algebra at rest (the thesis plant's stall current
  // V/Re = 2.49 A at 0 mph), not anything the ride did: nothing to read yet.
  if (get('time_s') === 0) {
    for (const id of IDS) {
      const el = $(`readout-${id}`);
      el.textContent = '—';
      el.title = 'No ride yet: press Play, Step or To the end.';
    }
    return;
  }
  for (const id of IDS) {
    const el = $(`readout-${id}`);
    el.removeAttribute('title');
    el.classList.remove('flagged', 'wraps');
    delete el.dataset.flag;
  }
  show($('readout-speed'), `${u.speed(get('speed_mps')).toFixed(2)} ${u.speedLabel}`, speedFlag(get('speed_mps')));
  // The road model's cadence is the rider's (native/road_rider.h): 0 on the freewheel while the bike rolls on (motor or momentum).
  const freewheeling = road && get('pedal_rpm') === 0 && get('speed_mps') > 0 && get('rider_state') === 0;
  show($('readout-rpm'), `${get('pedal_rpm').toFixed(0)} rpm${freewheeling ? ' (not pedalling)' : ''}`, cadenceFlag(get('pedal_rpm')));
  // The note wraps rather than ending in an ellipsis ("0 rpm (not pedall…") in a narrow readout column.
  if (freewheeling) {
    $('readout-rpm').classList.add('wraps');
    $('readout-rpm').title = 'Not pedalling: the cranks stand on the freewheel while the bike rolls on.';
  }
  show($('readout-voltage'), `${get('voltage_v').toFixed(2)} V`, packVoltageFlag(get('voltage_v')));
  $('readout-current').textContent = `${get('current_a').toFixed(3)} A`;
  $('readout-power').textContent = `${(get('voltage_v') * get('current_a')).toFixed(0)} W`;
  $('readout-soc').textContent = road ? `${(get('soc') * 100).toFixed(1)} %` : '— (road model)';
  if (road) show($('readout-motor-temp'), `${get('motor_temp_c').toFixed(1)} °C`, windingFlag(get('motor_temp_c')));
  else $('readout-motor-temp').textContent = '— (road model)';
  const status = get('status');
  // plant.h PLANT_STALLED: at rest, worded as the status line words it (held, standing or stalled).
  const still = status === 5 ? atRest({ road, settings: rest.settings, soc: road ? get('soc') : undefined, board: rest.board }).word : undefined;
  $('readout-rider').textContent = still ?? (road ? riderStateText(get('rider_state')) : 'riding');
  $('readout-distance').textContent = `${u.distance(get('distance_m')).toFixed(3)} ${u.distanceLabel}`;
  $('readout-time').textContent = formatRideTime(get('time_s'));
}

function show(el: HTMLElement, text: string, flag: string | undefined): void {
  el.textContent = flag ? `${text} ⚠` : text;
  if (!flag) return;
  el.title = flag;
  el.classList.add('flagged');
  el.dataset.flag = 'true';
}
