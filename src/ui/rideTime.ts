/**
 * Ride time as the readout and the Step note show it: minutes and seconds to the
 * hundredth, so one physics step (0.05 s by default) visibly advances it; "0.0 min"
 * hid every step of the first three seconds.
 */
import type { StatusEvent } from '../sim/schedulerProtocol.ts';

export function formatRideTime(t_s: number): string {
  if (!Number.isFinite(t_s) || t_s < 0) return '—';
  const min = Math.floor(t_s / 60);
  const s = t_s - 60 * min;
  return `${min}:${s.toFixed(2).padStart(5, '0')}`;
}

/** What the status line says after Step: where the ride is and how long a step is. */
export function stepNote(s: Pick<StatusEvent, 'time_s' | 'dt_s' | 'plantStatus'>): string {
  if (s.plantStatus !== 'running') return `Ride ended: ${s.plantStatus} at ${formatRideTime(s.time_s)}.`;
  return `Stepped to ${formatRideTime(s.time_s)} (min:s): one step is ${s.dt_s} s of riding. Play runs the steps continuously.`;
}
