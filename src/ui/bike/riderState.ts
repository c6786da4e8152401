/**
 * The road model's rider_state output as words, and the moments it changes: the
 * stops and walks the charts mark and the summary counts. The numbering is
 * road.c's (native/road.h documents it); the thesis variants always report 0.
 * State 3 comes only with the plant's "stalled" status, whose mark and words (held,
 * standing or stalled, by what asks the bike to move) are atRest.ts's: the chart marks
 * the status's start once, not the rider state as well.
 */
// road.c: RS_RIDE, RS_WALK, RS_STAND (standing a stop sign's dwell), RS_HELD (the rider holds the bike at rest: no roll-back).
export const RIDER_STATES = ['riding', 'walking', 'stopped at a stop sign', 'held at rest'] as const;

export const riderStateText = (v: number): string => RIDER_STATES[v] ?? `state ${v}`;

export interface RideEvent {
  time_s: number;
  distance_m: number;
  label: string;
  kind: 'change' | 'stop' | 'walk' | 'rest';
}

const KIND: Record<number, RideEvent['kind'] | undefined> = { 1: 'walk', 2: 'stop' };

/** Rows where the rider_state enters walking or a stop sign; `last` is the state before the first row. */
export function riderEvents(rows: { time_s: number; distance_m: number; rider_state: number }[], last: number): { events: RideEvent[]; last: number } {
  const events: RideEvent[] = [];
  for (const r of rows) {
    if (r.rider_state !== last) {
      const kind = KIND[r.rider_state];
      if (kind) events.push({ time_s: r.time_s, distance_m: r.distance_m, label: riderStateText(r.rider_state), kind });
      last = r.rider_state;
    }
  }
  return { events, last };
}
