/**
 * Ride time as the readout and the Step note show it: minutes and seconds to the
 * hundredth, so one physics step (0.05 s by default) visibly advances it; "0.0 min"
 * hid every step of the first three seconds.
 */

export function formatRideTime(t_s: number): string {
  if (!Number.isFinite(t_s) || t_s < 0) return '—';
  const min = Math.floor(t_s / 60);
  const s = t_s - 60 * min;
  return `${min}:${s.toFixed(2).padStart(5, '0')}`;
}
